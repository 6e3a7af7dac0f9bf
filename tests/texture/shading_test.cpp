// Tests for texture/shading.h: quantile scaling, grey values and grey+alpha PNG output.
#include "texture/shading.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

const double kNaN = std::nan("");

// ---- ScaleToUnit ---------------------------------------------------------------------------

TEST(ScaleToUnit, QuantilesOfZeroToThousand) {
  std::vector<double> v(1001);
  std::iota(v.begin(), v.end(), 0.0);
  std::shuffle(v.begin(), v.end(), std::mt19937(7));
  // c = 0.1: q_lo = quantile 0.05 = 0.05·1000 = 50, q_hi = quantile 0.95 = 950.
  const std::vector<double> s = ScaleToUnit(v, 0.1);
  for (size_t i = 0; i < v.size(); ++i) {
    const double expected = std::clamp((v[i] - 50.0) / 900.0, 0.0, 1.0);
    EXPECT_NEAR(s[i], expected, 1e-12) << v[i];
  }
}

TEST(ScaleToUnit, InterpolatesBetweenOrderStatistics) {
  // Sorted 0, 10, 15, 20, 30 with c = 0.2: quantile 0.1 at h = 0.1·4 = 0.4 → 0 + 0.4·10 = 4;
  // quantile 0.9 at h = 3.6 → 20 + 0.6·10 = 26.
  const std::vector<double> s = ScaleToUnit({30, 0, 15, 20, 10}, 0.2);
  EXPECT_NEAR(s[0], 1.0, 1e-12);
  EXPECT_NEAR(s[1], 0.0, 1e-12);
  EXPECT_NEAR(s[2], (15.0 - 4.0) / 22.0, 1e-12);
  EXPECT_NEAR(s[3], (20.0 - 4.0) / 22.0, 1e-12);
  // Sorted 0, 10, 20, 30 with c = 0.2: h = 0.3 → 3; h = 2.7 → 27.
  const std::vector<double> t = ScaleToUnit({30, 0, 20, 10}, 0.2);
  EXPECT_NEAR(t[3], (10.0 - 3.0) / 24.0, 1e-12);
  EXPECT_NEAR(t[2], (20.0 - 3.0) / 24.0, 1e-12);
}

TEST(ScaleToUnit, DuplicatesInterpolateToo) {
  // {1, 1, 1, 2}, c = 0.5: quantile 0.25 at h = 0.75 → 1; quantile 0.75 at h = 2.25 → 1.25.
  const std::vector<double> s = ScaleToUnit({2, 1, 1, 1}, 0.5);
  EXPECT_NEAR(s[0], 1.0, 1e-12);
  EXPECT_NEAR(s[1], 0.0, 1e-12);
}

TEST(ScaleToUnit, ZeroClipIsMinMax) {
  const std::vector<double> s = ScaleToUnit({2, 4, 10}, 0.0);
  EXPECT_DOUBLE_EQ(s[0], 0.0);
  EXPECT_DOUBLE_EQ(s[1], 0.25);
  EXPECT_DOUBLE_EQ(s[2], 1.0);
}

TEST(ScaleToUnit, MatchesSortedReference) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> dist(0.0, 2.0);
  std::vector<double> v(10001);
  for (double& x : v) x = dist(rng);
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const double c = 0.02;
  auto quantile = [&](double p) {  // the textbook definition on a sorted copy
    const double h = p * (sorted.size() - 1);
    const size_t k = static_cast<size_t>(std::floor(h));
    return sorted[k] + (h - k) * (sorted[std::min(k + 1, sorted.size() - 1)] - sorted[k]);
  };
  const double lo = quantile(c / 2), hi = quantile(1 - c / 2);
  const std::vector<double> s = ScaleToUnit(v, c);
  for (size_t i = 0; i < v.size(); ++i) {
    EXPECT_NEAR(s[i], std::clamp((v[i] - lo) / (hi - lo), 0.0, 1.0), 1e-12);
  }
}

TEST(ScaleToUnit, ClampsOutliers) {
  std::vector<double> v(1001);
  std::iota(v.begin(), v.end(), 0.0);
  v[0] = -1e9;
  v[1000] = 1e9;
  const std::vector<double> s = ScaleToUnit(v, 0.1);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(s[1000], 1.0);
  for (double x : s) {
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
}

TEST(ScaleToUnit, ConstantFieldIsZero) {
  const std::vector<double> s = ScaleToUnit({5, 5, kNaN, 5}, 0.001);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(s[1], 0.0);
  EXPECT_TRUE(std::isnan(s[2]));
  EXPECT_EQ(s[3], 0.0);
}

TEST(ScaleToUnit, NaNPassesThroughAndInfinitiesClamp) {
  const std::vector<double> s = ScaleToUnit({kNaN, 1, 3, kNaN, HUGE_VAL, -HUGE_VAL}, 0.0);
  EXPECT_TRUE(std::isnan(s[0]));
  EXPECT_EQ(s[1], 0.0);
  EXPECT_EQ(s[2], 1.0);
  EXPECT_TRUE(std::isnan(s[3]));
  EXPECT_EQ(s[4], 1.0);
  EXPECT_EQ(s[5], 0.0);
  const std::vector<double> all_nan = ScaleToUnit({kNaN, kNaN}, 0.1);
  EXPECT_TRUE(std::isnan(all_nan[0]) && std::isnan(all_nan[1]));
  EXPECT_TRUE(ScaleToUnit({}, 0.1).empty());
}

TEST(ScaleToUnit, RejectsBadClipFraction) {
  for (double c : {-0.1, 1.0, 2.0, kNaN}) EXPECT_THROW(ScaleToUnit({1, 2}, c), InputError) << c;
}

// ---- grey ----------------------------------------------------------------------------------

TEST(GreyValue, OneMinusSToThePower) {
  EXPECT_DOUBLE_EQ(GreyValue(0.5, 2), 0.25);
  EXPECT_DOUBLE_EQ(GreyValue(0.25, 4), 0.31640625);  // 0.75⁴
  EXPECT_DOUBLE_EQ(GreyValue(0.2, 1), 0.8);
  EXPECT_DOUBLE_EQ(GreyValue(0.0, 4), 1.0);    // open surface: bright
  EXPECT_DOUBLE_EQ(GreyValue(1.0, 4), 0.0);    // informative: dark
  EXPECT_DOUBLE_EQ(GreyValue(1.5, 0.5), 0.0);  // s is clamped into [0, 1]
  EXPECT_DOUBLE_EQ(GreyValue(-1.0, 3), 1.0);
  EXPECT_THROW(GreyValue(0.5, 0.0), InputError);
  EXPECT_THROW(GreyValue(0.5, -2.0), InputError);
}

TEST(GreyShading, ScalesThenShadesAndUnseenIsBlack) {
  const std::vector<double> g = GreyShading({0, 10, 20, 30, kNaN}, 2.0, 0.0);
  EXPECT_NEAR(g[0], 1.0, 1e-15);
  EXPECT_NEAR(g[1], 4.0 / 9.0, 1e-15);
  EXPECT_NEAR(g[2], 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(g[3], 0.0, 1e-15);
  EXPECT_EQ(g[4], 0.0);
  EXPECT_EQ(GreyShading({7, 7}, 4.0, 0.001), (std::vector<double>{1.0, 1.0}));  // constant: s = 0
  EXPECT_THROW(GreyShading({1, 2}, 0.0), InputError);
}

// ---- PNG -----------------------------------------------------------------------------------

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> pixels;
};

Image ReadBack(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // read the stored values, not premultiplied
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image img{spec.width, spec.height, spec.nchannels, {}};
  img.pixels.resize(static_cast<size_t>(img.width) * img.height * img.channels);
  if (!in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::UINT8, img.pixels.data())) {
    throw std::runtime_error("cannot read " + path + ": " + in->geterror());
  }
  in->close();
  return img;
}

TEST(WriteGreyPng, ReadsBackGreyAndAlpha) {
  test::TempDir dir;
  const std::string path = dir.File("grey.png");
  WriteGreyPng(path, 3, 2, {0.0, 0.5, 1.0, 0.25, 0.75, 0.2}, {1, 1, 1, 0, 1, 1});
  EXPECT_EQ(test::ListFiles(dir.path()),
            std::vector<std::string>{"grey.png"});  // no temporary left
  const Image img = ReadBack(path);
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  ASSERT_EQ(img.channels, 2);
  // round(255·g): 0, 127.5 → 128, 255, (invalid), 191.25 → 191, 51.
  const std::vector<uint8_t> expected = {0, 255, 128, 255, 255, 255, 0, 0, 191, 255, 51, 255};
  EXPECT_EQ(img.pixels, expected);
}

TEST(WriteGreyPng, ReplacesAnExistingFile) {
  test::TempDir dir;
  const std::string path = dir.File("grey.png");
  WriteGreyPng(path, 1, 1, {0.0}, {1});
  WriteGreyPng(path, 2, 1, {1.0, 1.0}, {1, 0});
  const Image img = ReadBack(path);
  EXPECT_EQ(img.width, 2);
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{255, 255, 0, 0}));
}

TEST(WriteGreyPng, FailuresThrowAndWriteNothing) {
  test::TempDir dir;
  const std::string missing_folder = dir.File("no/such/folder/grey.png");
  try {
    WriteGreyPng(missing_folder, 1, 1, {0.5}, {1});
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing_folder), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteGreyPng(dir.File("grey.nosuchformat"), 1, 1, {0.5}, {1}), IoError);
  EXPECT_THROW(WriteGreyPng(dir.File("short.png"), 2, 2, {0.5}, {1, 1, 1, 1}), InputError);
  EXPECT_THROW(WriteGreyPng(dir.File("short.png"), 1, 1, {0.5}, {}), InputError);
  EXPECT_THROW(WriteGreyPng(dir.File("empty.png"), 0, 0, {}, {}), InputError);
  EXPECT_TRUE(test::ListFiles(dir.path()).empty());
}

}  // namespace
}  // namespace terrainfo
