#pragma once
// Ray casting against a mesh (bounding-volume hierarchy, median splits; Möller–Trumbore in
// double), for footprints and for screening cameras inside or below the terrain. Built once,
// queried from any thread.
#include <cstdint>
#include <optional>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

struct RayHit {
  double t = 0;  // distance along the (unit) direction, metres
  uint32_t triangle = 0;
  bool front = false;  // the ray meets the triangle's front (counter-clockwise) side
};

class RayCaster {
 public:
  explicit RayCaster(const Mesh& mesh);
  // Nearest hit with t > t_min along origin + t·direction (direction need not be unit; t is then
  // in its units), either side of a triangle.
  std::optional<RayHit> Cast(const Vec3d& origin, const Vec3d& direction, double t_min = 0) const;
  size_t NumTriangles() const { return tris_.size(); }

 private:
  struct Node {
    double lo[3], hi[3];
    uint32_t first, count;  // leaf: triangle range in order_; inner: count = 0, first = right child
  };
  struct Tri {
    Vec3d a, e1, e2;
  };
  uint32_t Build(uint32_t begin, uint32_t end, int depth);

  std::vector<Tri> tris_;
  std::vector<uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace terrainfo
