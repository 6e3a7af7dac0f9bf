#include "mpi/channel_mpi.h"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <list>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "channel/area_code.h"
#include "channel/measures.h"
#include "channel/parallel_for.h"
#include "channel/sparse_store.h"
#include "core/error.h"
#include "core/progress.h"
#include "mpi/session.h"

namespace terrainfo::mpi {

namespace {

constexpr int kTagReduce = 101, kTagRow = 102, kTagPass1 = 103, kTagPass1Data = 104,
              kTagSlice = 105, kTagSliceData = 106;
constexpr size_t kRowHeader = 34;
constexpr size_t kChunkDoubles = size_t{1} << 19;  // 4 MiB per message of the reduction

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

int ToCount(size_t n, const char* what) {
  if (n > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw Error(std::string("MPI message too large: ") + what);
  }
  return static_cast<int>(n);
}

// MPI_THREAD_SERIALIZED: any thread may call MPI, one at a time.
std::mutex& MpiMutex() {
  static std::mutex m;
  return m;
}

// Job-wide counters on rank 0, reached with one-sided atomics (no rank has to answer requests,
// so rank 0 renders like every other rank): [0] the next view to claim, [1] views accumulated
// (pass 1), [2] views evaluated (pass 2).
class SharedCounters {
 public:
  explicit SharedCounters(int rank) {
    const MPI_Aint bytes = rank == 0 ? 3 * sizeof(uint64_t) : 0;
    MPI_Win_allocate(bytes, sizeof(uint64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &base_, &win_);
    MPI_Win_lock_all(0, win_);
    if (rank == 0) {
      auto* p = static_cast<uint64_t*>(base_);
      p[0] = p[1] = p[2] = 0;
      MPI_Win_sync(win_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  ~SharedCounters() {
    // Freeing the window is collective: never while unwinding from an error (the job is about to
    // be aborted, and the other ranks would not come).
    if (std::uncaught_exceptions() > 0) return;
    MPI_Win_unlock_all(win_);
    MPI_Win_free(&win_);
  }
  SharedCounters(const SharedCounters&) = delete;
  SharedCounters& operator=(const SharedCounters&) = delete;

  // Atomically adds `add` to counter `slot` and returns its previous value (thread-safe).
  uint64_t FetchAdd(int slot, uint64_t add) {
    std::lock_guard<std::mutex> lock(MpiMutex());
    uint64_t previous = 0;
    MPI_Fetch_and_op(&add, &previous, MPI_UINT64_T, 0, slot, MPI_SUM, win_);
    MPI_Win_flush(0, win_);
    return previous;
  }

 private:
  void* base_ = nullptr;
  MPI_Win win_ = MPI_WIN_NULL;
};

// Rows rendered by this rank's threads, consumed in the order they were claimed (ascending view
// indices), one at a time — as ForEachViewOrdered does for a whole view set.
struct ClaimQueue {
  std::mutex mutex;
  std::condition_variable cv;
  size_t claimed = 0, turn = 0, max_ahead = 0;
  bool exhausted = false, draining = false, stop = false;
  std::map<size_t, std::pair<size_t, std::unique_ptr<ViewHits>>> pending;  // by claim sequence
  std::vector<std::unique_ptr<ViewHits>> pool;
  std::exception_ptr error;
};

void ClaimWorker(ClaimQueue& q, const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                 SharedCounters& counters, const std::function<void(size_t, ViewHits&)>& consume,
                 const std::function<void(ViewHits&)>& prepare) {
  try {
    std::unique_ptr<EngineWorker> worker = engine.NewWorker();
    for (;;) {
      std::unique_ptr<ViewHits> row;
      size_t v, seq;
      {
        std::unique_lock<std::mutex> lock(q.mutex);
        q.cv.wait(lock, [&] { return q.stop || q.exhausted || q.claimed < q.turn + q.max_ahead; });
        if (q.stop || q.exhausted) return;
        // Claimed under the queue's lock: this rank's claims, and so its sequence, ascend.
        v = static_cast<size_t>(counters.FetchAdd(0, 1));
        if (v >= cameras.size()) {
          q.exhausted = true;
          q.cv.notify_all();
          return;
        }
        seq = q.claimed++;
        if (!q.pool.empty()) {
          row = std::move(q.pool.back());
          q.pool.pop_back();
        } else {
          row = std::make_unique<ViewHits>();
        }
      }
      worker->Render(cameras[v], *row);
      if (prepare) prepare(*row);
      std::unique_lock<std::mutex> lock(q.mutex);
      q.pending.emplace(seq, std::make_pair(v, std::move(row)));
      if (q.draining) continue;
      q.draining = true;
      for (auto it = q.pending.find(q.turn); it != q.pending.end() && !q.stop;
           it = q.pending.find(q.turn)) {
        const size_t view = it->second.first;
        std::unique_ptr<ViewHits> ready = std::move(it->second.second);
        q.pending.erase(it);
        lock.unlock();
        consume(view, *ready);
        lock.lock();
        q.pool.push_back(std::move(ready));
        ++q.turn;
        q.cv.notify_all();
      }
      q.draining = false;
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(q.mutex);
    if (!q.error) q.error = std::current_exception();
    q.stop = true;
    q.draining = false;
    q.cv.notify_all();
  }
}

// consume(v, row) may take the row's contents (swap them out).
void RenderClaimed(const std::vector<Camera>& cameras, const VisibilityEngine& engine, int threads,
                   SharedCounters& counters, const std::function<void(size_t, ViewHits&)>& consume,
                   const std::function<void(ViewHits&)>& prepare) {
  ClaimQueue q;
  q.max_ahead = 2 * static_cast<size_t>(threads) + 1;
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&] { ClaimWorker(q, cameras, engine, counters, consume, prepare); });
  }
  ClaimWorker(q, cameras, engine, counters, consume, prepare);
  for (auto& th : pool) th.join();
  if (q.error) std::rethrow_exception(q.error);
}

// Rank `root`'s n doubles to every rank.
void BroadcastDoubles(double* data, size_t n, int root = 0) {
  for (size_t off = 0; off < n; off += kChunkDoubles) {
    MPI_Bcast(data + off, static_cast<int>(std::min(kChunkDoubles, n - off)), MPI_DOUBLE, root,
              MPI_COMM_WORLD);
  }
}

// Sums `data` (n doubles) over the ranks into every rank, in a fixed order: a binomial tree in
// which rank r adds the partial sums of rank r + 2^k after its own (step k = 0, 1, ...), so rank
// 0 ends with ((s0 + s1) + (s2 + s3)) + ... whatever the timing; then a broadcast (a copy).
// MPI_Allreduce would leave the order to the library's algorithm choice.
void AllreduceSumFixedOrder(double* data, size_t n, int rank, int size) {
  std::vector<double> buffer;
  for (int step = 1; step < size; step <<= 1) {
    if (rank % (2 * step) != 0) {  // this subtree's sums go to rank − step; done
      for (size_t off = 0; off < n; off += kChunkDoubles) {
        MPI_Send(data + off, static_cast<int>(std::min(kChunkDoubles, n - off)), MPI_DOUBLE,
                 rank - step, kTagReduce, MPI_COMM_WORLD);
      }
      break;
    }
    if (rank + step >= size) continue;
    buffer.resize(std::min(kChunkDoubles, n));
    for (size_t off = 0; off < n; off += kChunkDoubles) {
      const size_t count = std::min(kChunkDoubles, n - off);
      MPI_Recv(buffer.data(), static_cast<int>(count), MPI_DOUBLE, rank + step, kTagReduce,
               MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      double* d = data + off;
      for (size_t i = 0; i < count; ++i) d[i] += buffer[i];
    }
  }
  BroadcastDoubles(data, n);
}

// Every rank's doubles, concatenated in rank order, on every rank (or on rank 0 only).
std::vector<double> GatherDoubles(const std::vector<double>& mine, int size, bool all,
                                  std::vector<int>* counts_out = nullptr) {
  const int count = ToCount(mine.size(), "gathered values");
  std::vector<int> counts(static_cast<size_t>(size)), displs(static_cast<size_t>(size));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  size_t total = 0;
  for (int r = 0; r < size; ++r) {
    displs[r] = ToCount(total, "gathered values");
    total += static_cast<size_t>(counts[r]);
  }
  std::vector<double> out(total);
  if (all) {
    MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, out.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, MPI_COMM_WORLD);
  } else {
    MPI_Gatherv(mine.data(), count, MPI_DOUBLE, out.data(), counts.data(), displs.data(),
                MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }
  if (counts_out) *counts_out = counts;
  return out;
}

// A row as bytes, for the --keep-channel gather (RowGatherImpl): view, count, total, unit,
// area-code flag, ids, then the areas — as 16-bit area codes when the row holds code values
// (analytic areas: exact, channel/area_code.h), else as doubles: 6 or 12 bytes per nonzero.
void PackRow(size_t view, const ViewHits& h, std::vector<uint8_t>& out) {
  const uint64_t v = view, n = h.size();
  const bool codes = h.area_codes;
  out.resize(kRowHeader + n * (codes ? 6 : 12));
  uint8_t* p = out.data();
  std::memcpy(p, &v, 8);
  std::memcpy(p + 8, &n, 8);
  std::memcpy(p + 16, &h.total, 8);
  std::memcpy(p + 24, &h.unit, 8);
  p[32] = codes ? 1 : 0;
  p[33] = 0;
  p += kRowHeader;
  if (n == 0) return;
  std::memcpy(p, h.ids.data(), n * 4);
  p += n * 4;
  if (codes) {
    for (size_t k = 0; k < n; ++k) {
      const uint16_t c = AreaToCode(h.areas[k]);
      std::memcpy(p + 2 * k, &c, 2);
    }
  } else {
    std::memcpy(p, h.areas.data(), n * 8);
  }
}

// Returns the row's view.
size_t UnpackRow(const std::vector<uint8_t>& in, ViewHits& h) {
  h.Clear();
  if (in.size() < kRowHeader) throw Error("MPI: a truncated channel row arrived");
  uint64_t v = 0, n = 0;
  std::memcpy(&v, in.data(), 8);
  std::memcpy(&n, in.data() + 8, 8);
  const bool codes = in[32] != 0;
  if (in.size() != kRowHeader + n * (codes ? 6 : 12)) {
    throw Error("MPI: a channel row of the wrong size arrived");
  }
  std::memcpy(&h.total, in.data() + 16, 8);
  std::memcpy(&h.unit, in.data() + 24, 8);
  h.area_codes = codes;
  const uint8_t* p = in.data() + kRowHeader;
  h.ids.resize(n);
  h.areas.resize(n);
  if (n == 0) return static_cast<size_t>(v);
  std::memcpy(h.ids.data(), p, n * 4);
  p += n * 4;
  if (codes) {
    for (size_t k = 0; k < n; ++k) {
      uint16_t c;
      std::memcpy(&c, p + 2 * k, 2);
      h.areas[k] = CodeToArea(c);
    }
  } else {
    std::memcpy(h.areas.data(), p, n * 8);
  }
  return static_cast<size_t>(v);
}

class RowGatherImpl final : public RowGather {
 public:
  RowGatherImpl(const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                std::unique_ptr<SparseChannelStore> store, std::vector<size_t> mine,
                std::vector<int> owner)
      : cameras_(cameras),
        engine_(engine),
        store_(std::move(store)),
        mine_(std::move(mine)),
        owner_(std::move(owner)) {}

  void ForEachRow(const std::function<void(size_t, const ViewHits&)>& consume) override {
    const int rank = Rank();
    ViewHits row;
    std::vector<uint8_t> bytes;
    if (rank != 0) {
      // Own rows in ascending order: rank 0 asks for rows in view order, so the row it waits for
      // is always the next one its owner sends — no deadlock.
      for (size_t k = 0; k < mine_.size(); ++k) {
        LocalRow(k, row);
        PackRow(mine_[k], row, bytes);
        MPI_Send(bytes.data(), ToCount(bytes.size(), "a channel row"), MPI_BYTE, 0, kTagRow,
                 MPI_COMM_WORLD);
      }
      return;
    }
    size_t k = 0;
    for (size_t v = 0; v < owner_.size(); ++v) {
      if (owner_[v] == 0) {
        LocalRow(k++, row);
      } else {
        MPI_Status status;
        MPI_Probe(owner_[v], kTagRow, MPI_COMM_WORLD, &status);
        int count = 0;
        MPI_Get_count(&status, MPI_BYTE, &count);
        bytes.resize(static_cast<size_t>(count));
        MPI_Recv(bytes.data(), count, MPI_BYTE, owner_[v], kTagRow, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        UnpackRow(bytes, row);
      }
      consume(v, row);
    }
  }

 private:
  void LocalRow(size_t k, ViewHits& row) {
    if (!store_->overflowed()) {
      store_->Decode(k, row);
      return;
    }
    if (!worker_) worker_ = engine_.NewWorker();
    worker_->Render(cameras_[mine_[k]], row);
  }

  const std::vector<Camera>& cameras_;
  const VisibilityEngine& engine_;
  std::unique_ptr<SparseChannelStore> store_;
  std::vector<size_t> mine_;  // this rank's views, ascending (= its store's rows)
  std::vector<int> owner_;    // per view, the rank that rendered it
  std::unique_ptr<EngineWorker> worker_;
};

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
void PassOneRows(const std::vector<Camera>& cameras, const VisibilityEngine& engine, int threads,
                 bool quiet, bool fail, PolygonalAccumulator& accumulator,
                 SparseChannelStore& store, std::vector<size_t>& mine) {
  const int rank = Rank(), size = Size();
  const bool root = rank == 0;
  const size_t nv = cameras.size();
  SharedCounters counters(rank);
  Progress progress("channel pass 1/2", nv, quiet);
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
        cameras, engine, threads, counters,
        [&](size_t v, ViewHits& hits) {
          if (fail) throw Error("view " + cameras[v].name + ": failure injected for the test");
          store.Append(hits);
          mine.push_back(v);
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

// Pass 1 with owner accumulation (Accumulation::kOwners). Rank r owns the triangles
// [bounds[r], bounds[r + 1]), |Z| split evenly. The rank that renders a view computes the view's
// statistics from its whole row, as PolygonalAccumulator::AddView does (H(Z|v) is a sum in row
// order), and cuts the prepared row into one slice per owner: contiguous parts of a row sorted by
// triangle id (analytic areas), else a stable partition. Every owner gets a slice of every view,
// empty ones too (a header alone), so it knows when a view is complete, and adds the slices of its
// triangles in view order, holding the ones that come early. A triangle's six sums take only its
// own entries, one per view, so they are ComputeChannel's, bit for bit, for any K; the ranks then
// copy each other's ranges (no addition). A slice travels as ids and areas (12 bytes per nonzero);
// its owner prepares it again. No thread is added: the thread that consumes a rank's rows sends,
// receives and adds between renders, and waits on nothing — every rank sends to every rank, so
// none may block until another takes its slices.
struct SliceHeader {
  uint64_t view, count, hits;                  // entries in this slice; entries in the whole row
  uint64_t area_codes;                         // ViewHits::area_codes of the row
  double total, entropy_bits, log_at, at_pow;  // a_t(v), H(Z|v), log2 a_t(v), a_t(v)^(1−α)
};

struct Slice {
  SliceHeader header{};
  std::shared_ptr<ViewHits> row;  // the rendered row or, when received, the slice alone
  size_t begin = 0, end = 0;      // the slice's entries in `row`
};

class OwnersPassOne {
 public:
  OwnersPassOne(size_t num_triangles, size_t num_views, double alpha,
                PolygonalAccumulator& accumulator, bool quiet)
      : rank_(Rank()),
        size_(Size()),
        nv_(num_views),
        alpha_(alpha),
        accumulator_(accumulator),
        bounds_(static_cast<size_t>(size_) + 1),
        views_(num_views),
        registered_(num_views, 0),
        progress_("channel pass 1/2", num_views, quiet) {
    for (int r = 0; r <= size_; ++r) {
      bounds_[r] = num_triangles * static_cast<size_t>(r) / static_cast<size_t>(size_);
    }
  }
  ~OwnersPassOne() {
    // Unwinding from an error (the job is about to be aborted): slices may still be in transfer,
    // so their buffers are left allocated rather than freed under MPI.
    if (!outgoing_.empty()) new std::list<Outgoing>(std::move(outgoing_));
    if (!incoming_.empty()) new std::list<Incoming>(std::move(incoming_));
  }
  OwnersPassOne(const OwnersPassOne&) = delete;
  OwnersPassOne& operator=(const OwnersPassOne&) = delete;

  // The first triangle of rank r's range (r = K: |Z|).
  size_t Bound(int r) const { return bounds_[r]; }

  // A row this rank rendered, prepared; its contents are taken. One call at a time.
  void Offer(size_t v, ViewHits& hits) {
    if (hits.log2_areas.size() != hits.size() || hits.pow_areas.size() != hits.size()) {
      throw Error("internal: a pass-1 row was not prepared");
    }
    // Taken in exchange for a spare row, whose vectors the next render reuses.
    std::shared_ptr<ViewHits> row = Spare(spare_rows_, kSpareRows);
    std::swap(*row, hits);
    const SliceHeader header = ViewHeader(v, *row);
    std::vector<Slice> slices(static_cast<size_t>(size_));
    const std::vector<uint32_t>& ids = row->ids;
    if (std::is_sorted(ids.begin(), ids.end())) {
      if (!ids.empty()) Owner(ids.back(), v);  // throws beyond the mesh
      size_t begin = 0;
      for (int r = 0; r < size_; ++r) {
        const size_t end =
            r + 1 == size_ ? ids.size()
                           : static_cast<size_t>(
                                 std::lower_bound(ids.begin() + static_cast<std::ptrdiff_t>(begin),
                                                  ids.end(), bounds_[r + 1]) -
                                 ids.begin());
        slices[r] = {header, row, begin, end};
        begin = end;
      }
    } else {
      std::vector<std::shared_ptr<ViewHits>> parts(static_cast<size_t>(size_));
      for (auto& part : parts) {
        part = Spare(spare_slices_, kSpareSlices);
        part->Clear();
      }
      for (size_t k = 0; k < ids.size(); ++k) {
        const int r = Owner(ids[k], v);
        ViewHits& part = *parts[r];
        part.ids.push_back(ids[k]);
        part.areas.push_back(row->areas[k]);
        part.log2_areas.push_back(row->log2_areas[k]);
        part.pow_areas.push_back(row->pow_areas[k]);
      }
      for (int r = 0; r < size_; ++r) slices[r] = {header, parts[r], 0, parts[r]->size()};
    }
    {
      std::lock_guard<std::mutex> lock(MpiMutex());
      for (int r = 0; r < size_; ++r) {
        if (r == rank_) continue;
        Outgoing& out = outgoing_.emplace_back();
        const Slice& s = slices[r];
        out.header = s.header;
        out.header.count = s.end - s.begin;
        out.row = s.row;
        MPI_Isend(&out.header, sizeof out.header, MPI_BYTE, r, kTagSlice, MPI_COMM_WORLD,
                  &out.requests[0]);
        if (out.header.count == 0) continue;
        const int n = ToCount(out.header.count, "a channel row's slice");
        const ViewHits& h = *s.row;
        MPI_Isend(h.ids.data() + s.begin, n, MPI_UINT32_T, r, kTagSliceData, MPI_COMM_WORLD,
                  &out.requests[1]);
        MPI_Isend(h.areas.data() + s.begin, n, MPI_DOUBLE, r, kTagSliceData, MPI_COMM_WORLD,
                  &out.requests[2]);
      }
    }
    Slice own = std::move(slices[rank_]);
    own.header.count = own.end - own.begin;
    Register(std::move(own));
    Poll();
    AddReady();
  }

  // After the last render: takes in and adds the remaining slices, until every view is added here
  // and every slice sent has been taken by its owner.
  void Drain() {
    for (;;) {
      const bool moved = Poll();
      AddReady();
      if (next_ >= nv_ && outgoing_.empty()) break;
      if (!moved) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  // The whole view set's statistics, in view order (complete after Drain).
  std::vector<ViewStats>& Views() { return views_; }

 private:
  struct Outgoing {
    SliceHeader header{};
    std::shared_ptr<ViewHits> row;  // sent from its own vectors: no copy
    MPI_Request requests[3] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL, MPI_REQUEST_NULL};
  };
  struct Incoming {
    Slice slice;
    MPI_Request requests[2] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL};
  };

  // A row no slice uses any more, from `spares` (which keeps up to `keep`), or a new one: the
  // vectors of rows and slices are reused rather than allocated (and faulted in) for every view.
  static std::shared_ptr<ViewHits> Spare(std::vector<std::shared_ptr<ViewHits>>& spares,
                                         size_t keep) {
    for (const auto& spare : spares) {
      if (spare.use_count() == 1) return spare;
    }
    auto row = std::make_shared<ViewHits>();
    if (spares.size() < keep) spares.push_back(row);
    return row;
  }

  int Owner(uint32_t id, size_t v) const {
    if (id >= bounds_.back()) {
      throw Error("MPI: view " + std::to_string(v) + " holds a triangle beyond the mesh");
    }
    return static_cast<int>(std::upper_bound(bounds_.begin() + 1, bounds_.end(), size_t{id}) -
                            (bounds_.begin() + 1));
  }

  // The view's statistics, from the whole row, with AddView's arithmetic.
  SliceHeader ViewHeader(size_t v, const ViewHits& row) const {
    SliceHeader h{v, 0, row.size(), row.area_codes ? 1u : 0u, row.total, 0, 0, 0};
    if (row.total > 0) {
      double sum_alog = 0;
      for (size_t k = 0; k < row.size(); ++k) sum_alog += row.areas[k] * row.log2_areas[k];
      h.log_at = std::log2(row.total);
      h.entropy_bits = h.log_at - sum_alog / row.total;
      h.at_pow = std::pow(row.total, 1.0 - alpha_);
    }
    return h;
  }

  void Register(Slice slice) {
    const size_t v = slice.header.view;
    if (v >= nv_ || registered_[v]) {
      throw Error("MPI: a slice of view " + std::to_string(v) + " arrived twice");
    }
    registered_[v] = 1;
    views_[v] = {slice.header.total, slice.header.entropy_bits,
                 static_cast<size_t>(slice.header.hits)};
    pending_.emplace(v, std::move(slice));
  }

  // Takes in the slices that have come and completes the sends; true when anything moved.
  bool Poll() {
    bool moved = false;
    std::vector<Slice> received;
    {
      std::lock_guard<std::mutex> lock(MpiMutex());
      for (;;) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagSlice, MPI_COMM_WORLD, &flag, &status);
        if (!flag) break;
        moved = true;
        Incoming& in = incoming_.emplace_back();
        SliceHeader& h = in.slice.header;
        const int source = status.MPI_SOURCE;
        MPI_Recv(&h, sizeof h, MPI_BYTE, source, kTagSlice, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        std::shared_ptr<ViewHits> row = Spare(spare_slices_, kSpareSlices);
        const size_t n = h.count;
        row->ids.resize(n);
        row->areas.resize(n);
        row->area_codes = h.area_codes != 0;
        in.slice.end = n;
        if (n > 0) {
          const int count = ToCount(n, "a channel row's slice");
          // Posted in the order of the headers: messages from one source keep their order.
          MPI_Irecv(row->ids.data(), count, MPI_UINT32_T, source, kTagSliceData, MPI_COMM_WORLD,
                    &in.requests[0]);
          MPI_Irecv(row->areas.data(), count, MPI_DOUBLE, source, kTagSliceData, MPI_COMM_WORLD,
                    &in.requests[1]);
        }
        in.slice.row = std::move(row);
      }
      for (auto it = incoming_.begin(); it != incoming_.end();) {
        int done = 0;
        MPI_Testall(2, it->requests, &done, MPI_STATUSES_IGNORE);
        if (!done) {
          ++it;
          continue;
        }
        received.push_back(std::move(it->slice));
        it = incoming_.erase(it);
        moved = true;
      }
      for (auto it = outgoing_.begin(); it != outgoing_.end();) {
        int done = 0;
        MPI_Testall(3, it->requests, &done, MPI_STATUSES_IGNORE);
        if (!done) {
          ++it;
          continue;
        }
        it = outgoing_.erase(it);
        moved = true;
      }
    }
    for (Slice& s : received) {
      const size_t v = s.header.view;
      for (size_t k = 0; k < s.row->size(); ++k) {
        const uint32_t id = s.row->ids[k];
        if (id < bounds_[rank_] || id >= bounds_[rank_ + 1]) {
          throw Error("MPI: view " + std::to_string(v) + " sent a triangle of another rank");
        }
      }
      // log2 a and a^α again, by the owner: Prepare is deterministic, so these are the bits the
      // rendering rank computed, for 12 bytes per nonzero on the network instead of 28.
      accumulator_.Prepare(*s.row);
      Register(std::move(s));
    }
    return moved;
  }

  // Adds, for this rank's triangles, the slices whose every earlier view has been added.
  void AddReady() {
    double* sums = accumulator_.RawSums();
    for (auto it = pending_.find(next_); it != pending_.end(); it = pending_.find(next_)) {
      const Slice& s = it->second;
      const SliceHeader& h = s.header;
      if (h.total > 0) {  // AddView's additions, field by field: the same bits
        const ViewHits& row = *s.row;
        for (size_t k = s.begin; k < s.end; ++k) {
          const double a = row.areas[k], pw = row.pow_areas[k];
          double* t = sums + 6 * static_cast<size_t>(row.ids[k]);
          t[0] += a;
          t[1] += a * row.log2_areas[k];
          t[2] += a * h.log_at;
          t[3] += a * h.entropy_bits;
          t[4] += pw * h.at_pow;
          t[5] += pw;
        }
      }
      pending_.erase(it);
      ++next_;
      progress_.Add();
    }
  }

  const int rank_, size_;
  const size_t nv_;
  const double alpha_;
  PolygonalAccumulator& accumulator_;
  std::vector<size_t> bounds_;
  std::vector<ViewStats> views_;
  std::vector<uint8_t> registered_;
  std::map<size_t, Slice> pending_;  // slices of this rank's triangles not yet added, by view
  size_t next_ = 0;                  // the next view to add
  std::list<Outgoing> outgoing_;     // sends not yet complete (stable addresses)
  std::list<Incoming> incoming_;     // receives not yet complete
  std::vector<std::shared_ptr<ViewHits>> spare_rows_, spare_slices_;
  const size_t kSpareRows = 4, kSpareSlices = 4 * static_cast<size_t>(size_) + 4;
  Progress progress_;
};

void PassOneOwners(const std::vector<Camera>& cameras, const VisibilityEngine& engine, int threads,
                   size_t num_triangles, double alpha, bool quiet, bool fail,
                   PolygonalAccumulator& accumulator, SparseChannelStore& store,
                   std::vector<size_t>& mine, double& seconds_reduce) {
  const int rank = Rank(), size = Size();
  const size_t nv = cameras.size();
  SharedCounters counters(rank);
  OwnersPassOne pass(num_triangles, nv, alpha, accumulator, quiet);
  RenderClaimed(
      cameras, engine, threads, counters,
      [&](size_t v, ViewHits& hits) {
        if (fail) throw Error("view " + cameras[v].name + ": failure injected for the test");
        store.Append(hits);
        mine.push_back(v);
        pass.Offer(v, hits);
      },
      [&](ViewHits& hits) { accumulator.Prepare(hits); });
  pass.Drain();
  accumulator.MutableViews() = std::move(pass.Views());
  // Every rank's range of sums to every rank: copies, so every rank holds the single-process sums.
  const auto t_reduce = std::chrono::steady_clock::now();
  double* sums = accumulator.RawSums();
  for (int r = 0; r < size; ++r) {
    BroadcastDoubles(sums + 6 * pass.Bound(r), 6 * (pass.Bound(r + 1) - pass.Bound(r)), r);
  }
  seconds_reduce = SecondsSince(t_reduce);
}

}  // namespace

ChannelResult ComputeChannelDistributed(const std::vector<Camera>& cameras, size_t num_triangles,
                                        const VisibilityEngine& engine,
                                        const ChannelOptions& options, Accumulation accumulation,
                                        DistributedChannelInfo* info,
                                        std::unique_ptr<RowGather>* gather) {
  options.Check();
  const int rank = Rank(), size = Size();
  const bool root = rank == 0;
  const size_t nv = cameras.size();
  ChannelResult result;
  result.threads = ResolveThreads(options.threads);
  if (result.threads > 1 && !ThreadsSerialized()) {
    if (root) Warn("the MPI library does not allow threads to call it: one thread per rank");
    result.threads = 1;
  }

  auto t0 = std::chrono::steady_clock::now();
  PolygonalAccumulator accumulator(num_triangles, options.alpha);
  auto store = std::make_unique<SparseChannelStore>(options.store_budget_bytes);
  std::vector<size_t> mine;  // the views this rank rendered, in claim (= ascending) order
  double seconds_reduce = 0;
  const size_t reduce_bytes = accumulator.NumRawSums() * sizeof(double);
  // The MPI test (tests/mpi/mpi_equal_test.sh) makes one rank fail in the middle of pass 1.
  const char* fail_rank = std::getenv("TERRAINFO_MPI_TEST_FAIL_RANK");
  const bool fail = fail_rank != nullptr && std::atoi(fail_rank) == rank;
  if (accumulation == Accumulation::kOwners) {
    PassOneOwners(cameras, engine, result.threads, num_triangles, options.alpha,
                  options.quiet || !root, fail, accumulator, *store, mine, seconds_reduce);
  } else if (accumulation == Accumulation::kRows) {
    PassOneRows(cameras, engine, result.threads, options.quiet || !root, fail, accumulator, *store,
                mine);
    // Rank 0 holds the sums of the whole view set, in view order; every rank gets them.
    const auto t_reduce = std::chrono::steady_clock::now();
    BroadcastDoubles(accumulator.RawSums(), accumulator.NumRawSums());
    std::vector<double> packed;
    if (root) {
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
    seconds_reduce = SecondsSince(t_reduce);
  } else {
    SharedCounters counters(rank);
    Progress progress("channel pass 1/2", nv, options.quiet || !root);
    size_t shown = 0;
    RenderClaimed(
        cameras, engine, result.threads, counters,
        [&](size_t v, ViewHits& hits) {
          if (fail) throw Error("view " + cameras[v].name + ": failure injected for the test");
          accumulator.AddView(hits);
          store->Append(hits);
          mine.push_back(v);
          // Aggregated progress: every rank counts its views on rank 0; rank 0 shows the total.
          const size_t done = static_cast<size_t>(counters.FetchAdd(1, 1)) + 1;
          if (root && done > shown) {
            progress.Add(done - shown);
            shown = done;
          }
        },
        [&](ViewHits& hits) { accumulator.Prepare(hits); });

    const auto t_reduce = std::chrono::steady_clock::now();
    AllreduceSumFixedOrder(accumulator.RawSums(), accumulator.NumRawSums(), rank, size);
    seconds_reduce = SecondsSince(t_reduce);
    if (root && shown < nv) progress.Add(nv - shown);
    // The whole view set's statistics, in view order, on every rank.
    std::vector<double> packed;
    const std::vector<ViewStats>& local = accumulator.MutableViews();
    for (size_t k = 0; k < mine.size(); ++k) {
      packed.insert(packed.end(), {static_cast<double>(mine[k]), local[k].total,
                                   local[k].entropy_bits, static_cast<double>(local[k].hits)});
    }
    std::vector<int> counts;
    const std::vector<double> all = GatherDoubles(packed, size, true, &counts);
    std::vector<ViewStats> views(nv);
    for (size_t at = 0; at + 4 <= all.size(); at += 4) {
      views[static_cast<size_t>(all[at])] = {all[at + 1], all[at + 2],
                                             static_cast<size_t>(all[at + 3])};
    }
    accumulator.MutableViews() = std::move(views);
  }
  // Who rendered which view (pass 2 and the row gather need it).
  std::vector<int> counts;
  const std::vector<double> owned =
      GatherDoubles(std::vector<double>(mine.begin(), mine.end()), size, true, &counts);
  std::vector<int> owner(nv, -1);
  {
    size_t at = 0;
    for (int r = 0; r < size; ++r) {
      for (int k = 0; k < counts[r]; ++k, ++at) {
        const auto v = static_cast<size_t>(owned[at]);
        if (v >= nv || owner[v] >= 0)
          throw Error("MPI: view " + std::to_string(v) + " claimed twice");
        owner[v] = r;
      }
    }
    for (size_t v = 0; v < nv; ++v) {
      if (owner[v] < 0) throw Error("MPI: view " + std::to_string(v) + " was never rendered");
    }
  }
  result.polygonal = accumulator.Finish();
  if (options.adjust_polygonal) options.adjust_polygonal(result.polygonal);
  result.seconds_pass1 = SecondsSince(t0);
  const PolygonalMeasures& m = result.polygonal;
  result.pixels_per_visible_triangle =
      m.nonzeros > 0 ? m.total_area / static_cast<double>(m.nonzeros) : 0.0;

  // Pass 2 on every rank: its own views, from its store while that held them.
  t0 = std::chrono::steady_clock::now();
  const ViewpointEvaluator evaluator(m);
  std::vector<size_t> used;  // local indices (store rows) of this rank's views that saw anything
  for (size_t k = 0; k < mine.size(); ++k) {
    if (m.views[mine[k]].total > 0) used.push_back(k);
  }
  size_t used_total = 0;
  for (size_t v = 0; v < nv; ++v) used_total += m.views[v].total > 0 ? 1 : 0;
  std::vector<ViewpointEvaluator::Row> local_rows(used.size());
  const bool from_store = !store->overflowed();
  {
    SharedCounters counters(rank);
    Progress progress("channel pass 2/2", used_total, options.quiet || !root);
    size_t shown = 0;
    std::mutex shown_mutex;
    const auto evaluate = [&](size_t j, const ViewHits& hits) {
      const size_t v = mine[used[j]];
      if (hits.total != m.views[v].total) {
        throw Error(std::string("engine ") + engine.Name() + " rendered view " + cameras[v].name +
                    " differently in pass 2");
      }
      local_rows[j] = evaluator.Evaluate(hits);
      const size_t done = static_cast<size_t>(counters.FetchAdd(2, 1)) + 1;
      if (root) {
        std::lock_guard<std::mutex> lock(shown_mutex);
        if (done > shown) {
          progress.Add(done - shown);
          shown = done;
        }
      }
    };
    if (from_store) {
      ParallelFor(
          used.size(), result.threads, [] { return ViewHits{}; },
          [&](size_t j, ViewHits& hits) {
            store->Decode(used[j], hits);
            evaluate(j, hits);
          });
    } else {
      struct Renderer {
        std::unique_ptr<EngineWorker> worker;
        ViewHits hits;
      };
      ParallelFor(
          used.size(), result.threads,
          [&] {
            return Renderer{engine.NewWorker(), {}};
          },
          [&](size_t j, Renderer& r) {
            r.worker->Render(cameras[mine[used[j]]], r.hits);
            evaluate(j, r.hits);
          });
    }
    MPI_Barrier(MPI_COMM_WORLD);
    if (root && shown < used_total) progress.Add(used_total - shown);
  }
  std::vector<double> rows_packed;
  for (size_t j = 0; j < used.size(); ++j) {
    const ViewpointEvaluator::Row& r = local_rows[j];
    rows_packed.insert(rows_packed.end(),
                       {static_cast<double>(mine[used[j]]), r.vmi, r.i3, r.vq1, r.vq2, r.vq3});
  }
  const std::vector<double> rows_all = GatherDoubles(rows_packed, size, false);
  int stored = from_store ? 1 : 0, all_stored = 0;
  MPI_Allreduce(&stored, &all_stored, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  unsigned long long bytes = from_store ? store->bytes() : 0, bytes_total = 0;
  MPI_Reduce(&bytes, &bytes_total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  result.second_pass_from_store = all_stored != 0;
  result.store_bytes = result.second_pass_from_store ? static_cast<size_t>(bytes_total) : 0;
  if (root) {
    std::vector<ViewpointEvaluator::Row> rows(nv);
    for (size_t at = 0; at + 6 <= rows_all.size(); at += 6) {
      rows[static_cast<size_t>(rows_all[at])] = {
          rows_all[at + 1], rows_all[at + 2], rows_all[at + 3], rows_all[at + 4], rows_all[at + 5]};
    }
    result.viewpoints = evaluator.Assemble(rows);
  }
  result.seconds_pass2 = SecondsSince(t0);

  if (info) {
    info->ranks = size;
    info->views_per_rank.assign(static_cast<size_t>(size), 0);
    for (int r = 0; r < size; ++r) info->views_per_rank[r] = static_cast<size_t>(counts[r]);
    info->seconds_reduce = seconds_reduce;
    info->reduce_bytes = reduce_bytes;
  }
  if (gather) {
    *gather = std::make_unique<RowGatherImpl>(cameras, engine, std::move(store), std::move(mine),
                                              std::move(owner));
  }
  return result;
}

}  // namespace terrainfo::mpi
