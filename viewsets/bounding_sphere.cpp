// Smallest enclosing sphere of a mesh's vertices (the frame of every generated view set,
// docs/method.md §2). CGAL stays inside this file: the public header speaks core types only.
#include <CGAL/Min_sphere_of_spheres_d.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "src/core/error.h"
#include "viewsets/viewsets.h"

namespace terrainfo {
namespace {

// Tag_true: the solver takes square roots, so centre and radius come out as plain doubles.
using Kernel = CGAL::Simple_cartesian<double>;
using Traits = CGAL::Min_sphere_of_spheres_d_traits_3<Kernel, double, CGAL::Tag_true>;
using Solver = CGAL::Min_sphere_of_spheres_d<Traits>;

constexpr size_t kSeedSamples = 1024;  // strided vertices in the first subset
constexpr size_t kBatch = 1024;        // most new support candidates added per round
constexpr double kRelTolerance =
    1e-12;  // a vertex this close outside (relative to R) counts as inside

Traits::Sphere PointSphere(const Vec3f& v) { return {Kernel::Point_3(v.x, v.y, v.z), 0.0}; }

BoundingSphere Solve(const std::vector<Traits::Sphere>& subset) {
  Solver solver(subset.begin(), subset.end());
  auto c = solver.center_cartesian_begin();
  BoundingSphere s;
  s.center.x = *c++;
  s.center.y = *c++;
  s.center.z = *c;
  s.radius = solver.radius();
  return s;
}

// First subset: a stride through the vertices plus the extremes along each axis.
std::vector<size_t> SeedIndices(const std::vector<Vec3f>& v) {
  std::vector<size_t> seeds;
  const size_t stride = std::max<size_t>(1, v.size() / kSeedSamples);
  for (size_t i = 0; i < v.size(); i += stride) seeds.push_back(i);
  auto axis_extremes = [&](auto coord) {
    auto [lo, hi] = std::minmax_element(
        v.begin(), v.end(), [&](const Vec3f& a, const Vec3f& b) { return coord(a) < coord(b); });
    seeds.push_back(static_cast<size_t>(lo - v.begin()));
    seeds.push_back(static_cast<size_t>(hi - v.begin()));
  };
  axis_extremes([](const Vec3f& p) { return p.x; });
  axis_extremes([](const Vec3f& p) { return p.y; });
  axis_extremes([](const Vec3f& p) { return p.z; });
  return seeds;
}

// Vertices outside `s` and not yet in the subset, farthest first, at most kBatch of them.
std::vector<size_t> FarthestOutside(const std::vector<Vec3f>& v, const std::vector<bool>& taken,
                                    const BoundingSphere& s) {
  const double limit = s.radius * (1.0 + kRelTolerance);
  std::vector<std::pair<double, size_t>> outside;
  for (size_t i = 0; i < v.size(); ++i) {
    const double d = (v[i].ToDouble() - s.center).Norm();
    if (d > limit && !taken[i]) outside.emplace_back(-d, i);
  }
  if (outside.size() > kBatch) {
    std::nth_element(outside.begin(), outside.begin() + kBatch, outside.end());
    outside.resize(kBatch);
  }
  std::vector<size_t> indices;
  for (const auto& [neg_d, i] : outside) indices.push_back(i);
  return indices;
}

}  // namespace

// The support points of a terrain's sphere are a handful of its vertices, so the exact sphere is
// found on a growing subset: solve, add the farthest vertices left outside, repeat until none is
// outside. The sphere of a subset that contains every vertex is the sphere of them all, and each
// round adds new vertices, so this terminates; memory stays at the subset's size, not the mesh's.
BoundingSphere SmallestEnclosingSphere(const Mesh& mesh) {
  const auto& v = mesh.vertices;
  if (v.empty()) ThrowInput("mesh", "has no vertices; expected at least one to frame the views");
  std::vector<bool> taken(v.size(), false);
  std::vector<Traits::Sphere> subset;
  std::vector<size_t> add = SeedIndices(v);
  BoundingSphere sphere;
  while (!add.empty()) {
    for (size_t i : add) {
      if (!taken[i]) subset.push_back(PointSphere(v[i]));
      taken[i] = true;
    }
    sphere = Solve(subset);
    add = FarthestOutside(v, taken, sphere);
  }
  return sphere;
}

}  // namespace terrainfo
