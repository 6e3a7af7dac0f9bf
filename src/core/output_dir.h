#pragma once
// All-or-nothing output folders (docs/cli.md, "Output folders"). A command writes every file into a
// hidden staging folder on the destination's own filesystem; Commit() then replaces the whole
// destination folder with it in one step, so that a reader sees the old folder or the new one,
// never a mix, and a kill at any instant leaves one of the two:
//
// - the destination does not exist: the staging folder `.NAME.partial-PID` beside it is renamed
//   into place;
// - it exists: the two folders are swapped with renameat2(RENAME_EXCHANGE) and the old one is
//   removed (where the filesystem cannot exchange: the old folder is renamed aside to
//   `.NAME.old-PID` first, and restored by the next run if a kill came in between);
// - it is a mount point (or cannot be renamed): the staging folder sits inside it, and the commit
//   moves the old entries into `.terrainfo-old-PID` (listing them first in a journal) and the new
//   ones in; the next run rolls an interrupted commit back from the journal. An entry that cannot
//   be renamed (EXDEV) is copied, fsync'ed and renamed within the destination filesystem.
//
// An existing destination must be a folder that is empty or holds an earlier terrainfo output
// (summary.json or report.json): a folder of other files is refused, never replaced. An advisory
// lock (flock on `.NAME.lock`) makes a second run into the same destination fail at once; SIGINT
// and SIGTERM remove the staging folder; staging folders of interrupted runs are removed by the
// next run into the same destination, with a warning. Symlinks in the destination are resolved
// first.
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace terrainfo {

class OutputDir {
 public:
  // Throws InputError for a destination that is a file, or a folder of other files; IoError when
  // another run holds the lock or the staging folder cannot be created.
  explicit OutputDir(const std::filesystem::path& destination);
  // The destination checks of the constructor alone (a file, or a folder of other files:
  // InputError), for commands to run before any work.
  static void CheckDestination(const std::filesystem::path& destination);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path inside the staging folder where the file `name` (a relative path) should be written; the
  // name joins Files(). Thread-safe; a job asks for its names in a fixed order (before handing them
  // to worker threads) so that Files() is the same on every run.
  std::filesystem::path File(const std::string& name);
  // The files asked for with File(), each once, in the order they were first asked for.
  std::vector<std::string> Files() const;
  // The files actually in the staging folder (relative paths, sorted), for checking Files().
  std::vector<std::string> StagedFiles() const;
  // Replaces the destination with the staged folder (see above). Inside an OutputGroup it only
  // marks this folder done; the group commits.
  void Commit();
  const std::filesystem::path& destination() const { return destination_; }
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }  // absolute, symlinks resolved

  // Test seam (tests/core/output_commit_test.cpp): called at each step of a commit with the step's
  // name ("synced", "swapped", "old-aside", "new-in", "entries-aside", "entry-in", "done"); a hook
  // may throw or end the process there. Not thread-safe; meant for tests only.
  static void SetCommitHook(std::function<void(const std::string& step)> hook);
  // Test seam: commit as on a filesystem without renameat2(RENAME_EXCHANGE) (the old folder aside).
  static void SetExchangeForTests(bool exchange);

 private:
  void Release();
  void RemoveCreatedParents();

  std::filesystem::path destination_;  // as given
  std::filesystem::path target_;       // absolute, symlinks resolved
  std::filesystem::path staging_;
  std::filesystem::path lock_path_;
  int lock_fd_ = -1;
  bool in_place_ = false;                               // staging inside the target (a mount point)
  bool nested_ = false;                                 // inside an OutputGroup: the group commits
  std::vector<std::filesystem::path> created_parents_;  // innermost first
  bool committed_ = false;
  std::vector<std::string> files_;  // File() names, first-asked order
  mutable std::mutex files_mutex_;
};

// One staging folder for several outputs that must appear together (terrainfo demo): while it
// lives, every OutputDir whose destination is the group's destination or lies under it stages
// inside the group's staging folder, and the group's Commit() commits them all at once.
class OutputGroup {
 public:
  explicit OutputGroup(const std::filesystem::path& destination);
  ~OutputGroup();
  OutputGroup(const OutputGroup&) = delete;
  OutputGroup& operator=(const OutputGroup&) = delete;
  void Commit();
  // Where a member's output `path` (the destination or under it) is while staged, for reading it.
  std::filesystem::path Staged(const std::filesystem::path& path) const;
  const OutputDir& dir() const { return dir_; }

 private:
  OutputDir dir_;
};

// The absolute path to record for `path` in an output (summary.json, links): inside an active
// OutputGroup's staging folder, the path it will have once committed.
std::filesystem::path RecordedPath(const std::filesystem::path& path);

// Refuses (InputError, before any work) an output folder that would replace or hold one of the
// inputs: `out` equal to an input folder, or an input file or folder inside `out`; paths compared
// after resolving symlinks and "..". `inputs` are (what, path) pairs, e.g. {"--dem", "r/dem.tif"};
// the message names both.
void CheckOutputAgainstInputs(
    const std::string& out_what, const std::filesystem::path& out,
    const std::vector<std::pair<std::string, std::filesystem::path>>& inputs);

}  // namespace terrainfo
