// The rasterizer against hand-counted coverage and brute-force ray casting.
#include "src/channel/rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "src/core/error.h"
#include "tests/channel/raycast_reference.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A square [−1,1]² at z = 0 split along its NW–SE diagonal, seen from straight above so that it
// exactly fills a 64×64 image: 64 pixel centres lie on the shared diagonal.
Mesh TwoTriangleSquare() {
  Mesh m;
  m.vertices = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};  // SW, SE, NW, NE
  m.triangles = {{2, 0, 1}, {2, 1, 3}};                           // (NW,SW,SE), (NW,SE,NE)
  return m;
}

Camera TopCamera(double height, int px) {
  const double fov = 2 * std::atan(1.0 / height) / kDeg;
  return LookAtCamera("top", {0, 0, height}, {0, 0, 0}, {0, 1, 0}, fov, px, px);
}

std::vector<uint32_t> Render(const Mesh& mesh, const Camera& cam, CullMode cull, double near) {
  Rasterizer r(mesh, RasterOptions{cull, near, {}});
  ItemBuffer buf;
  r.Render(cam, buf);
  return buf.items;
}

TEST(Rasterizer, TwoTrianglesShareTheDiagonalWithoutGapOrOverlap) {
  const auto items = Render(TwoTriangleSquare(), TopCamera(4.0, 64), CullMode::kBack, 1e-3);
  size_t count[2] = {0, 0}, empty = 0;
  for (uint32_t id : items) (id == ItemBuffer::kEmpty ? empty : count[id])++;
  // 63·64/2 = 2016 centres strictly on each side; the 64 on the diagonal go to exactly one.
  EXPECT_EQ(empty, 0u);
  EXPECT_EQ(std::min(count[0], count[1]), 2016u);
  EXPECT_EQ(std::max(count[0], count[1]), 2080u);
  // Triangle 0 (NW,SW,SE) is the lower-left half of the image: y > x.
  EXPECT_EQ(items[63 * 64 + 0], 0u);
  EXPECT_EQ(items[0 * 64 + 63], 1u);
}

TEST(Rasterizer, BackFacesAreCulledOrDrawnTwoSided) {
  Mesh square = TwoTriangleSquare();
  const Camera below =
      LookAtCamera("below", {0, 0, -4}, {0, 0, 0}, {0, 1, 0}, 2 * std::atan(0.25) / kDeg, 64, 64);
  const auto culled = Render(square, below, CullMode::kBack, 1e-3);
  EXPECT_TRUE(std::all_of(culled.begin(), culled.end(),
                          [](uint32_t id) { return id == ItemBuffer::kEmpty; }));
  const auto two_sided = Render(square, below, CullMode::kNone, 1e-3);
  EXPECT_EQ(std::count(two_sided.begin(), two_sided.end(), ItemBuffer::kEmpty), 0);
}

TEST(Rasterizer, NearerTriangleOccludes) {
  Mesh m = TwoTriangleSquare();
  // A small square 1 m above the big one, covering the image centre.
  const uint32_t base = static_cast<uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {{-0.2f, -0.2f, 1}, {0.2f, -0.2f, 1}, {-0.2f, 0.2f, 1}});
  m.triangles.push_back({base + 2, base + 0, base + 1});
  const auto items = Render(m, TopCamera(4.0, 64), CullMode::kBack, 1e-3);
  EXPECT_EQ(items[30 * 64 + 30], 2u);
  EXPECT_NE(items[5 * 64 + 5], 2u);
}

double Mismatch(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t diff = 0;
  for (size_t k = 0; k < a.size(); ++k) diff += a[k] != b[k];
  return static_cast<double>(diff) / a.size();
}

// Fraction of pixels where the rasterizer shows neither the ray's nearest triangle nor, for a
// centre exactly on a shared edge, the other triangle of that edge.
double Mismatch(const std::vector<uint32_t>& raster, const test::RayCast& rays) {
  size_t diff = 0;
  for (size_t k = 0; k < raster.size(); ++k) {
    diff += raster[k] != rays.items[k] &&
            (raster[k] != rays.alternate[k] || rays.alternate[k] == ItemBuffer::kEmpty);
  }
  return static_cast<double>(diff) / raster.size();
}

struct RayCase {
  const char* name;
  double azimuth_deg, elevation_deg, distance;
  CullMode cull;
  size_t min_covered;  // pixels the view must show, so the comparison means something
};

class AgainstRayCasting : public ::testing::TestWithParam<RayCase> {};

TEST_P(AgainstRayCasting, AtMostOnePixelInAThousandDiffers) {
  const RayCase c = GetParam();
  const Mesh terrain = test::SyntheticTerrain(20, 20, 1.0, 0.25);
  const double az = c.azimuth_deg * kDeg, el = c.elevation_deg * kDeg;
  const Vec3d eye{c.distance * std::cos(el) * std::sin(az),
                  c.distance * std::cos(el) * std::cos(az), c.distance * std::sin(el)};
  const Vec3d up = std::fabs(std::sin(el)) > 0.9998 ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1};
  const Camera cam = LookAtCamera(c.name, eye, {0, 0, 0}, up, 40.0, 120, 100);
  const auto raster = Render(terrain, cam, c.cull, 1e-3);
  const auto rays = test::RayCastItems(terrain, cam, c.cull, 1e-3);
  const size_t covered = std::count_if(rays.items.begin(), rays.items.end(),
                                       [](uint32_t id) { return id != ItemBuffer::kEmpty; });
  EXPECT_GE(covered, c.min_covered) << "the scene must fill a good part of the image";
  EXPECT_LE(Mismatch(raster, rays), 0.001);
}

INSTANTIATE_TEST_SUITE_P(
    Views, AgainstRayCasting,
    ::testing::Values(RayCase{"zenith", 0, 90, 35, CullMode::kBack, 5000},
                      RayCase{"oblique", 30, 45, 30, CullMode::kBack, 5000},
                      RayCase{"grazing", 200, 8, 28, CullMode::kBack, 1200},
                      RayCase{"grazing_two_sided", 110, 4, 28, CullMode::kNone, 1200},
                      RayCase{"from_below_two_sided", 60, -35, 30, CullMode::kNone, 5000},
                      RayCase{"from_below_culled", 60, -35, 30, CullMode::kBack, 20}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Rasterizer, NearPlaneClipsTrianglesThatCrossIt) {
  // A camera standing on the terrain, looking across it, with a far-reaching near plane: many
  // triangles straddle the plane and must be clipped, not dropped or drawn whole.
  const Mesh terrain = test::SyntheticTerrain(20, 20, 1.0, 0.25);
  const Camera cam = LookAtCamera("inside", {-6, -7, 3.5}, {4, 5, -1}, {0, 0, 1}, 70.0, 110, 90);
  for (double near : {4.0, 10.0}) {
    const auto raster = Render(terrain, cam, CullMode::kNone, near);
    const auto rays = test::RayCastItems(terrain, cam, CullMode::kNone, near);
    EXPECT_LE(Mismatch(raster, rays), 0.001) << "near " << near;
    const auto all = Render(terrain, cam, CullMode::kNone, 1e-3);
    EXPECT_GT(Mismatch(raster, all), 0.01) << "the near plane must remove something";
  }
}

TEST(Rasterizer, CameraInsideTheMeshUsesTheGuardBandFallback) {
  // Triangles passing right next to the eye project far beyond the ±2^21-pixel guard band.
  Mesh m;
  m.vertices = {{-1000, -1000, -1e-3f}, {1000, -1000, -1e-3f}, {0, 1000, -1e-3f}};
  m.triangles = {{0, 1, 2}};
  const Camera cam = LookAtCamera("eye", {0, 0, 0}, {0, 50, -0.5}, {0, 0, 1}, 60.0, 64, 48);
  const auto raster = Render(m, cam, CullMode::kBack, 1e-4);
  const auto rays = test::RayCastItems(m, cam, CullMode::kBack, 1e-4);
  EXPECT_LE(Mismatch(raster, rays), 0.001);
  EXPECT_GT(std::count(raster.begin(), raster.end(), 0u), 100);
}

TEST(Rasterizer, RejectsBadOptions) {
  EXPECT_THROW(ParseCullMode("front"), InputError);
  EXPECT_EQ(ParseCullMode("none"), CullMode::kNone);
  const Mesh m = TwoTriangleSquare();
  EXPECT_THROW(Rasterizer(m, RasterOptions{CullMode::kBack, 0.0, {}}), InputError);
}

// What the library says about a bad option: the RasterOptions field, the value and what was
// expected, never a command-line flag (the CLI names its flag instead, tests/cli).
std::string FieldMessage(const std::function<void()>& f, const std::string& field) {
  try {
    f();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no FieldError for " << field;
  return "";
}

TEST(Rasterizer, BadOptionsAreFieldErrorsNamingTheField) {
  EXPECT_EQ(FieldMessage([] { ParseCullMode("front"); }, "cull"),
            "cull front: expected 'back' or 'none'");
  EXPECT_EQ(FieldMessage([] { ParseAreaSpec("foo"); }, "area"),
            "area foo: expected pixels, analytic or supersample:K");
  EXPECT_EQ(FieldMessage([] { ParseAreaSpec("supersample:99"); }, "area"),
            "area supersample:99: expected supersample:K with K from 2 to 16");
  RasterOptions near;
  near.near_m = -1;
  EXPECT_EQ(FieldMessage([&] { near.Check(); }, "near_m"),
            "near_m -1: expected a positive distance in metres");
}

TEST(Rasterizer, CountItemsCountsPixelsPerTriangle) {
  ItemBuffer buf;
  buf.width = 3, buf.height = 2;
  buf.items = {2, 2, ItemBuffer::kEmpty, 0, 2, 0};
  std::vector<uint32_t> counts(3, 0);
  ViewHits hits;
  CountItems(buf, counts, hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits.ids[0], 2u);
  EXPECT_EQ(hits.areas[0], 3.0);
  EXPECT_EQ(hits.ids[1], 0u);
  EXPECT_EQ(hits.areas[1], 2.0);
  EXPECT_EQ(hits.total, 5.0);
  EXPECT_EQ(counts, std::vector<uint32_t>(3, 0));
}

}  // namespace
}  // namespace terrainfo
