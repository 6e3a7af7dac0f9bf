#include "src/app/job.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <set>
#include <thread>

#include "src/core/error.h"
#include "src/core/text.h"
#include "src/app/outputs.h"

namespace terrainfo::app {

using json = nlohmann::json;

namespace {
// "PREFIXTEXT" on stderr, TEXT from a printf format.
void PrintLine(const char* prefix, const char* format, va_list args) {
  char text[2048];
  std::vsnprintf(text, sizeof text, format, args);
  std::fprintf(stderr, "%s%s\n", prefix, text);
}
}  // namespace

void JobProgress::Note(const char* format, ...) const {
  if (quiet_) return;
  va_list args;
  va_start(args, format);
  PrintLine("terrainfo: ", format, args);
  va_end(args);
}

void JobProgress::Print(const char* format, ...) const {
  if (quiet_) return;
  va_list args;
  va_start(args, format);
  PrintLine("", format, args);
  va_end(args);
}

std::unique_ptr<Progress> JobProgress::Start(const std::string& label, size_t total,
                                             const std::string& unit) const {
  return std::make_unique<Progress>(label, total, quiet_, unit);
}

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json NewSummary(const std::string& command) {
  return {{"terrainfo_version", TERRAINFO_VERSION}, {"command", command}};
}

json WriteSummary(OutputDir& out, json summary) {
  std::vector<std::string> outputs = {"summary.json"};
  for (const std::string& f : out.Files()) {
    if (f != "summary.json") outputs.push_back(f);
  }
  const std::string path = out.File("summary.json").string();
  summary["outputs"] = outputs;
  WriteTextFile(path, summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  const std::vector<std::string> staged = out.StagedFiles();
  const std::set<std::string> listed(outputs.begin(), outputs.end());
  for (const std::string& f : staged) {
    if (!listed.count(f))
      throw IoError(out.destination().string() + ": " + f + " written but not listed");
  }
  const std::set<std::string> present(staged.begin(), staged.end());
  for (const std::string& f : outputs) {
    if (!present.count(f))
      throw IoError(out.destination().string() + ": " + f + " listed but not written");
  }
  return summary;
}

}  // namespace terrainfo::app
