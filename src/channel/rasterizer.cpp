// The rasterizer's core (rasterizer.h): the item buffer with its depth test — vertex projection,
// the drawing of the visible clusters' triangles in exact fixed point, and the near-plane and
// guard-band slow path. Clusters: raster_clusters.cpp; analytic areas: analytic_areas.cpp.
#include "src/channel/rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "src/channel/raster_internal.h"
#include "src/core/error.h"

namespace terrainfo {

using raster::kBehind;
using raster::kGuardPx;
using raster::kSub;
using raster::kSubBits;
using raster::Orient;
using raster::OwnsTies;
using raster::RoundToInt;
using raster::SnappedVertex;
using raster::SnapVertex;

namespace {

// Smallest pixel index whose centre (i·256 + 128) is >= v, and largest whose centre is <= v.
// C++20 defines >> on negative values as an arithmetic shift, i.e. floor division by 256.
inline int64_t FirstCentreAtOrAfter(int64_t v) { return (v - kSub / 2 + kSub - 1) >> kSubBits; }
inline int64_t LastCentreAtOrBefore(int64_t v) { return (v - kSub / 2) >> kSubBits; }

// A triangle ready to rasterize: positions in 1/256-pixel units (int64 exact, or double for the
// guard-band fallback) and 1/z per vertex.
template <typename T>
struct ScreenTri {
  T x[3], y[3];
  double iz[3];
};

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

Rasterizer::Rasterizer(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options) {
  options_.Check();
  vector_samples_ = options_.vector_samples && VectorSamplesAvailable();
  BuildClusters();
}

[[gnu::always_inline]] inline void Rasterizer::ProjectVertex(const Camera& cam, uint32_t k) {
  const SnappedVertex s = SnapVertex(cam, mesh_.vertices[k], options_.near_m);
  projected_[k] = {s.x, s.y, s.inv_z, s.flags};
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
      const uint32_t last = ClusterEnd(c);
      for (uint32_t t = c * kClusterSize; t < last; ++t) {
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
