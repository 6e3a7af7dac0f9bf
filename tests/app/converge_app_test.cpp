// app::RunConverge called in-process (src/app/converge.h): options in, the rows and the output
// folder out, the reference agreeing with itself, errors naming the field and writing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/converge.h"
#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using json = nlohmann::json;

// A tiny DEM (16 x 12 cells, 10 m) with a hill, in UTM zone 33N.
std::string TinyDem(const test::TempDir& dir) {
  const int w = 16, h = 12;
  std::vector<float> z(w * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      z[y * w + x] = float(20 * std::exp(-((x - 8.0) * (x - 8.0) + (y - 6.0) * (y - 6.0)) / 12.0) +
                           5 * std::sin(0.7 * x));
  }
  const std::string path = dir.File("dem.tif");
  test::WriteRaster(path, w, h, z, {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633);
  return path;
}

app::ConvergeOptions TinyStudy(const test::TempDir& dir) {
  app::ConvergeOptions o;
  o.input.dem = TinyDem(dir);
  o.views = "hemisphere:12";
  o.resolutions = "64,32";
  o.area = "pixels";
  o.threads = 2;
  o.quiet = true;
  o.out = dir.File("out");
  return o;
}

TEST(ConvergeApp, RowsAndTheFolderItsSummaryLists) {
  test::TempDir dir;
  const app::ConvergeResult r = app::RunConverge(TinyStudy(dir), app::JobProgress(true));
  EXPECT_EQ(r.resolutions, (std::vector<int>{32, 64}));
  EXPECT_EQ(r.runs, 2u);  // the reference (pixels at 64 px) is one of the pairs
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].area, "pixels");
  EXPECT_EQ(r.rows[0].resolution, 32);
  EXPECT_EQ(r.rows[1].resolution, 64);
  EXPECT_EQ(r.reference.area, "pixels");
  EXPECT_EQ(r.reference.resolution, 64);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.reference.spearman[k], 1.0, 1e-12);
    EXPECT_EQ(r.reference.mad[k], 0.0);
    EXPECT_EQ(r.rows[1].spearman[k], r.reference.spearman[k]);
    EXPECT_GE(r.rows[0].spearman[k], -1.0);
    EXPECT_LE(r.rows[0].spearman[k], 1.0);
  }
  EXPECT_GT(r.rows[0].seen_triangles, 0u);
  EXPECT_EQ(r.view_spec, "hemisphere:12");
  EXPECT_GT(r.views_in_set, 0u);
  EXPECT_EQ(test::ListFiles(dir.path() / "out"),
            (std::vector<std::string>{"converge.csv", "converge.svg", "summary.json"}));
  const json s = json::parse(test::ReadFile(dir.path() / "out" / "summary.json"));
  EXPECT_EQ(s.at("command"), "converge");
  EXPECT_EQ(s.at("outputs"), json({"summary.json", "converge.csv", "converge.svg"}));
  EXPECT_EQ(s.at("rows").size(), 2u);
  EXPECT_EQ(s.at("runs"), 2);
  const std::string csv = test::ReadFile(dir.path() / "out" / "converge.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header and two rows
}

// The field of a FieldError from RunConverge (and from Check), and that nothing was written.
std::string FieldOfError(const app::ConvergeOptions& o, const test::TempDir& dir) {
  std::string field, check_field;
  try {
    o.Check();
  } catch (const FieldError& e) {
    check_field = e.field();
  } catch (const InputError&) {
    check_field = "(not a field)";
  }
  try {
    app::RunConverge(o, app::JobProgress(true));
    ADD_FAILURE() << "no error";
  } catch (const FieldError& e) {
    field = e.field();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  // The reference is checked with the input (after loading it), not by Check.
  if (field != "reference") {
    EXPECT_EQ(check_field, field);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
  return field;
}

TEST(ConvergeApp, BadOptionsNameTheirFieldAndWriteNothing) {
  test::TempDir dir;
  const app::ConvergeOptions good = TinyStudy(dir);
  app::ConvergeOptions o = good;
  o.resolutions = "64,abc";
  EXPECT_EQ(FieldOfError(o, dir), "resolutions");
  try {
    o.Check();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.value(), "64,abc");
    EXPECT_EQ(e.expected(),
              "'abc' is not an integer; expected a comma-separated list of image sides in "
              "pixels, e.g. 320,640,1280,2560");
  }
  o = good;
  o.resolutions = "";
  EXPECT_EQ(FieldOfError(o, dir), "resolutions");
  o = good;
  o.area = "pixels,bogus";
  EXPECT_EQ(FieldOfError(o, dir), "area");
  o = good;
  o.area = "pixels,pixels";
  EXPECT_EQ(FieldOfError(o, dir), "area");
  o = good;
  o.cull = "front";
  EXPECT_EQ(FieldOfError(o, dir), "cull");
  o = good;
  o.alpha = 1;
  EXPECT_EQ(FieldOfError(o, dir), "alpha");
  o = good;
  o.store_mb = -2;
  EXPECT_EQ(FieldOfError(o, dir), "store_mb");
  o = good;
  o.out = "";
  EXPECT_EQ(FieldOfError(o, dir), "out");
  o = good;
  o.reference = "bogus";
  EXPECT_EQ(FieldOfError(o, dir), "reference");
  EXPECT_NO_THROW(good.Check());
}

}  // namespace
}  // namespace terrainfo
