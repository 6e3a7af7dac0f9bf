// Orientation of an imported mesh: the consistency check across shared edges, and the repair with
// CGAL's orient_polygon_soup followed by turning each part outward (closed) or up (open).
// CGAL stays inside this file (CONVENTIONS.md: no CGAL types in public headers).
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "terrain/mesh_import_internal.h"

namespace terrainfo::mesh_import {

namespace {

// One triangle's use of an undirected edge: key = (low welded id << 32) | high welded id.
struct EdgeUse {
  uint64_t key;
  uint32_t triangle;
  bool forward;  // the triangle runs low -> high
};

std::vector<EdgeUse> EdgeUses(const std::vector<uint32_t>& weld,
                              const std::vector<std::array<uint32_t, 3>>& tris) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * tris.size());
  for (uint32_t z = 0; z < tris.size(); ++z) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = weld[tris[z][k]], b = weld[tris[z][(k + 1) % 3]];
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      uses.push_back({(uint64_t{lo} << 32) | hi, z, a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });
  return uses;
}

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t Find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void Join(uint32_t a, uint32_t b) {
    a = Find(a), b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<uint32_t> parent_;
};

// Calls f(first, count) for each run of uses of the same edge.
template <typename F>
void ForEachEdge(const std::vector<EdgeUse>& uses, F f) {
  for (size_t i = 0; i < uses.size();) {
    size_t j = i + 1;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    f(i, j - i);
    i = j;
  }
}

Vec3d AreaVector(const std::vector<Vec3d>& p, const std::array<uint32_t, 3>& t) {
  return (p[t[1]] - p[t[0]]).Cross(p[t[2]] - p[t[0]]) * 0.5;
}

// An open part faces down only when its summed area vector points clearly down: more than this
// sine of its length below the horizontal (30°). A steeper part — a cliff face, an outcrop wall
// with overhangs, scanned from the side — has no "up" to face: its summed area vector points
// sideways (a scanned overhanging cliff's: 8.5° below the horizontal), and which side is its front
// is not judged from the mesh.
constexpr double kDownSine = 0.5;

// Parts (triangles joined through two-triangle edges) and, per triangle, whether its part faces
// away: a closed part (no boundary or non-manifold edge) with negative signed volume (inward), or
// an open part whose summed area vector points clearly down (kDownSine). `sideways`, when given,
// gets per triangle whether its part is open and steeper than that (neither up nor down).
std::vector<uint8_t> FacingAway(const std::vector<Vec3d>& positions,
                                const std::vector<std::array<uint32_t, 3>>& tris,
                                const std::vector<EdgeUse>& uses, UnionFind& parts,
                                std::vector<uint8_t>* sideways = nullptr) {
  std::vector<uint8_t> open(tris.size(), 0);
  ForEachEdge(uses, [&](size_t first, size_t n) {
    if (n == 2) {
      parts.Join(uses[first].triangle, uses[first + 1].triangle);
      return;
    }
    for (size_t k = first; k < first + n; ++k) open[uses[k].triangle] = 1;
  });
  std::vector<double> volume(tris.size(), 0.0);
  std::vector<Vec3d> area_vector(tris.size(), Vec3d{0, 0, 0});
  std::vector<uint8_t> part_open(tris.size(), 0);
  for (uint32_t z = 0; z < tris.size(); ++z) {
    const uint32_t root = parts.Find(z);
    const std::array<uint32_t, 3>& t = tris[z];
    // Volume relative to one vertex of the part keeps the terms small for UTM-sized parts.
    const Vec3d o = positions[tris[root][0]];
    volume[root] += (positions[t[0]] - o).Dot((positions[t[1]] - o).Cross(positions[t[2]] - o));
    area_vector[root] = area_vector[root] + AreaVector(positions, t);
    part_open[root] |= open[z];
  }
  std::vector<uint8_t> away(tris.size(), 0);
  for (uint32_t z = 0; z < tris.size(); ++z) {
    const uint32_t root = parts.Find(z);
    const Vec3d& a = area_vector[root];
    const bool steep = part_open[root] && !(std::abs(a.z) >= kDownSine * a.Norm());
    away[z] = part_open[root] ? !steep && a.z < 0 : volume[root] < 0;
    if (sideways) (*sideways)[z] = steep;
  }
  return away;
}

// CGAL calls this for every polygon it reverses (the visitor is copied: it writes through a
// pointer).
struct FlipVisitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<uint8_t>* flips = nullptr;
  void polygon_orientation_reversed(std::size_t id) { (*flips)[id] ^= 1; }
};

}  // namespace

std::vector<uint32_t> WeldByPosition(const std::vector<Vec3d>& p) {
  std::vector<uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  auto less = [&](uint32_t a, uint32_t b) {
    if (p[a].x != p[b].x) return p[a].x < p[b].x;
    if (p[a].y != p[b].y) return p[a].y < p[b].y;
    if (p[a].z != p[b].z) return p[a].z < p[b].z;
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<uint32_t> weld(p.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const bool same = i > 0 && p[order[i]].x == p[order[i - 1]].x &&
                      p[order[i]].y == p[order[i - 1]].y && p[order[i]].z == p[order[i - 1]].z;
    weld[order[i]] = same ? weld[order[i - 1]] : order[i];
  }
  return weld;
}

OrientationReport CheckOrientation(const std::vector<Vec3d>& positions,
                                   const std::vector<uint32_t>& weld,
                                   const std::vector<std::array<uint32_t, 3>>& tris) {
  OrientationReport r;
  const std::vector<EdgeUse> uses = EdgeUses(weld, tris);
  ForEachEdge(uses, [&](size_t first, size_t n) {
    if (n == 1) {
      ++r.boundary_edges;
    } else if (n == 2) {
      ++r.shared_edges;
      r.inconsistent_edges += uses[first].forward == uses[first + 1].forward;
    } else {
      ++r.non_manifold_edges;
    }
  });
  UnionFind parts(tris.size());
  const std::vector<uint8_t> away = FacingAway(positions, tris, uses, parts);
  double up = 0, turned = 0, total = 0;
  for (uint32_t z = 0; z < tris.size(); ++z) {
    r.components += parts.Find(z) == z;
    const Vec3d a = AreaVector(positions, tris[z]);
    const double area = a.Norm();
    total += area;
    if (a.z > 0) up += area;
    if (away[z]) turned += area;
  }
  r.up_area_fraction = total > 0 ? up / total : 0.0;
  r.facing_away_fraction = total > 0 ? turned / total : 0.0;
  return r;
}

std::vector<uint8_t> RepairOrientation(const std::vector<Vec3d>& positions,
                                       const std::vector<uint32_t>& weld,
                                       const std::vector<std::array<uint32_t, 3>>& tris) {
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  namespace PMP = CGAL::Polygon_mesh_processing;
  // The soup: one point per distinct position (weld ids renumbered densely).
  std::vector<uint32_t> dense(weld.size(), ImportedMesh::kNone);
  std::vector<Point> points;
  for (size_t i = 0; i < weld.size(); ++i) {
    if (weld[i] != i) continue;
    dense[i] = static_cast<uint32_t>(points.size());
    points.emplace_back(positions[i].x, positions[i].y, positions[i].z);
  }
  std::vector<std::array<std::size_t, 3>> soup(tris.size());
  for (size_t z = 0; z < tris.size(); ++z) {
    for (int k = 0; k < 3; ++k) soup[z][k] = dense[weld[tris[z][k]]];
  }
  std::vector<uint8_t> flips(tris.size(), 0);
  FlipVisitor visitor;
  visitor.flips = &flips;
  PMP::orient_polygon_soup(points, soup, CGAL::parameters::visitor(visitor));

  // Now each part is consistent but its side is arbitrary: turn closed parts outward (positive
  // signed volume) and open ones up (positive z of the summed area vector); an open part too
  // steep to have an up (kDownSine) keeps the side most of its area had in the input.
  std::vector<std::array<uint32_t, 3>> oriented = tris;
  for (size_t z = 0; z < tris.size(); ++z) {
    if (flips[z]) std::swap(oriented[z][1], oriented[z][2]);
  }
  const std::vector<EdgeUse> uses = EdgeUses(weld, oriented);
  UnionFind parts(tris.size());
  std::vector<uint8_t> sideways(tris.size(), 0);
  const std::vector<uint8_t> away = FacingAway(positions, oriented, uses, parts, &sideways);
  std::vector<double> flipped_area(tris.size(), 0.0), part_area(tris.size(), 0.0);
  for (size_t z = 0; z < tris.size(); ++z) {
    if (!sideways[z]) continue;
    const double area = AreaVector(positions, tris[z]).Norm();
    part_area[parts.Find(uint32_t(z))] += area;
    if (flips[z]) flipped_area[parts.Find(uint32_t(z))] += area;
  }
  for (size_t z = 0; z < tris.size(); ++z) {
    const uint32_t root = parts.Find(uint32_t(z));
    const bool turn = sideways[z] ? flipped_area[root] > 0.5 * part_area[root] : away[z] != 0;
    flips[z] ^= turn;
  }
  return flips;
}

}  // namespace terrainfo::mesh_import
