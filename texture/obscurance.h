#pragma once
// Obscurances (docs/method.md §8): the ambient-occlusion-like baseline users know, per triangle.
//
// W(z) = (1/π) ∫ ρ(d) cos θ dω over the front hemisphere of triangle z, ρ(d) = √(d/d_max) for a hit
// at distance d < d_max, else 1 (also when no hit). Monte Carlo: `rays` cosine-weighted rays, each
// from its own uniformly distributed point of the triangle, so W(z) is the mean of ρ; the ray
// starts a hair above the surface (1e-6 of the bounding radius) so the triangle never hits itself.
// 0 = fully occluded, 1 = open. The random numbers of triangle z depend only on (seed, z): the
// result is identical for every thread count. Ray casting is injected (a BVH, an Embree backend).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

struct ObscuranceOptions {
  int rays = 64;                        // rays per triangle, 1 to 65536
  double max_distance_fraction = 0.25;  // d_max as a fraction of the bounding radius, > 0
  double max_distance_m = 0;            // d_max in metres; 0 = use the fraction
  int threads = 0;                      // 0 = all hardware threads
  uint64_t seed = 1;                    // random stream
  void Check() const;                   // FieldError naming the wrong field
};

// Distance to the nearest hit along origin + t·direction (unit direction), t in (0, t_max];
// nullopt when nothing is hit within t_max. Called from several threads at once.
using RayDistance =
    std::function<std::optional<double>(const Vec3d& origin, const Vec3d& direction, double t_max)>;

struct ObscuranceResult {
  std::vector<double> obscurance;  // W per triangle, in [0, 1]
  double max_distance_m = 0;       // d_max used
  uint64_t rays_cast = 0;
};

ObscuranceResult ComputeObscurance(const Mesh& mesh, const ObscuranceOptions& options,
                                   const RayDistance& cast);

}  // namespace terrainfo
