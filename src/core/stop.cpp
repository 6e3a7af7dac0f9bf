#include "src/core/stop.h"

namespace terrainfo {

namespace {
thread_local const std::atomic<bool>* t_flag = nullptr;
}  // namespace

StopScope::StopScope(const std::atomic<bool>* flag) : previous_(t_flag) { t_flag = flag; }
StopScope::~StopScope() { t_flag = previous_; }

const std::atomic<bool>* StopFlag() { return t_flag; }

void CheckStop() {
  if (t_flag && t_flag->load(std::memory_order_relaxed)) throw Stopped();
}

}  // namespace terrainfo
