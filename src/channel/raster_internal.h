#pragma once
// Internals the rasterizer's files share (rasterizer.cpp, centre_snapper.cpp, analytic_areas.cpp,
// analytic_avx512.cpp): the fixed-point screen space, vertex snapping, the orientation and cull
// test and the tie rule. Not part of the public interface (rasterizer.h).
#include <cmath>
#include <cstdint>
#include <utility>

#include "src/channel/rasterizer.h"
#include "src/core/camera.h"
#include "src/core/geometry.h"

namespace terrainfo::raster {

constexpr int kSubBits = 8;  // fixed point: 1/256 pixel
constexpr int64_t kSub = int64_t{1} << kSubBits;
constexpr double kGuardPx = double(1 << 21);  // keeps every edge product below 2^62
constexpr uint32_t kBehind = 1, kOutside = 2;

// Round to nearest without a libm call (lrint is not inlined unless errno handling is disabled);
// |v| < 2^30 here. Halves round up; any consistent rule will do for snapping.
inline int32_t RoundToInt(double v) {
  const double f = v + 0.5;
  int32_t i = static_cast<int32_t>(f);
  return i - (f < i);
}

// Tie rule for a pixel centre exactly on edge a→b: antisymmetric in the edge direction, so the two
// triangles sharing an edge (which traverse it in opposite directions) never both take the pixel.
template <typename T>
inline bool OwnsTies(T dx, T dy) {
  return dy > 0 || (dy == 0 && dx < 0);
}

// Signed doubled area; with x right and y down, a triangle whose counter-clockwise side faces the
// camera has negative area. Returns false when the triangle is degenerate or culled; otherwise
// reorders it to positive area.
template <typename T>
inline bool Orient(T (&x)[3], T (&y)[3], double (&iz)[3], CullMode cull, T& area) {
  area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  if (area == 0) return false;
  if (area > 0 && cull == CullMode::kBack) return false;
  if (area < 0) {
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
    std::swap(iz[1], iz[2]);
    area = -area;
  }
  return true;
}

// A vertex in fixed-point screen space, as every drawing path and CentreSnapper see it.
struct SnappedVertex {
  int32_t x, y;  // 1/256 pixel units; 0 when flagged
  float inv_z;
  uint32_t flags;  // kBehind, kOutside
};

[[gnu::always_inline]] inline SnappedVertex SnapVertex(const Camera& cam, const Vec3f& v,
                                                       double near) {
  const auto& r = cam.cam_from_world;
  const double dx = v.x - cam.center.x, dy = v.y - cam.center.y, dz = v.z - cam.center.z;
  const double x = r[0] * dx + r[1] * dy + r[2] * dz;
  const double y = r[3] * dx + r[4] * dy + r[5] * dz;
  const double z = r[6] * dx + r[7] * dy + r[8] * dz;
  if (!(z >= near)) return {0, 0, 0.0f, kBehind};
  const double iz = 1.0 / z;
  const double sx = cam.fx * x * iz + cam.cx, sy = cam.fy * y * iz + cam.cy;
  if (!(std::fabs(sx) < kGuardPx && std::fabs(sy) < kGuardPx)) {
    return {0, 0, static_cast<float>(iz), kOutside};
  }
  return {RoundToInt(sx * kSub), RoundToInt(sy * kSub), static_cast<float>(iz), 0};
}

}  // namespace terrainfo::raster
