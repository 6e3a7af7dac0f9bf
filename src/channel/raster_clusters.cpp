// The rasterizer's clusters (rasterizer.h): consecutive triangles in groups of kClusterSize, each
// with a bounding sphere and a normal cone, and the test that lets a view skip a whole group —
// outside the view pyramid, behind the near plane or, with CullMode::kBack, facing away.
#include <algorithm>
#include <array>
#include <cmath>

#include "src/channel/rasterizer.h"

namespace terrainfo {

void Rasterizer::BuildClusters() {
  const auto& tris = mesh_.triangles;
  const auto& verts = mesh_.vertices;
  const size_t count = (tris.size() + kClusterSize - 1) / kClusterSize;
  clusters_.resize(count);
  for (size_t c = 0; c < count; ++c) {
    const size_t first = c * kClusterSize, last = std::min(tris.size(), first + kClusterSize);
    Cluster& cl = clusters_[c];
    // Bounding sphere: the box centre and the farthest corner from it.
    Vec3d lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    Vec3d axis{0, 0, 0};
    std::array<Vec3d, kClusterSize> normals;  // unit normals; zero for degenerate triangles
    for (size_t t = first; t < last; ++t) {
      Vec3d p[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = verts[tris[t][k]].ToDouble();
        lo = {std::min(lo.x, p[k].x), std::min(lo.y, p[k].y), std::min(lo.z, p[k].z)};
        hi = {std::max(hi.x, p[k].x), std::max(hi.y, p[k].y), std::max(hi.z, p[k].z)};
      }
      const Vec3d n = (p[1] - p[0]).Cross(p[2] - p[0]);
      const double len = n.Norm();
      normals[t - first] = len > 0 ? n * (1.0 / len) : Vec3d{0, 0, 0};
      axis = axis + normals[t - first];
    }
    cl.center = (lo + hi) * 0.5;
    double r2 = 0;
    for (size_t t = first; t < last; ++t) {
      for (int k = 0; k < 3; ++k) {
        const Vec3d d = verts[tris[t][k]].ToDouble() - cl.center;
        r2 = std::max(r2, d.Dot(d));
      }
    }
    cl.radius = std::sqrt(r2) * (1 + 1e-9) + 1e-9;
    // Normal cone: the mean unit normal and the largest angle of any triangle's normal to it. A
    // degenerate triangle (no normal) is never drawn and does not widen the cone.
    cl.cos_cone = -2;  // no cone: never culled as a whole for facing away
    const double axis_len = axis.Norm();
    if (axis_len > 0) {
      cl.axis = axis * (1.0 / axis_len);
      double cos_min = 1;
      for (size_t t = first; t < last; ++t) {
        const Vec3d& n = normals[t - first];
        if (n.Dot(n) > 0) cos_min = std::min(cos_min, n.Dot(cl.axis));
      }
      if (cos_min > 0) cl.cos_cone = cos_min;  // cones of 90° or more cannot face away as a whole
    }
  }
}

uint32_t Rasterizer::ClusterEnd(uint32_t c) const {
  return static_cast<uint32_t>(
      std::min<size_t>(mesh_.triangles.size(), size_t{c} * kClusterSize + kClusterSize));
}

bool Rasterizer::ClusterHidden(const Cluster& cl, const Camera& cam) const {
  // Entirely behind the near plane or outside one side of the view pyramid (planes through the
  // centre of projection and the image edges u = 0, u = W, v = 0, v = H): no triangle of it can
  // reach a pixel centre.
  const Vec3d c = cam.ToCamera(cl.center);
  const double r = cl.radius * (1 + 1e-6) + 1e-6;
  if (c.z + r < options_.near_m) return true;
  const double w = cam.width, h = cam.height;
  if ((cam.fx * c.x + cam.cx * c.z) < -r * std::hypot(cam.fx, cam.cx)) return true;
  if ((-cam.fx * c.x + (w - cam.cx) * c.z) < -r * std::hypot(cam.fx, w - cam.cx)) return true;
  if ((cam.fy * c.y + cam.cy * c.z) < -r * std::hypot(cam.fy, cam.cy)) return true;
  if ((-cam.fy * c.y + (h - cam.cy) * c.z) < -r * std::hypot(cam.fy, h - cam.cy)) return true;
  if (options_.cull != CullMode::kBack || cl.cos_cone <= -1) return false;
  // Facing away as a whole: every triangle's normal n lies within the cone (axis a, half-angle
  // θ), every point p within the sphere, and dot(n, p − C) >= |d|·cos(φ + θ) − r with d the
  // centre's offset from the camera C and φ its angle to a. Culled only with a margin of 1 % of
  // |d| (0.6°), so that no triangle the rasterizer would still see front-on after snapping its
  // vertices is dropped.
  const Vec3d d = cl.center - cam.center;
  const double dist = d.Norm();
  if (!(dist > r)) return false;
  const double cos_phi = std::clamp(d.Dot(cl.axis) / dist, -1.0, 1.0);
  const double sin_phi = std::sqrt(std::max(0.0, 1 - cos_phi * cos_phi));
  const double sin_cone = std::sqrt(std::max(0.0, 1 - cl.cos_cone * cl.cos_cone));
  const double cos_sum = cos_phi * cl.cos_cone - sin_phi * sin_cone;
  return cos_phi > 0 && cos_sum * dist - r > 0.01 * dist;
}

}  // namespace terrainfo
