#include "src/report/decimate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>

#include "src/core/error.h"

namespace terrainfo {

void DecimateOptions::Check() const {
  if (max_triangles == 0) throw InputError("DecimateOptions::max_triangles: must be > 0");
}

namespace {

double TriangleArea(const Mesh& m, const std::array<uint32_t, 3>& t) {
  const Vec3f& a = m.vertices[t[0]];
  const Vec3f& b = m.vertices[t[1]];
  const Vec3f& c = m.vertices[t[2]];
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
  return 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
}

// Cell id of every vertex on a grid of cell size h anchored at the bounding box's minimum corner;
// ids are renumbered densely in order of first appearance (deterministic).
std::vector<uint32_t> ClusterIds(const Mesh& m, double h, uint32_t& clusters) {
  Vec3f lo = m.vertices[0];
  for (const Vec3f& v : m.vertices) {
    lo.x = std::min(lo.x, v.x);
    lo.y = std::min(lo.y, v.y);
    lo.z = std::min(lo.z, v.z);
  }
  std::unordered_map<uint64_t, uint32_t> dense;
  std::vector<uint32_t> ids(m.vertices.size());
  for (size_t k = 0; k < m.vertices.size(); ++k) {
    const Vec3f& v = m.vertices[k];
    const auto cell = [h](double x) { return static_cast<uint64_t>(std::floor(x / h)) & 0x1FFFFF; };
    const uint64_t key = cell(v.x - lo.x) | cell(v.y - lo.y) << 21 | cell(v.z - lo.z) << 42;
    ids[k] = dense.emplace(key, static_cast<uint32_t>(dense.size())).first->second;
  }
  clusters = static_cast<uint32_t>(dense.size());
  return ids;
}

struct Accum {
  double area = 0;
  std::vector<double> sum, weight;
};

DecimateResult Cluster(const Mesh& m, const std::vector<std::vector<double>>& fields, double h) {
  uint32_t clusters = 0;
  const std::vector<uint32_t> ids = ClusterIds(m, h, clusters);
  DecimateResult r;
  r.decimated = true;
  r.cell_size_m = h;
  r.mesh.frame = m.frame;
  std::vector<std::array<double, 4>> centre(clusters, {0, 0, 0, 0});
  for (size_t k = 0; k < m.vertices.size(); ++k) {
    auto& c = centre[ids[k]];
    c[0] += m.vertices[k].x, c[1] += m.vertices[k].y, c[2] += m.vertices[k].z, c[3] += 1;
  }
  r.mesh.vertices.resize(clusters);
  for (uint32_t c = 0; c < clusters; ++c) {
    const double n = std::max(centre[c][3], 1.0);
    r.mesh.vertices[c] =
        Vec3f{static_cast<float>(centre[c][0] / n), static_cast<float>(centre[c][1] / n),
              static_cast<float>(centre[c][2] / n)};
  }
  // Merge triangles joining the same three cells (same corner cycle); keep first-seen order.
  std::map<std::array<uint32_t, 3>, size_t> index;
  std::vector<Accum> acc;
  for (size_t z = 0; z < m.triangles.size(); ++z) {
    const auto& t = m.triangles[z];
    std::array<uint32_t, 3> c{ids[t[0]], ids[t[1]], ids[t[2]]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    auto [it, fresh] = index.emplace(c, acc.size());
    if (fresh) {
      r.mesh.triangles.push_back(c);
      acc.push_back(
          {0, std::vector<double>(fields.size(), 0), std::vector<double>(fields.size(), 0)});
    }
    Accum& a = acc[it->second];
    const double w = std::max(TriangleArea(m, t), 1e-30);
    for (size_t f = 0; f < fields.size(); ++f) {
      if (std::isfinite(fields[f][z])) a.sum[f] += w * fields[f][z], a.weight[f] += w;
    }
  }
  r.face_fields.assign(fields.size(), std::vector<double>(acc.size()));
  for (size_t f = 0; f < fields.size(); ++f) {
    for (size_t k = 0; k < acc.size(); ++k) {
      r.face_fields[f][k] = acc[k].weight[f] > 0 ? acc[k].sum[f] / acc[k].weight[f]
                                                 : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return r;
}

}  // namespace

DecimateResult DecimateForViewer(const Mesh& mesh,
                                 const std::vector<std::vector<double>>& face_fields,
                                 const DecimateOptions& options) {
  options.Check();
  for (size_t f = 0; f < face_fields.size(); ++f) {
    if (face_fields[f].size() != mesh.NumTriangles()) {
      throw InputError("DecimateForViewer: field " + std::to_string(f) + " has " +
                       std::to_string(face_fields[f].size()) + " values for " +
                       std::to_string(mesh.NumTriangles()) + " triangles");
    }
  }
  if (mesh.NumTriangles() <= options.max_triangles) {
    return {mesh, face_fields, false, 0};
  }
  double area = 0;
  for (const auto& t : mesh.triangles) area += TriangleArea(mesh, t);
  double h = std::sqrt(std::max(area, 1e-12) / (static_cast<double>(options.max_triangles) / 2));
  for (;;) {
    DecimateResult r = Cluster(mesh, face_fields, h);
    if (r.mesh.NumTriangles() <= options.max_triangles) return r;
    h *= 1.1;
  }
}

}  // namespace terrainfo
