// Faults during an output commit (core/output_dir.h): a kill at each step and at random instants,
// SIGTERM, a mount point and a symlink to another filesystem. A reader of the destination must see
// the earlier folder or the new one, never a mix, and the next run must clean up what was left.
// The processes that die are fork()ed children; the mount cases run in a private mount namespace
// (unshare), and are skipped, with the reason, where the test may not create one.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/core/output_dir.h"
#include "src/core/progress.h"
#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using Files = std::vector<std::string>;

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}
std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

constexpr int kNewFiles = 60;

void MakeOld(const fs::path& dest) {
  Write(dest / "summary.json", "old");
  Write(dest / "a.txt", "old a");
  Write(dest / "only_old.txt", "x");
}
void StageNew(OutputDir& out) {
  Write(out.File("summary.json"), "new");
  Write(out.File("a.txt"), "new a");
  for (int k = 0; k < kNewFiles; ++k)
    Write(out.File("sub/f" + std::to_string(k) + ".txt"), std::string(2000, 'n'));
}
Files NewListing() {
  Files f = {"a.txt", "sub"};
  for (int k = 0; k < kNewFiles; ++k) f.push_back("sub/f" + std::to_string(k) + ".txt");
  f.push_back("summary.json");
  std::sort(f.begin(), f.end());
  return f;
}

// What a reader sees at dest: "old", "new", "missing", or "mixed: ..." (a failure).
std::string State(const fs::path& dest) {
  if (!fs::exists(dest)) return "missing";
  Files files = test::ListFiles(dest);
  files.erase(std::remove_if(files.begin(), files.end(),
                             [](const std::string& f) { return f.rfind(".terrainfo", 0) == 0; }),
              files.end());
  if (files == Files{"a.txt", "only_old.txt", "summary.json"} &&
      Read(dest / "summary.json") == "old" && Read(dest / "a.txt") == "old a") {
    return "old";
  }
  if (files == NewListing() && Read(dest / "summary.json") == "new" &&
      Read(dest / "a.txt") == "new a") {
    bool complete = true;
    for (int k = 0; k < kNewFiles; ++k)
      complete &= Read(dest / ("sub/f" + std::to_string(k) + ".txt")).size() == 2000;
    if (complete) return "new";
  }
  std::string s = "mixed:";
  for (const auto& f : files) s += " " + f;
  return s;
}

// Starts f in a child process (exit 0 when it returns, 3 when it throws); returns its pid.
pid_t Spawn(const std::function<void()>& f) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    MuteWarnings(true);
    try {
      f();
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  return pid;
}

// Runs f in a child process; returns its wait status.
int InChild(const std::function<void()>& f) {
  const pid_t pid = Spawn(f);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Kills the child (an _exit without destructors, as SIGKILL would) at `step` of its commit.
int CommitKilledAt(const fs::path& dest, const std::string& step, bool exchange) {
  return InChild([&] {
    OutputDir::SetExchangeForTests(exchange);
    OutputDir::SetCommitHook([&](const std::string& s) {
      if (s == step) ::_exit(42);
    });
    OutputDir out(dest);
    StageNew(out);
    out.Commit();
  });
}

// After a failed or killed run: the next run into dest (which fails too) cleans up.
void NextRunCleansUp(const fs::path& root, const fs::path& dest, const std::string& expected) {
  { OutputDir next(dest); }
  EXPECT_EQ(State(dest), expected);
  for (const auto& e : fs::directory_iterator(root)) {
    EXPECT_EQ(e.path().filename(), dest.filename()) << "left behind: " << e.path();
  }
}

TEST(OutputCommit, AKillAtEachStepLeavesTheOldOrTheNewFolder) {
  struct Case {
    const char* step;
    bool exchange;
    const char* seen;   // what a reader sees right after the kill
    const char* after;  // and after the next run's clean-up
  };
  for (const Case& c :
       {Case{"synced", true, "old", "old"}, Case{"swapped", true, "new", "new"},
        Case{"done", true, "new", "new"}, Case{"synced", false, "old", "old"},
        Case{"old-aside", false, "missing", "old"}, Case{"new-in", false, "new", "new"}}) {
    SCOPED_TRACE(std::string(c.step) + (c.exchange ? " (exchange)" : " (old folder aside)"));
    test::TempDir tmp;
    const fs::path dest = tmp.path() / "result";
    MakeOld(dest);
    const int status = CommitKilledAt(dest, c.step, c.exchange);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 42) << status;
    EXPECT_EQ(State(dest), c.seen);
    NextRunCleansUp(tmp.path(), dest, c.after);
  }
}

TEST(OutputCommit, KillsAtRandomInstantsNeverLeaveAMix) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  const auto run = [&] {
    OutputDir out(dest);
    StageNew(out);
    out.Commit();
  };
  // How long a whole run takes here, to spread the kills over it.
  MakeOld(dest);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(InChild(run), 0);
  const double run_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(State(dest), "new");
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<double> delay(0.0, 1.3 * run_us);
  int olds = 0, news = 0;
  for (int trial = 0; trial < 80; ++trial) {
    fs::remove_all(dest);
    MakeOld(dest);
    const pid_t pid = Spawn(run);
    ::usleep(static_cast<useconds_t>(delay(rng)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const std::string seen = State(dest);
    ASSERT_TRUE(seen == "old" || seen == "new") << "trial " << trial << ": " << seen;
    (seen == "old" ? olds : news)++;
    NextRunCleansUp(tmp.path(), dest, seen);
  }
  std::printf("80 kills over %.0f us runs: %d left the earlier folder, %d the new one\n", run_us,
              olds, news);
}

TEST(OutputCommit, SigtermRemovesTheStagingFolderAndTheLock) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  MakeOld(dest);
  const int status = InChild([&] {
    OutputDir out(dest);
    StageNew(out);
    ::raise(SIGTERM);
  });
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_EQ(State(dest), "old");
  EXPECT_EQ(test::ListFiles(tmp.path()),
            (Files{"result", "result/a.txt", "result/only_old.txt", "result/summary.json"}));
}

// ---- another filesystem: a tmpfs mount point, and a symlink onto it ----------------------------

// Runs f in a child with a private mount namespace and a tmpfs mounted at `mnt`; f returns "" on
// success or what failed. Returns "skip: why" where no namespace or mount is allowed.
std::string WithTmpfs(const fs::path& mnt, const std::function<std::string()>& f,
                      const char* size = "size=512m") {
  fs::create_directories(mnt);
  const fs::path result = mnt.parent_path() / "result.txt";
  const int status = InChild([&] {
    std::string r;
    if (::unshare(CLONE_NEWNS) != 0) {
      r = std::string("skip: unshare(CLONE_NEWNS): ") + std::strerror(errno);
    } else if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
               ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, size) != 0) {
      r = std::string("skip: mount tmpfs: ") + std::strerror(errno);
    } else {
      try {
        r = f();
      } catch (const std::exception& e) {
        r = std::string("exception: ") + e.what();
      }
    }
    std::ofstream(result) << r;
  });
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "child failed: status " + std::to_string(status);
  return Read(result);
}

#define RUN_ON_TMPFS(mnt, body, ...)                           \
  do {                                                         \
    const std::string r = WithTmpfs(mnt, body, ##__VA_ARGS__); \
    if (r.rfind("skip: ", 0) == 0) GTEST_SKIP() << r;          \
    EXPECT_EQ(r, "");                                          \
  } while (0)

TEST(OutputCommit, AMountPointIsReplacedEntryByEntry) {
  test::TempDir tmp;
  const fs::path mnt = tmp.path() / "mnt";
  RUN_ON_TMPFS(mnt, [&]() -> std::string {
    MakeOld(mnt);
    {
      OutputDir out(mnt);
      if (out.staging().parent_path() != mnt)
        return "staging not inside the mount point: " + out.staging().string();
      StageNew(out);
      out.Commit();
    }
    if (State(mnt) != "new") return "after the commit: " + State(mnt);
    if (test::ListFiles(mnt) != NewListing()) return "leftovers in the mount point";
    return "";
  });
}

TEST(OutputCommit, AKillDuringAnInPlaceCommitIsRolledBackOrCompleted) {
  test::TempDir tmp;
  const fs::path mnt = tmp.path() / "mnt";
  RUN_ON_TMPFS(mnt, [&]() -> std::string {
    for (const auto& [step, after] : std::vector<std::pair<std::string, std::string>>{
             {"synced", "old"}, {"entry-aside", "old"}, {"entry-in", "old"}, {"done", "new"}}) {
      for (const auto& e : fs::directory_iterator(mnt)) fs::remove_all(e.path());
      MakeOld(mnt);
      const int status = CommitKilledAt(mnt, step, true);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 42)
        return step + ": child status " + std::to_string(status);
      { OutputDir next(mnt); }  // the next run rolls back from the journal
      if (State(mnt) != after) return step + ": after the next run: " + State(mnt);
      const Files left = test::ListFiles(mnt);
      for (const auto& f : left) {
        if (f.rfind(".terrainfo", 0) == 0) return step + ": left behind " + f;
      }
    }
    return "";
  });
}

TEST(OutputCommit, ASymlinkOntoAnotherFilesystemIsCommittedThere) {
  if (!std::getenv("TERRAINFO_CLI"))
    GTEST_SKIP() << "needs the CLI: run through ctest (TERRAINFO_CLI)";
  test::TempDir tmp;
  const fs::path mnt = tmp.path() / "mnt";
  RUN_ON_TMPFS(mnt, [&]() -> std::string {
    fs::create_directories(mnt / "real");
    MakeOld(mnt / "real");
    fs::create_directory_symlink(mnt / "real", tmp.path() / "out");
    {
      OutputDir out(tmp.path() / "out");
      StageNew(out);
      out.Commit();
    }
    if (State(mnt / "real") != "new") return "after the commit: " + State(mnt / "real");
    if (!fs::is_symlink(tmp.path() / "out")) return "the symlink was replaced";
    // The whole CLI into the mount point and through the symlink (the case of `-v host:/out`).
    for (const fs::path& out : {mnt / "channel", tmp.path() / "out"}) {
      const test::CliResult run = test::RunCli(
          {"channel", "--dem", std::string(TERRAINFO_SAMPLES_DIR) + "/jacksboro_fault_dem.tif",
           "--views", "hemisphere:12", "--resolution", "64", "--out", out.string(), "-q"});
      if (run.exit_code != 0) {
        return "channel --out " + out.string() + ": exit " + std::to_string(run.exit_code) + ": " +
               run.stderr_text;
      }
      if (!fs::exists(out / "summary.json") || !fs::exists(out / "i2.tif"))
        return "channel --out " + out.string() + ": no outputs";
    }
    return "";
  });
}

TEST(OutputCommit, AFullDiskFailsTheRunAndLeavesNothing) {
  if (!std::getenv("TERRAINFO_CLI"))
    GTEST_SKIP() << "needs the CLI: run through ctest (TERRAINFO_CLI)";
  test::TempDir tmp;
  const fs::path mnt = tmp.path() / "mnt";
  RUN_ON_TMPFS(
      mnt,
      [&]() -> std::string {
        for (const char* cmd : {"channel", "demo"}) {
          std::vector<std::string> args = {cmd,  "--views", "hemisphere:12",        "--resolution",
                                           "64", "--out",   (mnt / "out").string(), "-q"};
          if (std::string(cmd) == "channel")
            args.insert(args.begin() + 1,
                        {"--dem", std::string(TERRAINFO_SAMPLES_DIR) + "/jacksboro_fault_dem.tif"});
          const test::CliResult run = test::RunCli(args);
          if (run.exit_code != 1)
            return std::string(cmd) + ": exit " + std::to_string(run.exit_code) + ": " +
                   run.stderr_text;
          if (run.stderr_text.find("disk full") == std::string::npos &&
              run.stderr_text.find("No space") == std::string::npos) {
            return std::string(cmd) + ": no word of the full disk: " + run.stderr_text;
          }
          if (!run.stdout_text.empty()) return std::string(cmd) + ": printed " + run.stdout_text;
          if (!test::ListFiles(mnt).empty())
            return std::string(cmd) + ": left " + test::ListFiles(mnt).front();
        }
        return "";
      },
      "size=1m");
}

}  // namespace
}  // namespace terrainfo
