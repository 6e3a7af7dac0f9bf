// Tests for core/output_dir.h: all-or-nothing output folders.
#include "core/output_dir.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "test_util.h"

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

TEST(OutputDir, CommitIntoExistingFolderReplacesSameNamedFiles) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directory(dest);
  Write(dest / "a.txt", "old");
  Write(dest / "keep.txt", "kept");
  {
    OutputDir out(dest);
    Write(out.File("a.txt"), "new");
    EXPECT_EQ(Read(dest / "a.txt"), "old");  // untouched until the run succeeds
    out.Commit();
  }
  EXPECT_EQ(Read(dest / "a.txt"), "new");
  EXPECT_EQ(Read(dest / "keep.txt"), "kept");
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/a.txt", "result/keep.txt"}));
}

TEST(OutputDir, ExistingFolderUntouchedWithoutCommit) {
  test::TempDir tmp;
  const fs::path dest = tmp.path() / "result";
  fs::create_directory(dest);
  Write(dest / "a.txt", "old");
  {
    OutputDir out(dest);
    Write(out.File("a.txt"), "new");
  }
  EXPECT_EQ(Read(dest / "a.txt"), "old");
  EXPECT_EQ(test::ListFiles(tmp.path()), (Files{"result", "result/a.txt"}));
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
