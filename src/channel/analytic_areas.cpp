// Analytic areas (rasterizer.h Rasterizer::MeasureAnalytic): per triangle of the view just
// rendered, its exact projected area clipped to the image times its visible fraction, from the
// pixels it won over the centres it covers or, for a triangle covering no centre, from samples of
// the depth buffer — eight triangles at a time where the CPU has AVX-512 (analytic_avx512.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "src/channel/analytic_avx512.h"
#include "src/channel/area_code.h"
#include "src/channel/raster_internal.h"
#include "src/channel/rasterizer.h"

namespace terrainfo {

using raster::BlockLanes;
using raster::kShare;
using raster::kSub;
using raster::kSubBits;
using raster::SampleBatch;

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

// SampleFraction for every triangle of the batch, eight at a time: the vector kernel.
void SampleFractionsVector(SampleBatch& b, const ItemBuffer& buf) {
#if TERRAINFO_X86_VECTOR
  raster::SampleFractionsAvx512(b, buf);
#else  // (not reached: vector_samples_ is false without the kernel)
  for (int c = 0; c < b.count; ++c) {
    const double x[3] = {b.x[0][c], b.x[1][c], b.x[2][c]}, y[3] = {b.y[0][c], b.y[1][c], b.y[2][c]};
    const double iz[3] = {b.iz[0][c], b.iz[1][c], b.iz[2][c]};
    b.fraction[c] = SampleFraction(x, y, iz, b.id[c], b.one_pixel[c] != 0, buf);
  }
#endif
}

}  // namespace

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
        raster::MeasureBlockAvx512(&tris[t0][0], t0, lanes, &projected_[0].x, w_fixed, h_fixed,
                                   cull_back, listed_lanes, batch, block);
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

}  // namespace terrainfo
