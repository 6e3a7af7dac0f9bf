// terrainfo render through the real binary: a free-camera render of a DEM at the requested size,
// and bad inputs (an unknown view name, a malformed --eye) that exit 3 and write nothing.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <set>
#include <vector>

#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<float> z(20 * 20);
    for (int r = 0; r < 20; ++r) {
      for (int c = 0; c < 20; ++c)
        z[static_cast<size_t>(r * 20 + c)] = float(10 * std::sin(c * 0.4) * std::cos(r * 0.3));
    }
    test::WriteRaster(tmp_.File("dem.tif"), 20, 20, z, {500000.0, 10.0, 0.0, 5200000.0, 0.0, -10.0},
                      32633);
  }
  test::TempDir tmp_;
};

TEST_F(RenderCli, FreeCameraWritesAPngOfTheRequestedSize) {
  const auto r =
      test::RunCli({"render", "--dem", tmp_.File("dem.tif"), "--eye", "500100,5199900,300",
                    "--target", "500100,5199900,0", "--up", "0,1,0", "--fov", "60", "--size",
                    "160x120", "--legend", "--headlight", "--out", tmp_.File("out"), "-q"});
  if (r.exit_code == 1 && r.stderr_text.find("OSMesa") != std::string::npos) {
    TERRAINFO_SKIP_MISSING_DEP(r.stderr_text);
  }
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string png = tmp_.File("out/render_free.png");
  ASSERT_TRUE(fs::exists(png));
  auto in = OIIO::ImageInput::open(png);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 160);
  EXPECT_EQ(in->spec().height, 120);
  const auto summary = nlohmann::json::parse(test::ReadFile(tmp_.File("out/summary.json")));
  EXPECT_EQ(summary["outputs"], nlohmann::json::array({"summary.json", "render_free.png"}));
  ASSERT_EQ(summary["renders"].size(), 1u);
  EXPECT_EQ(summary["renders"][0]["file"], "render_free.png");
  EXPECT_EQ(summary["renders"][0]["width"], 160);
}

// Distinct colours in an RGB(A) PNG (0 when it cannot be read).
size_t DistinctColours(const std::string& png) {
  auto in = OIIO::ImageInput::open(png);
  if (!in) return 0;
  const OIIO::ImageSpec spec = in->spec();
  std::vector<uint8_t> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data())) return 0;
  std::set<uint32_t> colours;
  for (size_t k = 0; k + 2 < px.size(); k += static_cast<size_t>(spec.nchannels)) {
    colours.insert(uint32_t(px[k]) << 16 | uint32_t(px[k + 1]) << 8 | px[k + 2]);
  }
  return colours.size();
}

// A measure shading from a channel folder, from a named view of the set, and the view sphere.
TEST_F(RenderCli, MeasureOfAChannelFromANamedViewAndTheViewSphere) {
  const auto ch =
      test::RunCli({"channel", "--dem", tmp_.File("dem.tif"), "--views", "hemisphere:42",
                    "--resolution", "64", "--out", tmp_.File("ch"), "-q"});
  ASSERT_EQ(ch.exit_code, 0) << ch.stderr_text;
  const auto r = test::RunCli({"render", "--channel", tmp_.File("ch"), "--measure", "i2", "--power",
                               "2", "--views", "hemisphere:42", "--view", "hemisphere42_0000",
                               "--size", "96x96", "--out", tmp_.File("m"), "-q"});
  if (r.exit_code == 1 && r.stderr_text.find("OSMesa") != std::string::npos) {
    TERRAINFO_SKIP_MISSING_DEP(r.stderr_text);
  }
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string measure_png = tmp_.File("m/render_hemisphere42_0000.png");
  ASSERT_TRUE(fs::exists(measure_png)) << test::ListFiles(tmp_.File("m")).size();
  // A grey shading of a varied I2 field: many grey levels, not a flat fill.
  EXPECT_GT(DistinctColours(measure_png), 10u);
  const auto vs = test::RunCli({"render", "--channel", tmp_.File("ch"), "--view-sphere", "vmi",
                                "--size", "200x150", "--out", tmp_.File("vs"), "-q"});
  ASSERT_EQ(vs.exit_code, 0) << vs.stderr_text;
  const std::vector<std::string> files = test::ListFiles(tmp_.File("vs"));
  size_t pngs = 0;
  for (const std::string& f : files) {
    if (f.size() > 4 && f.substr(f.size() - 4) == ".png") {
      ++pngs;
      // Viewpoints in thermal colours around the model: more than the background and the model.
      EXPECT_GT(DistinctColours(tmp_.File("vs/" + f)), 5u) << f;
    }
  }
  EXPECT_EQ(pngs, 1u);
}

TEST_F(RenderCli, UnknownViewNameExits3WithNoOutput) {
  const auto r = test::RunCli({"render", "--dem", tmp_.File("dem.tif"), "--views", "hemisphere:42",
                               "--view", "no_such_view", "--out", tmp_.File("out"), "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("no_such_view"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp_.File("out")));
}

TEST_F(RenderCli, BadEyeExits3WithNoOutput) {
  const auto r = test::RunCli({"render", "--dem", tmp_.File("dem.tif"), "--eye", "1,2", "--target",
                               "0,0,0", "--out", tmp_.File("out"), "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("--eye"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp_.File("out")));
}

}  // namespace
}  // namespace terrainfo
