#include "src/core/install_paths.h"

#include <cstdlib>
#include <system_error>

namespace terrainfo {

namespace fs = std::filesystem;

namespace {
// A non-empty environment variable, or nullptr.
const char* Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}
}  // namespace

fs::path ExecutablePath() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return p;
}

fs::path ShareDir() {
  if (const char* env = Env("TERRAINFO_SHARE")) return env;
  const fs::path exe = ExecutablePath();
  if (exe.empty()) return "share/terrainfo";  // no /proc: relative to the working folder
  return (exe.parent_path() / ".." / "share" / "terrainfo").lexically_normal();
}

fs::path SamplesDir() {
  if (const char* env = Env("TERRAINFO_SAMPLES")) return env;
  return ShareDir() / "samples";
}

fs::path ReportWebDir() {
  if (const char* env = Env("TERRAINFO_REPORT_WEB")) return env;
  return ShareDir() / "web";
}

}  // namespace terrainfo
