#include "channel/agreement.h"

#include <algorithm>
#include <cmath>
#include <span>

namespace terrainfo {

namespace {

struct StudyPoint {
  double pixels_per_visible_triangle;
  double spearman[3];
};

// Lower envelope of the study's measurements (docs/convergence.md, `bash
// tests/bench/convergence_study.sh`), per area mode, sorted by pixels per visible triangle: at
// each studied point the worst terrain's Spearman for I1, I2, I3.
#include "channel/agreement_table.inc"

std::optional<AgreementEstimate> Interpolate(std::span<const StudyPoint> table, double x) {
  if (table.empty() || !(x > 0)) return std::nullopt;
  AgreementEstimate e;
  if (x <= table.front().pixels_per_visible_triangle || x >= table.back().pixels_per_visible_triangle) {
    const StudyPoint& p = x <= table.front().pixels_per_visible_triangle ? table.front() : table.back();
    std::copy(p.spearman, p.spearman + 3, e.spearman);
    e.outside_study = x < table.front().pixels_per_visible_triangle ||
                      x > table.back().pixels_per_visible_triangle;
    return e;
  }
  size_t k = 1;
  while (table[k].pixels_per_visible_triangle < x) ++k;
  const StudyPoint &a = table[k - 1], &b = table[k];
  const double t = std::log(x / a.pixels_per_visible_triangle) /
                   std::log(b.pixels_per_visible_triangle / a.pixels_per_visible_triangle);
  for (int m = 0; m < 3; ++m) e.spearman[m] = a.spearman[m] + t * (b.spearman[m] - a.spearman[m]);
  return e;
}

}  // namespace

std::optional<AgreementEstimate> EstimateAgreement(const AreaSpec& area,
                                                   double pixels_per_visible_triangle) {
  switch (area.mode) {
    case AreaMode::kAnalytic: return Interpolate(kAnalyticStudy, pixels_per_visible_triangle);
    case AreaMode::kPixels: return Interpolate(kPixelStudy, pixels_per_visible_triangle);
    case AreaMode::kSupersample:
      return Interpolate(kPixelStudy,
                         pixels_per_visible_triangle * area.factor * area.factor);
  }
  return std::nullopt;
}

}  // namespace terrainfo
