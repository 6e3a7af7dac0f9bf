#include "viewsets/raycast.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace terrainfo {
namespace {
constexpr uint32_t kLeafSize = 4;
constexpr int kMaxDepth = 60;

double Axis(const Vec3d& v, int a) { return a == 0 ? v.x : a == 1 ? v.y : v.z; }
}  // namespace

RayCaster::RayCaster(const Mesh& mesh) {
  tris_.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].ToDouble(), b = mesh.vertices[t[1]].ToDouble(),
                c = mesh.vertices[t[2]].ToDouble();
    tris_.push_back({a, b - a, c - a});
  }
  order_.resize(tris_.size());
  for (uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
  if (!tris_.empty()) {
    nodes_.reserve(2 * tris_.size() / kLeafSize + 1);
    Build(0, static_cast<uint32_t>(tris_.size()), 0);
  }
}

uint32_t RayCaster::Build(uint32_t begin, uint32_t end, int depth) {
  const uint32_t index = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({});
  Node n{};
  for (int a = 0; a < 3; ++a) {
    n.lo[a] = std::numeric_limits<double>::infinity();
    n.hi[a] = -n.lo[a];
  }
  for (uint32_t i = begin; i < end; ++i) {
    const Tri& t = tris_[order_[i]];
    for (const Vec3d& p : {t.a, t.a + t.e1, t.a + t.e2}) {
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], Axis(p, a));
        n.hi[a] = std::max(n.hi[a], Axis(p, a));
      }
    }
  }
  if (end - begin <= kLeafSize || depth >= kMaxDepth) {
    n.first = begin;
    n.count = end - begin;
    nodes_[index] = n;
    return index;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (n.hi[a] - n.lo[a] > n.hi[axis] - n.lo[axis]) axis = a;
  }
  const uint32_t mid = begin + (end - begin) / 2;
  const auto centroid = [&](uint32_t k) {
    const Tri& t = tris_[k];
    return 3 * Axis(t.a, axis) + Axis(t.e1, axis) + Axis(t.e2, axis);
  };
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](uint32_t p, uint32_t q) { return centroid(p) < centroid(q); });
  Build(begin, mid, depth + 1);  // left child is index + 1
  n.first = Build(mid, end, depth + 1);
  n.count = 0;
  nodes_[index] = n;
  return index;
}

std::optional<RayHit> RayCaster::Cast(const Vec3d& o, const Vec3d& d, double t_min) const {
  if (nodes_.empty()) return std::nullopt;
  const double inv[3] = {1.0 / d.x, 1.0 / d.y, 1.0 / d.z};
  const double org[3] = {o.x, o.y, o.z};
  std::optional<RayHit> best;
  double t_best = std::numeric_limits<double>::infinity();
  uint32_t stack[2 * kMaxDepth + 8];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    double t0 = t_min, t1 = t_best;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      double ta = (n.lo[a] - org[a]) * inv[a], tb = (n.hi[a] - org[a]) * inv[a];
      if (std::isnan(ta) || std::isnan(tb)) {  // parallel ray on a slab face
        if (org[a] < n.lo[a] || org[a] > n.hi[a]) miss = true;
        continue;
      }
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (miss) continue;
    if (n.count == 0) {
      stack[top++] = n.first;
      stack[top++] = static_cast<uint32_t>(&n - nodes_.data()) + 1;
      continue;
    }
    for (uint32_t i = n.first; i < n.first + n.count; ++i) {
      const Tri& tri = tris_[order_[i]];
      const Vec3d p = d.Cross(tri.e2);
      const double det = tri.e1.Dot(p);
      if (det == 0 || !std::isfinite(det)) continue;
      const double inv_det = 1.0 / det;
      const Vec3d s = o - tri.a;
      const double u = s.Dot(p) * inv_det;
      if (u < 0 || u > 1) continue;
      const Vec3d q = s.Cross(tri.e1);
      const double v = d.Dot(q) * inv_det;
      if (v < 0 || u + v > 1) continue;
      const double t = tri.e2.Dot(q) * inv_det;
      if (t > t_min && t < t_best) {
        t_best = t;
        // Front side: the ray runs against the normal e1 × e2 (counter-clockwise seen from it).
        best = RayHit{t, order_[i], tri.e1.Cross(tri.e2).Dot(d) < 0};
      }
    }
  }
  return best;
}

}  // namespace terrainfo
