#include "texture/hillshade.h"

#include <algorithm>
#include <cmath>

namespace terrainfo {

std::vector<double> Hillshade(const Mesh& mesh, const DemGrid& grid, std::vector<uint8_t>& valid) {
  const size_t n = grid.first_triangle.size();
  std::vector<double> shade(n, 0.0);
  valid.assign(n, 0);
  const double lx = -0.5, ly = 0.5, lz = std::sqrt(0.5);
  for (size_t k = 0; k < n; ++k) {
    const uint32_t z = grid.first_triangle[k];
    if (z == DemGrid::kNoCell) continue;
    const auto& t = mesh.triangles[z];
    const Vec3d a = mesh.vertices[t[0]].ToDouble(), b = mesh.vertices[t[1]].ToDouble(),
                c = mesh.vertices[t[2]].ToDouble();
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y,
                 vz = c.z - a.z;
    double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len <= 0) continue;
    if (nz < 0) nx = -nx, ny = -ny, nz = -nz;
    shade[k] = std::clamp((nx * lx + ny * ly + nz * lz) / len, 0.0, 1.0);
    valid[k] = 1;
  }
  return shade;
}

}  // namespace terrainfo
