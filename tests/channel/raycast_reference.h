#pragma once
// Test oracle: the item buffer by brute-force ray casting — for every pixel centre, the nearest
// triangle hit (Möller–Trumbore in double) with the same culling and near-plane rules. A pixel
// centre on an edge shared by two triangles legitimately belongs to either: `alternate` holds the
// second triangle hit at the same distance (within rounding), kEmpty when there is none.
#include <cmath>
#include <cstdint>
#include <vector>

#include "src/channel/rasterizer.h"
#include "src/core/camera.h"
#include "src/core/mesh.h"

namespace terrainfo::test {

struct RayCast {
  std::vector<uint32_t> items, alternate;
};

inline RayCast RayCastItems(const Mesh& mesh, const Camera& cam, CullMode cull, double near_m) {
  constexpr double kEps = 1e-9;  // barycentric slack: rounding only, far below the 1/256-px snap
  RayCast out;
  out.items.assign(static_cast<size_t>(cam.width) * cam.height, ItemBuffer::kEmpty);
  out.alternate = out.items;
  const Vec3d forward = cam.Forward();
  for (int j = 0; j < cam.height; ++j) {
    for (int i = 0; i < cam.width; ++i) {
      const Vec3d d = cam.RayDirection(i + 0.5, j + 0.5);
      const double cos_axis = d.Dot(forward);
      double best_t = INFINITY;
      uint32_t best = ItemBuffer::kEmpty, alt = ItemBuffer::kEmpty;
      for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
        const Vec3d p0 = mesh.vertices[mesh.triangles[t][0]].ToDouble();
        const Vec3d e1 = mesh.vertices[mesh.triangles[t][1]].ToDouble() - p0;
        const Vec3d e2 = mesh.vertices[mesh.triangles[t][2]].ToDouble() - p0;
        if (cull == CullMode::kBack && e1.Cross(e2).Dot(d) >= 0) continue;  // back face
        const Vec3d pv = d.Cross(e2);
        const double det = e1.Dot(pv);
        if (det == 0) continue;
        const Vec3d tv = cam.center - p0;
        const double u = tv.Dot(pv) / det;
        if (u < -kEps || u > 1 + kEps) continue;
        const Vec3d qv = tv.Cross(e1);
        const double v = d.Dot(qv) / det;
        if (v < -kEps || u + v > 1 + kEps) continue;
        const double dist = e2.Dot(qv) / det;
        if (dist * cos_axis < near_m) continue;  // in front of the near plane only
        if (std::fabs(dist - best_t) <= 1e-9 * dist) {
          alt = t;
        } else if (dist < best_t) {
          best_t = dist, best = t, alt = ItemBuffer::kEmpty;
        }
      }
      out.items[static_cast<size_t>(j) * cam.width + i] = best;
      out.alternate[static_cast<size_t>(j) * cam.width + i] = alt;
    }
  }
  return out;
}

}  // namespace terrainfo::test
