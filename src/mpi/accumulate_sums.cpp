// Pass 1 with per-rank sums (Accumulation::kSums, docs/mpi.md): every rank accumulates the views
// it renders, and the sums are reduced over the ranks in a fixed order. Not bitwise the
// single-process sums: the additions run in another order.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <utility>

#include "src/core/progress.h"
#include "src/mpi/mpi_common.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

namespace {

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

}  // namespace

void AccumulateSums(PassOne& pass) {
  const int rank = Rank(), size = Size();
  const bool root = rank == 0;
  const size_t nv = pass.cameras.size();
  PolygonalAccumulator& accumulator = pass.accumulator;
  std::vector<size_t>& mine = pass.mine;
  SharedCounters counters(rank);
  Progress progress("channel pass 1/2", nv, pass.quiet);
  size_t shown = 0;
  RenderClaimed(
      pass.cameras, pass.engine, pass.threads, counters,
      [&](size_t v, ViewHits& hits) {
        if (pass.fault_hook) pass.fault_hook(rank, v);
        accumulator.AddView(hits);
        pass.store.Append(hits);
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
  pass.seconds_reduce = SecondsSince(t_reduce);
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

}  // namespace terrainfo::mpi
