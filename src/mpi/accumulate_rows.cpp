// Pass 1 with exact accumulation (Accumulation::kRows, docs/mpi.md): every rank sends its rows to
// rank 0, which adds them in view order.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/mpi/mpi_common.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

namespace {

// Pass 1's rows travel as a small header and then, from and into the rows' own vectors (no
// packing, Open MPI's single-copy transfer on a node), the ids, areas, log2 a and a^α: 28 bytes
// per nonzero, prepared by the rank that rendered the row, as in one process.
struct RowHeader {
  uint64_t view, count;
  double total, unit;
  uint64_t area_codes;
};

// Starts the five sends; `h` and `row` must live until they complete.
void SendRow(size_t view, RowHeader& h, const ViewHits& row, MPI_Request* requests) {
  h = {view, row.size(), row.total, row.unit, row.area_codes ? 1u : 0u};
  const int n = ToCount(row.size(), "a channel row");
  if (row.log2_areas.size() != row.size() || row.pow_areas.size() != row.size()) {
    throw Error("internal: a pass-1 row was not prepared");
  }
  std::lock_guard<std::mutex> lock(MpiMutex());
  MPI_Isend(&h, sizeof h, MPI_BYTE, 0, kTagPass1, MPI_COMM_WORLD, &requests[0]);
  MPI_Isend(row.ids.data(), n, MPI_UINT32_T, 0, kTagPass1Data, MPI_COMM_WORLD, &requests[1]);
  MPI_Isend(row.areas.data(), n, MPI_DOUBLE, 0, kTagPass1Data, MPI_COMM_WORLD, &requests[2]);
  MPI_Isend(row.log2_areas.data(), n, MPI_DOUBLE, 0, kTagPass1Data, MPI_COMM_WORLD, &requests[3]);
  MPI_Isend(row.pow_areas.data(), n, MPI_DOUBLE, 0, kTagPass1Data, MPI_COMM_WORLD, &requests[4]);
}

// Receives the row whose header `source` sent first (messages from one source keep their order).
// The caller holds the MPI mutex. Returns the row's view.
size_t ReceiveRow(int source, ViewHits& row) {
  RowHeader h{};
  MPI_Recv(&h, sizeof h, MPI_BYTE, source, kTagPass1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  const int n = ToCount(h.count, "a channel row");
  row.Clear();
  row.total = h.total;
  row.unit = h.unit;
  row.area_codes = h.area_codes != 0;
  row.ids.resize(h.count);
  row.areas.resize(h.count);
  row.log2_areas.resize(h.count);
  row.pow_areas.resize(h.count);
  MPI_Recv(row.ids.data(), n, MPI_UINT32_T, source, kTagPass1Data, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  MPI_Recv(row.areas.data(), n, MPI_DOUBLE, source, kTagPass1Data, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  MPI_Recv(row.log2_areas.data(), n, MPI_DOUBLE, source, kTagPass1Data, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  MPI_Recv(row.pow_areas.data(), n, MPI_DOUBLE, source, kTagPass1Data, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return static_cast<size_t>(h.view);
}

// Pass 1 with exact accumulation (Accumulation::kRows). The ranks render the views they claim
// and keep them for pass 2; the other ranks send each row to rank 0, where the rows of all ranks
// wait until every earlier view is accumulated. So rank 0 adds the views in view order, exactly as
// ComputeChannel does, and gets its bits. On rank 0 a receiving thread takes the rows in as they
// come (polling with short sleeps: a blocking receive would spin a core that renders) and an
// accumulating thread adds them in order, so that a sending rank never waits for an addition.
void RenderAndAddInOrder(PassOne& pass) {
  const std::vector<Camera>& cameras = pass.cameras;
  PolygonalAccumulator& accumulator = pass.accumulator;
  const int rank = Rank(), size = Size();
  const bool root = rank == 0;
  const size_t nv = cameras.size();
  SharedCounters counters(rank);
  Progress progress("channel pass 1/2", nv, pass.quiet);
  std::mutex order_mutex;
  std::condition_variable order_cv;
  std::map<size_t, std::unique_ptr<ViewHits>> waiting;  // rows that came before their turn
  size_t arrived = 0, next = 0;
  bool stop = false;
  std::exception_ptr error;
  const auto offer = [&](size_t v, std::unique_ptr<ViewHits> row) {
    std::lock_guard<std::mutex> lock(order_mutex);
    waiting.emplace(v, std::move(row));
    ++arrived;
    order_cv.notify_all();
  };
  const auto fail_with = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(order_mutex);
    if (!error) error = e;
    stop = true;
    order_cv.notify_all();
  };

  std::thread receiver, adder;
  if (root) {
    adder = std::thread([&] {
      try {
        for (;;) {
          std::unique_ptr<ViewHits> ready;
          {
            std::unique_lock<std::mutex> lock(order_mutex);
            order_cv.wait(lock, [&] { return stop || next >= nv || waiting.count(next) > 0; });
            if (stop || next >= nv) return;
            auto it = waiting.find(next);
            ready = std::move(it->second);
            waiting.erase(it);
          }
          accumulator.AddView(*ready);  // view order: ComputeChannel's sums, bit for bit
          progress.Add();
          std::lock_guard<std::mutex> lock(order_mutex);
          ++next;
          order_cv.notify_all();
        }
      } catch (...) {
        fail_with(std::current_exception());
      }
    });
  }
  if (root && size > 1) {
    receiver = std::thread([&] {
      try {
        for (;;) {
          {
            std::lock_guard<std::mutex> lock(order_mutex);
            if (stop || arrived >= nv) return;
          }
          int flag = 0;
          auto row = std::make_unique<ViewHits>();
          size_t v = 0;
          {
            std::lock_guard<std::mutex> lock(MpiMutex());
            MPI_Status status;
            MPI_Iprobe(MPI_ANY_SOURCE, kTagPass1, MPI_COMM_WORLD, &flag, &status);
            if (flag) v = ReceiveRow(status.MPI_SOURCE, *row);
          }
          if (!flag) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            continue;
          }
          offer(v, std::move(row));
        }
      } catch (...) {
        fail_with(std::current_exception());
      }
    });
  }
  const auto join = [&] {
    if (receiver.joinable()) receiver.join();
    if (adder.joinable()) adder.join();
  };
  // A rank other than 0 sends without waiting for rank 0 to take the row (nonblocking sends, a
  // few in flight, each with its own buffer), so it goes on rendering meanwhile.
  struct Outgoing {
    RowHeader header;
    ViewHits row;  // sent from its own vectors: no copy
    MPI_Request requests[5] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL, MPI_REQUEST_NULL,
                               MPI_REQUEST_NULL, MPI_REQUEST_NULL};
  };
  constexpr size_t kInFlight = 4;
  std::deque<Outgoing> outgoing;  // consume runs one call at a time
  const auto complete_sent = [&](bool all) {
    std::lock_guard<std::mutex> lock(MpiMutex());
    while (!outgoing.empty()) {
      int done = 0;
      if (all || outgoing.size() >= kInFlight) {
        MPI_Waitall(5, outgoing.front().requests, MPI_STATUSES_IGNORE);
        done = 1;
      } else {
        MPI_Testall(5, outgoing.front().requests, &done, MPI_STATUSES_IGNORE);
      }
      if (!done) break;
      outgoing.pop_front();
    }
  };
  try {
    RenderClaimed(
        cameras, pass.engine, pass.threads, counters,
        [&](size_t v, ViewHits& hits) {
          if (pass.fault_hook) pass.fault_hook(rank, v);
          pass.store.Append(hits);
          pass.mine.push_back(v);
          if (root) {
            auto row = std::make_unique<ViewHits>();
            std::swap(*row, hits);  // taken, not copied (the queue's pool gets an empty row)
            offer(v, std::move(row));
            return;
          }
          complete_sent(false);
          outgoing.emplace_back();
          Outgoing& out = outgoing.back();
          std::swap(out.row, hits);
          SendRow(v, out.header, out.row, out.requests);
        },
        [&](ViewHits& hits) { accumulator.Prepare(hits); });
    complete_sent(true);
  } catch (...) {
    fail_with(std::current_exception());
    join();
    throw;
  }
  join();
  if (error) std::rethrow_exception(error);
  if (root && next != nv) throw Error("MPI: pass 1 ended with views missing");
}

}  // namespace

void AccumulateRows(PassOne& pass) {
  RenderAndAddInOrder(pass);
  // Rank 0 holds the sums of the whole view set, in view order; every rank gets them.
  const auto t_reduce = std::chrono::steady_clock::now();
  PolygonalAccumulator& accumulator = pass.accumulator;
  const size_t nv = pass.cameras.size();
  BroadcastDoubles(accumulator.RawSums(), accumulator.NumRawSums());
  std::vector<double> packed;
  if (Rank() == 0) {
    for (const ViewStats& st : accumulator.MutableViews()) {
      packed.insert(packed.end(), {st.total, st.entropy_bits, static_cast<double>(st.hits)});
    }
  }
  packed.resize(3 * nv);
  BroadcastDoubles(packed.data(), packed.size());
  std::vector<ViewStats> views(nv);
  for (size_t v = 0; v < nv; ++v) {
    views[v] = {packed[3 * v], packed[3 * v + 1], static_cast<size_t>(packed[3 * v + 2])};
  }
  accumulator.MutableViews() = std::move(views);
  pass.seconds_reduce = SecondsSince(t_reduce);
}

}  // namespace terrainfo::mpi
