// app::RunRender called in-process (src/app/render.h): options in, the images written and listed in
// the result, errors naming the field (never a flag) and writing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/app/render.h"
#include "src/core/error.h"
#include "src/render/renderer.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using json = nlohmann::json;

// A 20 x 20 DEM (10 m cells) in UTM zone 33N, origin (500000, 5200000) at its top-left corner.
app::RenderJobOptions FreeCamera(const test::TempDir& dir) {
  std::vector<float> z(20 * 20);
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 20; ++c) z[r * 20 + c] = float(10 * std::sin(c * 0.4) * std::cos(r * 0.3));
  }
  test::WriteRaster(dir.File("dem.tif"), 20, 20, z, {500000.0, 10.0, 0.0, 5200000.0, 0.0, -10.0},
                    32633);
  app::RenderJobOptions o;
  o.input.dem = dir.File("dem.tif");
  o.eye = "500100,5199900,300";
  o.target = "500100,5199900,0";
  o.up = "0,1,0";
  o.fov_deg = 60;
  o.size = "64x48";
  o.legend = true;
  o.quiet = true;
  o.out = dir.File("out");
  return o;
}

TEST(RenderApp, FreeCameraWritesOneImageAndTheSummary) {
  if (const auto why = OffscreenUnavailable()) {
    TERRAINFO_SKIP_MISSING_DEP(*why);
  }
  test::TempDir dir;
  const app::RenderJobResult r = app::RunRender(FreeCamera(dir), app::JobProgress(true));
  ASSERT_EQ(r.renders.size(), 1u);
  EXPECT_EQ(r.renders[0].file, "render_free.png");
  EXPECT_EQ(r.renders[0].view, "free");
  EXPECT_EQ(r.renders[0].width, 64);
  EXPECT_EQ(r.renders[0].height, 48);
  EXPECT_EQ(r.terrain, dir.File("dem.tif"));
  EXPECT_EQ(test::ListFiles(dir.path() / "out"),
            (std::vector<std::string>{"render_free.png", "summary.json"}));
  const json s = json::parse(test::ReadFile(dir.path() / "out" / "summary.json"));
  EXPECT_EQ(s.at("command"), "render");
  EXPECT_EQ(s.at("renders").size(), 1u);
  EXPECT_EQ(s.at("renders")[0].at("file"), "render_free.png");
  EXPECT_TRUE(s.at("measure").is_null());
}

// The field of the FieldError of RunRender (Check agrees), and that nothing was written.
std::string FieldOfError(const app::RenderJobOptions& o, const test::TempDir& dir) {
  std::string field;
  EXPECT_THROW(o.Check(), InputError);
  try {
    app::RunRender(o, app::JobProgress(true));
    ADD_FAILURE() << "no error";
  } catch (const FieldError& e) {
    field = e.field();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
  return field;
}

TEST(RenderApp, BadOptionsNameTheirFieldAndWriteNothing) {
  test::TempDir dir;
  const app::RenderJobOptions good = FreeCamera(dir);
  EXPECT_NO_THROW(good.Check());
  app::RenderJobOptions o = good;
  o.eye = "1,2";
  EXPECT_EQ(FieldOfError(o, dir), "eye");
  o = good;
  o.size = "64";
  EXPECT_EQ(FieldOfError(o, dir), "size");
  o = good;
  o.measure = "i2";  // needs a channel folder
  EXPECT_EQ(FieldOfError(o, dir), "measure");
  o = good;
  o.fov_deg = 180;
  EXPECT_EQ(FieldOfError(o, dir), "fov_deg");
  o = good;
  o.background = "0,0,300";
  EXPECT_EQ(FieldOfError(o, dir), "background");
  o = good;
  o.eye = o.target = "";
  o.view_names = {"hemisphere12_0000"};
  EXPECT_EQ(FieldOfError(o, dir), "view_names");
  o = good;
  o.colormap = "rainbow";
  EXPECT_EQ(FieldOfError(o, dir), "colormap");
  // Two options that exclude each other: a plain InputError naming both by OptionName.
  o = good;
  o.views = "hemisphere:12";
  o.view_names = {"hemisphere12_0000"};
  try {
    app::RunRender(o, app::JobProgress(true));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "views and eye exclude each other");
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

// A view name not in the set: a FieldError of view_names naming the view, checked after loading.
TEST(RenderApp, UnknownViewNamesTheView) {
  test::TempDir dir;
  app::RenderJobOptions o = FreeCamera(dir);
  o.eye = o.target = "";
  o.views = "hemisphere:12";
  o.view_names = {"no_such_view"};
  try {
    app::RunRender(o, app::JobProgress(true));
    ADD_FAILURE() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "view_names");
    EXPECT_EQ(e.value(), "no_such_view");
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace terrainfo
