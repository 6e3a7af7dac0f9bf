#pragma once
// N best views across MPI ranks (`mpirun -np K terrainfo bestviews`, docs/mpi.md).
//
// Each rank holds the sparse channel of its own views (view v belongs to rank v mod K) and the
// transpose of those rows. At each greedy step the ranks agree on the best score with an
// allreduce max-loc, then on the lowest view index whose score is within the tie band (1e-12
// relative) of it with an allreduce min — the single-process rule. The winner's rank computes its
// gain and the triangles it covers and broadcasts them; every rank marks them covered and takes
// their weights off its own views' scores, in the broadcast order. Every score is therefore
// built from the same additions in the same order as in SelectBestViews, and the selection, its
// gains and coverages are bitwise those of the single-process run.
#include <cstddef>
#include <string>
#include <vector>

#include "src/channel/channel_file.h"
#include "src/select/best_views.h"

namespace terrainfo::mpi {

struct DistributedChannel {
  ChannelFile file;            // header and size; `file.channel` holds this rank's rows only
  std::vector<size_t> views;   // the whole-channel index of each local row (ascending)
  ChannelTriangleStats stats;  // over every row, in view order: bitwise ComputeTriangleStats
  size_t num_views = 0, nonzeros = 0;  // of the whole channel
};

// Collective. Every rank reads and verifies the whole file once, keeps its own rows and feeds every
// row to the triangle statistics (so they need no reduction and are exactly the single-process
// ones).
DistributedChannel ReadDistributedChannel(const std::string& path);

// Collective: SelectBestViews(channel, stats, importance, options) over the distributed channel;
// steps, covered, coverage figures and stop_reason on every rank; best_view and best_quality on
// rank 0 only (the selected rows are sent there).
// `stats`: channel.stats (or a copy).
BestViewsResult SelectBestViewsDistributed(const DistributedChannel& channel,
                                           const ChannelTriangleStats& stats,
                                           const std::vector<double>& importance,
                                           const BestViewsOptions& options);

}  // namespace terrainfo::mpi
