// Tests for core/stats.h: Spearman rank correlation (average ranks for ties) and mean absolute
// difference, over the pairs where both sides are finite.
#include "src/core/stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace terrainfo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SpearmanRank, PerfectMonotoneIsOne) {
  EXPECT_DOUBLE_EQ(SpearmanRank({1, 2, 3, 4, 5}, {10, 20, 30, 40, 50}), 1.0);
  // Not linear, only monotone.
  EXPECT_DOUBLE_EQ(SpearmanRank({1, 2, 3, 4, 5}, {1, 8, 27, 64, 1000}), 1.0);
  const std::vector<double> v = {0.3, -2, 7, 1e-9, 4};
  EXPECT_EQ(SpearmanRank(v, v), 1.0);  // exactly
}

TEST(SpearmanRank, ReversedIsMinusOne) {
  EXPECT_DOUBLE_EQ(SpearmanRank({1, 2, 3, 4, 5}, {5, 4, 3, 2, 1}), -1.0);
  EXPECT_DOUBLE_EQ(SpearmanRank({0.1, 0.2, 0.3}, {-1, -20, -300}), -1.0);
}

TEST(SpearmanRank, TiesTakeAverageRanks) {
  // a = 1, 2, 2, 3 → ranks 1, 2.5, 2.5, 4; b = 1, 3, 2, 4 → ranks 1, 3, 2, 4; mean rank 2.5.
  // Centred: a −1.5, 0, 0, 1.5; b −1.5, 0.5, −0.5, 1.5.
  // Σab = 4.5, Σa² = 4.5, Σb² = 5 → r = 4.5 / √22.5 = 3/√10.
  EXPECT_NEAR(SpearmanRank({1, 2, 2, 3}, {1, 3, 2, 4}), 3.0 / std::sqrt(10.0), 1e-15);
  // Ties on both sides: a = 10, 20, 20, 30, 40 → 1, 2.5, 2.5, 4, 5; b = 5, 5, 6, 8, 7 →
  // 1.5, 1.5, 3, 5, 4; mean 3. Centred a −2, −.5, −.5, 1, 2; b −1.5, −1.5, 0, 2, 1.
  // Σab = 3 + .75 + 0 + 2 + 2 = 7.75, Σa² = Σb² = 9.5 → r = 31/38.
  EXPECT_NEAR(SpearmanRank({10, 20, 20, 30, 40}, {5, 5, 6, 8, 7}), 31.0 / 38.0, 1e-15);
}

TEST(SpearmanRank, NonFinitePairsAreSkipped) {
  // Only (1,1), (2,3), (2,2), (3,4) remain: the tie case above.
  const std::vector<double> a = {1, kNaN, 2, 2, 5, 3, kInf};
  const std::vector<double> b = {1, 7, 3, 2, kNaN, 4, 0};
  EXPECT_NEAR(SpearmanRank(a, b), 3.0 / std::sqrt(10.0), 1e-15);
}

TEST(SpearmanRank, NaNWhenTooFewPairsOrConstant) {
  EXPECT_TRUE(std::isnan(SpearmanRank({}, {})));
  EXPECT_TRUE(std::isnan(SpearmanRank({1, 2}, {1, 2})));
  EXPECT_TRUE(std::isnan(SpearmanRank({1, 2, kNaN, 4}, {1, 2, 3, kNaN})));  // 2 pairs
  EXPECT_TRUE(std::isnan(SpearmanRank({1, 2, 3, 4}, {5, 5, 5, 5})));
  EXPECT_TRUE(std::isnan(SpearmanRank({7, 7, 7}, {1, 2, 3})));
  EXPECT_FALSE(std::isnan(SpearmanRank({1, 2, 3}, {1, 3, 2})));
  EXPECT_THROW(SpearmanRank({1, 2, 3}, {1, 2}), std::invalid_argument);
}

TEST(SpearmanRank, MatchesClassicFormulaWithoutTies) {
  // Without ties, r = 1 − 6 Σ d² / (n (n² − 1)), d = rank difference.
  const size_t n = 2000;
  std::mt19937 rng(11);
  std::vector<double> rank_a(n), rank_b(n);
  std::iota(rank_a.begin(), rank_a.end(), 1.0);
  std::iota(rank_b.begin(), rank_b.end(), 1.0);
  std::shuffle(rank_b.begin(), rank_b.end(), rng);
  // Partially ordered: swap some entries back so the correlation is clearly positive.
  std::sort(rank_b.begin(), rank_b.begin() + 1200);
  double d2 = 0;
  std::vector<double> a(n), b(n);
  for (size_t i = 0; i < n; ++i) {
    d2 += (rank_a[i] - rank_b[i]) * (rank_a[i] - rank_b[i]);
    a[i] = std::exp(rank_a[i] / 500.0);  // any increasing map of the ranks
    b[i] = -1.0 / rank_b[i];
  }
  const double nd = static_cast<double>(n);
  EXPECT_NEAR(SpearmanRank(a, b), 1.0 - 6.0 * d2 / (nd * (nd * nd - 1.0)), 1e-12);
}

TEST(SpearmanRank, InvariantUnderMonotoneTransforms) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const size_t n = 5000;
  std::vector<double> a(n), b(n);
  for (size_t i = 0; i < n; ++i) {
    a[i] = g(rng);
    b[i] = a[i] + 0.7 * g(rng);
    if (i % 17 == 0) a[i] = std::round(a[i]);  // some ties
    if (i % 101 == 0) b[i] = kNaN;
  }
  const double r = SpearmanRank(a, b);
  ASSERT_TRUE(std::isfinite(r));
  EXPECT_GT(r, 0.5);
  std::vector<double> ta(n), tb(n);
  for (size_t i = 0; i < n; ++i) {
    ta[i] = std::exp(3.0 * a[i]) + 2.0;  // strictly increasing
    tb[i] = std::cbrt(b[i]) * 10.0 - 4.0;
  }
  EXPECT_NEAR(SpearmanRank(ta, tb), r, 1e-12);
  std::vector<double> na(n);
  for (size_t i = 0; i < n; ++i) na[i] = -a[i];  // decreasing: the sign flips
  EXPECT_NEAR(SpearmanRank(na, b), -r, 1e-12);
  EXPECT_NEAR(SpearmanRank(b, a), r, 1e-12);  // symmetric
}

TEST(SpearmanRank, ManyEntries) {
  const size_t n = 1'000'000;
  std::vector<double> a(n), b(n);
  for (size_t i = 0; i < n; ++i) {
    a[i] = static_cast<double>(i % 1000);  // heavy ties
    b[i] = static_cast<double>(i);
  }
  // Exact value: the ranks of b are i+1; those of a are the tie-group means. Σ over the groups is
  // computed here in closed form by brute force over i (O(n)).
  const double mean = 0.5 * (static_cast<double>(n) + 1.0);
  long double sab = 0, saa = 0, sbb = 0;
  const double per = static_cast<double>(n / 1000);  // entries per tie group
  for (size_t i = 0; i < n; ++i) {
    const double group = static_cast<double>(i % 1000);
    const double ra = group * per + 0.5 * (per + 1.0);
    const double rb = static_cast<double>(i + 1);
    sab += (ra - mean) * (rb - mean);
    saa += (ra - mean) * (ra - mean);
    sbb += (rb - mean) * (rb - mean);
  }
  const double expected = static_cast<double>(sab / std::sqrt(saa * sbb));
  EXPECT_NEAR(SpearmanRank(a, b), expected, 1e-12);
}

TEST(MeanAbsDifference, OverFinitePairs) {
  EXPECT_DOUBLE_EQ(MeanAbsDifference({1, 2, 3}, {1, 2, 3}), 0.0);
  EXPECT_DOUBLE_EQ(MeanAbsDifference({1, 2, 3}, {2, 0, 3.5}), (1.0 + 2.0 + 0.5) / 3.0);
  // NaN/inf pairs skipped: only (0, 0.25) and (1, 0.5) count.
  EXPECT_DOUBLE_EQ(MeanAbsDifference({0, kNaN, 1, 4}, {0.25, 1, 0.5, -kInf}), 0.375);
  EXPECT_TRUE(std::isnan(MeanAbsDifference({kNaN}, {1})));
  EXPECT_TRUE(std::isnan(MeanAbsDifference({}, {})));
  EXPECT_THROW(MeanAbsDifference({1}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace terrainfo
