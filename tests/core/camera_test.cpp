// Tests for core/camera.h: the x-right / y-down / z-forward frame, projection and ray round trips.
#include "src/core/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace terrainfo {
namespace {

Vec3d Row(const Camera& cam, int r) {
  const auto& m = cam.cam_from_world;
  return {m[3 * r], m[3 * r + 1], m[3 * r + 2]};
}

double Det(const Camera& cam) { return Row(cam, 0).Cross(Row(cam, 1)).Dot(Row(cam, 2)); }

// Looking north-east-ish and level from (1, 2, 3) with world +z up.
Camera Level() { return LookAtCamera("level", {1, 2, 3}, {4, 6, 3}, {0, 0, 1}, 60.0, 640, 480); }

TEST(LookAtCamera, RightHandedOrthonormalFrame) {
  for (const Camera& cam :
       {Level(), LookAtCamera("tilted", {0, 0, 0}, {1, -2, -3}, {0, 0, 1}, 40, 64, 64),
        LookAtCamera("down", {0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40, 64, 64)}) {
    EXPECT_NEAR(Det(cam), 1.0, 1e-12) << cam.name;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(Row(cam, i).Dot(Row(cam, j)), i == j ? 1.0 : 0.0, 1e-12);
    }
  }
}

TEST(LookAtCamera, XRightYDownZForward) {
  const Camera cam = Level();
  const Vec3d fwd = Vec3d{3, 4, 0} * 0.2;
  EXPECT_NEAR((cam.Forward() - fwd).Norm(), 0.0, 1e-15);
  EXPECT_NEAR((Row(cam, 1) - Vec3d{0, 0, -1}).Norm(), 0.0, 1e-15);      // camera y = world down
  EXPECT_NEAR((Row(cam, 0) - Vec3d{0.8, -0.6, 0}).Norm(), 0.0, 1e-15);  // right of the view line
  const Vec3d target{4, 6, 3};
  const auto centre = cam.Project(target);
  ASSERT_TRUE(centre);
  EXPECT_NEAR((*centre)[0], 320.0, 1e-9);
  EXPECT_NEAR((*centre)[1], 240.0, 1e-9);
  const auto right = cam.Project(target + Vec3d{0.8, -0.6, 0});
  const auto above = cam.Project(target + Vec3d{0, 0, 1});
  ASSERT_TRUE(right && above);
  EXPECT_GT((*right)[0], 320.0);
  EXPECT_NEAR((*right)[1], 240.0, 1e-9);
  EXPECT_LT((*above)[1], 240.0);  // up in the world is up (smaller v) in the image
  EXPECT_NEAR((*above)[0], 320.0, 1e-9);
}

TEST(LookAtCamera, VerticalFieldOfViewAndIntrinsics) {
  const Camera cam = Level();
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  EXPECT_EQ(cam.fx, cam.fy);
  EXPECT_EQ(cam.cx, 320.0);
  EXPECT_EQ(cam.cy, 240.0);
  // A point 30° (half the fov) above the axis lands on the top edge of the image.
  const double t = 5.0, h = t * std::tan(std::numbers::pi / 6);
  const auto top = cam.Project(Vec3d{1, 2, 3} + Vec3d{3, 4, 0} * (t / 5.0) + Vec3d{0, 0, h});
  ASSERT_TRUE(top);
  EXPECT_NEAR((*top)[1], 0.0, 1e-9);
}

TEST(LookAtCamera, UpHintNeedNotBeOrthogonal) {
  const Camera a = LookAtCamera("a", {0, -10, 5}, {0, 0, 0}, {0, 0, 1}, 40, 64, 64);
  const Camera b = LookAtCamera("b", {0, -10, 5}, {0, 0, 0}, {0, 0, 7}, 40, 64, 64);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(a.cam_from_world[k], b.cam_from_world[k], 1e-15);
  EXPECT_NEAR(Row(a, 0).z, 0.0, 1e-15);  // image x stays horizontal
}

TEST(Camera, ProjectAndRayDirectionRoundTrip) {
  const Camera cam = LookAtCamera("c", {10, -4, 7}, {0, 1, 0}, {0, 0, 1}, 55.0, 800, 600);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> px(0, 800), py(0, 600), depth(0.5, 100);
  for (int i = 0; i < 1000; ++i) {
    const double u = px(rng), v = py(rng);
    const Vec3d ray = cam.RayDirection(u, v);
    EXPECT_NEAR(ray.Norm(), 1.0, 1e-12);
    const auto back = cam.Project(cam.center + ray * depth(rng));
    ASSERT_TRUE(back);
    EXPECT_NEAR((*back)[0], u, 1e-9);
    EXPECT_NEAR((*back)[1], v, 1e-9);
  }
  const Vec3d ray = cam.RayDirection(400, 300);
  EXPECT_NEAR((ray - cam.Forward()).Norm(), 0.0, 1e-12);  // the principal ray is the axis
}

TEST(Camera, PointsBehindOrOnTheCameraPlaneDoNotProject) {
  const Camera cam = Level();
  EXPECT_FALSE(cam.Project(cam.center - cam.Forward()));
  EXPECT_FALSE(cam.Project(cam.center + Row(cam, 0)));  // in the camera plane (z = 0)
  EXPECT_NEAR(cam.ToCamera(cam.center).Norm(), 0.0, 0.0);
  const Vec3d ahead = cam.ToCamera(cam.center + cam.Forward() * 2.0);
  EXPECT_NEAR((ahead - Vec3d{0, 0, 2}).Norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace terrainfo

namespace terrainfo {
namespace {

// A crop is the same projection with the image origin at the rectangle's corner, scaled.
TEST(CropCamera, ProjectsAsTheWholeImageShiftedAndScaled) {
  const Camera c = LookAtCamera("c", {3, -4, 5}, {0, 0, 0}, {0, 0, 1}, 50.0, 64, 48);
  const Camera t = CropCamera(c, 32, 12, 64, 48, 2);
  EXPECT_EQ(t.width, 64);
  EXPECT_EQ(t.height, 72);
  for (const Vec3d p : {Vec3d{0, 0, 0}, Vec3d{1, 0.5, -0.2}, Vec3d{-0.7, 1.2, 0.3}}) {
    const auto a = c.Project(p), b = t.Project(p);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR((*b)[0], ((*a)[0] - 32) * 2, 1e-9);
    EXPECT_NEAR((*b)[1], ((*a)[1] - 12) * 2, 1e-9);
  }
}

}  // namespace
}  // namespace terrainfo
