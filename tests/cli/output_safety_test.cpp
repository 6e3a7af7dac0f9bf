// Nothing lost (docs/cli.md, "Output folders"): no command replaces or deletes one of its inputs, a
// second run into a folder being written fails at once, a failed demo leaves nothing, and a kill
// of a real run leaves the earlier outputs. (The commit itself under kills, signals, mount points
// and symlinks: tests/core/output_commit_test.cpp.)
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "src/core/output_dir.h"
#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

const std::string kDem = std::string(TERRAINFO_SAMPLES_DIR) + "/jacksboro_fault_dem.tif";

// Every file under `dir` with its bytes, to compare before and after.
std::vector<std::pair<std::string, std::string>> Snapshot(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> s;
  for (const std::string& f : test::ListFiles(dir)) {
    if (fs::is_regular_file(dir / f)) s.emplace_back(f, test::ReadFile(dir / f));
  }
  return s;
}

class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto r =
        test::RunCli({"channel", "--dem", kDem, "--views", "hemisphere:42", "--resolution", "96",
                      "--keep-channel", "--out", tmp_.File("R"), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  }
  // Runs the command and expects it refused (exit 3, one line naming `mention`), R unchanged.
  void ExpectRefused(const std::vector<std::string>& args, const std::string& mention) {
    const auto before = Snapshot(tmp_.path());
    const auto r = test::RunCli(args);
    EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
    EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(mention), std::string::npos) << r.stderr_text;
    EXPECT_TRUE(Snapshot(tmp_.path()) == before) << "the refused run changed files";
  }
  test::TempDir tmp_;
};

TEST_F(OutputSafety, AnOutputThatWouldReplaceAnInputIsRefusedBeforeAnyWork) {
  const std::string R = tmp_.File("R");
  // A channel output used as the next run's input, written back into its own folder.
  ExpectRefused({"channel", "--dem", R + "/i1.tif", "--views", "hemisphere:12", "--out", R, "-q"},
                "--out holds the input --dem " + R + "/i1.tif");
  ExpectRefused(
      {"channel", "--mesh", R + "/polygonal.ply", "--views", "sphere:12", "--out", R, "-q"},
      "--out holds the input --mesh");
  ExpectRefused({"enhance", "--channel", R, "--out", R, "-q"},
                "--out is the folder of the input --channel");
  ExpectRefused({"bestviews", "--channel", R, "--n", "3", "--out", R, "-q"},
                "--out is the folder of the input --channel");
  ExpectRefused({"report", "--channel", R, "--out", R, "-q"},
                "--out is the folder of the input --channel");
  // Through a symlink and "..": compared after resolving.
  fs::create_directory_symlink(R, tmp_.path() / "link");
  ExpectRefused({"enhance", "--channel", tmp_.File("link"), "--out", R + "/../R", "-q"},
                "--out is the folder of the input --channel");
  // The folder holding the channel's own input DEM (recorded in its summary.json).
  fs::create_directories(tmp_.path() / "data");
  fs::copy_file(kDem, tmp_.path() / "data/dem.tif");
  const auto ch =
      test::RunCli({"channel", "--dem", tmp_.File("data/dem.tif"), "--views", "hemisphere:12",
                    "--resolution", "64", "--out", tmp_.File("C"), "-q"});
  ASSERT_EQ(ch.exit_code, 0) << ch.stderr_text;
  ExpectRefused({"enhance", "--channel", tmp_.File("C"), "--out", tmp_.File("data"), "-q"},
                "'s input");
  // Writing beside the inputs, or into a subfolder of an input folder, is fine.
  const auto ok = test::RunCli({"enhance", "--channel", R, "--out", R + "/enhanced", "-q"});
  EXPECT_EQ(ok.exit_code, 0) << ok.stderr_text;
  EXPECT_TRUE(fs::exists(tmp_.path() / "R/enhanced/summary.json"));
  EXPECT_TRUE(fs::exists(tmp_.path() / "R/summary.json"));
}

TEST_F(OutputSafety, ASecondRunIntoAFolderBeingWrittenFailsAtOnce) {
  OutputDir holder(tmp_.path() / "busy");  // another run holding the folder's lock
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = test::RunCli({"channel", "--dem", kDem, "--views", "hemisphere:12", "--resolution",
                               "64", "--out", tmp_.File("busy"), "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("another terrainfo run is writing this output folder"),
            std::string::npos)
      << r.stderr_text;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_FALSE(fs::exists(tmp_.path() / "busy"));
}

TEST_F(OutputSafety, AnInterruptedRunLeavesTheEarlierOutputsAndNothingElse) {
  const auto before = Snapshot(tmp_.path() / "R");
  const char* cli = std::getenv("TERRAINFO_CLI");
  ASSERT_NE(cli, nullptr);
  // A real run into R, interrupted (SIGINT, as Ctrl-C) and killed (SIGKILL) while it works.
  for (int sig : {SIGINT, SIGKILL}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGKILL");
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string out = tmp_.File("R");
      ::execl(cli, cli, "channel", "--dem", kDem.c_str(), "--views", "hemisphere:642",
              "--resolution", "640", "--keep-channel", "--out", out.c_str(), "-q",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Until its staging folder exists (it is working), then the signal.
    const fs::path staging = tmp_.path() / (".R.partial-" + std::to_string(pid));
    for (int k = 0; k < 600 && !fs::exists(staging); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(fs::exists(staging));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_TRUE(Snapshot(tmp_.path() / "R") == before);
    if (sig == SIGINT) {
      EXPECT_FALSE(fs::exists(staging)) << "SIGINT left the staging folder";
      EXPECT_FALSE(fs::exists(tmp_.path() / ".R.lock")) << "SIGINT left the lock file";
    } else {
      EXPECT_TRUE(fs::exists(staging));  // nothing can clean up after SIGKILL ...
    }
  }
  // ... but the next run into the folder does, and says so.
  const auto r = test::RunCli({"channel", "--dem", kDem, "--views", "hemisphere:12", "--resolution",
                               "64", "--out", tmp_.File("R"), "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("removed the staging folder of an interrupted run"),
            std::string::npos)
      << r.stderr_text;
  for (const auto& e : fs::directory_iterator(tmp_.path())) {
    EXPECT_NE(e.path().filename().string()[0], '.') << "left behind: " << e.path();
  }
}

TEST(DemoOutput, AFailingStepLeavesNoDemoFolder) {
  test::TempDir tmp;
  // Samples whose orthophoto is corrupt: the channel step succeeds, the enhance step fails.
  fs::create_directories(tmp.path() / "samples");
  fs::copy_file(kDem, tmp.path() / "samples/jacksboro_fault_dem.tif");
  test::WriteText(tmp.path() / "samples/jacksboro_orthophoto_utm.tif", "not a GeoTIFF\n");
  ::setenv("TERRAINFO_SAMPLES", (tmp.path() / "samples").c_str(), 1);
  const auto r = test::RunCli(
      {"demo", "--views", "hemisphere:12", "--resolution", "64", "--out", tmp.File("demo"), "-q"});
  ::unsetenv("TERRAINFO_SAMPLES");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.stdout_text, "") << "printed outputs that were never written";
  EXPECT_FALSE(fs::exists(tmp.path() / "demo"));
  EXPECT_EQ(test::ListFiles(tmp.path()),
            (std::vector<std::string>{"samples", "samples/jacksboro_fault_dem.tif",
                                      "samples/jacksboro_orthophoto_utm.tif"}));
}

}  // namespace
}  // namespace terrainfo
