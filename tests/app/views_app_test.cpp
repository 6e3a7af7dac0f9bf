// app::RunViews called in-process (src/app/views.h): options in, the exported view set and the
// result out, cameras dropped by name, errors naming the field (never a flag) and writing nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/views.h"
#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// 30 x 25 cells of 10 m in UTM 33N around (502490, 5203285), heights 300 +- 20 m, and three
// cameras: one south of the DEM looking north and down, one under the terrain, one at the sky.
struct Fixture {
  test::TempDir tmp;
  std::string dem = tmp.File("dem.tif"), poses = tmp.File("poses.csv");
  Fixture() {
    std::vector<float> z;
    for (int r = 0; r < 25; ++r) {
      for (int c = 0; c < 30; ++c)
        z.push_back(static_cast<float>(300 + 20 * std::sin(0.4 * c) * std::cos(0.3 * r)));
    }
    test::WriteRaster(dem, 30, 25, z, {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633);
    test::WriteText(poses,
                    "# crs: EPSG:32633\nname,x,y,z,yaw,pitch,roll,focal_px,width,height\n"
                    "good.jpg,502490.25,5203000.5,600,0,-45,0,500,640,480\n"
                    "under.jpg,502490,5203285,100,0,-45,0,500,640,480\n"
                    "sky.jpg,502490,5203285,800,0,60,0,500,640,480\n");
  }
  app::ViewsOptions Options() const {
    app::ViewsOptions o;
    o.input.dem = dem;
    o.views = poses;
    o.quiet = true;
    o.out = tmp.File("out");
    return o;
  }
  fs::path Out() const { return tmp.path() / "out"; }
};

json ReadJson(const fs::path& path) { return json::parse(test::ReadFile(path)); }

TEST(ViewsApp, PhotosOnATerrainExportCamerasFrustaAndFootprints) {
  Fixture f;
  const app::ViewsResult r = app::RunViews(f.Options(), app::JobProgress(true));
  EXPECT_EQ(r.out, f.tmp.File("out"));
  EXPECT_EQ(r.format, "csv");
  EXPECT_EQ(r.views, 1u);
  EXPECT_EQ(r.dropped, 2u);  // under.jpg and sky.jpg, by name
  EXPECT_TRUE(r.footprints);
  EXPECT_EQ(test::ListFiles(f.Out()),
            (std::vector<std::string>{"cameras.json", "footprints.geojson", "footprints.gpkg",
                                      "frusta.ply", "summary.json"}));
  json summary = ReadJson(f.Out() / "summary.json");
  EXPECT_EQ(summary.at("outputs"), (json{"summary.json", "cameras.json", "frusta.ply",
                                         "footprints.geojson", "footprints.gpkg"}));
  summary.erase("outputs");
  EXPECT_EQ(summary, r.summary);
  EXPECT_EQ(summary.at("command"), "views");
  EXPECT_EQ(summary.at("views_dropped").size(), 2u);
  EXPECT_EQ(summary.at("views_dropped")[0].at("name"), "under.jpg");
  const json fc = ReadJson(f.Out() / "footprints.geojson");
  ASSERT_EQ(fc.at("features").size(), 1u);
  EXPECT_EQ(fc.at("features")[0].at("properties").at("name"), "good.jpg");
  EXPECT_EQ(fc.at("features")[0].at("geometry").at("type"), "Polygon");
  EXPECT_EQ(fc.at("crs").at("properties").at("name"), "urn:ogc:def:crs:EPSG::32633");
  const std::string ply = test::ReadFile(f.Out() / "frusta.ply");
  EXPECT_NE(ply.find("element vertex 5\n"), std::string::npos);
  EXPECT_NE(ply.find("element edge 8\n"), std::string::npos);
}

TEST(ViewsApp, GeneratedSetsNeedATerrainAndPosesDoNot) {
  Fixture f;
  app::ViewsOptions gen = f.Options();
  gen.views = "hemisphere:12";
  gen.resolution_px = 128;
  const app::ViewsResult g = app::RunViews(gen, app::JobProgress(true));
  EXPECT_EQ(g.format, "generated");
  EXPECT_EQ(g.views, 6u);
  EXPECT_EQ(ReadJson(f.Out() / "cameras.json").size(), 6u);
  EXPECT_EQ(ReadJson(f.Out() / "cameras.json")[0].at("width"), 128);

  app::ViewsOptions bare = f.Options();
  bare.input.dem.clear();
  bare.out = f.tmp.File("bare");
  const app::ViewsResult b = app::RunViews(bare, app::JobProgress(true));
  EXPECT_EQ(b.views, 3u);  // nothing to screen against: all three as read
  EXPECT_EQ(b.dropped, 0u);
  EXPECT_FALSE(b.footprints);
  EXPECT_FALSE(fs::exists(f.tmp.path() / "bare" / "footprints.geojson"));
}

// The error of RunViews (Check agrees, but for the view set itself, parsed when it is loaded), and
// that nothing was written.
void ExpectRefused(const app::ViewsOptions& o, const Fixture& f, const std::string& field) {
  SCOPED_TRACE(field);
  if (field != "view_spec") {
    EXPECT_THROW(o.Check(), InputError);
  }
  try {
    app::RunViews(o, app::JobProgress(true));
    ADD_FAILURE() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  } catch (const InputError& e) {
    EXPECT_EQ(field, "") << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::ListFiles(f.tmp.path()), (std::vector<std::string>{"dem.tif", "poses.csv"}));
}

TEST(ViewsApp, BadOptionsNameTheirFieldAndWriteNothing) {
  Fixture f;
  app::ViewsOptions o = f.Options();
  o.views = "hemisphere:12";
  o.resolution_px = 0;  // "full": photo sets only
  ExpectRefused(o, f, "resolution_px");
  o = f.Options();
  o.image_size = "6000by4000";
  ExpectRefused(o, f, "image_size");
  o = f.Options();
  o.views = "sphere:7";
  ExpectRefused(o, f, "view_spec");
  o = f.Options();
  o.out.clear();
  ExpectRefused(o, f, "out");
  o = f.Options();
  o.views = "hemisphere:12";
  o.input.dem.clear();
  ExpectRefused(o, f, "");  // a generated set without a terrain
}

}  // namespace
}  // namespace terrainfo
