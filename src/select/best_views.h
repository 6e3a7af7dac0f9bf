#pragma once
// N best views with coverage-quality discarding (docs/method.md §7), on a sparse channel.
//
// Quality of triangle z in view v: q = a_z(v)/m_z, m_z = max_v a_z(v). A triangle is covered once
// a selected view sees it (criterion `any`) or sees it with q > τ (`quality:τ`).
// Coverage = Σ_{covered} m_z / Σ_{seen} m_z.
// Greedy: pick argmax_v Σ_{z not covered, z ∈ v} p(v|z) I'k(z) over the allowed, unselected views
// that see at least one uncovered triangle (ties → lowest view index: scores within 1e-12 relative
// of the maximum count as tied); mark what it covers; record its gain (that sum, recomputed from
// its row in stored order), cumulative gain and coverage; stop at N views, at the coverage target,
// or when no view sees an uncovered triangle. A target already reached selects nothing.
//
// Incremental: the channel's transpose lists, per triangle, the views that see it with their
// weight p(v|z) I'k(z); covering a triangle subtracts its weight from those views' scores only,
// so the whole run is O(nonzeros) plus O(views) per step for the argmax.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "src/channel/channel_file.h"
#include "src/channel/measures.h"
#include "src/core/error.h"

namespace terrainfo {

enum class ViewScore { kVq1, kVq2, kVq3 };

struct CoverageCriterion {
  bool quality = false;      // false: `any`; true: `quality:τ`
  double tau = 0.5;          // quality threshold τ in [0, 1)
  std::string Name() const;  // "any" or "quality:0.5"
};

// "vq1" | "vq2" | "vq3"; FieldError for the field "score" otherwise.
ViewScore ParseViewScore(const std::string& text);
const char* ViewScoreName(ViewScore s);
// "any" | "quality" (τ = 0.5) | "quality:τ"; FieldError for the field "criterion" otherwise.
CoverageCriterion ParseCriterion(const std::string& text);

struct BestViewsOptions {
  ViewScore score = ViewScore::kVq1;  // which I'k weighs the triangles
  size_t max_views = 10;              // N ≥ 1
  CoverageCriterion criterion;        // default quality:0.5
  double coverage_target = 0.9;       // in (0, 1]
  int threads = 0;                    // threads building the transpose (0: every core); the
                                      // selection does not depend on it
  void Check() const;                 // FieldError naming max_views, coverage_target or criterion
};

// Per-triangle quantities of the channel needed by every selection.
struct ChannelTriangleStats {
  std::vector<double> sum;         // S_z = Σ_v a_z(v)
  std::vector<double> max;         // m_z = max_v a_z(v)
  std::vector<double> i1, i2, i3;  // polygonal information, bits (NaN unseen), docs/method.md §4
  std::vector<uint8_t> seen;
  double total_area = 0;  // A
};

// Computes S_z, m_z and I1–I3 from the channel (the project's one-pass accumulator).
ChannelTriangleStats ComputeTriangleStats(const SparseChannel& channel);

// The same statistics from rows given one at a time, in view order (rows as SparseChannel::GetRow
// gives them): ComputeTriangleStats is this over every row, so both give the same bits.
class TriangleStatsBuilder {
 public:
  explicit TriangleStatsBuilder(size_t num_triangles);
  void AddRow(const ViewHits& row);
  ChannelTriangleStats Finish();

 private:
  ChannelTriangleStats stats_;
  PolygonalAccumulator accumulator_;
};

// I'k(z) of docs/method.md §5: I'1, I'2 = min–max scaled over seen triangles, I'3 = 1 − scaled I3;
// a constant field scales to 0; unseen triangles get 0.
std::vector<double> ScaledImportance(const ChannelTriangleStats& stats, ViewScore score);

struct BestViewsStep {
  size_t view = 0;
  double gain = 0, cumulative_gain = 0, coverage = 0;
  size_t newly_covered = 0;  // triangles this view covered
};

struct BestViewsResult {
  std::vector<BestViewsStep> steps;
  double initial_coverage = 0;       // before the first pick (from initially_covered)
  double total_importance = 0;       // Σ_{seen} I'k(z): the gain of covering everything
  std::vector<uint8_t> covered;      // per triangle, after the run
  std::vector<int64_t> best_view;    // per triangle: selected view with the highest q (first
                                     // selected on ties); -1 when no selected view sees it
  std::vector<double> best_quality;  // its q (NaN when none)
  std::string stop_reason;           // "n", "coverage", "no view sees an uncovered triangle"
};

// The docs/method.md §7 greedy. importance: I'k per triangle. allowed (optional, per view): only
// those views may be selected. initially_covered (optional, per triangle): triangles already
// covered (e.g. by a flown set) — they count towards coverage and weigh nothing.
BestViewsResult SelectBestViews(const SparseChannel& channel, const ChannelTriangleStats& stats,
                                const std::vector<double>& importance,
                                const BestViewsOptions& options,
                                const std::vector<uint8_t>* allowed = nullptr,
                                const std::vector<uint8_t>* initially_covered = nullptr);

// Triangles covered by a set of views under a criterion (for "what the flown set covered").
std::vector<uint8_t> CoveredBy(const SparseChannel& channel, const ChannelTriangleStats& stats,
                               const std::vector<size_t>& views,
                               const CoverageCriterion& criterion);

// Σ_{covered} m_z / Σ_{seen} m_z.
double CoverageOf(const ChannelTriangleStats& stats, const std::vector<uint8_t>& covered);

}  // namespace terrainfo
