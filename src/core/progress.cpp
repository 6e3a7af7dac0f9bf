#include "src/core/progress.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace terrainfo {

Progress::Progress(std::string label, size_t total, bool quiet, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Add(size_t n) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since >= (tty_ ? 0.25 : 5.0)) {
    last_print_ = now;
    Print(false);
  }
}

void Progress::Finish() {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  Print(true);
}

void Progress::Print(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  const double eta = rate > 0 && total_ > done_ ? (total_ - done_) / rate : 0.0;
  if (final_line) {
    std::fprintf(stderr, "%s%s: %zu/%zu %s in %.1f s (%.1f %s/s)\n", tty_ ? "\r\033[K" : "",
                 label_.c_str(), done_, total_, unit_.c_str(), elapsed, rate, unit_.c_str());
  } else {
    std::fprintf(stderr, "%s%s: %zu/%zu %s, %.1f %s/s, ETA %.0f s%s", tty_ ? "\r\033[K" : "",
                 label_.c_str(), done_, total_, unit_.c_str(), rate, unit_.c_str(), eta,
                 tty_ ? "" : "\n");
  }
  std::fflush(stderr);
}

namespace {
std::atomic<bool> g_warnings_muted{false};
}  // namespace

void MuteWarnings(bool mute) { g_warnings_muted = mute; }

void Warn(const std::string& message) {
  if (g_warnings_muted) return;
  std::fprintf(stderr, "warning: %s\n", message.c_str());
  std::fflush(stderr);
}

}  // namespace terrainfo
