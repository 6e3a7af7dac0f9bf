#pragma once
// The visibility channel across MPI ranks (`mpirun -np K terrainfo channel`, docs/mpi.md).
//
// Pass 1: the ranks share the views dynamically — each rank's render threads claim the next
// unrendered view from a counter on rank 0 (an MPI one-sided fetch-and-add), so a rank holding
// slow views never leaves the others idle. The per-triangle sums are then combined in double in
// a fixed order (Accumulation below) and shared, and every rank derives the same polygonal
// measures. Pass 2: each rank evaluates the viewpoint measures of its own views (from its sparse
// store, or by re-rendering them) in parallel; rank 0 gathers them.
//
// With Accumulation::kRows or kOwners the outputs are bitwise those of ComputeChannel for any K.
// Code: this function in channel_mpi.cpp, the strategies of pass 1 in accumulate_{owners,rows,
// sums}.cpp, the row gather in row_gather.cpp; channel_runner_mpi.h puts it behind ChannelRunner.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "src/channel/channel.h"

namespace terrainfo::mpi {

// How pass 1 combines the ranks' views (docs/mpi.md):
//  kRows: every rank sends its rendered, prepared rows to rank 0, which accumulates all
//    views in view order — bitwise the single-process sums; rank 0's accumulation and its
//    incoming row traffic (28 bytes per nonzero) bound the scaling.
//  kSums: every rank accumulates its own views; the 6·|Z| sums are reduced along a fixed binomial
//    tree — |Z| × 6 × 8 bytes per rank whatever the views, but the order of additions differs
//    from one process (≈1e-16 relative on the sums, more on measures that cancel).
//  kOwners (default): every rank owns a contiguous range of triangles; each rendered row is cut
//    by owner and each slice sent to its owner, which adds its triangles' slices in view order —
//    bitwise the single-process sums, with the accumulation and the traffic spread over the
//    ranks; the ranges are then copied to every rank (|Z| × 6 × 8 bytes in all).
enum class Accumulation { kRows, kSums, kOwners };

struct DistributedChannelInfo {
  int ranks = 1;
  std::vector<size_t> views_per_rank;  // pass-1 views each rank rendered (rank 0 only)
  double seconds_reduce = 0;           // the reduction (or gather) and broadcast of the sums
  size_t reduce_bytes = 0;             // |Z| × 6 accumulators × 8 bytes
};

// The rows of pass 1, still held by the ranks that rendered them, streamed to rank 0 in view order.
class RowGather {
 public:
  virtual ~RowGather() = default;
  // Collective: on rank 0 calls consume(v, row) for v = 0, 1, ..., one at a time; the other ranks
  // send their rows (decoded from their sparse store, or re-rendered when it overflowed).
  virtual void ForEachRow(const std::function<void(size_t, const ViewHits&)>& consume) = 0;
};

// ComputeChannel across the ranks of MPI_COMM_WORLD; every rank calls it with the same arguments
// (options.on_row is not used: ask for `gather` instead). Every rank gets the polygonal measures;
// the viewpoint measures, the store figures and `info` are complete on rank 0 only. `gather`, when
// given, receives the rows' gatherer (for --keep-channel), valid while `cameras` and `engine` live.
// options.fault_hook(rank, v) runs on the rank that rendered view v, before its row is used in
// pass 1 (tests make one rank fail with it: tests/mpi/).
ChannelResult ComputeChannelDistributed(const std::vector<Camera>& cameras, size_t num_triangles,
                                        const VisibilityEngine& engine,
                                        const ChannelOptions& options,
                                        Accumulation accumulation = Accumulation::kOwners,
                                        DistributedChannelInfo* info = nullptr,
                                        std::unique_ptr<RowGather>* gather = nullptr);

}  // namespace terrainfo::mpi
