#include "src/core/camera.h"

#include <cmath>
#include <numbers>

namespace terrainfo {

Vec3d Camera::ToCamera(const Vec3d& w) const {
  const Vec3d d = w - center;
  const auto& r = cam_from_world;
  return {r[0] * d.x + r[1] * d.y + r[2] * d.z, r[3] * d.x + r[4] * d.y + r[5] * d.z,
          r[6] * d.x + r[7] * d.y + r[8] * d.z};
}

std::optional<std::array<double, 2>> Camera::Project(const Vec3d& world) const {
  const Vec3d c = ToCamera(world);
  if (!(c.z > 0)) return std::nullopt;
  return std::array<double, 2>{fx * c.x / c.z + cx, fy * c.y / c.z + cy};
}

std::array<double, 2> Distort(const Distortion& d, double x, double y) {
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x),
          y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y};
}

std::optional<std::array<double, 2>> Camera::ProjectDistorted(const Vec3d& world) const {
  const Vec3d c = ToCamera(world);
  if (!(c.z > 0)) return std::nullopt;
  const auto [x, y] = Distort(distortion, c.x / c.z, c.y / c.z);
  return std::array<double, 2>{fx * x + cx, fy * y + cy};
}

Vec3d Camera::RayDirection(double u, double v) const {
  const Vec3d c{(u - cx) / fx, (v - cy) / fy, 1.0};
  const auto& r = cam_from_world;  // world = Rᵀ·c
  return Vec3d{r[0] * c.x + r[3] * c.y + r[6] * c.z, r[1] * c.x + r[4] * c.y + r[7] * c.z,
               r[2] * c.x + r[5] * c.y + r[8] * c.z}
      .Normalized();
}

Vec3d Camera::Forward() const { return {cam_from_world[6], cam_from_world[7], cam_from_world[8]}; }

Camera LookAtCamera(const std::string& name, const Vec3d& eye, const Vec3d& target,
                    const Vec3d& up_hint, double fov_deg, int width_px, int height_px) {
  const Vec3d forward = (target - eye).Normalized();
  // Image up = up_hint projected onto the image plane; camera y points down, so y = −up.
  const Vec3d up = (up_hint - forward * up_hint.Dot(forward)).Normalized();
  const Vec3d down = up * -1.0;
  const Vec3d right = down.Cross(forward);  // x = y × z for a right-handed camera frame
  Camera cam;
  cam.name = name;
  cam.center = eye;
  cam.cam_from_world = {right.x, right.y,   right.z,   down.x,   down.y,
                        down.z,  forward.x, forward.y, forward.z};
  cam.width = width_px;
  cam.height = height_px;
  const double half = fov_deg * std::numbers::pi / 360.0;
  cam.fy = 0.5 * height_px / std::tan(half);
  cam.fx = cam.fy;
  cam.cx = 0.5 * width_px;
  cam.cy = 0.5 * height_px;
  return cam;
}

Camera CropCamera(const Camera& c, int x0, int y0, int x1, int y1, int scale) {
  Camera t = c;
  t.fx = c.fx * scale;
  t.fy = c.fy * scale;
  t.cx = (c.cx - x0) * scale;
  t.cy = (c.cy - y0) * scale;
  t.width = (x1 - x0) * scale;
  t.height = (y1 - y0) * scale;
  return t;
}

}  // namespace terrainfo
