#pragma once
// Independent jobs run on a few threads, where a job may add jobs that depend on it (the output
// files of a run: docs/architecture.md, "Writing the outputs").
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace terrainfo {

// Worker threads for `requested`: itself when positive, else every core the machine has (at least
// one).
inline int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

class TaskGroup {
 public:
  using Task = std::function<void(TaskGroup&)>;
  // Queued jobs start in the order added; Then() puts a job at the front, so that the jobs a
  // finished one unblocked go next.
  void Add(Task task) {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(task));
  }
  void Then(Task task) {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_front(std::move(task));
    cv_.notify_one();
  }
  // Runs every job (those added while running included) on `threads` threads, this one among
  // them, and returns when all are done. After a job throws no new job starts, and the first
  // exception is rethrown once the running ones have finished.
  void Run(int threads) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back([this] { Work(); });
    Work();
    for (auto& th : pool) th.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return !queue_.empty() || running_ == 0 || error_; });
      if (error_ || queue_.empty()) break;  // failed, or nothing queued and nothing running
      Task task = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
      lock.unlock();
      std::exception_ptr failure;
      try {
        task(*this);
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      --running_;
      if (failure && !error_) error_ = failure;
      cv_.notify_all();
    }
    cv_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Task> queue_;
  int running_ = 0;
  std::exception_ptr error_;
};

}  // namespace terrainfo
