// Monte-Carlo obscurances per triangle (texture/obscurance.h, docs/method.md §8).
#include "texture/obscurance.h"
#include "src/core/tasks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "src/core/error.h"
#include "src/core/parallel_for.h"
#include "src/core/random.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

Vec3d ToD(const Vec3f& v) { return v.ToDouble(); }

double BoundingRadius(const Mesh& mesh) {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3f& v : mesh.vertices) {
    lo = {std::min(lo.x, double(v.x)), std::min(lo.y, double(v.y)), std::min(lo.z, double(v.z))};
    hi = {std::max(hi.x, double(v.x)), std::max(hi.y, double(v.y)), std::max(hi.z, double(v.z))};
  }
  const Vec3d d = hi - lo;
  return 0.5 * std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

double TriangleObscurance(const Mesh& mesh, size_t z, const ObscuranceOptions& o, double d_max,
                          double lift, const RayDistance& cast) {
  const auto& t = mesh.triangles[z];
  const Vec3d a = ToD(mesh.vertices[t[0]]), b = ToD(mesh.vertices[t[1]]),
              c = ToD(mesh.vertices[t[2]]);
  const Vec3d e1 = b - a, e2 = c - a;
  Vec3d n = e1.Cross(e2);
  const double len = n.Norm();
  if (!(len > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  n = n * (1.0 / len);
  // Orthonormal tangent frame (Duff et al. 2017, branchless).
  const double s = std::copysign(1.0, n.z), k = -1.0 / (s + n.z), m = n.x * n.y * k;
  const Vec3d tx{1.0 + s * n.x * n.x * k, s * m, -s * n.x}, ty{m, s + n.y * n.y * k, -n.y};
  SplitMix rng{o.seed * 0x100000001B3ull ^ (static_cast<uint64_t>(z) + 1) * 0xD6E8FEB86659FD93ull};
  double sum = 0;
  for (int r = 0; r < o.rays; ++r) {
    double u = rng.Uniform(), v = rng.Uniform();
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    const Vec3d p = a + e1 * u + e2 * v + n * lift;
    const double r1 = rng.Uniform(), r2 = rng.Uniform();
    const double phi = 2.0 * std::numbers::pi * r1, sin_t = std::sqrt(r2),
                 cos_t = std::sqrt(1.0 - r2);
    const Vec3d dir = tx * (sin_t * std::cos(phi)) + ty * (sin_t * std::sin(phi)) + n * cos_t;
    const std::optional<double> d = cast(p, dir, d_max);
    sum += d && *d < d_max ? std::sqrt(std::max(0.0, *d) / d_max) : 1.0;
  }
  return sum / o.rays;
}

}  // namespace

void ObscuranceOptions::Check() const {
  if (rays < 1 || rays > 65536) {
    throw FieldError("rays", std::to_string(rays), "expected 1 to 65536 rays per triangle");
  }
  if (!(max_distance_fraction > 0.0) || !std::isfinite(max_distance_fraction)) {
    throw FieldError("max_distance_fraction", FormatDouble(max_distance_fraction),
                     "expected a positive fraction of the bounding radius, e.g. 0.25");
  }
  if (!(max_distance_m >= 0.0) || !std::isfinite(max_distance_m)) {
    ThrowInput("obscurance max distance " + FormatDouble(max_distance_m), "expected metres >= 0");
  }
  if (threads < 0 || threads > 1024) {
    throw FieldError("threads", std::to_string(threads), "expected 0 (all) to 1024");
  }
}

ObscuranceResult ComputeObscurance(const Mesh& mesh, const ObscuranceOptions& o,
                                   const RayDistance& cast) {
  o.Check();
  ObscuranceResult r;
  const double radius = BoundingRadius(mesh);
  r.max_distance_m = o.max_distance_m > 0 ? o.max_distance_m : o.max_distance_fraction * radius;
  const double lift = 1e-6 * std::max(radius, 1e-9);
  const size_t n = mesh.NumTriangles();
  r.obscurance.assign(n, 0.0);
  constexpr size_t kChunk = 256;
  ParallelFor((n + kChunk - 1) / kChunk, ResolveThreads(o.threads), [&](size_t chunk) {
    for (size_t z = chunk * kChunk; z < std::min(n, (chunk + 1) * kChunk); ++z) {
      r.obscurance[z] = TriangleObscurance(mesh, z, o, r.max_distance_m, lift, cast);
    }
  });
  r.rays_cast = static_cast<uint64_t>(n) * static_cast<uint64_t>(o.rays);
  return r;
}

}  // namespace terrainfo
