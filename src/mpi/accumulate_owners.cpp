// Pass 1 with owner accumulation (Accumulation::kOwners, the default; docs/mpi.md): each rendered
// row is cut by triangle owner, and every rank adds its own triangles' slices in view order.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/mpi/mpi_common.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

namespace {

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

}  // namespace

void AccumulateOwners(PassOne& pass) {
  const int rank = Rank(), size = Size();
  PolygonalAccumulator& accumulator = pass.accumulator;
  SharedCounters counters(rank);
  OwnersPassOne owners(pass.num_triangles, pass.cameras.size(), pass.alpha, accumulator,
                       pass.quiet);
  RenderClaimed(
      pass.cameras, pass.engine, pass.threads, counters,
      [&](size_t v, ViewHits& hits) {
        if (pass.fault_hook) pass.fault_hook(rank, v);
        pass.store.Append(hits);
        pass.mine.push_back(v);
        owners.Offer(v, hits);
      },
      [&](ViewHits& hits) { accumulator.Prepare(hits); });
  owners.Drain();
  accumulator.MutableViews() = std::move(owners.Views());
  // Every rank's range of sums to every rank: copies, so every rank holds the single-process sums.
  const auto t_reduce = std::chrono::steady_clock::now();
  double* sums = accumulator.RawSums();
  for (int r = 0; r < size; ++r) {
    BroadcastDoubles(sums + 6 * owners.Bound(r), 6 * (owners.Bound(r + 1) - owners.Bound(r)), r);
  }
  pass.seconds_reduce = SecondsSince(t_reduce);
}

}  // namespace terrainfo::mpi
