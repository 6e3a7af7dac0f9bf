#include "src/channel/agreement.h"

#include <algorithm>
#include <cmath>
#include <span>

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
