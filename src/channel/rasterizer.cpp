#include "channel/rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#if defined(__x86_64__) && defined(__GNUC__)
#define TERRAINFO_X86_VECTOR 1
#include <immintrin.h>
#else
#define TERRAINFO_X86_VECTOR 0
#endif

#include "channel/area_code.h"
#include "core/error.h"
#include "core/text.h"

namespace terrainfo {

namespace {

constexpr int kSubBits = 8;  // fixed point: 1/256 pixel
constexpr int64_t kSub = int64_t{1} << kSubBits;
constexpr double kGuardPx = double(1 << 21);  // keeps every edge product below 2^62
constexpr uint32_t kBehind = 1, kOutside = 2;

// Smallest pixel index whose centre (i·256 + 128) is >= v, and largest whose centre is <= v.
// C++20 defines >> on negative values as an arithmetic shift, i.e. floor division by 256.
inline int64_t FirstCentreAtOrAfter(int64_t v) { return (v - kSub / 2 + kSub - 1) >> kSubBits; }
inline int64_t LastCentreAtOrBefore(int64_t v) { return (v - kSub / 2) >> kSubBits; }

// Round to nearest without a libm call (lrint is not inlined unless errno handling is disabled);
// |v| < 2^30 here. Halves round up; any consistent rule will do for snapping.
inline int32_t RoundToInt(double v) {
  const double f = v + 0.5;
  int32_t i = static_cast<int32_t>(f);
  return i - (f < i);
}

// A triangle ready to rasterize: positions in 1/256-pixel units (int64 exact, or double for the
// guard-band fallback) and 1/z per vertex.
template <typename T>
struct ScreenTri {
  T x[3], y[3];
  double iz[3];
};

// Tie rule for a pixel centre exactly on edge a→b: antisymmetric in the edge direction, so the two
// triangles sharing an edge (which traverse it in opposite directions) never both take the pixel.
template <typename T>
inline bool OwnsTies(T dx, T dy) {
  return dy > 0 || (dy == 0 && dx < 0);
}

// Fills the pixels of a triangle with positive area (vertices in 1/256-pixel units) whose centres
// lie inside, within the pixel bounds [i0, i1] × [j0, j1] (already clamped to the image).
// Edge functions E_ab(p) = dx·(py − ay) − dy·(px − ax); edge k is opposite vertex k.
// In analytic mode (buf.analytic) it also counts the centres inside the triangle, whatever their
// depth, into buf.coverage[id], and stores the winner's screen-space gradient of 1/z per pixel.
template <typename T>
inline void Fill(const T (&x)[3], const T (&y)[3], const double (&iz)[3], T area, int64_t i0,
                 int64_t i1, int64_t j0, int64_t j1, uint32_t id, ItemBuffer& buf) {
  constexpr int a[3] = {1, 2, 0}, b[3] = {2, 0, 1};
  T dx[3], dy[3], e_row[3];
  bool owns[3];
  const T px0 = static_cast<T>(i0 * kSub + kSub / 2), py0 = static_cast<T>(j0 * kSub + kSub / 2);
  for (int k = 0; k < 3; ++k) {
    dx[k] = x[b[k]] - x[a[k]];
    dy[k] = y[b[k]] - y[a[k]];
    owns[k] = OwnsTies(dx[k], dy[k]);
    e_row[k] = dx[k] * (py0 - y[a[k]]) - dy[k] * (px0 - x[a[k]]);
  }
  const double inv_area = 1.0 / static_cast<double>(area);
  float grad_x = 0, grad_y = 0;
  uint32_t covered = 0;
  if (buf.analytic) {  // d(1/z)/d(pixel): edge functions change by −dy·256 and dx·256 per pixel
    double gx = 0, gy = 0;
    for (int k = 0; k < 3; ++k) {
      gx -= static_cast<double>(dy[k]) * kSub * iz[k];
      gy += static_cast<double>(dx[k]) * kSub * iz[k];
    }
    grad_x = static_cast<float>(gx * inv_area);
    grad_y = static_cast<float>(gy * inv_area);
  }
  for (int64_t j = j0; j <= j1; ++j) {
    T e[3] = {e_row[0], e_row[1], e_row[2]};
    uint32_t* items = (buf.cover_only ? buf.own_items.data() : buf.items.data()) + j * buf.width;
    float* depth = buf.inv_depth.data() + j * buf.width;
    for (int64_t i = i0; i <= i1; ++i) {
      const bool inside = (e[0] > 0 || (e[0] == 0 && owns[0])) &&
                          (e[1] > 0 || (e[1] == 0 && owns[1])) &&
                          (e[2] > 0 || (e[2] == 0 && owns[2]));
      if (inside) {
        ++covered;
        const float depth_here = static_cast<float>((static_cast<double>(e[0]) * iz[0] +
                                                     static_cast<double>(e[1]) * iz[1] +
                                                     static_cast<double>(e[2]) * iz[2]) *
                                                    inv_area);
        if (depth_here > depth[i] || (depth_here == depth[i] && id < items[i])) {
          depth[i] = depth_here;
          items[i] = id;
          if (buf.analytic) {
            buf.surface[j * buf.width + i] = {depth_here, grad_x, grad_y};
          }
        }
      }
      for (int k = 0; k < 3; ++k) e[k] -= dy[k] * kSub;
    }
    for (int k = 0; k < 3; ++k) e_row[k] += dx[k] * kSub;
  }
  if (buf.analytic && covered > 0) {
    uint32_t& count = buf.coverage[id];
    if (count == 0) buf.covering.push_back(id);  // first centres of this view (a fan adds twice)
    count += covered;
  }
}

// Signed doubled area; with x right and y down, a triangle whose counter-clockwise side faces the
// camera has negative area. Returns false when the triangle is degenerate or culled; otherwise
// reorders it to positive area.
template <typename T>
inline bool Orient(T (&x)[3], T (&y)[3], double (&iz)[3], CullMode cull, T& area) {
  area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  if (area == 0) return false;
  if (area > 0 && cull == CullMode::kBack) return false;
  if (area < 0) {
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
    std::swap(iz[1], iz[2]);
    area = -area;
  }
  return true;
}

// Generic path (clipped or guard-band triangles): orientation, bounds, fill.
template <typename T>
void DrawTri(ScreenTri<T> t, uint32_t id, CullMode cull, ItemBuffer& buf) {
  T area;
  if (!Orient(t.x, t.y, t.iz, cull, area)) return;
  const T minx = std::min({t.x[0], t.x[1], t.x[2]}), maxx = std::max({t.x[0], t.x[1], t.x[2]});
  const T miny = std::min({t.y[0], t.y[1], t.y[2]}), maxy = std::max({t.y[0], t.y[1], t.y[2]});
  int64_t i0, i1, j0, j1;
  if constexpr (std::is_integral_v<T>) {
    i0 = FirstCentreAtOrAfter(minx), i1 = LastCentreAtOrBefore(maxx);
    j0 = FirstCentreAtOrAfter(miny), j1 = LastCentreAtOrBefore(maxy);
  } else {
    // Clamp in double before converting: fallback coordinates may be far beyond int64 pixels.
    const auto first = [](double v, int n) {
      return static_cast<int64_t>(std::clamp(std::ceil((v - 0.5 * kSub) / kSub), -1.0, double(n)));
    };
    const auto last = [](double v, int n) {
      return static_cast<int64_t>(std::clamp(std::floor((v - 0.5 * kSub) / kSub), -1.0, double(n)));
    };
    i0 = first(minx, buf.width), i1 = last(maxx, buf.width);
    j0 = first(miny, buf.height), j1 = last(maxy, buf.height);
  }
  i0 = std::max<int64_t>(i0, 0), j0 = std::max<int64_t>(j0, 0);
  i1 = std::min<int64_t>(i1, buf.width - 1), j1 = std::min<int64_t>(j1, buf.height - 1);
  if (i0 > i1 || j0 > j1) return;
  Fill(t.x, t.y, t.iz, area, i0, i1, j0, j1, id, buf);
}

}  // namespace

CullMode ParseCullMode(const std::string& text) {
  if (text == "back") return CullMode::kBack;
  if (text == "none") return CullMode::kNone;
  throw InputError("--cull " + text + ": expected 'back' or 'none'");
}

const char* CullModeName(CullMode mode) { return mode == CullMode::kBack ? "back" : "none"; }

std::string AreaSpec::Name() const {
  switch (mode) {
    case AreaMode::kPixels: return "pixels";
    case AreaMode::kAnalytic: return "analytic";
    case AreaMode::kSupersample: return "supersample:" + std::to_string(factor);
  }
  return "?";
}

AreaSpec ParseAreaSpec(const std::string& text) {
  if (text == "pixels") return {AreaMode::kPixels, 1};
  if (text == "analytic") return {AreaMode::kAnalytic, 1};
  const std::string prefix = "supersample:";
  if (text.rfind(prefix, 0) == 0) {
    const auto k = ParseInt(text.substr(prefix.size()));
    if (k && *k >= 2 && *k <= 16) return {AreaMode::kSupersample, static_cast<int>(*k)};
    throw InputError("--area " + text + ": expected supersample:K with K from 2 to 16");
  }
  throw InputError("--area " + text + ": expected pixels, analytic or supersample:K");
}

void RasterOptions::Check() const {
  if (!(near_m > 0) || !std::isfinite(near_m)) {
    throw InputError("--near " + FormatDouble(near_m) + ": expected a positive distance in metres");
  }
}

Rasterizer::Rasterizer(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options) {
  options_.Check();
  vector_samples_ = options_.vector_samples && VectorSamplesAvailable();
  BuildClusters();
}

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

namespace {

// A vertex in fixed-point screen space, as every drawing path and CentreSnapper see it.
struct SnappedVertex {
  int32_t x, y;  // 1/256 pixel units; 0 when flagged
  float inv_z;
  uint32_t flags;  // kBehind, kOutside
};

[[gnu::always_inline]] inline SnappedVertex SnapVertex(const Camera& cam, const Vec3f& v,
                                                       double near) {
  const auto& r = cam.cam_from_world;
  const double dx = v.x - cam.center.x, dy = v.y - cam.center.y, dz = v.z - cam.center.z;
  const double x = r[0] * dx + r[1] * dy + r[2] * dz;
  const double y = r[3] * dx + r[4] * dy + r[5] * dz;
  const double z = r[6] * dx + r[7] * dy + r[8] * dz;
  if (!(z >= near)) return {0, 0, 0.0f, kBehind};
  const double iz = 1.0 / z;
  const double sx = cam.fx * x * iz + cam.cx, sy = cam.fy * y * iz + cam.cy;
  if (!(std::fabs(sx) < kGuardPx && std::fabs(sy) < kGuardPx)) {
    return {0, 0, static_cast<float>(iz), kOutside};
  }
  return {RoundToInt(sx * kSub), RoundToInt(sy * kSub), static_cast<float>(iz), 0};
}

}  // namespace

[[gnu::always_inline]] inline void Rasterizer::ProjectVertex(const Camera& cam, uint32_t k) {
  const SnappedVertex s = SnapVertex(cam, mesh_.vertices[k], options_.near_m);
  projected_[k] = {s.x, s.y, s.inv_z, s.flags};
}

CentreSnapper::CentreSnapper(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options), vertices_(mesh.vertices.size(), Vertex{0, 0, 0, 0}) {}

void CentreSnapper::SetView(const Camera& camera) {
  camera_ = camera;
  if (++epoch_ == 0) {  // wrapped after 2^32 views
    for (Vertex& v : vertices_) v.epoch = 0;
    epoch_ = 1;
  }
}

SnappedTest CentreSnapper::Test(uint32_t tri, int i, int j) {
  int64_t x[3], y[3];
  // Orient reorders the vertices with their 1/z; carried in its place, the mesh-order index of
  // each.
  double vertex[3] = {0, 1, 2};
  for (int k = 0; k < 3; ++k) {
    const uint32_t id = mesh_.triangles[tri][k];
    Vertex& v = vertices_[id];
    if (v.epoch != epoch_) {
      const SnappedVertex s = SnapVertex(camera_, mesh_.vertices[id], options_.near_m);
      v = {s.x, s.y, s.flags, epoch_};
    }
    if (v.flags != 0) return {SnappedTest::kUnknown, 0};  // the rasterizer clips this triangle
    x[k] = v.x;
    y[k] = v.y;
  }
  // Degenerate and culled triangles cover nothing; positive area from here on.
  int64_t area;
  if (!Orient(x, y, vertex, options_.cull, area)) return {SnappedTest::kOutside, 7};
  // The edge functions and tie rule of Fill at the centre (i·256 + 128, j·256 + 128).
  constexpr int a[3] = {1, 2, 0}, b[3] = {2, 0, 1};
  const int64_t px = int64_t{i} * kSub + kSub / 2, py = int64_t{j} * kSub + kSub / 2;
  uint8_t failed = 0;
  for (int k = 0; k < 3; ++k) {
    const int64_t dx = x[b[k]] - x[a[k]], dy = y[b[k]] - y[a[k]];
    const int64_t e = dx * (py - y[a[k]]) - dy * (px - x[a[k]]);
    if (!(e > 0 || (e == 0 && OwnsTies(dx, dy))))
      failed |= uint8_t(1u << static_cast<int>(vertex[k]));
  }
  return {failed == 0 ? SnappedTest::kInside : SnappedTest::kOutside, failed};
}

void Rasterizer::Render(const Camera& cam, ItemBuffer& buf) {
  buf.width = cam.width;
  buf.height = cam.height;
  const size_t n = static_cast<size_t>(cam.width) * cam.height;
  buf.items.assign(n, ItemBuffer::kEmpty);
  buf.inv_depth.assign(n, 0.0f);
  buf.cover_only = false;
  buf.analytic = options_.area.mode == AreaMode::kAnalytic;
  if (buf.analytic) {
    buf.surface.resize(n);  // valid only where items[] is set: never read elsewhere, not cleared
    // All zero between views: MeasureAnalytic clears each entry as it reads it.
    if (buf.coverage.size() != mesh_.triangles.size())
      buf.coverage.assign(mesh_.triangles.size(), 0);
    buf.covering.clear();
  }
  Draw(cam, buf);
}

void Rasterizer::Cover(const Camera& cam, ItemBuffer& buf) {
  const size_t n = static_cast<size_t>(cam.width) * cam.height;
  if (buf.width != cam.width || buf.height != cam.height || buf.items.size() != n) {
    throw Error("rasterizer: Cover needs the items of a " + std::to_string(cam.width) + "x" +
                std::to_string(cam.height) + " view");
  }
  buf.own_items.assign(n, ItemBuffer::kEmpty);
  buf.inv_depth.assign(n, 0.0f);
  // Cleared, not just sized: MeasureAnalytic reads the surface wherever the *given* items are
  // set, and where the other engine's item has no counterpart here (a hair's difference at a
  // silhouette) a stale plane from an earlier view would make the result depend on the worker's
  // history. 1/z = 0 there: nothing is hidden by it.
  buf.surface.assign(n, {0.0f, 0.0f, 0.0f});
  buf.analytic = true;
  buf.cover_only = true;
  if (buf.coverage.size() != mesh_.triangles.size()) buf.coverage.assign(mesh_.triangles.size(), 0);
  buf.covering.clear();
  Draw(cam, buf);
  buf.cover_only = false;
}

void Rasterizer::Draw(const Camera& cam, ItemBuffer& buf) {
  const auto& tris = mesh_.triangles;
  visible_clusters_.clear();
  for (uint32_t c = 0; c < clusters_.size(); ++c) {
    if (!ClusterHidden(clusters_[c], cam)) visible_clusters_.push_back(c);
  }
  // Vertices, in one pass over the array: all of them when most clusters are visible, else only
  // those the visible clusters use (marked in stamp_ with this view's epoch_).
  projected_.resize(mesh_.vertices.size());
  const uint32_t nv = static_cast<uint32_t>(mesh_.vertices.size());
  if (visible_clusters_.size() * 2 >= clusters_.size()) {
    for (uint32_t k = 0; k < nv; ++k) ProjectVertex(cam, k);
  } else {
    if (stamp_.size() != mesh_.vertices.size()) stamp_.assign(mesh_.vertices.size(), 0), epoch_ = 0;
    if (++epoch_ == 0) {  // wrapped after 2^32 views
      std::fill(stamp_.begin(), stamp_.end(), 0);
      epoch_ = 1;
    }
    uint32_t lo = nv, hi = 0;  // the marked vertices' index range
    for (const uint32_t c : visible_clusters_) {
      for (uint32_t t = c * kClusterSize; t < ClusterEnd(c); ++t) {
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = tris[t][k];
          stamp_[v] = epoch_;
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
      }
    }
    for (uint32_t k = lo; k <= hi && k < nv; ++k) {
      if (stamp_[k] == epoch_) ProjectVertex(cam, k);
    }
  }
  for (const uint32_t c : visible_clusters_) {
    const uint32_t first = c * kClusterSize, last = ClusterEnd(c);
    for (uint32_t t = first; t < last; ++t) {
      const Projected& p0 = projected_[tris[t][0]];
      const Projected& p1 = projected_[tris[t][1]];
      const Projected& p2 = projected_[tris[t][2]];
      const uint32_t any = p0.flags | p1.flags | p2.flags;
      if (any != 0) {
        if ((p0.flags & p1.flags & p2.flags & kBehind) == 0) DrawClipped(cam, t, buf);
        continue;
      }
      // Most triangles of a dense mesh contain no pixel centre at all, or lie off screen: reject
      // them on their bounding box before any further set-up.
      const int64_t i0 = FirstCentreAtOrAfter(std::min({p0.x, p1.x, p2.x}));
      const int64_t i1 = LastCentreAtOrBefore(std::max({p0.x, p1.x, p2.x}));
      if (i0 > i1 || i1 < 0 || i0 >= buf.width) continue;
      const int64_t j0 = FirstCentreAtOrAfter(std::min({p0.y, p1.y, p2.y}));
      const int64_t j1 = LastCentreAtOrBefore(std::max({p0.y, p1.y, p2.y}));
      if (j0 > j1 || j1 < 0 || j0 >= buf.height) continue;
      int64_t x[3] = {p0.x, p1.x, p2.x}, y[3] = {p0.y, p1.y, p2.y}, area;
      double iz[3] = {p0.inv_z, p1.inv_z, p2.inv_z};
      if (!Orient(x, y, iz, options_.cull, area)) continue;
      Fill(x, y, iz, area, std::max<int64_t>(i0, 0), std::min<int64_t>(i1, buf.width - 1),
           std::max<int64_t>(j0, 0), std::min<int64_t>(j1, buf.height - 1), t, buf);
    }
  }
}

namespace {

// Area (pixels²) of a triangle (pixel coordinates) clipped to the image rectangle [0,w]×[0,h]:
// Sutherland–Hodgman against the four sides, then the shoelace formula.
double ClippedArea(const double (&x)[3], const double (&y)[3], double w, double h) {
  std::array<std::array<double, 2>, 9> poly{}, next{};
  int n = 3;
  for (int k = 0; k < 3; ++k) poly[k] = {x[k], y[k]};
  // Each side keeps points with sign·(coord − bound) <= 0.
  const struct {
    int axis;
    double bound, sign;
  } sides[4] = {{0, 0, -1}, {0, w, 1}, {1, 0, -1}, {1, h, 1}};
  for (const auto& side : sides) {
    int m = 0;
    for (int k = 0; k < n; ++k) {
      const auto& a = poly[k];
      const auto& b = poly[(k + 1) % n];
      const double da = side.sign * (a[side.axis] - side.bound);
      const double db = side.sign * (b[side.axis] - side.bound);
      if (da <= 0) next[m++] = a;
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
        const double t = da / (da - db);
        next[m++] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
      }
    }
    poly = next;
    n = m;
    if (n < 3) return 0.0;
  }
  double twice = 0;
  for (int k = 0; k < n; ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % n];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * std::fabs(twice);
}

// MeasureAnalytic's output buffers. A row that fills at least half of the |Z|-sized scratch takes
// the scratch itself (no copy: at 4M triangles 14 bytes per entry, 43 MB a view) and leaves its
// own buffer as the next scratch; a smaller row gets a copy of its entries, so that a row never
// holds more than twice its size. Resizing a buffer back to |Z| writes only the entries beyond
// its current size.
template <typename T>
void TakeScratch(std::vector<T>& scratch, size_t n, std::vector<T>& row) {
  if (scratch.size() >= n) return;  // kept from the last view
  // The row's buffer still holds its previous entries: taking the larger leaves less to write.
  if (row.capacity() > scratch.capacity()) scratch.swap(row);
  scratch.resize(n);
}

template <typename T>
void HandOver(std::vector<T>& scratch, size_t m, std::vector<T>& row) {
  if (2 * m >= scratch.size()) {
    row.swap(scratch);
    row.resize(m);  // shrinks: no allocation, nothing written
  } else {
    row.assign(scratch.data(), scratch.data() + m);
  }
}

// Triangles that cover no pixel centre, awaiting their visible fraction (MeasureAnalytic batches
// a cluster's), by component so that the fractions can be computed several at a time.
struct SampleBatch {
  static constexpr int kCapacity = 128;
  alignas(64) double x[3][kCapacity], y[3][kCapacity];  // vertices, pixels, positive area order
  alignas(64) double iz[3][kCapacity];                  // their 1/z
  alignas(64) uint32_t id[kCapacity];
  alignas(64) int32_t one_pixel[kCapacity];  // 1: every vertex lies in one pixel
  alignas(64) double fraction[kCapacity];    // the result
  int count = 0;
};

// Share of the three samples that pass, by (tested, visible).
constexpr double kShare[4][4] = {
    {0, 0, 0, 0}, {0, 1, 0, 0}, {0, 0.5, 1, 0}, {0, 1.0 / 3, 2.0 / 3, 1}};

// The visible fraction of a triangle that covers no pixel centre (vertices x, y in pixels, in
// positive-area order, and their 1/z): three
// screen-space samples (barycentric (2/3, 1/6, 1/6) and its permutations) are depth-tested against
// the plane of the surface visible in their pixel, extended from the pixel centre; the tolerance
// absorbs the curvature between neighbouring triangles of one surface. A sample on the pixel's
// own item or on an empty pixel passes. A triangle inside one pixel (the most common case on a
// dense mesh) has every sample in that pixel, inside the image (off-screen triangles never get
// here): if its first sample passes it is taken as wholly visible — its other samples would be
// tested against the same plane — otherwise all three count.
[[gnu::always_inline]] inline double SampleFraction(const double (&x)[3], const double (&y)[3],
                                                    const double (&iz)[3], uint32_t t,
                                                    bool one_pixel, const ItemBuffer& buf) {
  const double width = buf.width, height = buf.height;
  const uint32_t* items = buf.items.data();
  const ItemBuffer::Surface* surfaces = buf.surface.data();
  // Sample k: its position and its own 1/z.
  const auto sample = [&](int k, double& sx, double& sy, double& own) {
    const double w0 = k == 0 ? 2.0 / 3 : 1.0 / 6, w1 = k == 1 ? 2.0 / 3 : 1.0 / 6,
                 w2 = k == 2 ? 2.0 / 3 : 1.0 / 6;
    sx = w0 * x[0] + w1 * x[1] + w2 * x[2];
    sy = w0 * y[0] + w1 * y[1] + w2 * y[2];
    own = w0 * iz[0] + w1 * iz[1] + w2 * iz[2];
  };
  // A sample in pixel (i, j), not of the pixel's own item: in front of the pixel's surface?
  const auto passes = [](const ItemBuffer::Surface& f, int64_t i, int64_t j, double sx, double sy,
                         double own) {
    const double gx = f.grad_x, gy = f.grad_y;
    const double plane = f.inv_z + gx * (sx - (i + 0.5)) + gy * (sy - (j + 0.5));
    const double tolerance = 1e-5 * plane + 0.5 * (std::fabs(gx) + std::fabs(gy));
    return own >= plane - tolerance;
  };
  int tested = 0, visible = 0;
  if (one_pixel) {
    // The pixel is read once; every test is evaluated and then selected, without a branch on
    // its outcome (as good as random on a dense mesh). Where front is empty the surface is stale
    // but never read for the result: its own item or an empty pixel makes the first sample pass.
    double sx, sy, own;
    sample(0, sx, sy, own);
    const int64_t i = static_cast<int64_t>(sx), j = static_cast<int64_t>(sy);
    const size_t p = static_cast<size_t>(j) * buf.width + i;
    const uint32_t front = items[p];
    const ItemBuffer::Surface& f = surfaces[p];
    const bool first = (front == t) | (front == ItemBuffer::kEmpty) | passes(f, i, j, sx, sy, own);
    int later = 0;
    for (int k = 1; k < 3; ++k) {
      sample(k, sx, sy, own);
      later += passes(f, i, j, sx, sy, own);
    }
    tested = first ? 1 : 3;
    visible = first ? 1 : later;
  } else {
    for (int k = 0; k < 3; ++k) {
      double sx, sy, own;
      sample(k, sx, sy, own);
      if (!((sx >= 0) & (sx < width) & (sy >= 0) & (sy < height))) continue;
      ++tested;
      const int64_t i = static_cast<int64_t>(sx), j = static_cast<int64_t>(sy);
      const size_t p = static_cast<size_t>(j) * buf.width + i;
      const uint32_t front = items[p];
      visible +=
          (front == t) | (front == ItemBuffer::kEmpty) || passes(surfaces[p], i, j, sx, sy, own);
    }
  }
  return kShare[tested][visible];
}

#if TERRAINFO_X86_VECTOR
// (GCC 12 warns about the intrinsics' own deliberately undefined operands once inlined.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
// w0·v0 + w1·v1 + w2·v2, in SampleFraction's order.
__attribute__((target("avx512f,avx512vl"), always_inline)) inline __m512d Mix(
    __m512d w0, __m512d w1, __m512d w2, const __m512d (&v)[3]) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(w0, v[0]), _mm512_mul_pd(w1, v[1])),
                       _mm512_mul_pd(w2, v[2]));
}

// SampleFraction of eight triangles at a time with AVX-512: the same operations in the same order
// on each lane (the file is compiled without contraction into fused multiply-adds), so the same
// bits.
__attribute__((target("avx512f,avx512vl"))) void SampleFractionsAvx512(SampleBatch& b,
                                                                       const ItemBuffer& buf) {
  const __m512d width = _mm512_set1_pd(buf.width), height = _mm512_set1_pd(buf.height);
  const __m512d zero = _mm512_setzero_pd(), half = _mm512_set1_pd(0.5);
  const __m512d relative = _mm512_set1_pd(1e-5);
  const __m512d major = _mm512_set1_pd(2.0 / 3), minor = _mm512_set1_pd(1.0 / 6);
  const __m256i none = _mm256_setzero_si256(), one = _mm256_set1_epi32(1);
  const __m256i empty = _mm256_set1_epi32(static_cast<int>(ItemBuffer::kEmpty));
  const __m256i stride = _mm256_set1_epi32(buf.width);
  const void* items = buf.items.data();
  static_assert(sizeof(ItemBuffer::Surface) == 3 * sizeof(float));
  const float* surface = &buf.surface.data()->inv_z;  // three floats per pixel
  for (int c = 0; c < b.count; c += 8) {
    const __mmask8 lanes =
        b.count - c >= 8 ? 0xFF : static_cast<__mmask8>((1u << (b.count - c)) - 1);
    __m512d x[3], y[3], iz[3];
    for (int v = 0; v < 3; ++v) {
      x[v] = _mm512_maskz_loadu_pd(lanes, &b.x[v][c]);
      y[v] = _mm512_maskz_loadu_pd(lanes, &b.y[v][c]);
      iz[v] = _mm512_maskz_loadu_pd(lanes, &b.iz[v][c]);
    }
    const __m256i id = _mm256_maskz_loadu_epi32(lanes, &b.id[c]);
    const __mmask8 single = _mm256_mask_cmpneq_epi32_mask(
        lanes, _mm256_maskz_loadu_epi32(lanes, &b.one_pixel[c]), none);
    __m256i tested = none, visible = none, i0 = none, j0 = none, front0 = none;
    __m512d inv0 = zero, gx0 = zero, gy0 = zero;
    __mmask8 first = 0;
    for (int k = 0; k < 3; ++k) {
      const __m512d w0 = k == 0 ? major : minor, w1 = k == 1 ? major : minor,
                    w2 = k == 2 ? major : minor;
      const __m512d sx = Mix(w0, w1, w2, x), sy = Mix(w0, w1, w2, y), own = Mix(w0, w1, w2, iz);
      // Tested: every sample of a one-pixel triangle, the others' inside the image.
      const __mmask8 in_image = _mm512_mask_cmp_pd_mask(lanes, sx, zero, _CMP_GE_OQ) &
                                _mm512_cmp_pd_mask(sx, width, _CMP_LT_OQ) &
                                _mm512_cmp_pd_mask(sy, zero, _CMP_GE_OQ) &
                                _mm512_cmp_pd_mask(sy, height, _CMP_LT_OQ);
      const __mmask8 in = static_cast<__mmask8>(single | (in_image & ~single));
      __m256i i = _mm512_cvttpd_epi32(sx), j = _mm512_cvttpd_epi32(sy);
      // A one-pixel triangle's samples all read sample 0's pixel.
      const __mmask8 read = k == 0 ? in : static_cast<__mmask8>(in & ~single);
      if (k > 0) {
        i = _mm256_mask_blend_epi32(single, i, i0);
        j = _mm256_mask_blend_epi32(single, j, j0);
      }
      const __m256i p = _mm256_add_epi32(_mm256_mullo_epi32(j, stride), i);
      const __m256i p3 = _mm256_add_epi32(p, _mm256_add_epi32(p, p));
      __m256i front = _mm256_mmask_i32gather_epi32(none, read, p, items, 4);
      __m512d inv =
          _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), read, p3, surface, 4));
      __m512d gx =
          _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), read, p3, surface + 1, 4));
      __m512d gy =
          _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), read, p3, surface + 2, 4));
      if (k == 0) {
        i0 = i, j0 = j, front0 = front, inv0 = inv, gx0 = gx, gy0 = gy;
      } else {
        front = _mm256_mask_blend_epi32(single, front, front0);
        inv = _mm512_mask_blend_pd(single, inv, inv0);
        gx = _mm512_mask_blend_pd(single, gx, gx0);
        gy = _mm512_mask_blend_pd(single, gy, gy0);
      }
      const __m512d ci = _mm512_add_pd(_mm512_cvtepi32_pd(i), half);
      const __m512d cj = _mm512_add_pd(_mm512_cvtepi32_pd(j), half);
      const __m512d plane =
          _mm512_add_pd(_mm512_add_pd(inv, _mm512_mul_pd(gx, _mm512_sub_pd(sx, ci))),
                        _mm512_mul_pd(gy, _mm512_sub_pd(sy, cj)));
      const __m512d tolerance =
          _mm512_add_pd(_mm512_mul_pd(relative, plane),
                        _mm512_mul_pd(half, _mm512_add_pd(_mm512_abs_pd(gx), _mm512_abs_pd(gy))));
      const __mmask8 passes = _mm512_cmp_pd_mask(own, _mm512_sub_pd(plane, tolerance), _CMP_GE_OQ);
      const __mmask8 mine =
          _mm256_cmpeq_epi32_mask(front, id) | _mm256_cmpeq_epi32_mask(front, empty);
      const __mmask8 seen = in & (mine | passes);
      if (k == 0) first = seen & single;
      tested = _mm256_mask_add_epi32(tested, in, tested, one);
      visible = _mm256_mask_add_epi32(visible, seen, visible, one);
    }
    // A one-pixel triangle whose first sample passes: wholly visible. One whose first sample
    // fails: 3 tested, and its later samples see the same item (not its own, not empty).
    tested = _mm256_mask_mov_epi32(tested, first, one);
    visible = _mm256_mask_mov_epi32(visible, first, one);
    const __m256i index = _mm256_add_epi32(_mm256_slli_epi32(tested, 2), visible);
    _mm512_mask_storeu_pd(&b.fraction[c], lanes, _mm512_i32gather_pd(index, &kShare[0][0], 8));
  }
}

// Eight consecutive triangles for MeasureAnalytic (lanes: how many exist): per lane, the scalar
// path's tests and arithmetic in the same order. `tri` points at the first one's vertex indices,
// `projected` at the projected vertices (x, y, 1/z as float bits, flags: 16 bytes each). Lanes
// that are on screen, not degenerate, not culled, not flagged, not listed (covering no pixel
// centre) and inside the image are `simple`: their area goes to out.area and their vertices to the
// end of the batch, in lane order; the others that need measuring (clipped, flagged, listed)
// are `special`, left to the scalar path.
struct BlockLanes {
  uint32_t simple = 0, special = 0;
  alignas(64) double area[8];
};

__attribute__((target("avx512f,avx512vl"))) void MeasureBlockAvx512(
    const uint32_t* tri, uint32_t first_id, int lanes, const int32_t* projected, int64_t w_fixed,
    int64_t h_fixed, bool cull_back, uint32_t listed, SampleBatch& batch, BlockLanes& out) {
  const __mmask8 active = static_cast<__mmask8>((1u << lanes) - 1);
  const __m512i triple = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m256i zero = _mm256_setzero_si256();
  // The 3·lanes vertex indices, loaded as they lie (the 16 first, then the rest) and dealt out
  // to the lanes: vertex k of lane l is index 3l + k of the 24.
  const uint32_t words = 3u * static_cast<uint32_t>(lanes);
  const __m512i first16 = _mm512_maskz_loadu_epi32(
      static_cast<__mmask16>(words >= 16 ? 0xFFFF : (1u << words) - 1), tri);
  const __m512i last8 = words > 16 ? _mm512_maskz_loadu_epi32(
                                         static_cast<__mmask16>((1u << (words - 16)) - 1), tri + 16)
                                   : _mm512_setzero_si512();
  __m256i x[3], y[3], iz_bits[3], flags = zero;
  for (int k = 0; k < 3; ++k) {
    const __m256i v = _mm512_castsi512_si256(
        _mm512_permutex2var_epi32(first16, _mm512_add_epi32(triple, _mm512_set1_epi32(k)), last8));
    const __m256i twice = _mm256_add_epi32(v, v);  // in 8-byte units: a vertex is two
    const __m512i xy =
        _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), active, twice, projected, 8);
    const __m512i zf =
        _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), active, twice, projected + 2, 8);
    x[k] = _mm512_cvtepi64_epi32(xy);
    y[k] = _mm512_cvtepi64_epi32(_mm512_srli_epi64(xy, 32));
    iz_bits[k] = _mm512_cvtepi64_epi32(zf);
    flags = _mm256_or_si256(flags, _mm512_cvtepi64_epi32(_mm512_srli_epi64(zf, 32)));
  }
  const __mmask8 flagged = _mm256_mask_cmpneq_epi32_mask(active, flags, zero);
  const __m256i min_x = _mm256_min_epi32(_mm256_min_epi32(x[0], x[1]), x[2]);
  const __m256i max_x = _mm256_max_epi32(_mm256_max_epi32(x[0], x[1]), x[2]);
  const __m256i min_y = _mm256_min_epi32(_mm256_min_epi32(y[0], y[1]), y[2]);
  const __m256i max_y = _mm256_max_epi32(_mm256_max_epi32(y[0], y[1]), y[2]);
  // (x1 − x0)(y2 − y0) − (x2 − x0)(y1 − y0): differences below 2^31, products exact in 64 bits.
  const __m512i area2 =
      _mm512_sub_epi64(_mm512_mul_epi32(_mm512_cvtepi32_epi64(_mm256_sub_epi32(x[1], x[0])),
                                        _mm512_cvtepi32_epi64(_mm256_sub_epi32(y[2], y[0]))),
                       _mm512_mul_epi32(_mm512_cvtepi32_epi64(_mm256_sub_epi32(x[2], x[0])),
                                        _mm512_cvtepi32_epi64(_mm256_sub_epi32(y[1], y[0]))));
  const __m256i wf = _mm256_set1_epi32(static_cast<int32_t>(w_fixed));
  const __m256i hf = _mm256_set1_epi32(static_cast<int32_t>(h_fixed));
  const __m512i zero64 = _mm512_setzero_si512();
  __mmask8 rejected = _mm256_cmple_epi32_mask(max_x, zero) | _mm256_cmpge_epi32_mask(min_x, wf) |
                      _mm256_cmple_epi32_mask(max_y, zero) | _mm256_cmpge_epi32_mask(min_y, hf) |
                      _mm512_cmpeq_epi64_mask(area2, zero64);
  if (cull_back) rejected |= _mm512_cmpgt_epi64_mask(area2, zero64);
  const __mmask8 measured = static_cast<__mmask8>(active & ~flagged & ~rejected);
  const __mmask8 inside = _mm256_cmpge_epi32_mask(min_x, zero) &
                          _mm256_cmple_epi32_mask(max_x, wf) &
                          _mm256_cmpge_epi32_mask(min_y, zero) & _mm256_cmple_epi32_mask(max_y, hf);
  const __mmask8 simple = static_cast<__mmask8>(measured & inside & ~listed);
  out.simple = simple;
  out.special =
      static_cast<uint32_t>(((active & flagged) | (measured & ~simple) | (active & listed)) & 0xFF);
  if (simple == 0) return;
  // To positive area, as Orient does: vertices 1 and 2 swap where the area is negative.
  const __mmask8 negative = _mm512_cmplt_epi64_mask(area2, zero64);
  const __m256i x1 = _mm256_mask_blend_epi32(negative, x[1], x[2]),
                x2 = _mm256_mask_blend_epi32(negative, x[2], x[1]);
  const __m256i y1 = _mm256_mask_blend_epi32(negative, y[1], y[2]),
                y2 = _mm256_mask_blend_epi32(negative, y[2], y[1]);
  const __m256i z1 = _mm256_mask_blend_epi32(negative, iz_bits[1], iz_bits[2]);
  const __m256i z2 = _mm256_mask_blend_epi32(negative, iz_bits[2], iz_bits[1]);
  const __m512i positive = _mm512_abs_epi64(area2);
  // double(area2), rounded as the scalar conversion rounds it: the high 32 bits times 2^32 plus
  // the low 32 bits, both exact, so that the sum is the only rounding.
  const __m512d high = _mm512_cvtepi32_pd(_mm512_cvtepi64_epi32(_mm512_srli_epi64(positive, 32)));
  const __m512d low = _mm512_cvtepu32_pd(_mm512_cvtepi64_epi32(positive));
  const double pixel_area = 0.5 / double(kSub * kSub);
  const __m512d area =
      _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(high, _mm512_set1_pd(4294967296.0)), low),
                    _mm512_set1_pd(pixel_area));
  _mm512_store_pd(out.area, area);
  const __m512d unit = _mm512_set1_pd(1.0 / double(kSub));  // exact: a power of two
  const int at = batch.count;
  const __m256i xs[3] = {x[0], x1, x2}, ys[3] = {y[0], y1, y2}, zs[3] = {iz_bits[0], z1, z2};
  for (int k = 0; k < 3; ++k) {
    _mm512_mask_compressstoreu_pd(&batch.x[k][at], simple,
                                  _mm512_mul_pd(_mm512_cvtepi32_pd(xs[k]), unit));
    _mm512_mask_compressstoreu_pd(&batch.y[k][at], simple,
                                  _mm512_mul_pd(_mm512_cvtepi32_pd(ys[k]), unit));
    _mm512_mask_compressstoreu_pd(&batch.iz[k][at], simple,
                                  _mm512_cvtps_pd(_mm256_castsi256_ps(zs[k])));
  }
  const __m256i ids = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int32_t>(first_id)),
                                       _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  _mm256_mask_compressstoreu_epi32(&batch.id[at], simple, ids);
  const __m256i one_pixel =
      _mm256_maskz_mov_epi32(_mm256_cmpeq_epi32_mask(_mm256_srai_epi32(min_x, kSubBits),
                                                     _mm256_srai_epi32(max_x, kSubBits)) &
                                 _mm256_cmpeq_epi32_mask(_mm256_srai_epi32(min_y, kSubBits),
                                                         _mm256_srai_epi32(max_y, kSubBits)),
                             _mm256_set1_epi32(1));
  _mm256_mask_compressstoreu_epi32(&batch.one_pixel[at], simple, one_pixel);
  batch.count = at + __builtin_popcount(simple);
}

#pragma GCC diagnostic pop

bool HaveAvx512() {
  static const bool have = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return have;
}
#endif

// SampleFraction for every triangle of the batch, eight at a time: the vector kernel.
void SampleFractionsVector(SampleBatch& b, const ItemBuffer& buf) {
#if TERRAINFO_X86_VECTOR
  SampleFractionsAvx512(b, buf);
#else  // (not reached: vector_samples_ is false without the kernel)
  for (int c = 0; c < b.count; ++c) {
    const double x[3] = {b.x[0][c], b.x[1][c], b.x[2][c]}, y[3] = {b.y[0][c], b.y[1][c], b.y[2][c]};
    const double iz[3] = {b.iz[0][c], b.iz[1][c], b.iz[2][c]};
    b.fraction[c] = SampleFraction(x, y, iz, b.id[c], b.one_pixel[c] != 0, buf);
  }
#endif
}

}  // namespace

bool VectorKernelsCompiled() { return TERRAINFO_X86_VECTOR != 0; }

bool VectorSamplesAvailable() {
#if TERRAINFO_X86_VECTOR
  return HaveAvx512();
#else
  return false;
#endif
}

void Rasterizer::MeasureAnalytic(ItemBuffer& buf, std::vector<uint32_t>& won,
                                 ViewHits& hits) const {
  const auto& tris = mesh_.triangles;
  const size_t n = tris.size();
  // Written unconditionally and kept by advancing `m` (no unpredictable branch per triangle), into
  // the worker's |Z|-sized scratch, which the row then takes (see HandOver).
  TakeScratch(buf.scratch_ids, n, hits.ids);
  TakeScratch(buf.scratch_areas, n, hits.areas);
  TakeScratch(buf.scratch_codes, n, hits.codes);
  hits.Clear();
  uint32_t* out_ids = buf.scratch_ids.data();
  double* out_areas = buf.scratch_areas.data();
  uint16_t* out_codes = buf.scratch_codes.data();
  size_t m = 0;
  const int64_t w_fixed = int64_t{buf.width} * kSub, h_fixed = int64_t{buf.height} * kSub;
  const double width = buf.width, height = buf.height;
  const bool cull_back = options_.cull == CullMode::kBack;
  uint32_t* coverage = buf.coverage.data();
  constexpr double kPixelArea = 1.0 / double(kSub * kSub);
  // Each triangle's value is written unconditionally and kept by advancing m when positive. The
  // row's a_t(v) (four interleaved partial sums, by position in the row: a fixed order) and
  // Σ a·log2 a (PolygonalAccumulator::PrepareStats's sum, term for term: a value of 0 adds −0,
  // which changes no sum) are summed on the way.
  double partial[4] = {0, 0, 0, 0}, sum_alog = 0;
  const std::array<double, 1024>& log2_mantissas = AreaCodeLog2Mantissas();
  const auto emit = [&](uint32_t t, double value) {
    out_ids[m] = t;
    out_areas[m] = value;
    out_codes[m] = AreaToCode(value);  // (meaningless for 0, which is not kept)
    partial[m & 3] += value;
    sum_alog += value * AreaCodeLog2(value, log2_mantissas);
    m += value > 0;
  };
  // Pixel counts and coverage are read, and cleared for the next view, only for the listed
  // triangles (ascending, like t below): every other triangle has none. A listed triangle that
  // is not measured (in a hidden cluster, given an item by an item source) is only cleared.
  const uint32_t* listed = buf.covering.data();
  const uint32_t* const listed_end = listed + buf.covering.size();
  const auto clear_listed = [&](const uint32_t* end) {
    for (; listed != end; ++listed) won[*listed] = 0, coverage[*listed] = 0;
  };
  // With the vector kernel, a cluster at a time: each triangle's entry in order, those that cover
  // no pixel centre waiting in `batch` for their visible fraction, computed for the whole batch.
  // Without it, each triangle is measured and emitted in turn.
  static_assert(SampleBatch::kCapacity >= kClusterSize);
  struct Entry {
    uint32_t t;
    int32_t sampled;  // >= 0: `value` is the area, to be multiplied by batch.fraction[sampled]
    double value;
  };
  std::array<Entry, SampleBatch::kCapacity> entries;
  SampleBatch batch;
  static_assert(sizeof(Projected) == 16 && offsetof(Projected, inv_z) == 8,
                "MeasureBlockAvx512 reads projected vertices as two 8-byte halves");
  // (The vector kernel addresses pixels with 32-bit offsets, three floats per pixel.)
  const bool vector_samples =
      vector_samples_ && int64_t{buf.width} * buf.height * 3 < (int64_t{1} << 31);
  // (The block kernel addresses vertices with 32-bit offsets of 8 bytes, two per vertex.)
  const bool vector_blocks = vector_samples && mesh_.vertices.size() < (size_t{1} << 30) &&
                             buf.width <= (1 << 20) && buf.height <= (1 << 20);
  // Triangles of hidden clusters were never drawn and have no area in the image: only the
  // visible clusters' triangles are measured.
  for (const uint32_t c : visible_clusters_) {
    int count = 0;
    batch.count = 0;
    const auto put = [&](uint32_t t, double value) {
      if (vector_samples) {
        entries[count++] = {t, -1, value};
      } else {
        emit(t, value);
      }
    };
    // One triangle, every case (MeasureBlockAvx512 leaves the uncommon ones to this).
    const auto measure = [&](uint32_t t) {
      while (listed != listed_end && *listed < t) clear_listed(listed + 1);
      uint32_t pixels = 0, covered = 0;
      if (listed != listed_end && *listed == t) {
        pixels = won[t];
        covered = coverage[t];
        clear_listed(listed + 1);
      }
      const Projected& p0 = projected_[tris[t][0]];
      const Projected& p1 = projected_[tris[t][1]];
      const Projected& p2 = projected_[tris[t][2]];
      if ((p0.flags | p1.flags | p2.flags) != 0) {  // near plane or guard band: pixel count
        put(t, QuantizeArea(pixels));
        return;
      }
      int64_t x0 = p0.x, x1 = p1.x, x2 = p2.x, y0 = p0.y, y1 = p1.y, y2 = p2.y;
      const int64_t min_x = std::min({x0, x1, x2}), max_x = std::max({x0, x1, x2});
      const int64_t min_y = std::min({y0, y1, y2}), max_y = std::max({y0, y1, y2});
      int64_t area2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
      // Off screen, degenerate, or culled (front faces have negative signed area, see Orient).
      if ((max_x <= 0) | (min_x >= w_fixed) | (max_y <= 0) | (min_y >= h_fixed) | (area2 == 0) |
          (cull_back & (area2 > 0))) {
        return;
      }
      double iz0 = p0.inv_z, iz1 = p1.inv_z, iz2 = p2.inv_z;
      if (area2 < 0) {  // to positive area, as Orient does
        std::swap(x1, x2);
        std::swap(y1, y2);
        std::swap(iz1, iz2);
        area2 = -area2;
      }
      const double fx0 = double(x0) / kSub, fx1 = double(x1) / kSub, fx2 = double(x2) / kSub;
      const double fy0 = double(y0) / kSub, fy1 = double(y1) / kSub, fy2 = double(y2) / kSub;
      double area;
      if ((min_x >= 0) & (max_x <= w_fixed) & (min_y >= 0) & (max_y <= h_fixed)) {
        area = double(area2) * (0.5 * kPixelArea);
      } else {
        const double fx[3] = {fx0, fx1, fx2}, fy[3] = {fy0, fy1, fy2};
        area = ClippedArea(fx, fy, width, height);
      }
      // Visible fraction. Covering at least one pixel centre: pixels won over centres covered.
      // Otherwise from samples of the depth buffer (SampleFraction).
      if (covered >= kCoveredMin) {
        const double fraction =
            double(std::min(pixels, covered)) / double(covered);  // (pixels <= covered)
        // Rounded to 11 significant bits (area_code.h): the rows then store each area in 2 bytes.
        put(t, QuantizeArea(area * fraction));
        return;
      }
      const bool one_pixel = ((min_x >> kSubBits) == (max_x >> kSubBits)) &
                             ((min_y >> kSubBits) == (max_y >> kSubBits));
      if (!vector_samples) {
        const double x[3] = {fx0, fx1, fx2}, y[3] = {fy0, fy1, fy2}, iz[3] = {iz0, iz1, iz2};
        emit(t, QuantizeArea(area * SampleFraction(x, y, iz, t, one_pixel, buf)));
      } else {
        const int k = batch.count++;
        batch.x[0][k] = fx0, batch.x[1][k] = fx1, batch.x[2][k] = fx2;
        batch.y[0][k] = fy0, batch.y[1][k] = fy1, batch.y[2][k] = fy2;
        batch.iz[0][k] = iz0, batch.iz[1][k] = iz1, batch.iz[2][k] = iz2;
        batch.id[k] = t;
        batch.one_pixel[k] = one_pixel;
        entries[count++] = {t, k, area};
      }
    };
    const uint32_t first = c * kClusterSize, last = ClusterEnd(c);
    if (!vector_blocks) {
      for (uint32_t t = first; t < last; ++t) measure(t);
    } else {
#if TERRAINFO_X86_VECTOR
      // Eight triangles at a time: the common ones (not listed, not clipped, inside the image)
      // measured and batched by the vector kernel, the others here, each entry in triangle order.
      for (uint32_t t0 = first; t0 < last; t0 += 8) {
        {  // (the kernel's loads wait on memory: the indices 256 triangles ahead, the vertices of
           // one 32 ahead — on a grid-ordered mesh, its rows' vertices — are asked for now)
          const char* ahead =
              reinterpret_cast<const char*>(tris.data() + std::min<size_t>(n - 1, t0 + 256));
          __builtin_prefetch(ahead);
          __builtin_prefetch(ahead + 64);
          const auto& soon = tris[std::min<size_t>(n - 1, t0 + 32)];
          for (int k = 0; k < 3; ++k) __builtin_prefetch(&projected_[soon[k]]);
        }
        const int lanes = static_cast<int>(std::min<uint32_t>(8, last - t0));
        uint32_t listed_lanes = 0;
        for (const uint32_t* q = listed; q != listed_end && *q < t0 + 8; ++q) {
          if (*q >= t0) listed_lanes |= 1u << (*q - t0);
        }
        const int base = batch.count;
        BlockLanes block;
        MeasureBlockAvx512(&tris[t0][0], t0, lanes, &projected_[0].x, w_fixed, h_fixed, cull_back,
                           listed_lanes, batch, block);
        int rank = 0;
        for (uint32_t todo = block.simple | block.special; todo != 0; todo &= todo - 1) {
          const int lane = __builtin_ctz(todo);
          const uint32_t t = t0 + static_cast<uint32_t>(lane);
          if (block.simple & (1u << lane)) {
            entries[count++] = {t, base + rank++, block.area[lane]};
          } else {
            measure(t);
          }
        }
      }
#endif
    }
    if (batch.count > 0) SampleFractionsVector(batch, buf);
    for (int k = 0; k < count; ++k) {
      const Entry& e = entries[k];
      emit(e.t, e.sampled < 0 ? e.value : QuantizeArea(e.value * batch.fraction[e.sampled]));
    }
  }
  clear_listed(listed_end);
  buf.covering.clear();
  HandOver(buf.scratch_ids, m, hits.ids);
  HandOver(buf.scratch_areas, m, hits.areas);
  HandOver(buf.scratch_codes, m, hits.codes);
  hits.area_codes = true;  // every area went through QuantizeArea
  hits.total = (partial[0] + partial[1]) + (partial[2] + partial[3]);
  hits.area_log2_sum = sum_alog;
  hits.has_area_log2_sum = true;
}

// Slow path for triangles that cross the near plane or leave the guard band: clip against the
// near plane in camera space, then draw the fan in fixed point when it fits the guard band and in
// double precision otherwise.
void Rasterizer::DrawClipped(const Camera& cam, uint32_t tri, ItemBuffer& buf) const {
  std::array<Vec3d, 3> in;
  for (int k = 0; k < 3; ++k)
    in[k] = cam.ToCamera(mesh_.vertices[mesh_.triangles[tri][k]].ToDouble());
  const double near = options_.near_m;
  std::array<Vec3d, 4> poly;
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec3d& a = in[k];
    const Vec3d& b = in[(k + 1) % 3];
    const bool a_in = a.z >= near, b_in = b.z >= near;
    if (a_in) poly[n++] = a;
    if (a_in != b_in) {
      const double s = (near - a.z) / (b.z - a.z);
      poly[n++] = a + (b - a) * s;
      poly[n - 1].z = near;
    }
  }
  if (n < 3) return;
  double sx[4], sy[4], iz[4];
  bool fits = true;
  for (int k = 0; k < n; ++k) {
    iz[k] = 1.0 / poly[k].z;
    sx[k] = cam.fx * poly[k].x * iz[k] + cam.cx;
    sy[k] = cam.fy * poly[k].y * iz[k] + cam.cy;
    fits = fits && std::fabs(sx[k]) < kGuardPx && std::fabs(sy[k]) < kGuardPx;
  }
  for (int k = 1; k + 1 < n; ++k) {
    const int v[3] = {0, k, k + 1};
    if (fits) {
      ScreenTri<int64_t> st;
      for (int q = 0; q < 3; ++q) {
        st.x[q] = RoundToInt(sx[v[q]] * kSub);
        st.y[q] = RoundToInt(sy[v[q]] * kSub);
        st.iz[q] = iz[v[q]];
      }
      DrawTri(st, tri, options_.cull, buf);
    } else {
      ScreenTri<double> st;
      for (int q = 0; q < 3; ++q) {
        st.x[q] = sx[v[q]] * kSub;
        st.y[q] = sy[v[q]] * kSub;
        st.iz[q] = iz[v[q]];
      }
      DrawTri(st, tri, options_.cull, buf);
    }
  }
}

}  // namespace terrainfo

namespace terrainfo {

namespace {

class ItemWorker : public EngineWorker {
 public:
  ItemWorker(const Mesh& mesh, const RasterOptions& options, std::unique_ptr<ItemSource> source)
      : rasterizer_(mesh, options),
        area_(options.area),
        source_(std::move(source)),
        counts_(mesh.triangles.size(), 0) {}
  void Render(const Camera& camera, ViewHits& hits) override {
    if (area_.mode == AreaMode::kSupersample) return RenderTiles(camera, hits);
    Items(camera);
    if (area_.mode == AreaMode::kAnalytic) {
      if (source_) {
        // The source's items decide which centres a triangle won; the rasterizer's pass says at
        // how many of its centres it is hidden (covered minus won there). Coverage becomes
        // won + hidden, so a centre on an edge that the two engines give to different neighbours
        // biases neither (won / covered with the rasterizer's coverage would lose it).
        rasterizer_.Cover(camera, buffer_);
        for (uint32_t id : buffer_.own_items) {
          if (id != ItemBuffer::kEmpty) --buffer_.coverage[id];
        }
      }
      for (uint32_t id : buffer_.items) {
        if (id == ItemBuffer::kEmpty) continue;
        const uint32_t before = counts_[id]++;
        if (source_) {
          if (before == 0) buffer_.covering.push_back(id);  // perhaps not covered here
          ++buffer_.coverage[id];
        }
      }
      if (source_) {  // MeasureAnalytic reads the list ascending, each triangle once
        std::vector<uint32_t>& list = buffer_.covering;
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
      }
      rasterizer_.MeasureAnalytic(buffer_, counts_, hits);
      return;
    }
    CountItems(buffer_, counts_, hits);
  }

 private:
  void Items(const Camera& camera) {
    if (source_) {
      source_->RenderItems(camera, buffer_);
    } else {
      rasterizer_.Render(camera, buffer_);
    }
  }

  // supersample:K — pixel counts of the K×K tiles, in tile order, divided by K².
  void RenderTiles(const Camera& camera, ViewHits& hits) {
    hits.Clear();
    const int k = area_.factor;
    for (int ty = 0; ty < k; ++ty) {
      for (int tx = 0; tx < k; ++tx) {
        Items(TileCamera(camera, k, tx, ty));
        for (uint32_t id : buffer_.items) {
          if (id != ItemBuffer::kEmpty && counts_[id]++ == 0) hits.ids.push_back(id);
        }
      }
    }
    const double scale = 1.0 / (static_cast<double>(k) * k);
    hits.unit = scale;
    hits.areas.resize(hits.ids.size());
    for (size_t n = 0; n < hits.ids.size(); ++n) {
      hits.areas[n] = counts_[hits.ids[n]] * scale;
      counts_[hits.ids[n]] = 0;
      hits.total += hits.areas[n];
    }
  }

  Rasterizer rasterizer_;
  AreaSpec area_;
  std::unique_ptr<ItemSource> source_;  // null: the rasterizer draws the items
  ItemBuffer buffer_;
  std::vector<uint32_t> counts_;
};

}  // namespace

void CountItems(const ItemBuffer& buffer, std::vector<uint32_t>& counts, ViewHits& hits) {
  hits.Clear();
  for (uint32_t id : buffer.items) {
    if (id == ItemBuffer::kEmpty) continue;
    if (counts[id]++ == 0) hits.ids.push_back(id);
  }
  hits.areas.resize(hits.ids.size());
  hits.unit = 1.0;
  double total = 0;
  for (size_t k = 0; k < hits.ids.size(); ++k) {
    const uint32_t c = counts[hits.ids[k]];
    counts[hits.ids[k]] = 0;
    hits.areas[k] = c;
    total += c;
  }
  hits.total = total;
}

Camera TileCamera(const Camera& view, int factor, int tx, int ty) {
  Camera tile = view;
  tile.fx = view.fx * factor;
  tile.fy = view.fy * factor;
  tile.cx = view.cx * factor - static_cast<double>(tx) * view.width;
  tile.cy = view.cy * factor - static_cast<double>(ty) * view.height;
  return tile;
}

RasterEngine::RasterEngine(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options) {
  options_.Check();
}

std::unique_ptr<EngineWorker> RasterEngine::NewWorker() const {
  return NewItemWorker(mesh_, options_, nullptr);
}

std::unique_ptr<EngineWorker> NewItemWorker(const Mesh& mesh, const RasterOptions& options,
                                            std::unique_ptr<ItemSource> source) {
  return std::make_unique<ItemWorker>(mesh, options, std::move(source));
}

}  // namespace terrainfo
