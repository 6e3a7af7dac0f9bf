#pragma once
// Agreement between two per-triangle fields (the convergence study, docs/cli.md "terrainfo
// converge"): rank correlation and mean absolute difference over the entries both fields define.
#include <vector>

namespace terrainfo {

// Spearman's rank correlation of a and b over the pairs (a[i], b[i]) where both are finite:
// each side is ranked (1..n, tied values share the mean of their ranks), and the result is the
// Pearson correlation of the two rank vectors, in [−1, 1]. NaN when fewer than 3 such pairs exist
// or when either side is constant over them. O(n log n) time, O(n) extra memory (about 32 bytes
// per pair). Throws std::invalid_argument when the sizes differ.
double SpearmanRank(const std::vector<double>& a, const std::vector<double>& b);

// Mean of |a[i] − b[i]| over the same pairs (both finite); NaN when there is no such pair.
// Throws std::invalid_argument when the sizes differ.
double MeanAbsDifference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace terrainfo
