// app::RunEnhance called in-process (src/app/enhance.h): a channel folder of a DEM with a draped
// orthophoto, the channel job run first, obscurances without views; errors naming the field (never
// a flag) and writing nothing. Also the bake plan of texture/bake_plan.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/app/channel_job.h"
#include "src/app/enhance.h"
#include "src/core/error.h"
#include "tests/app/app_test_util.h"
#include "tests/test_util.h"
#include "texture/bake_plan.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// A 30 x 20 DEM (10 m cells, UTM 33N) and an orthophoto covering it.
struct Terrain {
  std::string dem, ortho;
};
Terrain WriteTerrain(const test::TempDir& dir) {
  const int w = 30, h = 20;
  std::vector<float> z(w * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      z[y * w + x] = float(25 * std::sin(x * 0.35) * std::cos(y * 0.3) + 0.8 * x);
  }
  Terrain t{dir.File("dem.tif"), dir.File("ortho.tif")};
  test::WriteRaster(t.dem, w, h, z, {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633);
  test::WriteRgbRaster(
      t.ortho, 60, 40,
      [](int x, int y) {
        return std::array<uint8_t, 3>{uint8_t(60 + x), uint8_t(90 + y), uint8_t(120)};
      },
      {502340.0, 5.0, 0.0, 5203410.0, 0.0, -5.0}, 32633);
  return t;
}

// The listed outputs are the folder's files (folders named "DIR/" stand for their files).
void ExpectListedAreWritten(const json& summary, const fs::path& out) {
  std::vector<std::string> listed = summary["outputs"].get<std::vector<std::string>>();
  ASSERT_FALSE(listed.empty());
  EXPECT_EQ(listed.front(), "summary.json");
  std::vector<std::string> files = test::ListFiles(out);
  for (const std::string& l : listed) {
    if (l.back() != '/') continue;
    files.erase(
        std::remove_if(files.begin(), files.end(),
                       [&](const std::string& f) { return f + "/" == l || f.rfind(l, 0) == 0; }),
        files.end());
    files.push_back(l);
  }
  std::sort(listed.begin(), listed.end());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(listed, files);
}

TEST(EnhanceApp, ChannelFolderWithItsDrapedOrthophoto) {
  test::TempDir dir;
  const Terrain t = WriteTerrain(dir);
  app::ChannelJobOptions c;
  c.input.dem = t.dem;
  c.views = "hemisphere:42";
  c.resolution_px = 64;
  c.texture = t.ortho;
  c.threads = 2;
  c.quiet = true;
  c.out = dir.File("ch");
  app::RunChannel(c, app::JobProgress(true));

  app::EnhanceOptions o;
  o.channel = dir.File("ch");
  o.channel_job.threads = 2;
  o.out = dir.File("en");
  const app::EnhanceResult r = app::RunEnhance(o, app::JobProgress(true));
  EXPECT_EQ(r.out, o.out);
  EXPECT_EQ(r.measure, "i2");
  EXPECT_EQ(r.mode, "grey");
  EXPECT_EQ(r.triangles, 2u * 30 * 20);
  EXPECT_GT(r.mean_grey, 0.0);
  EXPECT_LE(r.mean_grey, 1.0);
  EXPECT_TRUE(r.textured);
  EXPECT_TRUE(r.orthophoto);
  EXPECT_FALSE(r.ran_channel);
  EXPECT_EQ(r.textures, std::vector<std::string>{"texture_enhanced.png"});
  const json summary = ReadJson(dir.path() / "en" / "summary.json");
  EXPECT_EQ(summary, r.summary);
  EXPECT_EQ(summary["command"], "enhance");
  EXPECT_DOUBLE_EQ(summary["mean_grey"].get<double>(), r.mean_grey);
  EXPECT_EQ(summary["channel"]["view_set"], "hemisphere:42");
  // Today's order: the exports, the textures, the orthophoto.
  EXPECT_EQ(summary["outputs"],
            json({"summary.json", "enhanced.obj", "enhanced.mtl", "enhanced.ply", "enhanced.glb",
                  "frame.json", "texture_enhanced.png", "orthophoto_enhanced.tif"}));
  ExpectListedAreWritten(summary, dir.path() / "en");
}

TEST(EnhanceApp, RunsTheChannelJobFirstIntoItsChannelFolder) {
  test::TempDir dir;
  const Terrain t = WriteTerrain(dir);
  app::EnhanceOptions o;
  o.channel_job.input.dem = t.dem;
  o.channel_job.views = "hemisphere:12";
  o.channel_job.resolution_px = 48;
  o.channel_job.threads = 2;
  o.measure = "i1";
  o.mode = "thermal";
  o.interpolation = "face";
  o.out = dir.File("en");
  const app::EnhanceResult r = app::RunEnhance(o, app::JobProgress(true));
  EXPECT_TRUE(r.ran_channel);
  EXPECT_FALSE(r.textured);  // a DEM without an orthophoto: vertex colours only
  EXPECT_TRUE(r.textures.empty());
  EXPECT_TRUE(fs::exists(dir.path() / "en" / "channel" / "polygonal.csv"));
  EXPECT_EQ(r.summary["channel"]["folder"], "channel");
  EXPECT_EQ(r.summary["outputs"], json({"summary.json", "enhanced.obj", "enhanced.mtl",
                                        "enhanced.ply", "enhanced.glb", "frame.json", "channel/"}));
  EXPECT_EQ(ReadJson(dir.path() / "en" / "summary.json"), r.summary);
  ExpectListedAreWritten(r.summary, dir.path() / "en");
}

TEST(EnhanceApp, ObscurancesNeedNoViews) {
  test::TempDir dir;
  const Terrain t = WriteTerrain(dir);
  app::EnhanceOptions o;
  o.channel_job.input.dem = t.dem;
  o.measure = "obscurance";
  o.obscurance_rays = 8;
  o.texture = t.ortho;
  o.out = dir.File("en");
  const app::EnhanceResult r = app::RunEnhance(o, app::JobProgress(true));
  EXPECT_FALSE(r.ran_channel);
  EXPECT_TRUE(r.summary["channel"].is_null());
  EXPECT_EQ(r.summary["obscurance"]["rays_per_triangle"], 8);
  EXPECT_TRUE(r.orthophoto);
  EXPECT_TRUE(fs::exists(dir.path() / "en" / "orthophoto_enhanced.tif"));
  ExpectListedAreWritten(r.summary, dir.path() / "en");
}

// The error of `o`, which must be a FieldError of `field` whose message names no flag; nothing is
// written.
void ExpectFieldError(const app::EnhanceOptions& o, const std::string& field,
                      const std::string& needle) {
  test::ExpectFieldError([&] { app::RunEnhance(o, app::JobProgress(true)); }, o.out, field, needle);
}

TEST(EnhanceApp, BadOptionsNameTheirFieldAndWriteNothing) {
  test::TempDir dir;
  const Terrain t = WriteTerrain(dir);
  app::EnhanceOptions o;
  o.channel_job.input.dem = t.dem;
  o.measure = "obscurance";
  o.out = dir.File("en");
  {
    app::EnhanceOptions bad = o;
    bad.mode = "screen";
    ExpectFieldError(bad, "mode", "mode screen: expected grey, thermal");
  }
  {
    app::EnhanceOptions bad = o;
    bad.weight = 2;
    ExpectFieldError(bad, "weight", "weight 2");
  }
  {
    app::EnhanceOptions bad = o;
    bad.clip = 1;
    ExpectFieldError(bad, "clip", "clip 1: expected a clip fraction");
  }
  {
    app::EnhanceOptions bad = o;
    bad.obscurance_rays = 0;  // under the job's field, not ObscuranceOptions' "rays"
    ExpectFieldError(bad, "obscurance_rays", "obscurance_rays 0: expected 1 to 65536");
  }
  {
    app::EnhanceOptions bad = o;
    bad.texture_size = 8;
    ExpectFieldError(bad, "texture_size", "texture_size 8: expected");
  }
  {
    app::EnhanceOptions bad = o;
    bad.measure = "i2";  // no view set and no channel folder
    ExpectFieldError(bad, "views", "views: a view set is required to compute i2");
  }
  {
    app::EnhanceOptions bad = o;
    bad.out.clear();
    try {
      app::RunEnhance(bad, app::JobProgress(true));
      ADD_FAILURE() << "no error without out";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), "out");
    }
  }
  EXPECT_EQ(test::ListFiles(dir.path()), (std::vector<std::string>{"dem.tif", "ortho.tif"}));
}

TEST(BakePlan, OneBakePerTextureFileNamedAfterIt) {
  constexpr uint32_t kNone = 0xFFFFFFFFu;
  // Materials: a.png, b.png, a.png again, none, a b.png from another folder.
  const BakePlan plan = PlanTextureBakes(
      {"t/a.png", "t/b.png", "t/a.png", "", "u/b.png"}, {0, 1, 2, 3, kNone, 4, 0},
      {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, kNone, 2}});
  ASSERT_EQ(plan.bakes.size(), 3u);
  EXPECT_EQ(plan.bakes[0].output, "a_enhanced.png");
  EXPECT_EQ(plan.bakes[1].output, "b_enhanced.png");
  EXPECT_EQ(plan.bakes[2].output, "b_2_enhanced.png");
  EXPECT_EQ(plan.bakes[0].triangles, (std::vector<uint32_t>{0, 2}));  // 6 lacks a UV
  EXPECT_EQ(plan.bakes[1].triangles, (std::vector<uint32_t>{1}));
  EXPECT_EQ(plan.bakes[2].triangles, (std::vector<uint32_t>{5}));
  EXPECT_EQ(plan.material_outputs,
            (std::vector<std::string>{"a_enhanced.png", "b_enhanced.png", "a_enhanced.png", "",
                                      "b_2_enhanced.png"}));
  // Without UVs nothing is baked.
  const BakePlan none = PlanTextureBakes({"t/a.png"}, {0}, {});
  EXPECT_TRUE(none.bakes.empty());
  EXPECT_EQ(none.material_outputs, std::vector<std::string>{""});
}

}  // namespace
}  // namespace terrainfo
