#pragma once
// What the parts of the distributed channel share (src/mpi/channel_mpi.cpp, the three pass-1
// strategies accumulate_*.cpp and row_gather.cpp): message tags, the job's shared counters,
// claiming and rendering views, collectives on doubles, and the interface of a pass-1 strategy.
// Internal to src/mpi/: unlike the public headers, this one includes <mpi.h>.
#include <mpi.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "src/channel/engine.h"
#include "src/channel/measures.h"
#include "src/channel/sparse_store.h"
#include "src/core/camera.h"
#include "src/mpi/channel_mpi.h"

namespace terrainfo::mpi {

// Message tags of the channel's point-to-point traffic.
constexpr int kTagReduce = 101, kTagRow = 102, kTagPass1 = 103, kTagPass1Data = 104,
              kTagSlice = 105, kTagSliceData = 106;
constexpr size_t kChunkDoubles = size_t{1} << 19;  // 4 MiB per message of a reduction or broadcast

double SecondsSince(std::chrono::steady_clock::time_point t0);

// `n` as an MPI count; throws when it does not fit an int (`what` names the message).
int ToCount(size_t n, const char* what);

// MPI_THREAD_SERIALIZED: any thread may call MPI, one at a time, holding this mutex.
std::mutex& MpiMutex();

// Job-wide counters on rank 0, reached with one-sided atomics (no rank has to answer requests,
// so rank 0 renders like every other rank): [0] the next view to claim, [1] views accumulated
// (pass 1), [2] views evaluated (pass 2). Construction and destruction are collective.
class SharedCounters {
 public:
  explicit SharedCounters(int rank);
  ~SharedCounters();
  SharedCounters(const SharedCounters&) = delete;
  SharedCounters& operator=(const SharedCounters&) = delete;

  // Atomically adds `add` to counter `slot` and returns its previous value (thread-safe).
  uint64_t FetchAdd(int slot, uint64_t add);

 private:
  void* base_ = nullptr;
  MPI_Win win_ = MPI_WIN_NULL;
};

// This rank's part of pass 1: its `threads` render the views they claim from counter 0, and
// consume(v, row) takes the rows in the order they were claimed (ascending views), one at a time
// (ForEachClaimedView, channel/ordered_views.h). consume may take the row's contents.
void RenderClaimed(const std::vector<Camera>& cameras, const VisibilityEngine& engine, int threads,
                   SharedCounters& counters, const std::function<void(size_t, ViewHits&)>& consume,
                   const std::function<void(ViewHits&)>& prepare);

// Rank `root`'s n doubles to every rank.
void BroadcastDoubles(double* data, size_t n, int root = 0);

// Every rank's doubles, concatenated in rank order, on every rank (`all`) or on rank 0 only;
// `counts_out` gets each rank's count.
std::vector<double> GatherDoubles(const std::vector<double>& mine, int size, bool all,
                                  std::vector<int>* counts_out = nullptr);

// A pass-1 strategy (Accumulation in channel_mpi.h) on every rank, with the same arguments. It
// leaves, on every rank, the whole view set's sums and view statistics in `accumulator` (what
// ComputeChannel's pass 1 leaves before Finish), this rank's rows in `store` (one per view it
// rendered) and those views, ascending, in `mine`.
struct PassOne {
  const std::vector<Camera>& cameras;
  const VisibilityEngine& engine;
  int threads;
  size_t num_triangles;
  double alpha;
  bool quiet;                                                    // no progress line on this rank
  const std::function<void(int rank, size_t view)>& fault_hook;  // ChannelOptions::fault_hook
  PolygonalAccumulator& accumulator;
  SparseChannelStore& store;
  std::vector<size_t>& mine;
  double seconds_reduce = 0;  // set by the strategy: combining and sharing the sums
};

void AccumulateRows(PassOne& pass);    // accumulate_rows.cpp
void AccumulateSums(PassOne& pass);    // accumulate_sums.cpp
void AccumulateOwners(PassOne& pass);  // accumulate_owners.cpp

// The gather of the rows this rank rendered (`store`'s rows, of the views `mine`, ascending);
// `owner`: per view, the rank that rendered it (row_gather.cpp).
std::unique_ptr<RowGather> MakeRowGather(const std::vector<Camera>& cameras,
                                         const VisibilityEngine& engine,
                                         std::unique_ptr<SparseChannelStore> store,
                                         std::vector<size_t> mine, std::vector<int> owner);

}  // namespace terrainfo::mpi
