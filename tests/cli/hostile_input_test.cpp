// Nothing silently accepted, sizes checked before allocation, messages that name the user's flag
// (docs/cli.md, "Limits" and "Exit codes"): each case a real run of the CLI.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

const std::string kDem = std::string(TERRAINFO_SAMPLES_DIR) + "/jacksboro_fault_dem.tif";
const std::string kOrtho = std::string(TERRAINFO_SAMPLES_DIR) + "/jacksboro_orthophoto_utm.tif";

// Runs with an environment variable set for the child only.
test::CliResult RunWithEnv(const char* name, const char* value,
                           const std::vector<std::string>& args) {
  ::setenv(name, value, 1);
  test::CliResult r = test::RunCli(args);
  ::unsetenv(name);
  return r;
}

void ExpectOneLine(const test::CliResult& r, int code, const std::string& mention) {
  EXPECT_EQ(r.exit_code, code) << r.stderr_text;
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find(mention), std::string::npos)
      << "'" << mention << "' in: " << r.stderr_text;
}

TEST(HostileInput, ResolutionOutsideItsRangeIsAUsageError) {
  test::TempDir tmp;
  for (const char* v : {"-5", "-1", "0", "7", "99999", "abc", "64px"}) {
    SCOPED_TRACE(v);
    const auto r = test::RunCli({"channel", "--dem", kDem, "--views", "hemisphere:12",
                                 "--resolution", v, "--out", tmp.File("out"), "-q"});
    ExpectOneLine(r, 2, "--resolution: expected a side in pixels from 16 to 16384, or full");
    EXPECT_FALSE(fs::exists(tmp.path() / "out"));
  }
}

TEST(HostileInput, MessagesNameTheFlagTheUserGave) {
  test::TempDir tmp;
  const auto ref =
      test::RunCli({"converge", "--dem", kDem, "--views", "hemisphere:12", "--resolutions", "32,64",
                    "--reference", "bogus", "--out", tmp.File("c"), "-q"});
  ExpectOneLine(ref, 3, "--reference bogus: expected pixels, analytic or supersample:K");
  EXPECT_EQ(ref.stderr_text.find("--area"), std::string::npos) << ref.stderr_text;

  const auto ch =
      test::RunCli({"channel", "--dem", kDem, "--views", "hemisphere:12", "--resolution", "64",
                    "--keep-channel", "--out", tmp.File("ch"), "-q"});
  ASSERT_EQ(ch.exit_code, 0) << ch.stderr_text;
  const auto cand = test::RunCli({"bestviews", "--channel", tmp.File("ch"), "--candidates",
                                  "sphere:7", "--n", "2", "--out", tmp.File("bv"), "-q"});
  ExpectOneLine(cand, 3, "--candidates sphere:7");
  EXPECT_EQ(cand.stderr_text.find("--views"), std::string::npos) << cand.stderr_text;
  EXPECT_FALSE(fs::exists(tmp.path() / "c"));
  EXPECT_FALSE(fs::exists(tmp.path() / "bv"));
}

TEST(HostileInput, AnUndeclaredNodataSpikeInADemIsNamed) {
  test::TempDir tmp;
  std::vector<float> z(40 * 30, 250.0f);
  for (int k = 0; k < 40 * 30; ++k) z[k] += static_cast<float>(k % 40);
  z[17 * 40 + 23] = 3.0e38f;
  test::WriteRaster(tmp.File("spike.tif"), 40, 30, z, {500000.0, 10.0, 0.0, 5200000.0, 0.0, -10.0},
                    32633);
  const auto r =
      test::RunCli({"channel", "--dem", tmp.File("spike.tif"), "--views", "hemisphere:12",
                    "--resolution", "64", "--out", tmp.File("out"), "-q"});
  ExpectOneLine(r, 3, tmp.File("spike.tif") + ": cell (column 23, row 17) holds 3");
  EXPECT_NE(r.stderr_text.find("undeclared nodata"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(HostileInput, RenderBuffersAreSizedAgainstTheMemoryBudget) {
  test::TempDir tmp;
  const std::vector<std::string> base = {"channel",       "--dem",        kDem,  "--views",
                                         "hemisphere:12", "--resolution", "2000"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    a.insert(a.end(), {"--out", tmp.File(out), "-q"});
    return a;
  };
  // 2000² analytic: 80 MB per worker. One worker over the budget: refused, naming --resolution.
  const auto one = RunWithEnv("TERRAINFO_MAX_MEMORY_MB", "50", with({"--threads", "1"}, "a"));
  ExpectOneLine(
      one, 3,
      "--resolution 2000: one view's render buffers need 80 MB, above the memory budget of 52 MB");
  // Two explicit workers over it: refused, naming --threads and how many fit.
  const auto two = RunWithEnv("TERRAINFO_MAX_MEMORY_MB", "120", with({"--threads", "2"}, "b"));
  ExpectOneLine(two, 3, "--threads 2 at --resolution 2000");
  EXPECT_NE(two.stderr_text.find("use --threads 1 or fewer"), std::string::npos) << two.stderr_text;
  // Automatic workers: as many as fit, with a warning (not hidden by -q), and the run succeeds.
  const auto fit = RunWithEnv("TERRAINFO_MAX_MEMORY_MB", "120",
                              with({"--threads", "0", "--area", "pixels"}, "c"));
  EXPECT_EQ(fit.exit_code, 0) << fit.stderr_text;
  if (std::thread::hardware_concurrency() > 7) {
    EXPECT_NE(fit.stderr_text.find("worker threads instead of"), std::string::npos)
        << fit.stderr_text;
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "a"));
  EXPECT_FALSE(fs::exists(tmp.path() / "b"));
}

TEST(HostileInput, AnOrthophotoTooLargeToEnhanceIsRefusedFromItsHeader) {
  test::TempDir tmp;
  const auto r =
      RunWithEnv("TERRAINFO_MAX_MEMORY_MB", "1",
                 {"enhance", "--dem", kDem, "--texture", kOrtho, "--views", "hemisphere:12",
                  "--resolution", "64", "--out", tmp.File("out"), "-q"});
  ExpectOneLine(r, 3, kOrtho + ": the orthophoto is ");
  EXPECT_NE(r.stderr_text.find("above the memory budget of 1 MB"), std::string::npos)
      << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(HostileInput, ASparse100000SquaredOrthophotoIsRefusedFromItsHeaderAtOnce) {
  test::TempDir tmp;
  // The sample orthophoto's extent and CRS, declared at 100000 x 100000 pixels in a sparse GeoTIFF
  // of a few kB (no block written).
  GDALAllRegister();
  GDALDatasetUniquePtr src(GDALDataset::Open(kOrtho.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(src);
  double gt[6];
  ASSERT_EQ(src->GetGeoTransform(gt), CE_None);
  gt[1] *= double(src->GetRasterXSize()) / 100000.0;
  gt[5] *= double(src->GetRasterYSize()) / 100000.0;
  const std::string sparse = tmp.File("sparse.tif");
  {
    const char* opts[] = {"TILED=YES", "SPARSE_OK=TRUE", "COMPRESS=DEFLATE", nullptr};
    GDALDatasetUniquePtr dst(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
        sparse.c_str(), 100000, 100000, 3, GDT_Byte, const_cast<char**>(opts)));
    ASSERT_TRUE(dst);
    dst->SetGeoTransform(gt);
    dst->SetProjection(src->GetProjectionRef());
  }
  EXPECT_LT(fs::file_size(sparse), 4'000'000u);
  const auto t0 = std::chrono::steady_clock::now();
  for (const char* cmd : {"enhance", "channel"}) {
    SCOPED_TRACE(cmd);
    const auto r =
        test::RunCli({cmd, "--dem", kDem, "--texture", sparse, "--views", "hemisphere:12",
                      "--resolution", "64", "--out", tmp.File("out"), "-q"});
    ExpectOneLine(r, 3,
                  sparse +
                      ": the orthophoto is 100000 x 100000 pixels; enhancing it at that resolution "
                      "needs 100.0 GB");
    EXPECT_FALSE(fs::exists(tmp.path() / "out"));
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
}

TEST(HostileInput, ALongOutputNameWorks) {
  test::TempDir tmp;
  const std::string out = tmp.File(std::string(250, 'o'));
  const auto r = test::RunCli({"channel", "--dem", kDem, "--views", "hemisphere:12", "--resolution",
                               "64", "--out", out, "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  EXPECT_EQ(test::ListFiles(tmp.path()).front(), std::string(250, 'o'));  // nothing else beside it
}

TEST(HostileInput, ViewsWhoseNamesMapToOneFileRenderIntoTwo) {
  test::TempDir tmp;
  std::ifstream in(std::string(TERRAINFO_SAMPLES_DIR) + "/helicopter_survey/poses.csv");
  std::string comment, header, row;
  std::getline(in, comment);
  std::getline(in, header);
  std::getline(in, row);
  const std::string rest = row.substr(row.find(','));
  test::WriteText(tmp.path() / "poses.csv",
                  header + "\nsub/a.JPG" + rest + "\nsub_a.JPG" + rest + "\n");
  const auto r = test::RunCli({"render", "--dem", kDem, "--views", tmp.File("poses.csv"), "--view",
                               "sub/a.JPG", "--view", "sub_a.JPG", "--size", "64x48", "--out",
                               tmp.File("png"), "-q"});
  if (r.exit_code == 1 && r.stderr_text.find("OSMesa") != std::string::npos) {
    TERRAINFO_SKIP_MISSING_DEP(r.stderr_text);
  }
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(fs::exists(tmp.path() / "png/render_sub_a.JPG.png"));
  EXPECT_TRUE(fs::exists(tmp.path() / "png/render_sub_a.JPG-2.png"));
}

}  // namespace
}  // namespace terrainfo
