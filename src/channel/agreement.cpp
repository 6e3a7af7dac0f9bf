#include "src/channel/agreement.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include "src/core/parallel_for.h"

namespace terrainfo {

namespace {

struct StudyPoint {
  double x;  // pixels per visible triangle (pixel counting) or image side in pixels (analytic)
  double spearman[3];
};

// Lower envelope of the study's measurements (docs/convergence.md, `bash
// tests/bench/convergence_study.sh`), per area mode, sorted by x: at each studied point the worst
// terrain's Spearman for I1, I2, I3.
#include "src/channel/agreement_table.inc"

std::optional<AgreementEstimate> Interpolate(std::span<const StudyPoint> table, double x) {
  if (table.empty() || !(x > 0)) return std::nullopt;
  AgreementEstimate e;
  if (x <= table.front().x || x >= table.back().x) {
    const StudyPoint& p = x <= table.front().x ? table.front() : table.back();
    std::copy(p.spearman, p.spearman + 3, e.spearman);
    e.outside_study = x < table.front().x || x > table.back().x;
    return e;
  }
  size_t k = 1;
  while (table[k].x < x) ++k;
  const StudyPoint &a = table[k - 1], &b = table[k];
  const double t = std::log(x / a.x) / std::log(b.x / a.x);
  for (int m = 0; m < 3; ++m) e.spearman[m] = a.spearman[m] + t * (b.spearman[m] - a.spearman[m]);
  return e;
}

}  // namespace

std::optional<AgreementEstimate> EstimateAgreement(const AreaSpec& area,
                                                   double pixels_per_visible_triangle,
                                                   int resolution_px) {
  switch (area.mode) {
    case AreaMode::kAnalytic: return Interpolate(kAnalyticStudy, resolution_px);
    case AreaMode::kPixels: return Interpolate(kPixelStudy, pixels_per_visible_triangle);
    case AreaMode::kSupersample:
      return Interpolate(kPixelStudy, pixels_per_visible_triangle * area.factor * area.factor);
  }
  return std::nullopt;
}

}  // namespace terrainfo

namespace terrainfo {

std::vector<size_t> AgreementSampleViews(size_t num_views) {
  const size_t k = std::min(num_views, std::max<size_t>(8, (num_views + 7) / 14));
  std::vector<size_t> views;
  for (size_t j = 0; j < k; ++j) {
    views.push_back(std::min(
        num_views - 1, static_cast<size_t>((double(j) + 0.5) * double(num_views) / double(k))));
  }
  return views;
}

ViewSample AgreementSampleBySize(const std::vector<ViewStats>& views) {
  const size_t k = AgreementSampleViews(views.size()).size();
  std::vector<double> size(views.size(), 0.0);
  double total = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    if (views[v].total > 0)
      size[v] = double(views[v].hits) * double(views[v].hits) / views[v].total;
    total += size[v];
  }
  ViewSample sample;
  if (!(total > 0) || k == 0) return sample;
  // Systematic PPS: points (j + 1/2)·Σx/k on the cumulated sizes; a view over Σx/k is drawn once,
  // with π_v = 1.
  double cumulated = 0;
  size_t j = 0;
  for (size_t v = 0; v < views.size() && j < k; ++v) {
    const double next = cumulated + size[v];
    bool drawn = false;
    while (j < k && (double(j) + 0.5) * total / double(k) < next) {
      drawn = true;
      ++j;
    }
    if (drawn) {
      sample.views.push_back(v);
      sample.inclusion.push_back(std::min(1.0, double(k) * size[v] / total));
    }
    cumulated = next;
  }
  return sample;
}

TileDraw DrawAgreementTile(const std::vector<double>& tile_sizes, double u) {
  const size_t n = tile_sizes.size();
  TileDraw draw;
  if (n == 0) return draw;
  double total = 0;
  for (const double x : tile_sizes) total += std::max(0.0, x);
  // q_t = (1 − w)·x_t / Σx + w / n: in proportion to size, and never below w / n (a tile whose
  // triangles' centroids all lie outside it may still hold parts of them).
  constexpr double kEven = 0.1;
  const double w = total > 0 ? kEven : 1.0;
  double cumulated = 0;
  for (size_t t = 0; t < n; ++t) {
    const double q =
        (1 - w) * (total > 0 ? std::max(0.0, tile_sizes[t]) / total : 0.0) + w / double(n);
    cumulated += q;
    draw.tile = int(t);
    draw.probability = q;
    if (u < cumulated) break;
  }
  return draw;
}

PixelRect AgreementTileBounds(int width, int height, int tiles_per_side, int tile) {
  const int t = std::max(1, tiles_per_side), tx = tile % t, ty = tile / t;
  auto cut = [t](int side, int i) { return int(int64_t(side) * i / t); };
  return {cut(width, tx), cut(height, ty), cut(width, tx + 1), cut(height, ty + 1)};
}

namespace {

double XLog2X(double a) { return a > 0 ? a * std::log2(a) : 0.0; }

}  // namespace

FineChanges EstimateFineChanges(const PolygonalMeasures& m, size_t num_views,
                                const std::vector<size_t>& views, double fine_area_scale,
                                const FineUnitSource& units, const FineChangeOptions& options) {
  const size_t n = m.p.size(), k = views.size();
  const std::vector<uint32_t>* const compared = options.compared;
  const size_t count = compared ? compared->size() : n;
  // Position of each triangle among those compared (kNone: not compared).
  constexpr uint32_t kNone = 0xFFFFFFFFu;
  std::vector<uint32_t> position;
  if (compared) {
    position.assign(n, kNone);
    for (size_t i = 0; i < count; ++i) {
      if ((*compared)[i] < n) position[(*compared)[i]] = uint32_t(i);
    }
  }
  const auto position_of = [&](uint32_t z) -> uint32_t {
    return z >= n ? kNone : compared ? position[z] : z;
  };
  FineChanges out;
  for (int q = 0; q < 3; ++q) {
    out.half_a[q].assign(count, 0.0f);
    out.half_b[q].assign(count, 0.0f);
    out.sum_sq[q].assign(count, 0.0f);
  }
  out.num_views = num_views;
  out.sampled_views = k;
  if (k < 2 || n == 0 || !(m.total_area > 0)) return out;
  const double total = m.total_area, log_total = std::log2(total);
  const double hv = m.entropy_views_bits, hz = m.entropy_triangles_bits;
  const size_t k_a = (k + 1) / 2, k_b = k / 2;
  const double share_a = double(k_a) / double(k), share_b = double(k_b) / double(k);
  // The two halves (even- and odd-numbered units) on up to two threads, each with its own
  // scratch and its own Σ δ² / π (added after).
  std::vector<float> sum_sq_odd[3];
  std::vector<uint8_t> changed(count, 0), changed_odd;
  auto half_of = [&](size_t parity) {
    std::vector<float>* const half = parity == 0 ? out.half_a : out.half_b;
    std::vector<float>* const sum_sq = parity == 0 ? out.sum_sq : sum_sq_odd;
    std::vector<uint8_t>& changed_here = parity == 0 ? changed : changed_odd;
    if (parity == 1) {
      for (int q = 0; q < 3; ++q) sum_sq_odd[q].assign(count, 0.0f);
      changed_odd.assign(count, 0);
    }
    // Per compared triangle: a (run row) and b (finer row) of the unit at hand.
    std::vector<double> a(count, 0.0), b(count, 0.0);
    std::vector<uint8_t> touched(count, 0);
    std::vector<uint32_t> list;
    for (size_t j = parity; j < k; j += 2) {
      const size_t v = views[j];
      if (v >= m.views.size()) continue;
      const FineUnit unit = units(j, int(parity));
      const double pi = unit.inclusion > 0 ? unit.inclusion : 1.0;
      const float scale = static_cast<float>(1.0 / (pi * (parity == 0 ? share_a : share_b)));
      const float square_scale = static_cast<float>(1.0 / pi);
      const double log_at = m.views[v].total > 0 ? std::log2(m.views[v].total) : 0.0;
      const double hzv = m.views[v].entropy_bits;
      list.clear();
      auto add = [&](const ViewHits& row, std::vector<double>& to, double factor) {
        for (size_t e = 0; e < row.size(); ++e) {
          const uint32_t p = position_of(row.ids[e]);
          if (p == kNone) continue;
          if (!touched[p]) {
            touched[p] = 1;
            list.push_back(p);
          }
          to[p] += row.areas[e] * factor;
        }
      };
      if (unit.part) {
        // Only the tile's triangles change: their entries of the view's row are looked up, the
        // rest of the row (outside the tile) is the same at both resolutions.
        add(*unit.part, b, -1.0);
        add(*unit.fine, b, fine_area_scale);
        const ViewHits& row = *unit.base;
        for (size_t e = 0; e < row.size(); ++e) {
          const uint32_t p = position_of(row.ids[e]);
          if (p != kNone && touched[p]) {
            a[p] += row.areas[e];
            b[p] += row.areas[e];
          }
        }
      } else {
        add(*unit.base, a, 1.0);
        add(*unit.fine, b, fine_area_scale);
      }
      for (const uint32_t p : list) {
        const double az = a[p], bz = std::max(0.0, b[p]);
        a[p] = b[p] = 0;
        touched[p] = 0;
        const uint32_t z = compared ? (*compared)[p] : p;
        if (!m.seen[z] || az == bz) continue;
        // The run's sums of triangle z, from its measures (docs/method.md §4).
        const double s = m.p[z] * total, log_s = std::log2(s);
        const double l = s * (m.i2[z] - hv + log_s);              // L_z
        const double pz = l - s * (m.i1[z] + log_s - log_total);  // P_z
        const double qs = s * (hz - m.i3[z]);                     // Q_z
        const double s2 = s - az + bz;
        if (!(s2 > 0)) continue;
        const double l2 = l - XLog2X(az) + XLog2X(bz);
        const double p2 = pz + (bz - az) * log_at, q2 = qs + (bz - az) * hzv;
        const double log_s2 = std::log2(s2);
        const double d[3] = {(l2 - p2) / s2 - log_s2 + log_total - m.i1[z],
                             hv - log_s2 + l2 / s2 - m.i2[z], hz - q2 / s2 - m.i3[z]};
        for (int q = 0; q < 3; ++q) {
          half[q][p] += scale * static_cast<float>(d[q]);
          sum_sq[q][p] += square_scale * static_cast<float>(d[q] * d[q]);
        }
        changed_here[p] = 1;
      }
    }
  };
  ParallelFor(2, std::max(1, options.threads), [&](size_t parity) { half_of(parity); });
  for (int q = 0; q < 3; ++q)
    for (size_t p = 0; p < count; ++p) out.sum_sq[q][p] += sum_sq_odd[q][p];
  for (size_t p = 0; p < count; ++p) out.changed_triangles += changed[p] | changed_odd[p];
  return out;
}

FineChanges EstimateFineChanges(const PolygonalMeasures& m, size_t num_views,
                                const std::vector<size_t>& views,
                                const std::vector<double>& inclusion,
                                const std::vector<const ViewHits*>& base,
                                const std::vector<const ViewHits*>& fine, double fine_area_scale,
                                const std::vector<const ViewHits*>* part,
                                const FineChangeOptions& options) {
  return EstimateFineChanges(
      m, num_views, views, fine_area_scale,
      [&](size_t j, int) {
        return FineUnit{base[j], part ? (*part)[j] : nullptr, fine[j],
                        j < inclusion.size() ? inclusion[j] : 1.0};
      },
      options);
}

double MeasuredSpearman(const std::vector<double>& run, const std::vector<float>& a,
                        const std::vector<float>& b, const std::vector<float>& sum_sq,
                        size_t num_views, size_t sampled_views) {
  const size_t n = run.size();
  if (n < 2 || a.size() != n || b.size() != n || sum_sq.size() != n || sampled_views < 2)
    return NAN;
  const double big_n = double(num_views), cross_weight = (big_n - 1) / big_n;
  const double square_weight = 1.0;  // sum_sq is already weighted by 1/π
  // Sorted as (value, triangle) pairs: contiguous keys sort several times faster than an order
  // of indices compared through the values; ties in triangle order, as before.
  std::vector<std::pair<double, uint32_t>> pairs(n);
  for (uint32_t z = 0; z < n; ++z) pairs[z] = {run[z], z};
  std::sort(pairs.begin(), pairs.end());
  std::vector<uint32_t> order(n);
  std::vector<double> sorted(n);
  for (size_t r = 0; r < n; ++r) {
    sorted[r] = pairs[r].first;
    order[r] = pairs[r].second;
  }
  pairs = {};
  const size_t groups = std::clamp<size_t>(n / 500, 1, 200);
  double deficit = 0;
  for (size_t g = 0; g < groups; ++g) {
    const size_t lo = g * n / groups, hi = (g + 1) * n / groups;
    if (hi - lo < 2) continue;
    const double count = double(hi - lo);
    double mean_a = 0, mean_b = 0;
    for (size_t r = lo; r < hi; ++r) {
      mean_a += a[order[r]];
      mean_b += b[order[r]];
    }
    mean_a /= count;
    mean_b /= count;
    // Σ_z (e_z − ē)² = Σ_z e_z² − count·ē², e_z² estimated by (N−1)/N·a·b + N/k·Σ_j δ_j².
    double squares = 0;
    for (size_t r = lo; r < hi; ++r) {
      const uint32_t z = order[r];
      squares += cross_weight * double(a[z]) * double(b[z]) + square_weight * double(sum_sq[z]);
    }
    const double spread = std::max(0.0, squares - count * mean_a * mean_b);
    // The run's density of values about the group: its share of the triangles over a window of
    // half-width h, h the larger of the group's half-width and its rms change — the span over
    // which the changes move the group's triangles. Over the group alone, a group of (nearly)
    // tied values — triangles seen by one view share the largest I2 up to rounding — would have
    // a density without bound; over the changes' span, one triangle's rank moves by at most
    // about the window's count.
    const double width = sorted[std::min(hi, n - 1)] - sorted[lo];
    const double h = std::max(0.5 * width, std::sqrt(spread / count));
    if (!(h > 0)) continue;
    const double centre = 0.5 * (sorted[lo] + sorted[std::min(hi, n - 1)]);
    const size_t in_window = size_t(std::upper_bound(sorted.begin(), sorted.end(), centre + h) -
                                    std::lower_bound(sorted.begin(), sorted.end(), centre - h));
    const double density = double(in_window) / double(n) / (2 * h);
    deficit += density * density * spread;
  }
  return std::clamp(1.0 - 6.0 / double(n) * deficit, -1.0, 1.0);
}

}  // namespace terrainfo
