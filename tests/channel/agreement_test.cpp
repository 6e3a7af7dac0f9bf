// The in-run agreement measurement's estimator (channel/agreement.h EstimateFineChanges,
// MeasuredSpearman): exact where it must be, the Horvitz–Thompson scaling of a sample of views,
// and the Spearman it measures against the one it estimates.
#include "src/channel/agreement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/channel/measures.h"
#include "src/core/stats.h"

namespace terrainfo {
namespace {

using Matrix = std::vector<std::vector<double>>;

ViewHits Row(const std::vector<double>& a) {
  ViewHits hits;
  for (uint32_t z = 0; z < a.size(); ++z) {
    if (a[z] > 0) {
      hits.ids.push_back(z);
      hits.areas.push_back(a[z]);
      hits.total += a[z];
    }
  }
  return hits;
}

PolygonalMeasures Measures(const Matrix& a) {
  PolygonalAccumulator acc(a[0].size(), 0.6);
  for (const auto& row : a) acc.AddView(Row(row));
  return acc.Finish();
}

Matrix RandomChannel(size_t views, size_t triangles, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Matrix a(views, std::vector<double>(triangles, 0.0));
  for (auto& row : a)
    for (double& x : row) x = u(rng) < 0.7 ? 0.05 + u(rng) : 0.0;
  for (size_t z = 0; z < triangles; ++z) a[z % views][z] += 0.5;  // every triangle seen
  return a;
}

// The estimate of all N views' change from the two halves (each half's sum is already scaled
// by N over its own count): their weighted mean.
double Estimate(const FineChanges& f, int q, size_t z) {
  const double ka = double((f.sampled_views + 1) / 2), kb = double(f.sampled_views / 2);
  return (ka * f.half_a[q][z] + kb * f.half_b[q][z]) / (ka + kb);
}

// Inclusion probabilities of an even sample: k / N each.
std::vector<double> Even(const std::vector<size_t>& views, size_t n) {
  return std::vector<double>(views.size(), double(views.size()) / double(n));
}

struct Sample {
  std::vector<ViewHits> rows, fine;
  std::vector<const ViewHits*> base_rows, fine_rows;
  Sample(const Matrix& a, const Matrix& changed, const std::vector<size_t>& views, double scale) {
    for (const size_t v : views) {
      rows.push_back(Row(a[v]));
      fine.push_back(Row(changed[v]));
      for (double& x : fine.back().areas) x /= scale;
    }
    for (size_t j = 0; j < rows.size(); ++j) {
      base_rows.push_back(&rows[j]);
      fine_rows.push_back(&fine[j]);
    }
  }
};

TEST(AgreementSampleViews, SpreadsAboutOneViewInFourteen) {
  EXPECT_EQ(AgreementSampleViews(3), (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(AgreementSampleViews(8).size(), 8u);
  EXPECT_EQ(AgreementSampleViews(50).size(), 8u);
  const std::vector<size_t> v = AgreementSampleViews(162);
  ASSERT_EQ(v.size(), 12u);
  for (size_t j = 1; j < v.size(); ++j) {
    EXPECT_GT(v[j], v[j - 1]);
    EXPECT_NEAR(double(v[j] - v[j - 1]), 13.5, 1.0);
  }
  EXPECT_LT(v.back(), 162u);
  EXPECT_EQ(AgreementSampleViews(642).size(), 46u);
}

// Views drawn by size x_v = hits² / a_t(v): a view of many small entries is drawn with certainty,
// empty views never, and the others in proportion.
TEST(AgreementSampleBySize, DrawsTheViewsOfManySmallTrianglesFirst) {
  std::vector<ViewStats> views(160);
  for (size_t v = 0; v < views.size(); ++v) {
    views[v].hits = 1000;
    views[v].total = 1000.0;  // x = 1000
  }
  views[3].hits = 20000;  // x = 400 000: above Σx / k
  views[3].total = 1000.0;
  views[50].hits = 0;  // empty
  views[50].total = 0;
  const ViewSample s = AgreementSampleBySize(views);
  ASSERT_EQ(s.views.size(), s.inclusion.size());
  ASSERT_GE(s.views.size(), 2u);
  EXPECT_LE(s.views.size(), AgreementSampleViews(160).size());
  EXPECT_EQ(s.views[0], 3u);
  EXPECT_EQ(s.inclusion[0], 1.0);
  const double total = 400000.0 + 158 * 1000.0;
  for (size_t j = 1; j < s.views.size(); ++j) {
    EXPECT_NE(s.views[j], 50u);
    EXPECT_GT(s.views[j], s.views[j - 1]);
    EXPECT_NEAR(s.inclusion[j], 11 * 1000.0 / total, 1e-12);
  }
}

TEST(EstimateFineChanges, SameRowsChangeNothing) {
  const Matrix a = RandomChannel(40, 300, 1);
  const PolygonalMeasures m = Measures(a);
  const std::vector<size_t> views = AgreementSampleViews(a.size());
  // The finer rows, at 4 times the pixels, have areas 4 times larger: scaled back by 1/4.
  const Sample sample(a, a, views, 0.25);
  const FineChanges f = EstimateFineChanges(m, a.size(), views, Even(views, a.size()),
                                            sample.base_rows, sample.fine_rows, 0.25);
  EXPECT_EQ(f.changed_triangles, 0u);
  EXPECT_EQ(f.sampled_views, views.size());
  for (int q = 0; q < 3; ++q) {
    for (size_t z = 0; z < m.p.size(); ++z) {
      EXPECT_EQ(f.half_a[q][z], 0.0f);
      EXPECT_EQ(f.half_b[q][z], 0.0f);
      EXPECT_EQ(f.sum_sq[q][z], 0.0f);
    }
  }
}

// Every view sampled (N ≤ 8), one view's row changed without changing its a_t(v) or H(Z|v) (two
// pairs of triangles' areas exchanged): the estimate is the changed channel's measures, but for
// H(Z) in I3 (kept: global figures converge long before per-triangle ones).
TEST(EstimateFineChanges, OneChangedViewOfAFullSampleIsExact) {
  const Matrix a = RandomChannel(6, 200, 2);
  const PolygonalMeasures m = Measures(a);
  const std::vector<size_t> views = AgreementSampleViews(a.size());
  ASSERT_EQ(views.size(), 6u);
  Matrix changed = a;
  std::swap(changed[2][10], changed[2][11]);
  std::swap(changed[2][40], changed[2][77]);
  ASSERT_NE(changed[2][10], changed[2][11]);
  const PolygonalMeasures truth = Measures(changed);
  const Sample sample(a, changed, views, 1.0);
  const FineChanges f = EstimateFineChanges(m, a.size(), views, Even(views, a.size()),
                                            sample.base_rows, sample.fine_rows, 1.0);
  size_t differing = 0;
  for (size_t z = 0; z < a[2].size(); ++z) differing += a[2][z] != changed[2][z];
  ASSERT_GE(differing, 2u);
  EXPECT_EQ(f.changed_triangles, differing);
  for (size_t z = 0; z < m.p.size(); ++z) {
    EXPECT_NEAR(m.i1[z] + Estimate(f, 0, z), truth.i1[z], 1e-6) << z;
    EXPECT_NEAR(m.i2[z] + Estimate(f, 1, z), truth.i2[z], 1e-6) << z;
    EXPECT_NEAR(m.i3[z] - m.entropy_triangles_bits + Estimate(f, 2, z),
                truth.i3[z] - truth.entropy_triangles_bits, 1e-6)
        << z;
  }
  EXPECT_GT(std::fabs(Estimate(f, 1, 10)), 1e-3);
}

// A systematic change in every view (triangle 7's areas follow a trend over the views that the
// finer rows flatten by a tenth) is found from a sample of 11 of 160 views: the sampled changes,
// scaled by N/k, estimate the change all N views make, roughly; the other triangles have none.
TEST(EstimateFineChanges, ScalesASystematicChangeFromTheSample) {
  const size_t n = 160;
  Matrix a = RandomChannel(n, 100, 3), changed = a;
  for (size_t v = 0; v < n; ++v) {
    a[v][7] = 1.0 + 0.5 * double(v) / double(n);
    changed[v][7] = 1.0 + 0.45 * double(v) / double(n);
  }
  const PolygonalMeasures m = Measures(a), truth = Measures(changed);
  const std::vector<size_t> views = AgreementSampleViews(n);
  ASSERT_EQ(views.size(), 11u);
  const Sample sample(a, changed, views, 1.0);
  const FineChanges f =
      EstimateFineChanges(m, n, views, Even(views, n), sample.base_rows, sample.fine_rows, 1.0);
  EXPECT_EQ(f.changed_triangles, 1u);
  // (H(V) moves too in the changed channel; I2 − H(V) is triangle 7's own.)
  const double true_change =
      (truth.i2[7] - truth.entropy_views_bits) - (m.i2[7] - m.entropy_views_bits);
  ASSERT_GT(std::fabs(true_change), 1e-4);
  // The views' changes differ in sign (views above the triangle's mean share lose, the others
  // gain), so 11 of them give its total only roughly: a third off here.
  EXPECT_NEAR(Estimate(f, 1, 7), true_change, 0.4 * std::fabs(true_change));
  EXPECT_LT(f.half_a[1][7], 0.0f);
  EXPECT_LT(f.half_b[1][7], 0.0f);
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (z != 7) {
      EXPECT_EQ(f.half_a[1][z], 0.0f);
    }
  }
}

// MeasuredSpearman against the Spearman it estimates: triangles with evenly spread values, each
// view changing each triangle by noise (the errors of one view's finer row) plus a share of a
// per-triangle change; from 11 of 160 views, the measured figure is within a fifth of the true
// deficit 1 − ρ, where adding up the sampled changes' squares alone would make it several times
// too large (the noise of so few views).
TEST(MeasuredSpearman, EstimatesTheWholeRunsAgreementFromASample) {
  const size_t n = 20000, views = 160;
  const std::vector<size_t> sampled = AgreementSampleViews(views);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> run(n), fine(n);
  std::vector<float> a(n, 0), b(n, 0), sq(n, 0), naive(n, 0);
  const double ka = double((sampled.size() + 1) / 2), kb = double(sampled.size() / 2);
  for (size_t z = 0; z < n; ++z) {
    run[z] = double(z) / double(n);
    const double own = 0.01 * gauss(rng);  // the triangle's change, spread over the views
    double total = 0;
    size_t next = 0;
    for (size_t v = 0; v < views; ++v) {
      const double d = own / double(views) + 0.002 * gauss(rng);
      total += d;
      if (next < sampled.size() && sampled[next] == v) {
        (next % 2 == 0 ? a : b)[z] +=
            static_cast<float>(d * double(views) / (next % 2 == 0 ? ka : kb));
        sq[z] += static_cast<float>(d * d * double(views) / double(sampled.size()));
        naive[z] += static_cast<float>(d * double(views) / double(sampled.size()));
        ++next;
      }
    }
    fine[z] = run[z] + total;
  }
  const double truth = SpearmanRank(run, fine);
  ASSERT_LT(truth, 0.999);
  ASSERT_GT(truth, 0.9);
  const double measured = MeasuredSpearman(run, a, b, sq, views, sampled.size());
  EXPECT_NEAR(1 - measured, 1 - truth, 0.2 * (1 - truth)) << truth;
  std::vector<double> naive_fine(n);
  for (size_t z = 0; z < n; ++z) naive_fine[z] = run[z] + naive[z];
  EXPECT_GT(1 - SpearmanRank(run, naive_fine), 3 * (1 - truth));
}

// A block of values tied up to rounding — triangles seen by one view share the largest I2, equal
// to within 1e-15 — changed by their views' noise only. The group of such values has a width of
// 1e-15: a density taken over the group's width alone made the measured figure −1 (clamped) for a
// true agreement of 0.99. The density over the changes' span keeps the block's share bounded.
TEST(MeasuredSpearman, NearlyTiedValuesDoNotExplode) {
  const size_t n = 20000, views = 160, tied = 3000;
  const std::vector<size_t> sampled = AgreementSampleViews(views);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> run(n), fine(n);
  std::vector<float> a(n, 0), b(n, 0), sq(n, 0);
  const double ka = double((sampled.size() + 1) / 2), kb = double(sampled.size() / 2);
  for (size_t z = 0; z < n; ++z) {
    const bool in_block = z >= n - tied;
    run[z] = in_block ? 5.9 + double(z % 3) * 8.9e-16 : 5.0 * double(z) / double(n - tied);
    const double own = in_block ? 0.0 : 0.01 * gauss(rng);
    const double noise = in_block ? 1e-5 : 0.002;
    double total = 0;
    size_t next = 0;
    for (size_t v = 0; v < views; ++v) {
      const double d = own / double(views) + noise * gauss(rng);
      total += d;
      if (next < sampled.size() && sampled[next] == v) {
        (next % 2 == 0 ? a : b)[z] +=
            static_cast<float>(d * double(views) / (next % 2 == 0 ? ka : kb));
        sq[z] += static_cast<float>(d * d * double(views) / double(sampled.size()));
        ++next;
      }
    }
    fine[z] = run[z] + total;
  }
  const double truth = SpearmanRank(run, fine);
  ASSERT_GT(truth, 0.98);
  const double measured = MeasuredSpearman(run, a, b, sq, views, sampled.size());
  EXPECT_GT(measured, 0.9) << truth;
  EXPECT_LT(1 - measured, 3 * (1 - truth)) << measured << " " << truth;
}

}  // namespace
}  // namespace terrainfo

namespace terrainfo {
namespace {

// The tiles partition the image: every pixel in exactly one, boundaries at floor(i·W / T).
TEST(AgreementTileBounds, PartitionTheImage) {
  for (const int t : {1, 2, 3}) {
    std::vector<int> cover(641 * 480, 0);
    for (int tile = 0; tile < t * t; ++tile) {
      const PixelRect r = AgreementTileBounds(641, 480, t, tile);
      EXPECT_LT(r.x0, r.x1);
      EXPECT_LT(r.y0, r.y1);
      for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) ++cover[size_t(y) * 641 + x];
    }
    EXPECT_EQ(std::count(cover.begin(), cover.end(), 1), long(cover.size())) << t;
  }
  const PixelRect r = AgreementTileBounds(641, 480, 2, 3);
  EXPECT_EQ(r.x0, 320);
  EXPECT_EQ(r.y0, 240);
  EXPECT_EQ(r.x1, 641);
  EXPECT_EQ(r.y1, 480);
}

// q_t = 0.9·x_t / Σx + 0.1 / n: by size, every tile possible; u picks the tile whose interval of
// the cumulated q holds it.
TEST(DrawAgreementTile, ByTileSizeAndNeverImpossible) {
  const std::vector<double> sizes = {0, 3, 1, 0};
  const double q[4] = {0.025, 0.7, 0.25, 0.025};
  const double us[4] = {0.01, 0.3, 0.9, 0.99};
  for (int t = 0; t < 4; ++t) {
    const TileDraw d = DrawAgreementTile(sizes, us[t]);
    EXPECT_EQ(d.tile, t);
    EXPECT_NEAR(d.probability, q[t], 1e-12);
  }
  const TileDraw even = DrawAgreementTile({0, 0, 0, 0}, 0.6);
  EXPECT_EQ(even.tile, 2);
  EXPECT_NEAR(even.probability, 0.25, 1e-12);
}

// A tile's finer row replaces the view's row over the tile only: with the tile's rows given
// (base_part), the change is that of the view's row with those triangles' entries replaced.
TEST(EstimateFineChanges, TileReplacesTheViewsRowOverTheTileOnly) {
  const Matrix a = RandomChannel(8, 300, 11);
  const PolygonalMeasures m = Measures(a);
  const std::vector<size_t> views = AgreementSampleViews(a.size());
  ASSERT_EQ(views.size(), a.size());
  // The tile: triangles 100–199 of each view; the finer areas there 1.3× (0.2 added to seen ones
  // elsewhere would not be in the tile and must not count).
  Matrix tile(a.size(), std::vector<double>(a[0].size(), 0.0)), tile_fine = tile, changed = a;
  for (size_t v = 0; v < a.size(); ++v) {
    for (size_t z = 100; z < 200; ++z) {
      tile[v][z] = a[v][z];
      tile_fine[v][z] = 1.3 * a[v][z] + (z % 7 == 0 ? 0.2 : 0.0);
      changed[v][z] = tile_fine[v][z];
    }
  }
  const Sample whole(a, changed, views, 4.0);
  const Sample parts(tile, tile_fine, views, 4.0);
  const std::vector<double> pi = Even(views, a.size());
  const FineChanges expected =
      EstimateFineChanges(m, a.size(), views, pi, whole.base_rows, whole.fine_rows, 4.0);
  FineChangeOptions options;
  options.threads = 2;
  const FineChanges got = EstimateFineChanges(m, a.size(), views, pi, whole.base_rows,
                                              parts.fine_rows, 4.0, &parts.base_rows, options);
  EXPECT_EQ(got.changed_triangles, expected.changed_triangles);
  EXPECT_GT(got.changed_triangles, 50u);
  for (int q = 0; q < 3; ++q) {
    for (size_t z = 0; z < a[0].size(); ++z) {
      EXPECT_NEAR(got.half_a[q][z], expected.half_a[q][z],
                  1e-6 + 1e-5 * std::abs(expected.half_a[q][z]));
      EXPECT_NEAR(got.half_b[q][z], expected.half_b[q][z],
                  1e-6 + 1e-5 * std::abs(expected.half_b[q][z]));
      if (z < 100 || z >= 200) {
        EXPECT_EQ(got.half_a[q][z], 0.0f);
      }
    }
  }
  // Only the triangles asked for, in their order: the same changes for them.
  std::vector<uint32_t> compared;
  for (uint32_t z = 0; z < a[0].size(); z += 3) compared.push_back(z);
  options.compared = &compared;
  const FineChanges some = EstimateFineChanges(m, a.size(), views, pi, whole.base_rows,
                                               parts.fine_rows, 4.0, &parts.base_rows, options);
  ASSERT_EQ(some.half_a[1].size(), compared.size());
  size_t in_tile = 0;
  for (size_t i = 0; i < compared.size(); ++i) {
    EXPECT_EQ(some.half_a[1][i], got.half_a[1][compared[i]]);
    EXPECT_EQ(some.half_b[2][i], got.half_b[2][compared[i]]);
    EXPECT_EQ(some.sum_sq[1][i], got.sum_sq[1][compared[i]]);
    in_tile += compared[i] >= 100 && compared[i] < 200;
  }
  EXPECT_EQ(some.changed_triangles, in_tile);
}

}  // namespace
}  // namespace terrainfo
