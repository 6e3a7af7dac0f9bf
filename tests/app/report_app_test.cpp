// app::RunReport called in-process (src/app/report.h): the report of a DEM's channel and enhance
// runs (its files, report.json, the viewer's size, decimation over the budget), errors naming the
// field (never a flag) and writing nothing. Also the hillshade of texture/hillshade.h.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/app/channel_job.h"
#include "src/app/enhance.h"
#include "src/app/report.h"
#include "src/core/error.h"
#include "tests/app/app_test_util.h"
#include "tests/test_util.h"
#include "texture/hillshade.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

class ReportApp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir();
    const int w = 30, h = 25;
    std::vector<float> z(w * h);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c)
        z[r * w + c] = float(40 * std::sin(c * 0.4) * std::cos(r * 0.3) + 3 * c);
    }
    test::WriteRaster(tmp_->File("dem.tif"), w, h, z, {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0},
                      32633);
    app::ChannelJobOptions c;
    c.input.dem = tmp_->File("dem.tif");
    c.views = "hemisphere:42";
    c.resolution_px = 64;
    c.threads = 2;
    c.quiet = true;
    c.out = tmp_->File("ch");
    app::RunChannel(c, app::JobProgress(true));
    app::EnhanceOptions e;
    e.channel = tmp_->File("ch");
    e.out = tmp_->File("en");
    app::RunEnhance(e, app::JobProgress(true));
  }
  static void TearDownTestSuite() { delete tmp_; }
  static app::ReportOptions Options(const std::string& out) {
    app::ReportOptions o;
    o.channel = tmp_->File("ch");
    o.enhance = tmp_->File("en");
    o.obscurance_rays = 4;
    o.threads = 2;
    o.out = tmp_->File(out);
    return o;
  }
  static test::TempDir* tmp_;
};
test::TempDir* ReportApp::tmp_ = nullptr;

TEST_F(ReportApp, WritesTheReportAndSaysWhatItHolds) {
  const app::ReportOptions o = Options("report");
  const app::ReportResult r = app::RunReport(o, app::JobProgress(true));
  EXPECT_EQ(r.out, o.out);
  EXPECT_EQ(r.index, fs::absolute(fs::path(o.out) / "index.html").string());
  EXPECT_EQ(r.triangles, 2u * 30 * 25);
  EXPECT_EQ(r.viewer_triangles, r.triangles);
  EXPECT_FALSE(r.decimated);
  const fs::path out = o.out;
  for (const char* f : {"index.html", "viewer.js", "report.css", "data.js", "report.json",
                        "img/hillshade.png", "img/i1.png", "img/i2.png", "img/i3.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream in(out / "report.json");
  const json report = json::parse(in);
  EXPECT_EQ(report, r.report);
  EXPECT_EQ(report["command"], "report");
  EXPECT_EQ(report["mesh"]["viewer_triangles"], r.viewer_triangles);
  EXPECT_EQ(report["libraries"], r.libraries);
  EXPECT_EQ(report["enhance"], fs::absolute(tmp_->File("en")).string());
  EXPECT_FALSE(report.contains("bestviews"));
  const std::string data = test::ReadFile(out / "data.js");
  EXPECT_NE(data.find("\"s_obscurance\""), std::string::npos);
}

TEST_F(ReportApp, DecimatesOverTheBudget) {
  app::ReportOptions o = Options("small");
  o.max_triangles = 300;
  o.obscurance_rays = 0;
  const app::ReportResult r = app::RunReport(o, app::JobProgress(true));
  EXPECT_TRUE(r.decimated);
  EXPECT_LE(r.viewer_triangles, 300u);
  EXPECT_GT(r.viewer_triangles, 0u);
  EXPECT_EQ(r.report["mesh"]["decimation"], "vertex clustering");
  EXPECT_EQ(test::ReadFile(fs::path(o.out) / "data.js").find("\"s_obscurance\""),
            std::string::npos);
}

void ExpectFieldError(const app::ReportOptions& o, const std::string& field,
                      const std::string& needle) {
  test::ExpectFieldError([&] { app::RunReport(o, app::JobProgress(true)); }, o.out, field, needle);
}

TEST_F(ReportApp, BadOptionsNameTheirFieldAndWriteNothing) {
  {
    app::ReportOptions o = Options("bad");
    o.channel.clear();
    ExpectFieldError(o, "channel", "channel: required");
  }
  {
    app::ReportOptions o = Options("bad");
    o.out.clear();
    try {
      app::RunReport(o, app::JobProgress(true));
      ADD_FAILURE() << "no error without out";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), "out");
    }
  }
  {
    app::ReportOptions o = Options("bad");
    o.max_triangles = 10;
    ExpectFieldError(o, "max_triangles", "max_triangles 10: expected 100 to 100000000");
  }
  {
    app::ReportOptions o = Options("bad");
    o.obscurance_rays = -1;
    ExpectFieldError(o, "obscurance_rays", "obscurance_rays -1: expected 1 to 65536");
  }
  {
    app::ReportOptions o = Options("bad");
    o.channel = tmp_->File("nowhere");
    ExpectFieldError(o, "channel", "no summary.json (expected a folder written by terrainfo");
  }
  {
    app::ReportOptions o = Options("bad");
    o.enhance = tmp_->File("ch");  // a channel folder given as the enhance run
    try {
      app::RunReport(o, app::JobProgress(true));
      ADD_FAILURE() << "a channel folder taken for an enhance folder";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("field command: expected \"enhance\" (enhance takes"),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out));
  }
  {
    app::ReportOptions o = Options("bad");
    o.texture = tmp_->File("missing.tif");
    ExpectFieldError(o, "texture", "missing.tif: no such file");
  }
}

TEST(Hillshade, PerCellFromItsFirstTriangle) {
  // A 2 x 1 grid; a cell without triangles is not valid and has shade 0.
  Mesh m;
  m.vertices = {{0, 1, 1}, {1, 1, 0}, {2, 1, 1}, {0, 0, 0}, {1, 0, 0}, {2, 0, 1}};
  m.triangles = {{0, 3, 4}, {0, 4, 1}, {1, 4, 5}, {1, 5, 2}};
  DemGrid g;
  g.width = 2;
  g.height = 1;
  g.first_triangle = {0, 2};
  std::vector<uint8_t> valid;
  const std::vector<double> s = Hillshade(m, g, valid);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(valid, (std::vector<uint8_t>{1, 1}));
  EXPECT_GT(s[0], 0.0);
  EXPECT_LE(s[0], 1.0);
  g.first_triangle = {0, DemGrid::kNoCell};
  const std::vector<double> one = Hillshade(m, g, valid);
  EXPECT_EQ(valid, (std::vector<uint8_t>{1, 0}));
  EXPECT_EQ(one[1], 0.0);
  EXPECT_EQ(one[0], s[0]);
}

}  // namespace
}  // namespace terrainfo
