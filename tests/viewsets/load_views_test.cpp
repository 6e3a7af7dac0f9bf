// Tests for viewsets/raycast.h and viewsets/load_views.h: ray casting against a brute-force
// oracle, cameras inside/below the terrain or looking away, footprints, photo-aspect scaling.
#include "viewsets/load_views.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "src/core/error.h"
#include "tests/test_util.h"
#include "viewsets/orientation.h"

namespace terrainfo {
namespace {

std::optional<double> BruteForce(const Mesh& m, const Vec3d& o, const Vec3d& d) {
  std::optional<double> best;
  for (const auto& t : m.triangles) {
    const Vec3d a = m.vertices[t[0]].ToDouble(), e1 = m.vertices[t[1]].ToDouble() - a,
                e2 = m.vertices[t[2]].ToDouble() - a;
    const Vec3d p = d.Cross(e2);
    const double det = e1.Dot(p);
    if (std::abs(det) < 1e-300) continue;
    const Vec3d s = o - a;
    const double u = s.Dot(p) / det;
    const Vec3d q = s.Cross(e1);
    const double v = d.Dot(q) / det, t_hit = e2.Dot(q) / det;
    if (u >= 0 && v >= 0 && u + v <= 1 && t_hit > 0 && (!best || t_hit < *best)) best = t_hit;
  }
  return best;
}

TEST(RayCaster, AgreesWithBruteForce) {
  const Mesh mesh = test::SyntheticTerrain(24, 18, 1.0, 0.1);
  const RayCaster caster(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-15, 15), dir(-1, 1);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3d o{xy(rng), xy(rng), 6};
    const Vec3d d = Vec3d{dir(rng), dir(rng), -std::abs(dir(rng)) - 0.05}.Normalized();
    const auto got = caster.Cast(o, d);
    const auto want = BruteForce(mesh, o, d);
    ASSERT_EQ(got.has_value(), want.has_value()) << i;
    if (!got) continue;
    ++hits;
    EXPECT_NEAR(got->t, *want, 1e-9);
    EXPECT_TRUE(got->front);  // from above, the terrain's top side
  }
  EXPECT_GT(hits, 150);
}

Mesh FlatSquare(double half) {
  Mesh m;
  const float h = static_cast<float>(half);
  m.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(ScreenCamera, ReportsBelowAndLookingAway) {
  const Mesh mesh = test::SyntheticTerrain(20, 20, 1.0, 0.1);
  const RayCaster caster(mesh);
  const Camera good = LookAtCamera("good", {0, -20, 15}, {0, 0, 0}, {0, 0, 1}, 50, 64, 48);
  EXPECT_FALSE(ScreenCamera(good, caster));
  const Camera below = LookAtCamera("below", {1, 1, -5}, {1, 1, -10}, {0, 1, 0}, 50, 64, 48);
  EXPECT_EQ(ScreenCamera(below, caster).value_or(""), "inside or below the terrain");
  const Camera away = LookAtCamera("away", {1, 1, 20}, {1, 1, 40}, {0, 1, 0}, 50, 64, 48);
  EXPECT_NE(ScreenCamera(away, caster).value_or("").find("looks away"), std::string::npos);
  Camera broken = good;
  broken.center.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ScreenCamera(broken, caster).value_or("").find("invalid"), std::string::npos);
}

TEST(Footprint, NadirCameraOverAPlaneIsItsImageRectangle) {
  const Mesh plane = FlatSquare(1000);
  const RayCaster caster(plane);
  Camera c;
  c.center = {0, 0, 100};
  c.cam_from_world = CamFromWorldOpk(0, 0, 0);  // looking down, image top north
  c.width = 400;
  c.height = 200;
  c.fx = c.fy = 200;
  c.cx = 200;
  c.cy = 100;
  const auto poly = Footprint(c, caster, 4);
  ASSERT_EQ(poly.size(), 16u);
  // Upper-left image corner: x = −100 m (west), y = +50 m (north), on the plane.
  EXPECT_NEAR(poly[0].x, -100, 1e-9);
  EXPECT_NEAR(poly[0].y, 50, 1e-9);
  EXPECT_NEAR(poly[4].x, 100, 1e-9);  // upper right
  EXPECT_NEAR(poly[8].y, -50, 1e-9);  // lower right
  for (const Vec3d& p : poly) EXPECT_NEAR(p.z, 0, 1e-9);
}

TEST(Footprint, ObliqueViewOverTheHorizonStopsAtTheTerrainEdge) {
  const Mesh plane = FlatSquare(500);
  const RayCaster caster(plane);
  const Camera c = LookAtCamera("oblique", {0, -600, 50}, {0, 0, 0}, {0, 0, 1}, 60, 96, 64);
  const auto poly = Footprint(c, caster, 8);
  ASSERT_GE(poly.size(), 3u);
  for (const Vec3d& p : poly) {
    EXPECT_LE(std::abs(p.x), 500 + 1e-6);
    EXPECT_LE(std::abs(p.y), 500 + 1e-6);
  }
}

TEST(ScaleToLongSide, KeepsTheAspectAndTheCornerRays) {
  Camera c = LookAtCamera("p", {1, 2, 3}, {5, 5, 0}, {0, 0, 1}, 50, 6000, 4000);
  c.cx = 3010;
  c.cy = 1990;
  const Camera s = ScaleToLongSide(c, 1024);
  EXPECT_EQ(s.width, 1024);
  EXPECT_EQ(s.height, 683);
  for (const auto& uv : {std::array<double, 2>{0, 0}, {6000, 4000}, {3010, 1990}}) {
    const Vec3d a = c.RayDirection(uv[0], uv[1]);
    const Vec3d b = s.RayDirection(uv[0] * 1024 / 6000, uv[1] * 683 / 4000);
    EXPECT_LT((a - b).Norm(), 1e-12);
  }
  const Camera full = ScaleToLongSide(c, 0);
  EXPECT_EQ(full.width, 6000);
  const Camera tall =
      ScaleToLongSide(LookAtCamera("t", {0, 0, 9}, {0, 0, 0}, {0, 1, 0}, 40, 3000, 4000), 1000);
  EXPECT_EQ(tall.height, 1000);
  EXPECT_EQ(tall.width, 750);
}

// Bad options are FieldErrors of the options' fields, naming no command-line flag.
TEST(ViewSourceOptions, CheckThrowsAFieldErrorOfTheWrongField) {
  ViewSourceOptions o;
  o.photo_long_side_px = 8;
  try {
    o.Check();
    ADD_FAILURE() << "8 pixels did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "photo_long_side_px");
    EXPECT_EQ(std::string(e.what()),
              "photo_long_side_px 8: image side out of range; expected 16 to 16384 pixels or "
              "'full'");
  }
  o.photo_long_side_px = 0;  // the photos' own size
  EXPECT_NO_THROW(o.Check());
  o.generated.distance_factor = 0.5;
  try {
    o.Check();
    ADD_FAILURE() << "distance 0.5 did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "distance_factor");
    EXPECT_EQ(e.value(), "0.5");
  }
}

}  // namespace
}  // namespace terrainfo
