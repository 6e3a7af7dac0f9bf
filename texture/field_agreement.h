#pragma once
// How close information fields are to reference fields once both are scaled for display
// (ScaleToUnit, docs/method.md §6): the agreement the convergence study reports for I1, I2 and I3
// (docs/convergence.md, `terrainfo converge`).
#include <cmath>
#include <vector>

namespace terrainfo {

struct FieldAgreement {
  double spearman = NAN;  // Spearman's rank correlation of the scaled fields (core/stats.h)
  double mad = NAN;       // their mean absolute difference
};

// The fields scaled as the references were: ScaleToUnit with clip_fraction, one by one.
std::vector<std::vector<double>> ScaleFields(const std::vector<const std::vector<double>*>& fields,
                                             double clip_fraction);

// fields[k] scaled with clip_fraction and compared with references[k] (scaled the same way, see
// ScaleFields), the fields in parallel unless `parallel` is false (each comparison sorts its pairs:
// about 1 s per 5M triangles). Throws std::invalid_argument when the counts or sizes differ.
std::vector<FieldAgreement> CompareScaledFields(
    const std::vector<const std::vector<double>*>& fields,
    const std::vector<std::vector<double>>& references, double clip_fraction, bool parallel);

}  // namespace terrainfo
