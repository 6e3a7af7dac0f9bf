#pragma once
// How close a run's measures are to convergence, estimated from the convergence study
// (docs/convergence.md) — not measured on the run's own mesh (`terrainfo converge` measures it).
#include <optional>

#include "src/channel/rasterizer.h"

namespace terrainfo {

struct AgreementEstimate {
  double spearman[3] = {0, 0, 0};  // estimated Spearman of scaled I1, I2, I3 with the reference
  bool outside_study = false;      // pixels_per_visible_triangle outside the studied range
};

// The study's lowest agreement over its terrains, interpolated in log scale between the studied
// points and clamped outside them: for pixel counting at the run's pixels per visible triangle
// (A / nonzeros: the count's noise), for analytic areas at the run's image side (the resolution
// of their visibility test). supersample:K is looked up as pixel counting with K² times the
// pixels per visible triangle.
std::optional<AgreementEstimate> EstimateAgreement(const AreaSpec& area,
                                                   double pixels_per_visible_triangle,
                                                   int resolution_px);

// The agreement the defaults must reach (issue 3): Spearman ≥ 0.98 for I1, I2 and I3.
inline constexpr double kAgreementTarget = 0.98;

}  // namespace terrainfo
