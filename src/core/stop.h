#pragma once
// Stopping a running job from outside it (the Python module: Ctrl-C, or a progress callback that
// raises). The thread that runs a job installs a flag (StopScope); the job calls CheckStop()
// between units of its work on that thread — after reading its input, between selection steps,
// between the files it writes — and ParallelFor (core/parallel_for.h) checks the calling thread's
// flag before each item on all its threads, so that long parallel loops (obscurances, texture
// bakes, reading a channel file) stop too. Once the flag is set, Stopped is thrown and the job
// unwinds as for any error: its staged output folder is removed, nothing is left behind. Without a
// flag (the command line, whose Ctrl-C ends the process) the checks do nothing.
#include <atomic>

#include "src/core/error.h"

namespace terrainfo {

class Stopped : public Error {
 public:
  Stopped() : Error("stopped") {}
};

// Installs `flag` as this thread's stop flag for its lifetime (the previous one restored after).
class StopScope {
 public:
  explicit StopScope(const std::atomic<bool>* flag);
  ~StopScope();
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;

 private:
  const std::atomic<bool>* previous_;
};

// Throws Stopped when this thread's stop flag is set.
void CheckStop();
// This thread's stop flag (null: none), for loops that run on other threads (ParallelFor).
const std::atomic<bool>* StopFlag();

}  // namespace terrainfo
