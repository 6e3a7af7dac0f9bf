#pragma once
// The project's one parallel loop over independent items: the channel's second pass (and its MPI
// variant), reading a channel file's rows, the best-views transpose, the texture bake and the
// obscurances. Items are claimed in turn (dynamic balance); nothing may depend on which thread
// ran an item.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "src/core/stop.h"

namespace terrainfo {

// Runs body(k, state) for k in [0, n) on up to `threads` threads (this one among them, never more
// than n), each with its own state from make_state(). After a body throws no new item starts; the
// first exception is rethrown once every thread stopped. The calling thread's stop flag
// (core/stop.h), when it has one, is checked before each item: once set, Stopped is thrown.
template <class MakeState, class Body>
void ParallelFor(size_t n, int threads, MakeState make_state, Body body) {
  const std::atomic<bool>* const stop = StopFlag();
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&] {
    try {
      auto state = make_state();
      for (size_t k = next++; k < n; k = next++) {
        if (stop && stop->load(std::memory_order_relaxed)) throw Stopped();
        body(k, state);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  const size_t workers =
      std::min<size_t>(static_cast<size_t>(std::max(threads, 1)), std::max<size_t>(n, 1));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < workers; ++t) pool.emplace_back(run);
  run();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

// The same without a per-thread state: body(k).
template <class Body>
void ParallelFor(size_t n, int threads, Body body) {
  struct None {};
  ParallelFor(
      n, threads, [] { return None{}; }, [&](size_t k, None&) { body(k); });
}

}  // namespace terrainfo
