#include "core/output_dir.h"

#include <unistd.h>

#include <system_error>

#include "core/error.h"

namespace terrainfo {

namespace fs = std::filesystem;

OutputDir::OutputDir(const fs::path& destination) : destination_(destination) {
  std::error_code ec;
  if (fs::exists(destination_, ec) && !fs::is_directory(destination_, ec)) {
    ThrowInput(destination_.string(), "output path exists and is not a folder");
  }
  // "out/" and "out/." name the folder "out": the staging folder goes beside it, never inside it.
  fs::path target = fs::absolute(destination_, ec).lexically_normal();
  if (!target.has_filename()) target = target.parent_path();
  staging_ = target.parent_path() / ("." + target.filename().string() + ".partial-" +
                                     std::to_string(::getpid()));
  // Remember the missing ancestors we create, so that a failed run removes them again.
  for (fs::path p = target.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_parents_.push_back(p);
    if (p == p.root_path()) break;
  }
  fs::create_directories(staging_, ec);
  if (ec) {
    RemoveCreatedParents();
    throw IoError(destination_.string() + ": cannot create output folder: " + ec.message());
  }
}

OutputDir::~OutputDir() {
  std::error_code ec;
  fs::remove_all(staging_, ec);  // nothing half-written survives a failed run
  if (!committed_) RemoveCreatedParents();
}

void OutputDir::RemoveCreatedParents() {
  std::error_code ec;
  for (const fs::path& p : created_parents_) fs::remove(p, ec);  // innermost first; only if empty
}

fs::path OutputDir::File(const std::string& name) const { return staging_ / name; }

void OutputDir::Commit() {
  std::error_code ec;
  fs::create_directories(destination_, ec);
  if (ec) throw IoError(destination_.string() + ": cannot create output folder: " + ec.message());
  for (const auto& entry : fs::directory_iterator(staging_)) {
    fs::rename(entry.path(), destination_ / entry.path().filename(), ec);
    if (ec) {
      throw IoError((destination_ / entry.path().filename()).string() +
                    ": cannot move output into place: " + ec.message());
    }
  }
  committed_ = true;
}

}  // namespace terrainfo
