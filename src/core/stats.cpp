#include "src/core/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

namespace terrainfo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckSizes(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  if (a.size() != b.size()) {
    throw std::invalid_argument(std::string(what) + ": the two fields differ in size");
  }
}

// Replaces every value by its rank (1-based; ties take the mean of the ranks they span).
// Sorting (value, index) pairs keeps the sort cache-friendly for tens of millions of entries.
template <typename Index>
void RankInPlace(std::vector<double>& values) {
  const size_t n = values.size();
  std::vector<std::pair<double, Index>> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = {values[i], static_cast<Index>(i)};
  std::sort(order.begin(), order.end());  // values are finite: a strict weak order
  size_t i = 0;
  while (i < n) {
    size_t j = i + 1;
    while (j < n && order[j].first == order[i].first) ++j;
    // Positions i..j-1 hold ranks i+1..j: their mean is (i + 1 + j) / 2.
    const double rank = 0.5 * static_cast<double>(i + 1 + j);
    for (size_t k = i; k < j; ++k) values[order[k].second] = rank;
    i = j;
  }
}

}  // namespace

double SpearmanRank(const std::vector<double>& a, const std::vector<double>& b) {
  CheckSizes(a, b, "SpearmanRank");
  size_t pairs = 0;
  for (size_t i = 0; i < a.size(); ++i) pairs += std::isfinite(a[i]) && std::isfinite(b[i]);
  std::vector<double> ra, rb;
  ra.reserve(pairs);
  rb.reserve(pairs);
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      ra.push_back(a[i]);
      rb.push_back(b[i]);
    }
  }
  const size_t n = ra.size();
  if (n < 3) return kNaN;
  if (n <= std::numeric_limits<uint32_t>::max()) {
    RankInPlace<uint32_t>(ra);
    RankInPlace<uint32_t>(rb);
  } else {
    RankInPlace<size_t>(ra);
    RankInPlace<size_t>(rb);
  }
  // Average ranks always have mean (n + 1) / 2; centred sums in extended precision.
  const long double mean = 0.5L * (static_cast<long double>(n) + 1.0L);
  long double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    const long double da = ra[i] - mean, db = rb[i] - mean;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (saa <= 0 || sbb <= 0) return kNaN;  // a constant side: all ranks tied
  // sqrt(saa * sbb) rather than sqrt(saa) * sqrt(sbb): identical sides give exactly 1.
  const double r = static_cast<double>(sab / std::sqrt(saa * sbb));
  return std::clamp(r, -1.0, 1.0);
}

double MeanAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  CheckSizes(a, b, "MeanAbsDifference");
  long double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      sum += std::abs(a[i] - b[i]);
      ++n;
    }
  }
  return n == 0 ? kNaN : static_cast<double>(sum / static_cast<long double>(n));
}

}  // namespace terrainfo
