// The N-best-views greedy of docs/method.md §7 (src/select/best_views.h): a hand-computed 3-view,
// 4-triangle case, the stop rule, monotone gains and coverage, incremental == recomputation on
// random channels, deterministic ties, and the scaled importance against its definition.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "src/core/error.h"
#include "src/select/best_views.h"

namespace terrainfo {
namespace {

SparseChannel MakeChannel(size_t triangles,
                          const std::vector<std::vector<std::pair<uint32_t, double>>>& rows) {
  SparseChannel ch;
  ch.num_triangles = triangles;
  for (const auto& r : rows) {
    ViewHits h;
    for (const auto& [z, a] : r) {
      h.ids.push_back(z);
      h.areas.push_back(a);
      h.total += a;
    }
    ch.AppendRow(h);
  }
  return ch;
}

// A sees z0 (4 px), z1 (4); B sees z1 (2), z2 (6); C sees z0 (1), z2 (1), z3 (3).
// S = {5, 6, 7, 3}, m = {4, 4, 6, 3}, Σ m = 17.
SparseChannel HandCase() {
  return MakeChannel(4, {{{0, 4}, {1, 4}}, {{1, 2}, {2, 6}}, {{0, 1}, {2, 1}, {3, 3}}});
}

std::vector<size_t> Order(const BestViewsResult& r) {
  std::vector<size_t> v;
  for (const auto& s : r.steps) v.push_back(s.view);
  return v;
}

BestViewsOptions Opts(const std::string& criterion, size_t n = 10, double target = 1.0) {
  BestViewsOptions o;
  o.criterion = ParseCriterion(criterion);
  o.max_views = n;
  o.coverage_target = target;
  return o;
}

TEST(BestViews, HandCaseUniformImportanceAny) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  // Scores Σ p(v|z): A = 4/5 + 4/6, B = 2/6 + 6/7, C = 1/5 + 1/7 + 3/3. A first; then C (z2, z3:
  // 1/7 + 1) beats B (6/7); C covers the rest.
  const BestViewsResult r = SelectBestViews(ch, s, {1, 1, 1, 1}, Opts("any"));
  ASSERT_EQ(Order(r), (std::vector<size_t>{0, 2}));
  EXPECT_NEAR(r.steps[0].gain, 4.0 / 5 + 4.0 / 6, 1e-15);
  EXPECT_NEAR(r.steps[1].gain, 1.0 / 7 + 1.0, 1e-15);
  EXPECT_NEAR(r.steps[1].cumulative_gain, 4.0 / 5 + 4.0 / 6 + 8.0 / 7, 1e-15);
  EXPECT_NEAR(r.steps[0].coverage, 8.0 / 17, 1e-15);
  EXPECT_DOUBLE_EQ(r.steps[1].coverage, 1.0);
  EXPECT_EQ(r.best_view, (std::vector<int64_t>{0, 0, 2, 2}));
  EXPECT_DOUBLE_EQ(r.best_quality[2], 1.0 / 6);
}

TEST(BestViews, HandCaseUniformImportanceQuality) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  // quality:0.5: C sees z2 with q = 1/6 and leaves it uncovered, so B follows for z2.
  const BestViewsResult r = SelectBestViews(ch, s, {1, 1, 1, 1}, Opts("quality:0.5"));
  ASSERT_EQ(Order(r), (std::vector<size_t>{0, 2, 1}));
  EXPECT_NEAR(r.steps[1].gain, 8.0 / 7, 1e-15);
  EXPECT_NEAR(r.steps[1].coverage, 11.0 / 17, 1e-15);
  EXPECT_NEAR(r.steps[2].gain, 6.0 / 7, 1e-15);
  EXPECT_DOUBLE_EQ(r.steps[2].coverage, 1.0);
  EXPECT_EQ(r.best_view, (std::vector<int64_t>{0, 0, 1, 2}));
}

// Survey planning (--candidates): A is the flown set, B and C are candidates. A already covers
// z0 and z1 (coverage 8/17); only candidates may be picked, scored on what A left uncovered.
TEST(BestViews, HandCasePlanningFromWhatTheFlownSetLeft) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  const std::vector<uint8_t> allowed = {0, 1, 1};
  for (const char* criterion : {"any", "quality:0.5"}) {
    const BestViewsOptions o = Opts(criterion);
    const std::vector<uint8_t> covered = CoveredBy(ch, s, {0}, o.criterion);
    EXPECT_EQ(covered, (std::vector<uint8_t>{1, 1, 0, 0})) << criterion;
    const BestViewsResult r = SelectBestViews(ch, s, {1, 1, 1, 1}, o, &allowed, &covered);
    EXPECT_NEAR(r.initial_coverage, 8.0 / 17, 1e-15) << criterion;
    // Uncovered z2, z3: C scores 1/7 + 3/3 = 8/7, B scores 6/7. C first.
    ASSERT_GE(r.steps.size(), 1u) << criterion;
    EXPECT_EQ(r.steps[0].view, 2u) << criterion;
    EXPECT_NEAR(r.steps[0].gain, 8.0 / 7, 1e-15) << criterion;
    if (std::string(criterion) == "any") {
      // C covers z2 and z3: everything, so the planning stops.
      ASSERT_EQ(Order(r), (std::vector<size_t>{2}));
      EXPECT_DOUBLE_EQ(r.steps[0].coverage, 1.0);
    } else {
      // C sees z2 with q = 1/6 only: B follows for it.
      ASSERT_EQ(Order(r), (std::vector<size_t>{2, 1}));
      EXPECT_NEAR(r.steps[0].coverage, 11.0 / 17, 1e-15);
      EXPECT_NEAR(r.steps[1].gain, 6.0 / 7, 1e-15);
      EXPECT_DOUBLE_EQ(r.steps[1].coverage, 1.0);
    }
  }
}

TEST(BestViews, HandCaseImportanceAndTies) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  // I' = {0, 0, 1, 1}: A scores 0, B 6/7, C 8/7: C first, covering z0, z2, z3 (13/17). Left: z1
  // of weight 0, seen by A and B with equal score 0: the tie goes to the lower index, A.
  const BestViewsResult r = SelectBestViews(ch, s, {0, 0, 1, 1}, Opts("any"));
  ASSERT_EQ(Order(r), (std::vector<size_t>{2, 0}));
  EXPECT_NEAR(r.steps[0].coverage, 13.0 / 17, 1e-15);
  EXPECT_EQ(r.steps[1].gain, 0.0);
  EXPECT_EQ(r.stop_reason, "coverage");
}

// I'k from the definitions of docs/method.md §4–5, densely.
std::vector<double> DenseImportance(const SparseChannel& ch, ViewScore score) {
  const size_t nv = ch.NumViews(), nz = ch.num_triangles;
  std::vector<std::vector<double>> a(nv, std::vector<double>(nz, 0));
  double A = 0;
  for (size_t v = 0; v < nv; ++v) {
    for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) a[v][ch.ids[k]] = ch.areas[k];
    A += ch.totals[v];
  }
  std::vector<double> pv(nv), pz(nz, 0), hzv(nv, 0);
  for (size_t v = 0; v < nv; ++v) {
    pv[v] = ch.totals[v] / A;
    for (size_t z = 0; z < nz; ++z) {
      pz[z] += a[v][z] / A;
      const double p = a[v][z] / ch.totals[v];
      if (p > 0) hzv[v] -= p * std::log2(p);
    }
  }
  double hv = 0, hz = 0;
  for (double p : pv) hv -= p > 0 ? p * std::log2(p) : 0;
  for (double p : pz) hz -= p > 0 ? p * std::log2(p) : 0;
  std::vector<double> f(nz);
  for (size_t z = 0; z < nz; ++z) {
    double i1 = 0, hvz = 0, i3 = 0;
    for (size_t v = 0; v < nv; ++v) {
      const double p = a[v][z] / (pz[z] * A);
      if (p <= 0) continue;
      i1 += p * std::log2(p / pv[v]);
      hvz -= p * std::log2(p);
      i3 += p * (hz - hzv[v]);
    }
    f[z] = score == ViewScore::kVq1 ? i1 : score == ViewScore::kVq2 ? hv - hvz : i3;
  }
  double lo = INFINITY, hi = -INFINITY;
  for (double x : f) lo = std::min(lo, x), hi = std::max(hi, x);
  for (double& x : f)
    x = score == ViewScore::kVq3 ? 1 - (x - lo) / (hi - lo) : (x - lo) / (hi - lo);
  return f;
}

// The greedy recomputed from scratch at every step (the reference for the incremental one).
std::vector<BestViewsStep> Reference(const SparseChannel& ch, const ChannelTriangleStats& s,
                                     const std::vector<double>& imp, const BestViewsOptions& o) {
  std::vector<uint8_t> covered(ch.num_triangles, 0), used(ch.NumViews(), 0);
  std::vector<BestViewsStep> steps;
  double cum = 0;
  while (steps.size() < o.max_views && CoverageOf(s, covered) < o.coverage_target) {
    std::vector<double> score(ch.NumViews(), -1);
    double best = -INFINITY;
    for (size_t v = 0; v < ch.NumViews(); ++v) {
      bool any = false;
      double sc = 0;
      for (uint64_t k = ch.row_begin[v]; k < ch.row_begin[v + 1]; ++k) {
        if (covered[ch.ids[k]]) continue;
        any = true;
        sc += ch.areas[k] / s.sum[ch.ids[k]] * imp[ch.ids[k]];
      }
      if (any && !used[v]) score[v] = sc, best = std::max(best, sc);
    }
    if (!std::isfinite(best)) break;
    size_t pick = 0;
    while (score[pick] < best - 1e-12 * std::max(std::abs(best), 1e-300)) ++pick;
    used[pick] = 1;
    BestViewsStep st;
    st.view = pick;
    st.gain = score[pick];
    for (uint64_t k = ch.row_begin[pick]; k < ch.row_begin[pick + 1]; ++k) {
      const uint32_t z = ch.ids[k];
      if (o.criterion.quality ? ch.areas[k] / s.max[z] > o.criterion.tau : true) covered[z] = 1;
    }
    cum += st.gain;
    st.cumulative_gain = cum;
    st.coverage = CoverageOf(s, covered);
    steps.push_back(st);
  }
  return steps;
}

SparseChannel RandomChannel(std::mt19937_64& rng, size_t nz, size_t nv, bool integer) {
  std::vector<std::vector<std::pair<uint32_t, double>>> rows(nv);
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t v = 0; v < nv; ++v) {
    const double density = 0.05 + 0.5 * u(rng);
    for (uint32_t z = 0; z < nz; ++z) {
      if (u(rng) < density)
        rows[v].push_back({z, integer ? double(1 + rng() % 20) : 0.01 + 5 * u(rng)});
    }
  }
  return MakeChannel(nz, rows);
}

TEST(BestViews, ImportanceMatchesDefinition) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  for (ViewScore score : {ViewScore::kVq1, ViewScore::kVq2, ViewScore::kVq3}) {
    const std::vector<double> got = ScaledImportance(s, score), want = DenseImportance(ch, score);
    for (size_t z = 0; z < 4; ++z)
      EXPECT_NEAR(got[z], want[z], 1e-12) << ViewScoreName(score) << " z" << z;
  }
}

TEST(BestViews, HandCaseEveryScoreAndCriterionMatchesReference) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  for (ViewScore score : {ViewScore::kVq1, ViewScore::kVq2, ViewScore::kVq3}) {
    for (const char* c : {"any", "quality:0.5"}) {
      const std::vector<double> imp = DenseImportance(ch, score);
      const BestViewsResult r = SelectBestViews(ch, s, ScaledImportance(s, score), Opts(c));
      const std::vector<BestViewsStep> ref = Reference(ch, s, imp, Opts(c));
      ASSERT_EQ(r.steps.size(), ref.size()) << ViewScoreName(score) << " " << c;
      for (size_t k = 0; k < ref.size(); ++k) {
        EXPECT_EQ(r.steps[k].view, ref[k].view);
        EXPECT_NEAR(r.steps[k].gain, ref[k].gain, 1e-12);
      }
    }
  }
}

TEST(BestViews, StopsAtTheCoverageTarget) {
  const SparseChannel ch = HandCase();
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  // A alone reaches 8/17 = 0.47 ≥ 0.4: exactly one view, not one too many.
  BestViewsResult r = SelectBestViews(ch, s, {1, 1, 1, 1}, Opts("any", 10, 0.4));
  EXPECT_EQ(Order(r), (std::vector<size_t>{0}));
  EXPECT_EQ(r.stop_reason, "coverage");
  // A target already met by the initially covered triangles selects nothing.
  const std::vector<uint8_t> all(4, 1);
  r = SelectBestViews(ch, s, {1, 1, 1, 1}, Opts("any", 10, 0.9), nullptr, &all);
  EXPECT_TRUE(r.steps.empty());
  // N stops first.
  r = SelectBestViews(ch, s, {1, 1, 1, 1}, Opts("quality:0.5", 2, 1.0));
  EXPECT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.stop_reason, "n");
}

TEST(BestViews, IncrementalEqualsRecomputationOnRandomChannels) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const SparseChannel ch = RandomChannel(rng, 40 + trial * 7, 5 + trial % 9, trial % 2 == 0);
    const ChannelTriangleStats s = ComputeTriangleStats(ch);
    for (ViewScore score : {ViewScore::kVq1, ViewScore::kVq2, ViewScore::kVq3}) {
      const std::vector<double> imp = ScaledImportance(s, score);
      for (const char* c : {"any", "quality:0.5", "quality:0.8"}) {
        const BestViewsOptions o = Opts(c, 50, trial % 3 == 0 ? 0.9 : 1.0);
        const BestViewsResult r = SelectBestViews(ch, s, imp, o);
        const std::vector<BestViewsStep> ref = Reference(ch, s, imp, o);
        ASSERT_EQ(Order(r).size(), ref.size()) << trial << " " << c;
        for (size_t k = 0; k < ref.size(); ++k) {
          ASSERT_EQ(r.steps[k].view, ref[k].view) << trial << " " << c << " step " << k;
          EXPECT_NEAR(r.steps[k].gain, ref[k].gain, 1e-9 * (1 + ref[k].gain));
          EXPECT_DOUBLE_EQ(r.steps[k].coverage, ref[k].coverage);
        }
        // Gains never increase, coverage never decreases.
        for (size_t k = 1; k < r.steps.size(); ++k) {
          EXPECT_LE(r.steps[k].gain, r.steps[k - 1].gain * (1 + 1e-9) + 1e-12);
          EXPECT_GE(r.steps[k].coverage, r.steps[k - 1].coverage);
          EXPECT_GE(r.steps[k].cumulative_gain, r.steps[k - 1].cumulative_gain);
        }
        if (!r.steps.empty() && r.stop_reason == "coverage") {
          EXPECT_GE(r.steps.back().coverage, o.coverage_target);
          if (r.steps.size() > 1) {
            EXPECT_LT(r.steps[r.steps.size() - 2].coverage, o.coverage_target);
          }
        }
      }
    }
  }
}

// Large enough for the transpose to be built in many blocks (one per ~131K slots), on several
// threads: the selection is bitwise that of one thread.
TEST(BestViews, ThreadsDoNotChangeTheSelection) {
  std::mt19937_64 rng(11);
  const SparseChannel ch = RandomChannel(rng, 120000, 24, false);
  ASSERT_GT(ch.NumNonzeros(), 5u * (size_t{1} << 17));
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  const std::vector<double> imp = ScaledImportance(s, ViewScore::kVq1);
  BestViewsOptions o = Opts("quality:0.5", 8, 1.0);
  o.threads = 1;
  const BestViewsResult one = SelectBestViews(ch, s, imp, o);
  ASSERT_GE(one.steps.size(), 3u);
  for (int threads : {2, 3, 8}) {
    o.threads = threads;
    const BestViewsResult r = SelectBestViews(ch, s, imp, o);
    ASSERT_EQ(r.steps.size(), one.steps.size()) << threads;
    for (size_t k = 0; k < r.steps.size(); ++k) {
      EXPECT_EQ(r.steps[k].view, one.steps[k].view) << threads;
      EXPECT_EQ(r.steps[k].gain, one.steps[k].gain) << threads;  // bitwise
      EXPECT_EQ(r.steps[k].cumulative_gain, one.steps[k].cumulative_gain) << threads;
      EXPECT_EQ(r.steps[k].coverage, one.steps[k].coverage) << threads;
      EXPECT_EQ(r.steps[k].newly_covered, one.steps[k].newly_covered) << threads;
    }
    EXPECT_EQ(r.best_view, one.best_view) << threads;
  }
}

TEST(BestViews, TiesGoToTheLowestViewDeterministically) {
  // Views 1 and 2 are identical, view 0 sees less: 1 wins over 2 every time.
  const SparseChannel ch =
      MakeChannel(3, {{{0, 1}}, {{0, 2}, {1, 2}, {2, 2}}, {{0, 2}, {1, 2}, {2, 2}}});
  const ChannelTriangleStats s = ComputeTriangleStats(ch);
  for (int run = 0; run < 3; ++run) {
    const BestViewsResult r = SelectBestViews(ch, s, {1, 1, 1}, Opts("any"));
    EXPECT_EQ(Order(r), (std::vector<size_t>{1}));
  }
}

TEST(BestViews, OptionsAreChecked) {
  EXPECT_THROW(ParseViewScore("vq4"), InputError);
  EXPECT_THROW(ParseCriterion("quality:1.5"), InputError);
  EXPECT_THROW(ParseCriterion("some"), InputError);
  EXPECT_EQ(ParseCriterion("quality").tau, 0.5);
  BestViewsOptions o;
  o.coverage_target = 0;
  EXPECT_THROW(o.Check(), InputError);
}

// The library names the BestViewsOptions field and the value, never a command-line flag.
TEST(BestViews, BadOptionsAreFieldErrorsNamingTheField) {
  const auto message = [](const std::function<void()>& f, const std::string& field) {
    try {
      f();
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), field);
      return std::string(e.what());
    }
    ADD_FAILURE() << "no FieldError for " << field;
    return std::string();
  };
  EXPECT_EQ(message([] { ParseViewScore("vq4"); }, "score"), "score vq4: expected vq1, vq2 or vq3");
  EXPECT_EQ(message([] { ParseCriterion("some"); }, "criterion"),
            "criterion some: expected any, quality or quality:T with 0 <= T < 1");
  BestViewsOptions o;
  o.max_views = 0;
  EXPECT_EQ(message([&] { o.Check(); }, "max_views"), "max_views 0: expected at least 1 view");
  o.max_views = 3;
  o.coverage_target = 1.5;
  EXPECT_EQ(message([&] { o.Check(); }, "coverage_target"),
            "coverage_target 1.5: expected a fraction in (0, 1]");
  o.coverage_target = 0.9;
  o.criterion.quality = true;
  o.criterion.tau = 1;
  EXPECT_EQ(message([&] { o.Check(); }, "criterion"), "criterion quality:1: expected 0 <= T < 1");
}

}  // namespace
}  // namespace terrainfo
