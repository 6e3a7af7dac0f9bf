// Tests for core/output_dir.h: all-or-nothing output folders.
#include "src/core/output_dir.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using Files = std::vector<std::string>;

void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(OutputDir, FilesAppearOnlyAfterCommit) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  {
    OutputDir out(dest);
    Write(out.File("a.txt"), "alpha");
    Write(out.File("b.txt"), "beta");
    EXPECT_FALSE(fs::exists(dest));
    out.Commit();
    EXPECT_EQ(Read(dest / "a.txt"), "alpha");
    EXPECT_EQ(Read(dest / "b.txt"), "beta");
  }
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/a.txt", "result/b.txt"}));
}

TEST(OutputDir, NothingRemainsWithoutCommit) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  {
    OutputDir out(dest);
    Write(out.File("a.txt"), "alpha");
    EXPECT_TRUE(fs::exists(out.File("a.txt")));
  }
  EXPECT_TRUE(test::ListFiles(tmp.path()).empty());  // no destination, no staging folder
}

TEST(OutputDir, TrailingSeparatorStillStagesBesideTheDestination) {
  test::TempDir tmp;
  {
    OutputDir out(tmp.path() / "result/");
    Write(out.File("a.txt"), "alpha");
  }
  EXPECT_TRUE(test::ListFiles(tmp.path()).empty());
  {
    OutputDir out(tmp.path() / "result/");
    Write(out.File("a.txt"), "alpha");
    out.Commit();
  }
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/a.txt"}));
}

TEST(OutputDir, CommitReplacesAnEarlierOutputAsAWhole) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directory(dest);
  Write(dest / "summary.json", "old");
  Write(dest / "stale.txt", "from the earlier run");
  {
    OutputDir out(dest);
    Write(out.File("summary.json"), "new");
    Write(out.File("a.txt"), "alpha");
    EXPECT_EQ(Read(dest / "summary.json"), "old");  // untouched until the run succeeds
    out.Commit();
  }
  EXPECT_EQ(Read(dest / "summary.json"), "new");
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/a.txt", "result/summary.json"}));
}

TEST(OutputDir, ExistingOutputUntouchedWithoutCommit) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directory(dest);
  Write(dest / "summary.json", "old");
  {
    OutputDir out(dest);
    Write(out.File("summary.json"), "new");
  }
  EXPECT_EQ(Read(dest / "summary.json"), "old");
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/summary.json"}));
}

TEST(OutputDir, AFolderOfOtherFilesIsRefusedNotReplaced) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "documents";
  fs::create_directory(dest);
  Write(dest / "thesis.tex", "years of work");
  try {
    OutputDir out(dest);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an earlier terrainfo output"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Read(dest / "thesis.tex"), "years of work");
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"documents", "documents/thesis.tex"}));
}

TEST(OutputDir, AnEmptyExistingFolderIsFilled) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directory(dest);
  {
    OutputDir out(dest);
    Write(out.File("a.txt"), "alpha");
    out.Commit();
  }
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/a.txt"}));
}

TEST(OutputDir, ASecondRunIntoTheSameFolderFailsAtOnce) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  {
    OutputDir first(dest);
    try {
      OutputDir second(dest);
      FAIL() << "no exception";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("another terrainfo run is writing this output folder"),
                std::string::npos)
          << e.what();
    }
    Write(first.File("summary.json"), "first");
    first.Commit();
  }
  {
    OutputDir third(dest);  // the lock went with the first
    Write(third.File("summary.json"), "{}");
    third.Commit();
  }
  EXPECT_EQ(test::ListFiles(tmp.path()),
            (Files{"result", "result/summary.json"}));  // no lock file left
}

TEST(OutputDir, StagingFoldersOfInterruptedRunsAreRemoved) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directories(tmp.path() / ".result.partial-999999/sub");
  Write(tmp.path() / ".result.partial-999999/sub/big.bin", std::string(1000, 'x'));
  fs::create_directories(tmp.path() / ".other.partial-999999");  // another folder's: not ours
  {
    OutputDir out(dest);
    Write(out.File("a.txt"), "alpha");
    out.Commit();
  }
  EXPECT_EQ(test::ListFiles(tmp.path()),
            (Files{".other.partial-999999", "result", "result/a.txt"}));
}

TEST(OutputDir, AFolderSetAsideByAnInterruptedCommitIsRestored) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directories(tmp.path() / ".result.old-999999");
  Write(tmp.path() / ".result.old-999999/summary.json", "old");
  { OutputDir out(dest); }  // a run that fails: the earlier outputs are back in place
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/summary.json"}));
  EXPECT_EQ(Read(dest / "summary.json"), "old");
}

TEST(OutputDir, ASymlinkedDestinationIsWrittenWhereItPoints) {
  test::TempDir tmp;
  fs::create_directories(tmp.path() / "disk/real");
  Write(tmp.path() / "disk/real/summary.json", "old");
  fs::create_directories(tmp.path() / "work");
  fs::create_directory_symlink(tmp.path() / "disk/real", tmp.path() / "work/out");
  {
    OutputDir out(tmp.path() / "work/out");
    EXPECT_EQ(out.staging().parent_path(),
              fs::canonical(tmp.path() / "disk"));  // beside the real folder
    Write(out.File("summary.json"), "new");
    out.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(tmp.path() / "work/out"));
  EXPECT_EQ(Read(tmp.path() / "work/out/summary.json"), "new");
  EXPECT_EQ(test::ListFiles(tmp.path() / "disk"), (Files{"real", "real/summary.json"}));
}

TEST(OutputDir, ALongFolderNameStagesUnderAShortenedName) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / std::string(250, 'n');
  {
    OutputDir out(dest);
    EXPECT_LE(out.staging().filename().string().size(), 255u);
    Write(out.File("a.txt"), "alpha");
    out.Commit();
  }
  EXPECT_EQ(Read(dest / "a.txt"), "alpha");
  EXPECT_EQ(test::ListFiles(tmp.path()).size(), 2u);
}

TEST(OutputDir, AGroupCommitsItsMembersTogether) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "demo";
  {
    OutputGroup group(dest);
    {
      OutputDir channel(dest);
      Write(channel.File("summary.json"), "channel");
      channel.Commit();
    }
    {
      OutputDir enhanced(dest / "enhanced");
      Write(enhanced.File("summary.json"), "enhance");
      EXPECT_EQ(RecordedPath(group.Staged(dest)), fs::absolute(dest));
      enhanced.Commit();
    }
    EXPECT_FALSE(fs::exists(dest));  // nothing before the group commits
    EXPECT_EQ(Read(group.Staged(dest / "enhanced") / "summary.json"), "enhance");
    group.Commit();
  }
  EXPECT_EQ(test::ListFiles(tmp.path()),
            (Files{"demo", "demo/enhanced", "demo/enhanced/summary.json", "demo/summary.json"}));
}

TEST(OutputDir, AFailedGroupLeavesNothing) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "demo";
  {
    OutputGroup group(dest);
    OutputDir channel(dest);
    Write(channel.File("summary.json"), "channel");
    channel.Commit();
  }  // the later steps failed: no commit
  EXPECT_TRUE(test::ListFiles(tmp.path()).empty());
}

TEST(CheckOutputAgainstInputs, RefusesAnOutputThatIsOrHoldsAnInput) {
  test::TempDir tmp;
  fs::create_directories(tmp.path() / "r/sub");
  Write(tmp.path() / "r/i1.tif", "dem");
  fs::create_directory_symlink(tmp.path() / "r", tmp.path() / "link");
  const auto refused = [&](const fs::path& out, const fs::path& in) {
    try {
      CheckOutputAgainstInputs("--out", out, {{"--dem", in}});
      return std::string();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(refused(tmp.path() / "r", tmp.path() / "r/i1.tif").find("--out holds the input --dem"),
            std::string::npos);
  EXPECT_NE(
      refused(tmp.path() / "r", tmp.path() / "r").find("--out is the folder of the input --dem"),
      std::string::npos);
  EXPECT_NE(refused(tmp.path() / "link", tmp.path() / "r/sub/../i1.tif"),
            "");  // through a symlink and ".."
  EXPECT_NE(refused(tmp.path() / "r/sub/..", tmp.path() / "link/i1.tif"), "");
  EXPECT_EQ(refused(tmp.path() / "r/sub", tmp.path() / "r/i1.tif"),
            "");                                                   // an output beside the input
  EXPECT_EQ(refused(tmp.path() / "r/out", tmp.path() / "r"), "");  // inside an input folder
}

TEST(OutputDir, RegularFileDestinationIsInputError) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  Write(dest, "a file");
  try {
    OutputDir out(dest);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dest.string() + ": ", 0), 0u) << e.what();
  }
  EXPECT_EQ(Read(dest), "a file");
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result"}));
}

}  // namespace
}  // namespace terrainfo
