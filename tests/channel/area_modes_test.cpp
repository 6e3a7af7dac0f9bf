// Area modes (docs/method.md §3, issue 3): analytic areas against exact geometry and
// high-resolution pixel counts, supersampling in tiles, and the channel identities in every mode.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <numbers>

#include "src/channel/area_code.h"
#include "src/channel/channel.h"
#include "src/channel/measures.h"
#include "src/channel/rasterizer.h"
#include "src/channel/sparse_store.h"
#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A camera 10 m above the origin looking straight down; the image spans [−1, 1]² m at z = 0
// (fov chosen so), so one pixel of an N×N image is (2/N)² m² there and image x = world x.
Camera Top(int px) {
  return LookAtCamera("top", {0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 2 * std::atan(0.1) / kDeg, px, px);
}

ViewHits RenderHits(const Mesh& mesh, const Camera& cam, const std::string& area) {
  RasterOptions opt;
  opt.area = ParseAreaSpec(area);
  RasterEngine engine(mesh, opt);
  ViewHits hits;
  engine.NewWorker()->Render(cam, hits);
  return hits;
}

double AreaOf(const ViewHits& hits, uint32_t id) {
  for (size_t k = 0; k < hits.size(); ++k) {
    if (hits.ids[k] == id) return hits.areas[k];
  }
  return 0.0;
}

Mesh Triangle(Vec3f a, Vec3f b, Vec3f c) {
  Mesh m;
  m.vertices = {a, b, c};
  m.triangles = {{0, 1, 2}};
  return m;
}

TEST(AreaModes, ParsesAndNamesModes) {
  EXPECT_EQ(ParseAreaSpec("pixels").mode, AreaMode::kPixels);
  EXPECT_EQ(ParseAreaSpec("analytic").Name(), "analytic");
  EXPECT_EQ(ParseAreaSpec("supersample:4").factor, 4);
  EXPECT_EQ(ParseAreaSpec("supersample:4").Name(), "supersample:4");
  for (const char* bad : {"", "exact", "supersample:", "supersample:1", "supersample:17",
                          "supersample:x", "Pixels"}) {
    EXPECT_THROW(ParseAreaSpec(bad), InputError) << bad;
  }
}

TEST(AreaModes, FullyVisibleTriangleMatchesGeometryAndHighResolutionPixels) {
  // Counter-clockwise seen from above; area 0.5·1.3·0.9 = 0.585 m² at z = 0.
  const Mesh m = Triangle({-0.6f, -0.5f, 0}, {0.7f, -0.45f, 0}, {0.1f, 0.4f, 0});
  const double exact_px = 0.5 * std::fabs(1.3 * 0.9 - 0.05 * 0.7) / std::pow(2.0 / 64, 2);
  const double analytic = AreaOf(RenderHits(m, Top(64), "analytic"), 0);
  EXPECT_NEAR(analytic, exact_px, 1e-3 * exact_px);
  const double fine = AreaOf(RenderHits(m, Top(4096), "pixels"), 0) / (64.0 * 64.0);
  EXPECT_NEAR(analytic, fine, 0.005 * fine);
  const double super = AreaOf(RenderHits(m, Top(64), "supersample:8"), 0);
  EXPECT_NEAR(super, fine, 0.01 * fine);
}

TEST(AreaModes, TriangleHalfHiddenBehindAnotherKeepsHalfItsArea) {
  Mesh m = Triangle({-0.8f, -0.8f, 0}, {0.8f, -0.8f, 0}, {-0.8f, 0.8f, 0});
  // An occluder 1 m higher covering x < 0 of the whole image (a large triangle pair).
  const uint32_t b = 3;
  m.vertices.insert(m.vertices.end(), {{-3, -3, 1}, {0, -3, 1}, {-3, 3, 1}, {0, 3, 1}});
  m.triangles.push_back({b, b + 1, b + 3});
  m.triangles.push_back({b, b + 3, b + 2});
  // The lower triangle's projected area, and the part of it at image x > 0 (x = 0 is the line
  // through the camera, so the occluder's edge projects to the image centre column).
  const double px = std::pow(2.0 / 128, 2);
  const double whole = 0.5 * 1.6 * 1.6 / px;
  const double right = 0.5 * 0.8 * 0.8 / px;  // the corner of the triangle with x > 0
  const ViewHits hits = RenderHits(m, Top(128), "analytic");
  EXPECT_NEAR(AreaOf(hits, 0), right, 0.02 * right);
  EXPECT_LT(AreaOf(hits, 0), 0.5 * whole);
}

TEST(AreaModes, TriangleCrossingTheImageBorderCountsItsClippedArea) {
  // Half of this triangle lies beyond the image's right border (world x = 1).
  const Mesh m = Triangle({0.5f, -0.5f, 0}, {1.5f, -0.5f, 0}, {0.5f, 0.5f, 0});
  const double px = std::pow(2.0 / 64, 2);
  // Inside x <= 1: the triangle minus the corner beyond x = 1 (a right triangle of legs 0.5).
  const double clipped = (0.5 * 1.0 * 1.0 - 0.5 * 0.5 * 0.5) / px;
  EXPECT_NEAR(AreaOf(RenderHits(m, Top(64), "analytic"), 0), clipped, 1e-3 * clipped);
  const double fine = AreaOf(RenderHits(m, Top(2048), "pixels"), 0) / (32.0 * 32.0);
  EXPECT_NEAR(fine, clipped, 0.01 * clipped);
}

TEST(AreaModes, SupersampleTilesCoverTheFullResolutionImage) {
  // K×K tiles at the view's own size see exactly what one K-times-larger image sees.
  const Mesh terrain = test::SyntheticTerrain(30, 30, 1.0, 0.3);
  const Camera cam = LookAtCamera("c", {40, -50, 45}, {0, 0, 0}, {0, 0, 1}, 40.0, 48, 40);
  Camera big = cam;
  big.width *= 3, big.height *= 3, big.fx *= 3, big.fy *= 3, big.cx *= 3, big.cy *= 3;
  const ViewHits tiles = RenderHits(terrain, cam, "supersample:3");
  const ViewHits whole = RenderHits(terrain, big, "pixels");
  ASSERT_EQ(tiles.size(), whole.size());
  EXPECT_NEAR(tiles.total * 9, whole.total, 1e-9);
  for (size_t k = 0; k < whole.size(); ++k) {
    EXPECT_NEAR(AreaOf(tiles, whole.ids[k]) * 9, whole.areas[k], 1e-9);
  }
}

// The tiles of a partition of the image (CropCamera), rendered one by one, see what the whole
// image sees: pixel counts add up exactly; analytic areas (clipped to each tile, visible fractions
// from the same pixel centres) of the triangles inside a tile up to rounding, while a sub-pixel
// triangle cut by a tile border has its visible fraction estimated in each tile from the samples
// there (about 2 % of the triangles here, 0.06 % of the area); at twice the scale, the tiles add
// up to the twice finer image. The in-run agreement measurement renders such tiles.
TEST(AreaModes, CroppedTilesAddUpToTheWholeView) {
  const Mesh terrain = test::SyntheticTerrain(80, 80, 0.5, 0.4);
  const Camera cam = LookAtCamera("c", {45, -55, 40}, {0, 0, 0}, {0, 0, 1}, 40.0, 121, 96);
  const int xs[] = {0, 60, 121}, ys[] = {0, 35, 96};
  for (const int scale : {1, 2}) {
    Camera whole_cam = cam;
    if (scale == 2) whole_cam = CropCamera(cam, 0, 0, cam.width, cam.height, 2);
    for (const char* area : {"pixels", "analytic"}) {
      SCOPED_TRACE(std::string(area) + " at scale " + std::to_string(scale));
      const ViewHits whole = RenderHits(terrain, whole_cam, area);
      std::map<uint32_t, double> sum;
      double total = 0;
      for (int ty = 0; ty < 2; ++ty) {
        for (int tx = 0; tx < 2; ++tx) {
          const Camera tile = CropCamera(cam, xs[tx], ys[ty], xs[tx + 1], ys[ty + 1], scale);
          EXPECT_EQ(tile.width, (xs[tx + 1] - xs[tx]) * scale);
          const ViewHits hits = RenderHits(terrain, tile, area);
          for (size_t k = 0; k < hits.size(); ++k) sum[hits.ids[k]] += hits.areas[k];
          total += hits.total;
        }
      }
      ASSERT_GT(whole.size(), 1000u);
      const bool pixels = std::string(area) == "pixels";
      EXPECT_NEAR(double(sum.size()), double(whole.size()), pixels ? 0 : 0.005 * whole.size());
      EXPECT_NEAR(total, whole.total, (pixels ? 0 : 1e-3) * whole.total);
      size_t same = 0;
      for (size_t k = 0; k < whole.size(); ++k) {
        const double a = whole.areas[k], b = sum[whole.ids[k]];
        if (pixels) {
          EXPECT_EQ(a, b) << "triangle " << whole.ids[k];
        } else {
          same += std::abs(a - b) <= 1e-6 * a;
        }
      }
      if (!pixels) {
        EXPECT_GE(double(same), 0.97 * double(whole.size()));
      }
    }
  }
}

// MeasureAnalytic sums a_t(v) and Σ a·log2 a as it measures; both must be the sums that the
// accumulator would form from the row (PrepareStats: in row order; the total: four partial sums by
// position), bit for bit, since the deferred channel relies on them.
TEST(AreaModes, AnalyticRowCarriesItsOwnSumsBitForBit) {
  const Mesh terrain = test::SyntheticTerrain(60, 60, 1.0, 0.3);
  const Camera cam = LookAtCamera("oblique", {50, -60, 45}, {0, 0, 0}, {0, 0, 1}, 40.0, 96, 80);
  const ViewHits hits = RenderHits(terrain, cam, "analytic");
  ASSERT_GT(hits.size(), 1000u);
  ASSERT_TRUE(hits.has_area_log2_sum);
  ViewHits row = hits;  // the same entries, the sum to be formed again from them
  row.has_area_log2_sum = false;
  row.area_log2_sum = 0;
  PolygonalAccumulator(terrain.NumTriangles(), 2.0).PrepareStats(row);
  EXPECT_EQ(row.area_log2_sum, hits.area_log2_sum);
  double by_definition = 0, partial[4] = {0, 0, 0, 0};
  for (size_t k = 0; k < hits.size(); ++k) {
    by_definition += hits.areas[k] * std::log2(hits.areas[k]);
    partial[k & 3] += hits.areas[k];
  }
  EXPECT_NEAR(hits.area_log2_sum, by_definition, 1e-9 * std::fabs(by_definition));
  EXPECT_EQ(hits.total, (partial[0] + partial[1]) + (partial[2] + partial[3]));
  // The row's area codes, for the sparse store: one per area, each that area's code.
  ASSERT_EQ(hits.codes.size(), hits.size());
  for (size_t k = 0; k < hits.size(); ++k) {
    ASSERT_TRUE(IsAreaCodeValue(hits.areas[k])) << k;
    ASSERT_EQ(hits.codes[k], AreaToCode(hits.areas[k])) << k;
  }
  SparseChannelStore with(size_t{1} << 30), without(size_t{1} << 30);
  ViewHits no_codes = hits;
  no_codes.codes.clear();
  ASSERT_TRUE(with.Append(hits));
  ASSERT_TRUE(without.Append(no_codes));
  EXPECT_EQ(with.bytes(), without.bytes());
  ViewHits a, b;
  with.Decode(0, a);
  without.Decode(0, b);
  EXPECT_EQ(a.ids, hits.ids);
  EXPECT_EQ(a.areas, hits.areas);
  EXPECT_EQ(b.areas, hits.areas);
  // A row already summed is left as it is.
  ViewHits again = hits;
  PolygonalAccumulator(terrain.NumTriangles(), 2.0).PrepareStats(again);
  EXPECT_EQ(again.area_log2_sum, hits.area_log2_sum);
}

// The vector kernels (RasterOptions::vector_samples: triangles measured eight at a time, and the
// samples of sub-pixel triangles) must give the scalar path's rows bit for bit: dense terrains
// (most triangles inside one pixel, or across a pixel border without covering a centre), views
// that cut the terrain at the image border, a view from inside the terrain (near-plane clipping),
// with and without back-face culling.
TEST(AreaModes, VectorSampleTestsGiveTheScalarRowsBitForBit) {
  if (!VectorSamplesAvailable()) GTEST_SKIP() << "this CPU has no AVX-512F/VL";
  const Mesh terrain = test::SyntheticTerrain(300, 300, 1.0, 0.3);  // x, y in [−150, 150]
  const float ground = terrain.vertices[150 * 301 + 150].z;
  const std::vector<Camera> views = {
      LookAtCamera("oblique", {200, -240, 180}, {0, 0, 0}, {0, 0, 1}, 40.0, 96, 80),
      LookAtCamera("border", {0, 0, 200}, {60, 40, 0}, {0, 1, 0}, 50.0, 101, 77),
      LookAtCamera("grazing", {-260, 10, 25}, {0, 0, 0}, {0, 0, 1}, 70.0, 128, 64),
      LookAtCamera("inside", {0, 0, ground + 1.0f}, {80, 20, ground - 5.0f}, {0, 0, 1}, 100.0, 90,
                   90),
  };
  // One view's analytic row by the scalar path (a) and by the vector kernels (b).
  const auto render_both = [](const Mesh& mesh, const Camera& cam, CullMode cull, ViewHits& a,
                              ViewHits& b) {
    RasterOptions scalar, vector;
    scalar.area = vector.area = ParseAreaSpec("analytic");
    scalar.cull = vector.cull = cull;
    scalar.vector_samples = false;
    RasterEngine(mesh, scalar).NewWorker()->Render(cam, a);
    RasterEngine(mesh, vector).NewWorker()->Render(cam, b);
  };
  size_t sampled = 0;
  for (const CullMode cull : {CullMode::kBack, CullMode::kNone}) {
    for (const Camera& cam : views) {
      ViewHits a, b;
      render_both(terrain, cam, cull, a, b);
      ASSERT_GT(a.size(), 100u) << cam.name;
      EXPECT_EQ(a.ids, b.ids) << cam.name;
      EXPECT_EQ(a.areas, b.areas) << cam.name;
      EXPECT_EQ(a.codes, b.codes) << cam.name;
      EXPECT_EQ(a.total, b.total) << cam.name;
      EXPECT_EQ(a.area_log2_sum, b.area_log2_sum) << cam.name;
      for (double v : a.areas) sampled += v < 0.5;  // (sub-pixel: most cover no centre)
    }
  }
  EXPECT_GT(sampled, 20000u);
  // A mesh whose last block of eight is partial (the kernel's masked loads): 179 999 and 179 997
  // triangles end the last cluster with 7 and 5 lanes. A view of that corner must see the last
  // triangles, with the scalar path's entries.
  for (const size_t dropped : {1u, 3u}) {
    Mesh trimmed = terrain;
    trimmed.triangles.resize(trimmed.triangles.size() - dropped);
    const uint32_t last = static_cast<uint32_t>(trimmed.triangles.size() - 1);
    const Camera corner =
        LookAtCamera("corner", {90, 90, 70}, {140, 140, 0}, {0, 0, 1}, 40.0, 120, 100);
    ViewHits a, b;
    render_both(trimmed, corner, CullMode::kBack, a, b);
    size_t tail = 0;  // entries of the last cluster's last block
    for (uint32_t id : a.ids) tail += id >= last - last % 8;
    EXPECT_GT(tail, 2u) << dropped;
    EXPECT_EQ(a.ids, b.ids) << dropped;
    EXPECT_EQ(a.areas, b.areas) << dropped;
    EXPECT_EQ(a.codes, b.codes) << dropped;
  }
}

class IdentitiesInEveryMode : public ::testing::TestWithParam<const char*> {};

TEST_P(IdentitiesInEveryMode, DecompositionsHold) {
  const Mesh terrain = test::SyntheticTerrain(40, 40, 1.0, 0.3);
  std::vector<Camera> cams;
  for (int k = 0; k < 9; ++k) {
    const double az = 0.7 * k, el = (20 + 7 * k) * kDeg;
    cams.push_back(LookAtCamera(
        "v" + std::to_string(k),
        {80 * std::cos(el) * std::sin(az), 80 * std::cos(el) * std::cos(az), 80 * std::sin(el)},
        {0, 0, 0}, {0, 0, 1}, 38.9, 64, 64));
  }
  RasterOptions ro;
  ro.area = ParseAreaSpec(GetParam());
  RasterEngine engine(terrain, ro);
  ChannelOptions co;
  co.quiet = true;
  const ChannelResult r = ComputeChannel(cams, terrain.NumTriangles(), engine, co);
  const PolygonalMeasures& m = r.polygonal;
  const double I = m.mutual_information_bits;
  ASSERT_GT(I, 0.0);
  double s[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) continue;
    s[0] += m.p[z] * m.i1[z], s[1] += m.p[z] * m.i2[z], s[2] += m.p[z] * m.i3[z];
  }
  for (size_t k = 0; k < cams.size(); ++k) {
    if (std::isnan(r.viewpoints.p[k])) continue;
    v[0] += r.viewpoints.p[k] * r.viewpoints.vmi[k];
    v[1] += r.viewpoints.p[k] * r.viewpoints.i2[k];
    v[2] += r.viewpoints.p[k] * r.viewpoints.i3[k];
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s[k], I, 1e-9 * I) << GetParam() << " triangle I" << k + 1;
    EXPECT_NEAR(v[k], I, 1e-9 * I) << GetParam() << " view I" << k + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, IdentitiesInEveryMode,
                         ::testing::Values("pixels", "analytic", "supersample:2"));

}  // namespace
}  // namespace terrainfo
