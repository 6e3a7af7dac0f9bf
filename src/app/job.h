#pragma once
// What every application job (src/app, one per subcommand) shares: where it reports progress, its
// clock, its thread count and the summary.json it leaves in its output folder.
#include <chrono>
#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "src/core/output_dir.h"
#include "src/core/progress.h"
#include "src/core/tasks.h"

namespace terrainfo::app {

// Where a job reports while it runs: notes ("terrainfo: ...") and progress lines on stderr unless
// quiet. Warnings (core/progress.h Warn) always print: they change what a result means.
class JobProgress {
 public:
  explicit JobProgress(bool quiet = false) : quiet_(quiet) {}
  bool quiet() const { return quiet_; }
  // One line "terrainfo: TEXT" on stderr, unless quiet (printf-style).
  void Note(const char* format, ...) const __attribute__((format(printf, 2, 3)));
  // One line "TEXT" as given, unless quiet (printf-style): for notes a job words itself
  // ("terrainfo demo: ...").
  void Print(const char* format, ...) const __attribute__((format(printf, 2, 3)));
  // A progress counter for `total` items of `unit` (silent when quiet).
  std::unique_ptr<Progress> Start(const std::string& label, size_t total,
                                  const std::string& unit = "views") const;

 private:
  bool quiet_;
};

// Seconds since construction (or the last Restart).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Worker threads: core/tasks.h ResolveThreads (0 = every core the machine has, at least 1).
using terrainfo::ResolveThreads;

// JSON has no NaN: a missing (non-finite) value is null.
nlohmann::json NumberOrNull(double v);

// The summary.json of a command: {"terrainfo_version", "command"} to which the job adds its fields.
nlohmann::json NewSummary(const std::string& command);

// Writes `summary` as summary.json in `out` with "outputs": summary.json, then every file the job
// asked `out` for (OutputDir::Files, in that order). Throws IoError when the list and the staged
// folder disagree (a file listed but not written, or written but not listed): the list is the
// folder's. Names from the input (materials, paths) need not be UTF-8: invalid bytes become U+FFFD.
// Returns the summary as written.
nlohmann::json WriteSummary(OutputDir& out, nlohmann::json summary);

}  // namespace terrainfo::app
