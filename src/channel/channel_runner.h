#pragma once
// Where the passes of the channel run: in this process (MakeLocalChannelRunner) or across the
// ranks of an MPI job (src/mpi/channel_runner_mpi.h). A front end chooses the runner once, at
// start-up — an MPI build started by an MPI launcher takes the distributed one — and runs every
// channel through this interface, without knowing which one it holds.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "src/channel/channel.h"

namespace terrainfo {

// How a run was spread over processes (e.g. summary.json's "mpi" block); in one process only
// `ranks` (1) and `views_per_rank` (every view) are set.
struct ChannelRunInfo {
  int ranks = 1;
  std::vector<size_t> views_per_rank;  // pass-1 views each rank rendered (complete on the leader)
  std::string accumulation;            // across ranks: owners, rows or sums
  std::string distribution;            // across ranks: how the views were shared out, in words
  std::string reduction;               // across ranks: how the sums were combined, in words
  size_t sums_bytes = 0;               // across ranks: |Z| × 6 accumulators × 8 bytes
  double seconds_reduce = 0;           // across ranks: combining and sharing the sums
};

// The rows of pass 1, in view order, on the leader (e.g. to write the channel file).
struct ChannelRowSink {
  // Called once, on the leader, before the first row: in one process before pass 1; across ranks
  // after both passes have ended on every rank, so that a rank that fails leaves nothing behind
  // (the place to create the output folder and open the file). May be empty.
  std::function<void()> open;
  // row(v, hits) for v = 0, 1, 2, ..., one call at a time, on the leader.
  std::function<void(size_t view, const ViewHits& hits)> row;
};

class ChannelRunner {
 public:
  virtual ~ChannelRunner() = default;

  // True across MPI ranks (even one), false in one process.
  virtual bool distributed() const = 0;
  // This process prints and writes the outputs: always in one process, rank 0 across ranks.
  virtual bool leader() const = 0;
  // Processes sharing this machine's memory and cores, this one included (1 in one process): an
  // automatic store budget is to be divided by it, and once Run has returned the leader may
  // write on that many times its threads (after UseNodeCores).
  virtual int processes_on_node() const = 0;

  // ComputeChannel, run where this runner runs it; every process calls it with the same
  // arguments. Every process gets the polygonal measures; the viewpoint measures, the store
  // figures and `info` are complete on the leader only. `rows`, when given, receives the pass-1
  // rows (ChannelRowSink); options.on_row, when set, sees them too, on the leader, at the same
  // moment. Throws what ComputeChannel throws (FieldError for bad options first).
  virtual ChannelResult Run(const std::vector<Camera>& cameras, size_t num_triangles,
                            const VisibilityEngine& engine, const ChannelOptions& options,
                            const ChannelRowSink* rows = nullptr,
                            ChannelRunInfo* info = nullptr) = 0;

  // On the leader, once Run has returned: lets the calling thread, and the threads it starts from
  // then on, run on the cores of this machine's other processes, which are done (nothing in one
  // process).
  virtual void UseNodeCores() {}
};

// The runner of this process alone: ComputeChannel.
std::unique_ptr<ChannelRunner> MakeLocalChannelRunner();

}  // namespace terrainfo
