#pragma once
// A minimal thread pool loop shared by the channel's second pass (channel.cpp) and its MPI
// variant (src/mpi/channel_mpi.cpp).
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace terrainfo {

// Runs body(k, state) for k in [0, n) on `threads` threads, each with its own state from
// make_state(); for work whose results need no ordering (pass 2). Rethrows the first exception
// after every thread stopped.
template <class MakeState, class Body>
void ParallelFor(size_t n, int threads, MakeState make_state, Body body) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&] {
    try {
      auto state = make_state();
      for (size_t k = next++; k < n; k = next++) body(k, state);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace terrainfo
