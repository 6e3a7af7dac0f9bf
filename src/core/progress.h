#pragma once
// Progress on stderr for long work: items done, rate and ETA. Thread-safe; silent when quiet.
// On a terminal the line is redrawn in place; otherwise a line is printed at most every few
// seconds.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace terrainfo {

class Progress {
 public:
  Progress(std::string label, size_t total, bool quiet, std::string unit = "views");
  ~Progress();
  void Add(size_t n = 1);  // n more items done
  void Finish();           // final line (once)

 private:
  void Print(bool final_line);
  std::string label_, unit_;
  size_t total_, done_ = 0;
  bool quiet_, tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mutex_;
};

// Warnings always reach stderr (even with --quiet): they change what a result means.
void Warn(const std::string& message);
// Distributed runs (docs/mpi.md): the ranks other than 0 mute their warnings, which rank 0 prints
// once for the job.
void MuteWarnings(bool mute);

}  // namespace terrainfo
