#include "src/mpi/mpi_common.h"

#include <algorithm>
#include <exception>
#include <limits>
#include <optional>
#include <string>

#include "src/channel/ordered_views.h"
#include "src/core/error.h"

namespace terrainfo::mpi {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int ToCount(size_t n, const char* what) {
  if (n > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw Error(std::string("MPI message too large: ") + what);
  }
  return static_cast<int>(n);
}

std::mutex& MpiMutex() {
  static std::mutex m;
  return m;
}

SharedCounters::SharedCounters(int rank) {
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

SharedCounters::~SharedCounters() {
  // Freeing the window is collective: never while unwinding from an error (the job is about to
  // be aborted, and the other ranks would not come).
  if (std::uncaught_exceptions() > 0) return;
  MPI_Win_unlock_all(win_);
  MPI_Win_free(&win_);
}

uint64_t SharedCounters::FetchAdd(int slot, uint64_t add) {
  std::lock_guard<std::mutex> lock(MpiMutex());
  uint64_t previous = 0;
  MPI_Fetch_and_op(&add, &previous, MPI_UINT64_T, 0, slot, MPI_SUM, win_);
  MPI_Win_flush(0, win_);
  return previous;
}

void RenderClaimed(const std::vector<Camera>& cameras, const VisibilityEngine& engine, int threads,
                   SharedCounters& counters, const std::function<void(size_t, ViewHits&)>& consume,
                   const std::function<void(ViewHits&)>& prepare) {
  // Claimed under the queue's lock: this rank's claims, and so the order it consumes, ascend.
  ForEachClaimedView(
      cameras, engine, threads,
      [&]() -> std::optional<size_t> { return static_cast<size_t>(counters.FetchAdd(0, 1)); },
      consume, prepare);
}

void BroadcastDoubles(double* data, size_t n, int root) {
  for (size_t off = 0; off < n; off += kChunkDoubles) {
    MPI_Bcast(data + off, static_cast<int>(std::min(kChunkDoubles, n - off)), MPI_DOUBLE, root,
              MPI_COMM_WORLD);
  }
}

std::vector<double> GatherDoubles(const std::vector<double>& mine, int size, bool all,
                                  std::vector<int>* counts_out) {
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

}  // namespace terrainfo::mpi
