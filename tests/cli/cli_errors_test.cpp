// End-to-end tests of the CLI's failure paths through the real binary ($TERRAINFO_CLI): exit codes
// (2 usage, 3 bad input), the one-line error message, and that a failed run writes nothing and
// leaves its inputs alone. Also --help and --version. Successful runs are in cli_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using test::WriteText;

struct FileStamp {
  uintmax_t size;
  fs::file_time_type mtime;
  std::string content;
  bool operator==(const FileStamp&) const = default;
};
FileStamp Stamp(const fs::path& p) {
  return {fs::file_size(p), fs::last_write_time(p), ReadFile(p)};
}

constexpr float kNodata = -9999.0f;
const std::array<double, 6> kUtmGrid = {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0};

std::vector<float> Hills(int w, int h, double relief) {
  std::vector<float> z;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      z.push_back(static_cast<float>(300 + relief * std::sin(0.4 * c) * std::cos(0.3 * r)));
    }
  }
  return z;
}

// A valid 30×25 projected DEM.
void WriteGoodDem(const std::string& path) {
  test::WriteRaster(path, 30, 25, Hills(30, 25, 20.0), kUtmGrid, 32633, true, kNodata);
}

// One failing run in a fresh folder holding the input files; `out` is <tmp>/out.
struct Failure {
  test::CliResult result;
  std::string line;  // stderr without its final newline
};

// Runs the CLI and checks the bad-input contract: exit `code`, exactly one line on stderr that
// contains every string of `mentions`, nothing on stdout, no output folder, no staging folder
// (".out.partial-PID") and no other new file beside the inputs, inputs unmodified.
Failure ExpectFailure(const test::TempDir& tmp, const std::vector<std::string>& args, int code,
                      const std::vector<std::string>& mentions) {
  std::vector<std::pair<fs::path, FileStamp>> inputs;
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    if (e.is_regular_file()) inputs.emplace_back(e.path(), Stamp(e.path()));
  }
  const std::vector<std::string> before = test::ListFiles(tmp.path());
  Failure f;
  f.result = test::RunCli(args);
  const std::string& err = f.result.stderr_text;
  std::string joined;
  for (const auto& a : args) joined += " " + a;
  SCOPED_TRACE("terrainfo" + joined);
  EXPECT_EQ(f.result.exit_code, code) << err;
  EXPECT_EQ(f.result.stdout_text, "");
  EXPECT_FALSE(err.empty());
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "expected ONE line:\n" << err;
  if (!err.empty() && err.back() == '\n') f.line = err.substr(0, err.size() - 1);
  for (const auto& m : mentions) EXPECT_NE(err.find(m), std::string::npos) << m << " in: " << err;
  EXPECT_EQ(test::ListFiles(tmp.path()), before) << "a failed run changed the folder";
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }
  for (const auto& [path, stamp] : inputs) {
    EXPECT_TRUE(Stamp(path) == stamp) << path << " was modified";
  }
  return f;
}

std::vector<std::string> Channel(const test::TempDir& tmp, const std::string& dem,
                                 std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"channel", "--dem", dem, "--out", tmp.File("out"), "--quiet"};
  // Small defaults unless the case sets them itself (an option given twice is a usage error).
  for (const char* opt : {"--views", "--resolution"}) {
    if (std::find(extra.begin(), extra.end(), opt) == extra.end()) {
      args.push_back(opt);
      args.push_back(std::string(opt) == "--views" ? "hemisphere:42" : "128");
    }
  }
  for (auto& e : extra) args.push_back(std::move(e));
  return args;
}

// The one line has the documented shape "terrainfo: error: FILE-OR-OPTION: what is wrong".
void ExpectBadInput(const test::TempDir& tmp, const std::vector<std::string>& args,
                    const std::string& subject, const std::vector<std::string>& what) {
  std::vector<std::string> mentions = what;
  mentions.push_back(subject);
  const Failure f = ExpectFailure(tmp, args, 3, mentions);
  EXPECT_EQ(f.line.rfind("terrainfo: error: " + subject, 0), 0u) << f.line;
  EXPECT_NE(f.line.find(": ", std::string("terrainfo: error: ").size() + subject.size()),
            std::string::npos)
      << f.line;
}

// ---- Help, version, usage ---------------------------------------------------------------------

TEST(CliUsage, HelpMentionsEveryOption) {
  const test::CliResult top = test::RunCli({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  for (const char* s : {"channel", "demo", "--help", "--version"}) {
    EXPECT_NE(top.stdout_text.find(s), std::string::npos) << s;
  }
  const std::vector<std::string> shared = {"--views",    "--resolution", "--cull",    "--alpha",
                                           "--distance", "--near",       "--threads", "--store-mb",
                                           "--quiet",    "--out",        "--help"};
  const test::CliResult channel = test::RunCli({"channel", "--help"});
  EXPECT_EQ(channel.exit_code, 0);
  EXPECT_NE(channel.stdout_text.find("--dem"), std::string::npos);
  const test::CliResult demo = test::RunCli({"demo", "--help"});
  EXPECT_EQ(demo.exit_code, 0);
  for (const auto& s : shared) {
    EXPECT_NE(channel.stdout_text.find(s), std::string::npos) << "channel --help lacks " << s;
    EXPECT_NE(demo.stdout_text.find(s), std::string::npos) << "demo --help lacks " << s;
  }
  // Defaults are shown (--views is required for channel, so only demo has one).
  EXPECT_NE(demo.stdout_text.find("hemisphere:642"), std::string::npos);
  EXPECT_NE(channel.stdout_text.find("640"), std::string::npos);
}

TEST(CliUsage, VersionPrintsAVersionTheRevisionAndTheFeatures) {
  const test::CliResult r = test::RunCli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  // "terrainfo MAJOR.MINOR.PATCH (git REV)\n" then one line per feature (docs/cli.md). No
  // std::regex: GCC 12 warns inside it under the sanitizers.
  const std::string& v = r.stdout_text;
  const std::string prefix = "terrainfo ";
  ASSERT_EQ(v.rfind(prefix, 0), 0u) << v;
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.back(), '\n') << v;
  const std::string first = v.substr(0, v.find('\n'));
  const size_t paren = first.find(" (git ");
  ASSERT_NE(paren, std::string::npos) << first;
  const std::string number = first.substr(prefix.size(), paren - prefix.size());
  int dots = 0;
  bool ok = !number.empty() && std::isdigit(static_cast<unsigned char>(number.front())) &&
            std::isdigit(static_cast<unsigned char>(number.back()));
  for (char ch : number) {
    dots += ch == '.';
    ok = ok && (ch == '.' || std::isdigit(static_cast<unsigned char>(ch)));
  }
  EXPECT_TRUE(ok && dots == 2) << "not a version: '" << number << "'";
  // The revision: hex digits (optionally "-modified"), or "unknown" outside a git checkout.
  std::string rev = first.substr(paren + 6);
  ASSERT_FALSE(rev.empty());
  EXPECT_EQ(rev.back(), ')') << first;
  rev.pop_back();
  if (rev != "unknown") {
    const std::string hex = rev.substr(0, rev.find('-'));
    EXPECT_GE(hex.size(), 7u) << rev;
    EXPECT_EQ(hex.find_first_not_of("0123456789abcdef"), std::string::npos) << rev;
    EXPECT_TRUE(rev.size() == hex.size() || rev.substr(hex.size()) == "-modified") << rev;
  }
  for (const char* feature :
       {"\nengines: raster, Embree 3.", ", OSMesa ", "\nMPI: ", "\nAVX-512 kernels: "}) {
    EXPECT_NE(v.find(feature), std::string::npos) << "--version lacks '" << feature << "': " << v;
  }
}

TEST(CliUsage, UsageErrorsExitTwo) {
  test::TempDir tmp;
  WriteGoodDem(tmp.File("dem.tif"));
  ExpectFailure(tmp, {}, 2, {"subcommand", "--help"});
  ExpectFailure(tmp, {"frobnicate"}, 2, {"--help"});
  const std::string dem = tmp.File("dem.tif"), out = tmp.File("out");
  ExpectFailure(tmp, {"channel", "--dem", dem, "--out", out, "--views", "hemisphere:12", "--bogus"},
                2, {"--bogus"});
  ExpectFailure(tmp, {"channel", "--out", out, "--views", "hemisphere:12"}, 2, {"--dem"});
  ExpectFailure(tmp, {"channel", "--dem", dem, "--views", "hemisphere:12"}, 2, {"--out"});
  ExpectFailure(tmp, {"channel", "--dem", dem, "--out", out}, 2, {"--views"});
  ExpectFailure(
      tmp,
      {"channel", "--dem", dem, "--out", out, "--views", "hemisphere:12", "--resolution", "many"},
      2, {"--resolution"});
  ExpectFailure(
      tmp,
      {"channel", "--dem", dem, "--out", out, "--views", "hemisphere:12", "--views", "sphere:12"},
      2, {"--views"});
}

// ---- Bad input files --------------------------------------------------------------------------

TEST(CliBadInput, MissingDemFile) {
  test::TempDir tmp;
  ExpectBadInput(tmp, Channel(tmp, tmp.File("missing.tif")), tmp.File("missing.tif"),
                 {"not found"});
}

TEST(CliBadInput, TextFileAsDem) {
  test::TempDir tmp;
  WriteText(tmp.File("notes.tif"), "These are my field notes, not a raster.\n");
  ExpectBadInput(tmp, Channel(tmp, tmp.File("notes.tif")), tmp.File("notes.tif"), {"not a raster"});
}

TEST(CliBadInput, TruncatedGeoTiff) {
  test::TempDir tmp;
  const std::string full = tmp.File("full.tif");
  test::WriteRaster(full, 200, 150, Hills(200, 150, 20.0), kUtmGrid, 32633, true, kNodata);
  const std::string bytes = ReadFile(full);
  fs::remove(full);
  WriteText(tmp.File("cut.tif"), bytes.substr(0, bytes.size() / 2));
  const Failure f = ExpectFailure(tmp, Channel(tmp, tmp.File("cut.tif")), 3, {tmp.File("cut.tif")});
  const bool says_why = f.line.find("truncated") != std::string::npos ||
                        f.line.find("not a raster") != std::string::npos;
  EXPECT_TRUE(says_why) << f.line;
}

TEST(CliBadInput, AllNodataDem) {
  test::TempDir tmp;
  std::vector<float> z(30 * 25, kNodata);
  z[7] = std::numeric_limits<float>::quiet_NaN();
  test::WriteRaster(tmp.File("empty.tif"), 30, 25, z, kUtmGrid, 32633, true, kNodata);
  ExpectBadInput(tmp, Channel(tmp, tmp.File("empty.tif")), tmp.File("empty.tif"), {"nodata"});
}

TEST(CliBadInput, FewerThanTwoByTwoValidCells) {
  test::TempDir tmp;
  // Five valid cells, but no two rows of two adjacent valid cells.
  std::vector<float> z(6 * 5, kNodata);
  for (int k : {0, 1, 2, 3, 9}) z[k] = 100.0f + static_cast<float>(k);
  z[8] = std::numeric_limits<float>::quiet_NaN();
  test::WriteRaster(tmp.File("sparse.tif"), 6, 5, z, kUtmGrid, 32633, true, kNodata);
  ExpectBadInput(tmp, Channel(tmp, tmp.File("sparse.tif")), tmp.File("sparse.tif"), {"2 x 2"});
}

TEST(CliBadInput, AbsurdGridSize) {
  test::TempDir tmp;
  WriteText(tmp.File("huge.vrt"),
            "<VRTDataset rasterXSize=\"2000000\" rasterYSize=\"2000000\">\n"
            "  <GeoTransform>500000, 1, 0, 5200000, 0, -1</GeoTransform>\n"
            "  <VRTRasterBand dataType=\"Float32\" band=\"1\"/>\n"
            "</VRTDataset>\n");
  ExpectBadInput(tmp, Channel(tmp, tmp.File("huge.vrt")), tmp.File("huge.vrt"), {"too large"});
}

TEST(CliBadInput, NoViewSeesAnyTriangle) {
  test::TempDir tmp;
  std::vector<float> z(20 * 20);
  for (size_t k = 0; k < z.size(); ++k) z[k] = 100.0f + 0.01f * static_cast<float>(k % 20);
  test::WriteRaster(tmp.File("flat.tif"), 20, 20, z, kUtmGrid, 32633, true, kNodata);
  // Views below the horizon see only back faces, which --cull back drops. This error comes after
  // the staging folder exists: it must be gone too.
  ExpectBadInput(
      tmp,
      Channel(tmp, tmp.File("flat.tif"), {"--views", "cap:162:-90:-30:0:360", "--cull", "back"}),
      tmp.File("flat.tif"), {"no view", "sees any triangle", "cap:162:-90:-30:0:360"});
}

// ---- Bad options ------------------------------------------------------------------------------

TEST(CliBadInput, BadOptionValues) {
  test::TempDir tmp;
  const std::string dem = tmp.File("dem.tif");
  WriteGoodDem(dem);
  struct Case {
    std::vector<std::string> extra;
    std::string subject;
    std::vector<std::string> what;
  };
  const std::vector<Case> cases = {
      {{"--views", "sphere:100"}, "--views sphere:100", {"icosphere", "12, 42, 162"}},
      {{"--views", "cube:12"}, "--views cube:12", {"cube", "expected"}},
      {{"--views", "hemisphere"}, "--views hemisphere", {"expected"}},
      {{"--cull", "front"}, "--cull front", {"back", "none"}},
      {{"--alpha", "1"}, "--alpha ", {"different from 1"}},
      {{"--alpha", "-0.5"}, "--alpha ", {"> 0"}},
      {{"--distance", "0.5"}, "--distance 0.5", {"above 1"}},
      {{"--near", "0"}, "--near ", {"positive"}},
      {{"--threads", "-1"}, "--threads -1", {"0", "1024"}},
      {{"--store-mb", "-2"}, "--store-mb -2", {"-1", "MiB"}},
  };
  for (const Case& c : cases) {
    ExpectBadInput(tmp, Channel(tmp, dem, c.extra), c.subject, c.what);
  }
}

TEST(CliBadInput, ExistingOutputFolderIsUntouchedOnFailure) {
  test::TempDir tmp;
  const std::string dem = tmp.File("dem.tif");
  WriteGoodDem(dem);
  fs::create_directory(tmp.path() / "out");
  WriteText(tmp.path() / "out" / "summary.json", "an earlier result\n");
  WriteText(tmp.File("notes.tif"), "not a raster\n");
  const FileStamp keep = Stamp(tmp.path() / "out" / "summary.json");
  std::vector<float> flat(20 * 20, 100.0f);
  test::WriteRaster(tmp.File("flat.tif"), 20, 20, flat, kUtmGrid, 32633, true, kNodata);
  ExpectBadInput(tmp, Channel(tmp, tmp.File("notes.tif")), tmp.File("notes.tif"), {});
  ExpectBadInput(tmp, Channel(tmp, dem, {"--views", "sphere:100"}), "--views sphere:100", {});
  ExpectBadInput(tmp, Channel(tmp, tmp.File("flat.tif"), {"--views", "cap:162:-90:-30:0:360"}),
                 tmp.File("flat.tif"), {"no view"});
  EXPECT_EQ(test::ListFiles(tmp.path() / "out"), std::vector<std::string>{"summary.json"});
  EXPECT_TRUE(Stamp(tmp.path() / "out" / "summary.json") == keep);
}

TEST(CliBadInput, AnOutputFolderOfOtherFilesIsRefusedBeforeAnyWork) {
  test::TempDir tmp;
  const std::string dem = tmp.File("dem.tif");
  WriteGoodDem(dem);
  fs::create_directory(tmp.path() / "out");
  WriteText(tmp.path() / "out" / "keep.txt", "the user's own file\n");
  const FileStamp keep = Stamp(tmp.path() / "out" / "keep.txt");
  ExpectBadInput(tmp, Channel(tmp, dem), tmp.File("out"), {"not an earlier terrainfo output"});
  EXPECT_EQ(test::ListFiles(tmp.path() / "out"), std::vector<std::string>{"keep.txt"});
  EXPECT_TRUE(Stamp(tmp.path() / "out" / "keep.txt") == keep);
}

TEST(CliBadInput, OutputPathThatIsAFile) {
  test::TempDir tmp;
  const std::string dem = tmp.File("dem.tif");
  WriteGoodDem(dem);
  WriteText(tmp.File("out"), "a file where the output folder should go\n");
  ExpectBadInput(tmp, Channel(tmp, dem), tmp.File("out"), {"not a folder"});
}

// ---- Runtime failures -------------------------------------------------------------------------

TEST(CliRuntimeFailure, UncreatableOutputFolderExitsOne) {
  test::TempDir tmp;
  const std::string dem = tmp.File("dem.tif");
  WriteGoodDem(dem);
  const std::string out = "/proc/terrainfo-cli-test-out";  // nobody may create folders in /proc
  const Failure f = ExpectFailure(
      tmp, {"channel", "--dem", dem, "--out", out, "--views", "hemisphere:12", "--quiet"}, 1,
      {"terrainfo-cli-test-out", "cannot create output folder"});
  EXPECT_EQ(f.line.rfind("terrainfo: error: ", 0), 0u) << f.line;
  EXPECT_FALSE(fs::exists(out));
}

// Known bug (reported, not fixed here: src/core/output_dir.cpp, OutputDir::OutputDir): the
// staging folder is made with create_directories, so missing parents of --out are created, and a
// failed run leaves them behind. Enable once OutputDir removes what it created.
TEST(CliBadInput, FailedRunCreatesNoParentFolders) {
  test::TempDir tmp;
  std::vector<float> flat(20 * 20, 100.0f);
  test::WriteRaster(tmp.File("flat.tif"), 20, 20, flat, kUtmGrid, 32633, true, kNodata);
  ExpectFailure(tmp,
                {"channel", "--dem", tmp.File("flat.tif"), "--out", tmp.File("a/b/out"), "--views",
                 "cap:162:-90:-30:0:360", "--resolution", "32", "--quiet"},
                3, {"no view"});
  EXPECT_FALSE(fs::exists(tmp.path() / "a"));
}

}  // namespace
}  // namespace terrainfo
