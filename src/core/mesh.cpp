#include <cmath>
#include <limits>
#include <stdexcept>

#include "src/core/mesh.h"

namespace terrainfo {

std::vector<double> VertexValues(const Mesh& mesh, const std::vector<double>& per_triangle) {
  if (per_triangle.size() != mesh.NumTriangles()) {
    throw std::invalid_argument("VertexValues: one value per triangle expected");
  }
  std::vector<double> sum(mesh.NumVertices(), 0.0), weight(mesh.NumVertices(), 0.0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double value = per_triangle[t];
    if (!std::isfinite(value)) continue;
    const auto& tri = mesh.triangles[t];
    const Vec3d a = mesh.vertices[tri[0]].ToDouble();
    const double area =
        0.5 *
        (mesh.vertices[tri[1]].ToDouble() - a).Cross(mesh.vertices[tri[2]].ToDouble() - a).Norm();
    for (uint32_t v : tri) {
      sum[v] += area * value;
      weight[v] += area;
    }
  }
  for (size_t v = 0; v < sum.size(); ++v) {
    sum[v] = weight[v] > 0 ? sum[v] / weight[v] : std::numeric_limits<double>::quiet_NaN();
  }
  return sum;
}

Mesh SubMesh(const Mesh& mesh, const std::vector<uint8_t>& keep, std::vector<size_t>& kept) {
  constexpr uint32_t kNone = 0xFFFFFFFFu;
  Mesh sub;
  sub.frame = mesh.frame;
  std::vector<uint32_t> remap(mesh.NumVertices(), kNone);
  for (size_t z = 0; z < mesh.NumTriangles(); ++z) {
    if (!keep[z]) continue;
    std::array<uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      uint32_t& r = remap[mesh.triangles[z][k]];
      if (r == kNone) {
        r = static_cast<uint32_t>(sub.vertices.size());
        sub.vertices.push_back(mesh.vertices[mesh.triangles[z][k]]);
      }
      t[k] = r;
    }
    sub.triangles.push_back(t);
    kept.push_back(z);
  }
  return sub;
}

}  // namespace terrainfo
