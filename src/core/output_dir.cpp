#include "src/core/output_dir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>

#include "src/core/error.h"
#include "src/core/progress.h"

namespace terrainfo {

namespace fs = std::filesystem;

namespace {

std::function<void(const std::string&)>& Hook() {
  static std::function<void(const std::string&)> hook;
  return hook;
}
bool g_exchange = true;

void Step(const char* name) {
  if (Hook()) Hook()(name);
}

// ---- cleanup on SIGINT/SIGTERM ----------------------------------------------------------------
// The handler may only make async-signal-safe calls: it walks the registered paths with openat,
// getdents64, unlinkat and close, then re-raises the signal with its default action.
constexpr int kSlots = 32;
constexpr size_t kSlotPath = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 registered
  char path[kSlotPath];
};
Slot g_slots[kSlots];

struct Dirent64 {
  uint64_t d_ino;
  int64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[1];
};

void RemoveTreeAt(int parent, const char* name, int depth) {
  if (::unlinkat(parent, name, 0) == 0 || errno == ENOENT) return;
  if (depth >= 24) return;
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[2048];
  for (int pass = 0; pass < 64; ++pass) {  // entries removed while reading: read again until empty
    ::lseek(fd, 0, SEEK_SET);
    bool any = false;
    long n;
    while ((n = ::syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0) {
      for (long off = 0; off < n;) {
        auto* d = reinterpret_cast<Dirent64*>(buf + off);
        off += d->d_reclen;
        const char* e = d->d_name;
        if (e[0] == '.' && (e[1] == '\0' || (e[1] == '.' && e[2] == '\0'))) continue;
        any = true;
        RemoveTreeAt(fd, e, depth + 1);
      }
    }
    if (!any) break;
  }
  ::close(fd);
  ::unlinkat(parent, name, AT_REMOVEDIR);
}

extern "C" void OnTerminatingSignal(int sig) {
  const int saved = errno;
  for (Slot& s : g_slots) {
    if (s.state.load() == 2) RemoveTreeAt(AT_FDCWD, s.path, 0);
  }
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  errno = saved;
  ::raise(sig);
}

void InstallSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL)
        continue;  // keep a caller's own
      struct sigaction sa {};
      sa.sa_handler = OnTerminatingSignal;
      ::sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

int RegisterCleanup(const fs::path& p) {
  const std::string s = p.string();
  if (s.size() >= kSlotPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;
}
void UnregisterCleanup(int& slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
  slot = -1;
}
// Slots of one OutputDir (staging folder and lock file), by its address.
std::mutex g_slot_mu;
std::vector<std::pair<const void*, int>> g_owned;
void Own(const void* who, const fs::path& p) {
  const int slot = RegisterCleanup(p);
  std::lock_guard<std::mutex> lock(g_slot_mu);
  if (slot >= 0) g_owned.emplace_back(who, slot);
}
void Disown(const void* who) {
  std::lock_guard<std::mutex> lock(g_slot_mu);
  for (auto it = g_owned.begin(); it != g_owned.end();) {
    if (it->first == who) {
      UnregisterCleanup(it->second);
      it = g_owned.erase(it);
    } else {
      ++it;
    }
  }
}

// ---- names ------------------------------------------------------------------------------------
// ".NAME" for the staging, old and lock names beside the target: shortened with a hash of NAME so
// that the longest of them (".partial-" and ten digits) stays within NAME_MAX (255 bytes).
std::string Stem(const std::string& name) {
  const std::string s = "." + name;
  constexpr size_t kMax = 255 - 19;
  if (s.size() <= kMax) return s;
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return s.substr(0, kMax - 17) + "-" + hex;
}
constexpr const char* kInPlaceStem = ".terrainfo";

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

bool IsUnder(const fs::path& p, const fs::path& dir) {
  const fs::path rel = p.lexically_relative(dir);
  return !rel.empty() && rel != "." && *rel.begin() != "..";
}

fs::path Resolved(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec).lexically_normal();
  if (!abs.has_filename() && abs != abs.root_path()) abs = abs.parent_path();
  fs::path r = fs::weakly_canonical(abs, ec);
  return ec ? abs : r.lexically_normal();
}

fs::path PlainAbsolute(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec).lexically_normal();
  if (!abs.has_filename() && abs != abs.root_path()) abs = abs.parent_path();
  return abs;
}

void FsyncPath(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// fsync every file and folder of a tree (the staged outputs before they are published).
void FsyncTree(const fs::path& root) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const bool dir = it->is_directory(ec);
    if (dir || it->is_regular_file(ec)) FsyncPath(it->path(), dir);
  }
  FsyncPath(root, true);
}

// Moves `from` to `to` (replacing nothing: `to` must not exist) on one filesystem; across
// filesystems (EXDEV) by a copy beside `to`, fsync'ed, renamed into place, then `from` removed.
void MoveEntry(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) == 0) return;
  if (errno != EXDEV) {
    throw IoError(to.string() + ": cannot move output into place: " + std::strerror(errno));
  }
  const fs::path tmp =
      to.parent_path() / (std::string(kInPlaceStem) + ".copy-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::copy(from, tmp, fs::copy_options::recursive | fs::copy_options::copy_symlinks, ec);
  if (ec) {
    fs::remove_all(tmp, ec);
    throw IoError(to.string() + ": cannot copy output into place: " + ec.message());
  }
  if (fs::is_directory(tmp))
    FsyncTree(tmp);
  else
    FsyncPath(tmp, false);
  if (::rename(tmp.c_str(), to.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(tmp, ec);
    throw IoError(to.string() + ": cannot move output into place: " + why);
  }
  fs::remove_all(from, ec);
}

std::vector<std::string> Entries(const fs::path& dir, const std::string& skip_prefix) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (!StartsWith(n, skip_prefix)) names.push_back(n);
  }
  return names;
}

// A folder that terrainfo may replace as a whole: empty, or holding an earlier output.
bool Replaceable(const fs::path& dir, bool in_place) {
  std::error_code ec;
  bool empty = true;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (in_place && StartsWith(n, std::string(kInPlaceStem) + ".old-"))
      return true;  // a commit to roll back
    if (in_place && StartsWith(n, kInPlaceStem)) continue;
    if (n == "summary.json" || n == "report.json") return true;
    empty = false;
  }
  return empty;
}

// An existing target is replaced entry by entry, in place, when it cannot be renamed: the root, a
// mount point (another device than its parent's), or a folder whose parent is not writable.
bool ReplacedInPlace(const fs::path& target) {
  struct stat ts {
  }, ps{};
  const fs::path parent = target.parent_path();
  return target == target.root_path() || ::stat(target.c_str(), &ts) != 0 ||
         ::stat(parent.c_str(), &ps) != 0 || ts.st_dev != ps.st_dev ||
         ::access(parent.c_str(), W_OK) != 0;
}

void RequireReplaceable(const fs::path& destination, const fs::path& target, bool in_place) {
  if (!Replaceable(target, in_place)) {
    ThrowInput(
        destination.string(),
        "the output folder exists and holds files that are not an earlier "
        "terrainfo output (no summary.json or report.json); terrainfo replaces its output folder "
        "as a whole, so choose a new or empty folder");
  }
}

// The in-place commit's journal: the old entries' names, NUL-separated.
constexpr const char* kJournal = ".journal";
constexpr const char* kDone = ".done";

void WriteJournal(const fs::path& old_dir, const std::vector<std::string>& names) {
  const fs::path j = old_dir / kJournal;
  {
    std::ofstream out(j, std::ios::binary);
    for (const std::string& n : names) out << n << '\0';
    if (!out) throw IoError(j.string() + ": cannot write the commit journal");
  }
  FsyncPath(j, false);
  FsyncPath(old_dir, true);
}

// Rolls back (or, when it had finished, completes) an in-place commit that a kill interrupted.
void RecoverInPlace(const fs::path& target, const fs::path& old_dir) {
  std::error_code ec;
  if (fs::exists(old_dir / kDone)) {
    fs::remove_all(old_dir, ec);
    Warn(target.string() + ": completed an interrupted commit (removed " +
         old_dir.filename().string() + ")");
    return;
  }
  std::set<std::string> old_names;
  if (fs::exists(old_dir / kJournal)) {
    std::ifstream in(old_dir / kJournal, std::ios::binary);
    std::string n;
    while (std::getline(in, n, '\0')) old_names.insert(n);
    for (const std::string& n2 : Entries(target, kInPlaceStem)) {
      if (!old_names.count(n2)) fs::remove_all(target / n2, ec);  // a new entry already moved in
    }
    for (const std::string& n2 : old_names) {
      if (fs::exists(fs::symlink_status(old_dir / n2))) {
        fs::remove_all(target / n2, ec);
        fs::rename(old_dir / n2, target / n2, ec);
      }
    }
  }  // no journal: nothing had been moved yet
  fs::remove_all(old_dir, ec);
  Warn(target.string() +
       ": rolled back an interrupted commit; the folder holds its earlier outputs");
}

OutputGroup* g_group = nullptr;
fs::path g_group_destination;  // as given, absolute (for RecordedPath)

}  // namespace

void OutputDir::SetCommitHook(std::function<void(const std::string&)> hook) {
  Hook() = std::move(hook);
}
void OutputDir::SetExchangeForTests(bool exchange) { g_exchange = exchange; }

void OutputDir::CheckDestination(const fs::path& destination) {
  const fs::path target = Resolved(destination);
  if (g_group && (target == g_group->dir().target() || IsUnder(target, g_group->dir().target())))
    return;
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    ThrowInput(destination.string(), "output path exists and is not a folder");
  RequireReplaceable(destination, target, ReplacedInPlace(target));
}

OutputDir::OutputDir(const fs::path& destination) : destination_(destination) {
  target_ = Resolved(destination_);
  std::error_code ec;
  // Inside an OutputGroup: stage within its staging folder, commit with it.
  if (g_group &&
      (target_ == g_group->dir().target() || IsUnder(target_, g_group->dir().target()))) {
    nested_ = true;
    staging_ = g_group->dir().staging() / target_.lexically_relative(g_group->dir().target());
    fs::create_directories(staging_, ec);
    if (ec) throw IoError(destination_.string() + ": cannot create output folder: " + ec.message());
    return;
  }
  const fs::file_status st = fs::status(target_, ec);
  const bool exists = fs::exists(st);
  if (exists && !fs::is_directory(st)) {
    ThrowInput(destination_.string(), "output path exists and is not a folder");
  }
  const fs::path parent = target_.parent_path();
  if (exists) {
    in_place_ = ReplacedInPlace(target_);
  } else {
    // Remember the missing ancestors we create, so that a failed run removes them again.
    for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      created_parents_.push_back(p);
      if (p == p.root_path()) break;
    }
    fs::create_directories(parent, ec);
    if (ec) {
      RemoveCreatedParents();
      throw IoError(destination_.string() + ": cannot create output folder: " + ec.message());
    }
  }
  const fs::path home = in_place_ ? target_ : parent;
  const std::string stem =
      in_place_ ? std::string(kInPlaceStem) : Stem(target_.filename().string());
  const std::string pid = std::to_string(::getpid());
  InstallSignalCleanup();

  // The lock: a second run into the same folder fails at once.
  lock_path_ = home / (stem + ".lock");
  for (int attempt = 0; attempt < 8 && lock_fd_ < 0; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      const std::string why = std::strerror(errno);
      RemoveCreatedParents();
      throw IoError(destination_.string() + ": cannot create output folder (lock " +
                    lock_path_.string() + "): " + why);
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const bool busy = errno == EWOULDBLOCK;
      ::close(fd);
      if (busy) {
        throw IoError(
            destination_.string() + ": another terrainfo run is writing this output folder (lock " +
            lock_path_.string() + "); wait for it to finish or choose another output folder");
      }
      throw IoError(destination_.string() +
                    ": cannot lock the output folder: " + std::strerror(errno));
    }
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) == 0 && ::stat(lock_path_.c_str(), &b) == 0 && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev) {
      lock_fd_ = fd;  // still the file at that path (not one a finishing run just removed)
    } else {
      ::close(fd);
    }
  }
  if (lock_fd_ < 0) throw IoError(destination_.string() + ": cannot lock the output folder");
  Own(this, lock_path_);

  // Under the lock no other run stages for this folder: what is left is from interrupted runs.
  staging_ = home / (stem + ".partial-" + pid);
  for (const auto& e : fs::directory_iterator(home, ec)) {
    const std::string n = e.path().filename().string();
    if (e.path() == staging_) continue;
    if (StartsWith(n, stem + ".partial-") || StartsWith(n, stem + ".copy-")) {
      fs::remove_all(e.path(), ec);
      Warn(e.path().string() + ": removed the staging folder of an interrupted run");
    } else if (StartsWith(n, stem + ".old-")) {
      if (in_place_) {
        RecoverInPlace(target_, e.path());
      } else if (!fs::exists(target_)) {
        fs::rename(e.path(), target_, ec);
        Warn(target_.string() + ": restored from " + n +
             " (a run was interrupted while replacing it)");
      } else {
        fs::remove_all(e.path(), ec);
        Warn(e.path().string() + ": removed the earlier outputs an interrupted run had set aside");
      }
    }
  }
  if (fs::is_directory(target_) && !Replaceable(target_, in_place_)) {
    Release();
    RequireReplaceable(destination_, target_, in_place_);
  }
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) {
    const std::string why = ec.message();
    Release();
    RemoveCreatedParents();
    throw IoError(destination_.string() + ": cannot create output folder: " + why);
  }
  Own(this, staging_);
}

OutputDir::~OutputDir() {
  if (nested_) return;  // the group's staging folder holds it
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);  // nothing half-written survives a failed run
  Release();
  if (!committed_) RemoveCreatedParents();
}

void OutputDir::Release() {
  Disown(this);
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

void OutputDir::RemoveCreatedParents() {
  std::error_code ec;
  for (const fs::path& p : created_parents_) fs::remove(p, ec);  // innermost first; only if empty
}

fs::path OutputDir::File(const std::string& name) {
  {
    std::lock_guard<std::mutex> lock(files_mutex_);
    if (std::find(files_.begin(), files_.end(), name) == files_.end()) files_.push_back(name);
  }
  return staging_ / name;
}

std::vector<std::string> OutputDir::Files() const {
  std::lock_guard<std::mutex> lock(files_mutex_);
  return files_;
}

std::vector<std::string> OutputDir::StagedFiles() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(staging_, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec)) names.push_back(it->path().lexically_relative(staging_).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void OutputDir::Commit() {
  if (nested_ || committed_) {
    committed_ = true;
    return;
  }
  FsyncTree(staging_);
  Step("synced");
  std::error_code ec;
  const std::string pid = std::to_string(::getpid());
  const fs::path parent = target_.parent_path();
  bool in_place = in_place_;
  if (!in_place) {
    if (!fs::exists(fs::symlink_status(target_, ec))) {
      if (::rename(staging_.c_str(), target_.c_str()) != 0) {
        throw IoError(destination_.string() +
                      ": cannot move output into place: " + std::strerror(errno));
      }
      Step("renamed");
    } else if (g_exchange ? ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(),
                                        RENAME_EXCHANGE) == 0
                          : (errno = EINVAL, false)) {
      Step("swapped");
      fs::remove_all(staging_, ec);  // now the earlier outputs
    } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
      // No exchange on this filesystem: the old folder aside (restored by the next run if a kill
      // comes before the new one is in), then the new one in.
      const fs::path old = parent / (Stem(target_.filename().string()) + ".old-" + pid);
      if (::rename(target_.c_str(), old.c_str()) != 0) {
        throw IoError(destination_.string() +
                      ": cannot replace the output folder: " + std::strerror(errno));
      }
      Step("old-aside");
      if (::rename(staging_.c_str(), target_.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::rename(old.c_str(), target_.c_str());
        throw IoError(destination_.string() + ": cannot move output into place: " + why);
      }
      Step("new-in");
      fs::remove_all(old, ec);
    } else if (errno == EXDEV || errno == EBUSY) {
      in_place = true;  // e.g. a folder of an overlay's lower layer: entry by entry, below
    } else {
      throw IoError(destination_.string() +
                    ": cannot move output into place: " + std::strerror(errno));
    }
  }
  if (in_place) {
    // The folder itself stays (a mount point): its entries are replaced, journalled.
    const fs::path old = target_ / (std::string(kInPlaceStem) + ".old-" + pid);
    fs::create_directory(old, ec);
    if (ec)
      throw IoError(destination_.string() + ": cannot replace the output folder: " + ec.message());
    const std::vector<std::string> olds = Entries(target_, kInPlaceStem);
    std::vector<std::string> olds_here;
    for (const std::string& n : olds) {
      if (target_ / n != staging_ && target_ / n != lock_path_) olds_here.push_back(n);
    }
    WriteJournal(old, olds_here);
    for (const std::string& n : olds_here) {
      MoveEntry(target_ / n, old / n);
      Step("entry-aside");
    }
    for (const std::string& n : Entries(staging_, "\x01")) {
      MoveEntry(staging_ / n, target_ / n);
      Step("entry-in");
    }
    { std::ofstream(old / kDone) << "done\n"; }
    FsyncPath(old / kDone, false);
    FsyncPath(target_, true);
    fs::remove_all(old, ec);
    fs::remove_all(staging_, ec);
  }
  FsyncPath(in_place ? target_ : parent, true);
  committed_ = true;
  Step("done");
}

// ---- OutputGroup -------------------------------------------------------------------------------

OutputGroup::OutputGroup(const fs::path& destination) : dir_(destination) {
  g_group = this;
  g_group_destination = PlainAbsolute(destination);
}

OutputGroup::~OutputGroup() {
  if (g_group == this) g_group = nullptr;
}

void OutputGroup::Commit() {
  g_group = nullptr;
  dir_.Commit();
}

fs::path OutputGroup::Staged(const fs::path& path) const {
  const fs::path abs = PlainAbsolute(path);
  if (abs == g_group_destination) return dir_.staging();
  if (IsUnder(abs, g_group_destination))
    return dir_.staging() / abs.lexically_relative(g_group_destination);
  const fs::path r = Resolved(path);
  if (r == dir_.target() || IsUnder(r, dir_.target()))
    return dir_.staging() / r.lexically_relative(dir_.target());
  return path;
}

fs::path RecordedPath(const fs::path& path) {
  const fs::path abs = PlainAbsolute(path);
  if (!g_group) return fs::absolute(path);
  const fs::path& staging = g_group->dir().staging();
  if (abs == staging) return g_group_destination;
  if (IsUnder(abs, staging)) return g_group_destination / abs.lexically_relative(staging);
  return fs::absolute(path);
}

void CheckOutputAgainstInputs(const std::string& out_what, const fs::path& out,
                              const std::vector<std::pair<std::string, fs::path>>& inputs) {
  const fs::path o = Resolved(out);
  for (const auto& [what, p] : inputs) {
    if (p.empty()) continue;
    const fs::path r = Resolved(p);
    if (r == o) {
      ThrowInput(out.string(), out_what + " is the folder of the input " + what + " " + p.string() +
                                   "; write the outputs into another folder");
    }
    if (IsUnder(r, o)) {
      ThrowInput(
          out.string(),
          out_what + " holds the input " + what + " " + p.string() +
              ", which replacing the folder would delete; write the outputs into another folder");
    }
  }
}

}  // namespace terrainfo
