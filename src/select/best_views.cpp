#include "src/select/best_views.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "src/channel/measures.h"
#include "src/core/error.h"
#include "src/core/memory_budget.h"
#include "src/core/parallel_for.h"
#include "src/core/stop.h"
#include "src/core/tasks.h"
#include "src/core/text.h"

namespace terrainfo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTieRelative = 1e-12;

// The transpose of the channel: per triangle, the views that see it and their weights
// p(v|z) I'k(z) = a_z(v) I'k(z) / S_z.
struct Transpose {
  std::vector<uint64_t> begin;
  // Default-initialised arrays: every slot is written once by BuildTranspose, so zero-filling
  // hundreds of megabytes first would only double the memory traffic.
  std::unique_ptr<uint32_t[]> view;
  std::unique_ptr<double[]> weight;
};

// p(v|z) I'k(z) of one channel entry: always this expression, so that every use gives the same
// bits.
inline double Weight(double area, double sum, double importance) { return area / sum * importance; }

// Builds the transpose and, in the same pass over the rows, each view's score over the
// uncovered triangles and its count of them.
Transpose BuildTranspose(const SparseChannel& ch, const ChannelTriangleStats& s,
                         const std::vector<double>& importance, const std::vector<uint8_t>& covered,
                         int threads_requested, std::vector<double>& score,
                         std::vector<uint64_t>& uncovered) {
  Transpose t;
  t.begin.assign(ch.num_triangles + 1, 0);
  for (uint32_t z : ch.ids) ++t.begin[z + 1];
  for (size_t z = 0; z < ch.num_triangles; ++z) t.begin[z + 1] += t.begin[z];
  std::vector<uint64_t> fill(t.begin.begin(), t.begin.end() - 1);
  t.view.reset(new uint32_t[ch.NumNonzeros()]);
  t.weight.reset(new double[ch.NumNonzeros()]);
  AdviseHugePages(t.view.get(), ch.NumNonzeros() * sizeof(uint32_t));
  AdviseHugePages(t.weight.get(), ch.NumNonzeros() * sizeof(double));
  const size_t nv = ch.NumViews();
  const auto put = [&](size_t v, uint64_t k) {
    const uint32_t z = ch.ids[k];
    const uint64_t slot = fill[z]++;
    t.view[slot] = static_cast<uint32_t>(v);
    t.weight[slot] = Weight(ch.areas[k], s.sum[z], importance[z]);
  };
  // Rows with ascending ids (analytic rows always) are transposed one block of triangles at a
  // time, so that the slots being filled stay in cache; other rows are scattered directly. Either
  // way each triangle's views come in view order.
  bool ascending = true;
  for (size_t v = 0; v < nv && ascending; ++v) {
    for (uint64_t k = ch.row_begin[v] + 1; k < ch.row_begin[v + 1]; ++k) {
      if (ch.ids[k] <= ch.ids[k - 1]) {
        ascending = false;
        break;
      }
    }
  }
  const int threads = ResolveThreads(threads_requested);
  if (ascending) {
    // Blocks of triangles whose slots fit in cache; each block finds its part of every row by
    // binary search, so that the blocks are independent and may run on several threads.
    constexpr size_t kBlockSlots = size_t{1} << 17;  // ~1.5 MB of view ids and weights
    std::vector<size_t> block_start = {0};
    while (block_start.back() < ch.num_triangles) {
      const size_t z0 = block_start.back();
      size_t z1 = z0 + 1;
      while (z1 < ch.num_triangles && t.begin[z1 + 1] - t.begin[z0] <= kBlockSlots) ++z1;
      block_start.push_back(z1);
    }
    ParallelFor(block_start.size() - 1, threads, [&](size_t b) {
      const uint32_t z0 = static_cast<uint32_t>(block_start[b]);
      const uint32_t z1 = static_cast<uint32_t>(block_start[b + 1]);
      for (size_t v = 0; v < nv; ++v) {
        const uint32_t* row = ch.ids.data() + ch.row_begin[v];
        const uint32_t* row_end = ch.ids.data() + ch.row_begin[v + 1];
        for (const uint32_t* k = std::lower_bound(row, row_end, z0); k < row_end && *k < z1; ++k) {
          put(v, static_cast<uint64_t>(k - ch.ids.data()));
        }
      }
    });
  } else {
    for (size_t v = 0; v < nv; ++v) {
      for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) put(v, k);
    }
  }
  score.assign(nv, 0.0);
  uncovered.assign(nv, 0);
  ParallelFor(nv, threads, [&](size_t v) {  // each view's sum in stored order, on one thread
    double sum = 0;
    uint64_t open = 0;
    for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) {
      const uint32_t z = ch.ids[k];
      if (covered[z]) continue;
      sum += Weight(ch.areas[k], s.sum[z], importance[z]);
      ++open;
    }
    score[v] = sum;
    uncovered[v] = open;
  });
  return t;
}

bool Covers(const CoverageCriterion& c, double area, double max_area) {
  return c.quality ? area / max_area > c.tau : area > 0;
}

// The allowed, unselected view with the highest score among those that still see an uncovered
// triangle; ties (within kTieRelative of the maximum) go to the lowest index. -1 when none.
int64_t PickView(const std::vector<double>& score, const std::vector<uint64_t>& uncovered,
                 const std::vector<uint8_t>& selectable) {
  double best = -std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < score.size(); ++v) {
    if (selectable[v] && uncovered[v] > 0) best = std::max(best, score[v]);
  }
  if (!std::isfinite(best)) return -1;
  const double floor = best - kTieRelative * std::max(std::abs(best), 1e-300);
  for (size_t v = 0; v < score.size(); ++v) {
    if (selectable[v] && uncovered[v] > 0 && score[v] >= floor) return static_cast<int64_t>(v);
  }
  return -1;
}

}  // namespace

std::string CoverageCriterion::Name() const {
  return quality ? "quality:" + FormatDouble(tau) : "any";
}

ViewScore ParseViewScore(const std::string& text) {
  if (text == "vq1") return ViewScore::kVq1;
  if (text == "vq2") return ViewScore::kVq2;
  if (text == "vq3") return ViewScore::kVq3;
  throw FieldError("score", text, "expected vq1, vq2 or vq3");
}

const char* ViewScoreName(ViewScore s) {
  return s == ViewScore::kVq1 ? "vq1" : s == ViewScore::kVq2 ? "vq2" : "vq3";
}

CoverageCriterion ParseCriterion(const std::string& text) {
  CoverageCriterion c;
  if (text == "any") return c;
  c.quality = true;
  if (text == "quality") return c;
  if (text.rfind("quality:", 0) == 0) {
    const auto tau = ParseDouble(text.substr(8));
    if (tau && *tau >= 0 && *tau < 1) {
      c.tau = *tau;
      return c;
    }
  }
  throw FieldError("criterion", text, "expected any, quality or quality:T with 0 <= T < 1");
}

void BestViewsOptions::Check() const {
  if (max_views < 1)
    throw FieldError("max_views", std::to_string(max_views), "expected at least 1 view");
  if (!(coverage_target > 0 && coverage_target <= 1)) {
    throw FieldError("coverage_target", FormatDouble(coverage_target),
                     "expected a fraction in (0, 1]");
  }
  if (criterion.quality && !(criterion.tau >= 0 && criterion.tau < 1)) {
    throw FieldError("criterion", criterion.Name(), "expected 0 <= T < 1");
  }
}

// α only affects the Tsallis fields, unused here.
TriangleStatsBuilder::TriangleStatsBuilder(size_t nz) : accumulator_(nz, 0.6) {
  stats_.sum.assign(nz, 0.0);
  stats_.max.assign(nz, 0.0);
}

void TriangleStatsBuilder::AddRow(const ViewHits& row) {
  ChannelTriangleStats& s = stats_;
  for (size_t k = 0; k < row.size(); ++k) {
    s.sum[row.ids[k]] += row.areas[k];
    s.max[row.ids[k]] = std::max(s.max[row.ids[k]], row.areas[k]);
  }
  accumulator_.AddView(row);
}

ChannelTriangleStats TriangleStatsBuilder::Finish() {
  ChannelTriangleStats s = std::move(stats_);
  PolygonalMeasures m = accumulator_.Finish();
  s.i1 = std::move(m.i1);
  s.i2 = std::move(m.i2);
  s.i3 = std::move(m.i3);
  s.seen = std::move(m.seen);
  s.total_area = m.total_area;
  return s;
}

ChannelTriangleStats ComputeTriangleStats(const SparseChannel& ch) {
  TriangleStatsBuilder builder(ch.num_triangles);
  ViewHits row;
  for (size_t v = 0; v < ch.NumViews(); ++v) {
    ch.GetRow(v, row);
    builder.AddRow(row);
  }
  return builder.Finish();
}

std::vector<double> ScaledImportance(const ChannelTriangleStats& s, ViewScore score) {
  const std::vector<double>& f = score == ViewScore::kVq1   ? s.i1
                                 : score == ViewScore::kVq2 ? s.i2
                                                            : s.i3;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t z = 0; z < f.size(); ++z) {
    if (!s.seen[z]) continue;
    lo = std::min(lo, f[z]);
    hi = std::max(hi, f[z]);
  }
  const double inv_range = hi > lo ? 1.0 / (hi - lo) : 0.0;
  std::vector<double> out(f.size(), 0.0);
  for (size_t z = 0; z < f.size(); ++z) {
    if (!s.seen[z]) continue;
    const double scaled = (f[z] - lo) * inv_range;
    out[z] = score == ViewScore::kVq3 ? 1.0 - scaled : scaled;
  }
  return out;
}

double CoverageOf(const ChannelTriangleStats& s, const std::vector<uint8_t>& covered) {
  double num = 0, den = 0;
  for (size_t z = 0; z < s.max.size(); ++z) {
    if (!s.seen[z]) continue;
    den += s.max[z];
    if (covered[z]) num += s.max[z];
  }
  return den > 0 ? num / den : 0.0;
}

std::vector<uint8_t> CoveredBy(const SparseChannel& ch, const ChannelTriangleStats& s,
                               const std::vector<size_t>& views, const CoverageCriterion& c) {
  std::vector<uint8_t> covered(ch.num_triangles, 0);
  for (size_t v : views) {
    for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) {
      if (Covers(c, ch.areas[k], s.max[ch.ids[k]])) covered[ch.ids[k]] = 1;
    }
  }
  return covered;
}

BestViewsResult SelectBestViews(const SparseChannel& ch, const ChannelTriangleStats& s,
                                const std::vector<double>& importance,
                                const BestViewsOptions& options,
                                const std::vector<uint8_t>* allowed,
                                const std::vector<uint8_t>* initially_covered) {
  options.Check();
  const size_t nv = ch.NumViews(), nz = ch.num_triangles;
  BestViewsResult r;
  r.covered = initially_covered ? *initially_covered : std::vector<uint8_t>(nz, 0);
  std::vector<double> score;
  std::vector<uint64_t> uncovered;
  const Transpose t =
      BuildTranspose(ch, s, importance, r.covered, options.threads, score, uncovered);
  std::vector<uint8_t> selectable(nv, 1);
  if (allowed) selectable = *allowed;
  for (size_t z = 0; z < nz; ++z) {
    if (s.seen[z]) r.total_importance += importance[z];
  }

  r.initial_coverage = CoverageOf(s, r.covered);
  double coverage = r.initial_coverage, cumulative = 0;
  r.stop_reason = "no view sees an uncovered triangle";
  for (;;) {
    CheckStop();  // between steps: a job stopped from outside (core/stop.h)
    if (r.steps.size() >= options.max_views) {
      r.stop_reason = "n";
      break;
    }
    if (coverage >= options.coverage_target) {
      r.stop_reason = "coverage";
      break;
    }
    const int64_t pick = PickView(score, uncovered, selectable);
    if (pick < 0) break;
    const size_t v = static_cast<size_t>(pick);
    selectable[v] = 0;
    BestViewsStep step;
    step.view = v;
    for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) {
      const uint32_t z = ch.ids[k];
      if (!r.covered[z])
        step.gain += Weight(ch.areas[k], s.sum[z], importance[z]);  // in stored order
    }
    for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) {
      const uint32_t z = ch.ids[k];
      if (r.covered[z] || !Covers(options.criterion, ch.areas[k], s.max[z])) continue;
      r.covered[z] = 1;
      ++step.newly_covered;
      for (uint64_t j = t.begin[z]; j < t.begin[z + 1]; ++j) {
        score[t.view[j]] -= t.weight[j];
        --uncovered[t.view[j]];
      }
    }
    cumulative += step.gain;
    coverage = CoverageOf(s, r.covered);  // summed afresh in triangle order: re-derivable exactly
    step.cumulative_gain = cumulative;
    step.coverage = coverage;
    r.steps.push_back(step);
  }

  r.best_view.assign(nz, -1);
  r.best_quality.assign(nz, kNaN);
  for (const BestViewsStep& step : r.steps) {
    for (uint64_t k = ch.row_begin[step.view]; k < ch.row_begin[step.view + 1]; ++k) {
      const uint32_t z = ch.ids[k];
      const double q = ch.areas[k] / s.max[z];
      if (r.best_view[z] < 0 || q > r.best_quality[z]) {
        r.best_view[z] = static_cast<int64_t>(step.view);
        r.best_quality[z] = q;
      }
    }
  }
  return r;
}

}  // namespace terrainfo
