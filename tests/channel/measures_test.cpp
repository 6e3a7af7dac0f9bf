// Measures of the visibility channel: hand-computed values and the identities of docs/method.md
// §4–5.
#include "src/channel/measures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "src/core/error.h"
#include "tests/channel/dense_reference.h"

namespace terrainfo {
namespace {

using Matrix = std::vector<std::vector<double>>;

PolygonalMeasures Accumulate(const Matrix& a, double alpha) {
  PolygonalAccumulator acc(a.empty() ? 0 : a[0].size(), alpha);
  for (const auto& row : a) {
    ViewHits hits;
    for (uint32_t z = 0; z < row.size(); ++z) {
      if (row[z] > 0) {
        hits.ids.push_back(z);
        hits.areas.push_back(row[z]);
        hits.total += row[z];
      }
    }
    acc.AddView(hits);
  }
  return acc.Finish();
}

ViewpointMeasures Viewpoints(const Matrix& a, const PolygonalMeasures& m) {
  ViewpointEvaluator eval(m);
  std::vector<ViewpointEvaluator::Row> rows(a.size());
  for (size_t v = 0; v < a.size(); ++v) {
    ViewHits hits;
    for (uint32_t z = 0; z < a[v].size(); ++z)
      if (a[v][z] > 0) hits.ids.push_back(z), hits.areas.push_back(a[v][z]), hits.total += a[v][z];
    rows[v] = eval.Evaluate(hits);
  }
  return eval.Assemble(rows);
}

void ExpectRel(double expected, double actual, double rel, const char* what) {
  EXPECT_NEAR(actual, expected, rel * std::max(1.0, std::fabs(expected))) << what;
}

TEST(Measures, HandComputedTwoTriangleChannel) {
  // View 0 sees triangle 0 with 3 pixels and triangle 1 with 1; view 1 sees triangle 1 with 4.
  const Matrix a = {{3, 1}, {0, 4}};
  PolygonalMeasures m = Accumulate(a, 0.6);
  const double hz = -(0.375 * std::log2(0.375) + 0.625 * std::log2(0.625));
  const double hz_v0 = -(0.75 * std::log2(0.75) + 0.25 * std::log2(0.25));
  EXPECT_DOUBLE_EQ(m.total_area, 8);
  EXPECT_NEAR(m.entropy_views_bits, 1.0, 1e-15);
  EXPECT_NEAR(m.entropy_triangles_bits, hz, 1e-15);
  EXPECT_NEAR(m.mutual_information_bits, hz - 0.5 * hz_v0, 1e-15);
  EXPECT_NEAR(m.p[0], 0.375, 1e-15);
  // p(v|z0) = (1, 0): I1 = log2(1/0.5) = 1, H(V|z0) = 0 so I2 = 1, I3 = I2(v0) = H(Z) − H(Z|v0).
  EXPECT_NEAR(m.i1[0], 1.0, 1e-14);
  EXPECT_NEAR(m.i2[0], 1.0, 1e-14);
  EXPECT_NEAR(m.i3[0], hz - hz_v0, 1e-14);
  // p(v|z1) = (0.2, 0.8).
  EXPECT_NEAR(m.i1[1], 0.2 * std::log2(0.4) + 0.8 * std::log2(1.6), 1e-14);
  EXPECT_NEAR(m.i2[1], 1.0 + 0.2 * std::log2(0.2) + 0.8 * std::log2(0.8), 1e-14);
  EXPECT_NEAR(m.i3[1], 0.2 * (hz - hz_v0) + 0.8 * hz, 1e-14);
  // Tsallis I1α(z0) = (1 − 1^α·0.5^(1−α))/(1 − α) (eq. 5.15).
  EXPECT_NEAR(m.i1_tsallis[0], (1 - std::pow(0.5, 0.4)) / 0.4, 1e-14);
  ViewpointMeasures vp = Viewpoints(a, m);
  // VMI(v1): p(z|v1) = (0, 1) → log2(1/p(z1)) = log2(8/5).
  EXPECT_NEAR(vp.vmi[1], std::log2(1.6), 1e-14);
  EXPECT_NEAR(vp.i2[1], hz, 1e-14);
  EXPECT_NEAR(vp.i3[0], 0.75 * m.i2[0] + 0.25 * m.i2[1], 1e-14);
}

Matrix RandomChannel(std::mt19937_64& rng, int views, int triangles, bool integer) {
  std::uniform_real_distribution<double> u(0, 1);
  Matrix a(views, std::vector<double>(triangles, 0));
  for (auto& row : a)
    for (double& x : row)
      if (u(rng) < 0.45) x = integer ? std::floor(1 + 40 * u(rng) * u(rng)) : 1e-3 + 9 * u(rng);
  for (double& x : a[1]) x = 0;    // a view that sees nothing is dropped
  for (auto& row : a) row[3] = 0;  // an unseen triangle
  return a;
}

class RandomChannels : public ::testing::TestWithParam<int> {};

TEST_P(RandomChannels, AccumulatorsMatchDefinitionsAndIdentitiesHold) {
  std::mt19937_64 rng(1234 + GetParam());
  const bool integer = GetParam() % 2 == 0;
  const double alpha = GetParam() % 3 == 0 ? 0.6 : 1.7;
  const Matrix a = RandomChannel(rng, 7 + GetParam(), 60 + 13 * GetParam(), integer);
  PolygonalMeasures m = Accumulate(a, alpha);
  ViewpointMeasures vp = Viewpoints(a, m);
  test::DenseMeasures d = test::ComputeDense(a, alpha);
  const double I = m.mutual_information_bits;
  ExpectRel(d.mutual_information_bits, I, 1e-12, "I(V;Z)");
  EXPECT_EQ(m.seen[3], 0);
  EXPECT_TRUE(std::isnan(m.i1[3]));
  EXPECT_EQ(m.used_views, a.size() - 1);
  double s1 = 0, s2 = 0, s3 = 0, st1 = 0, st2 = 0;
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) continue;
    ExpectRel(d.i1[z], m.i1[z], 1e-10, "I1");
    ExpectRel(d.i2[z], m.i2[z], 1e-10, "I2");
    ExpectRel(d.i3[z], m.i3[z], 1e-10, "I3");
    ExpectRel(d.i1_tsallis[z], m.i1_tsallis[z], 1e-10, "I1 Tsallis");
    ExpectRel(d.i2_tsallis[z], m.i2_tsallis[z], 1e-10, "I2 Tsallis");
    s1 += m.p[z] * m.i1[z], s2 += m.p[z] * m.i2[z], s3 += m.p[z] * m.i3[z];
    st1 += m.p[z] * m.i1_tsallis[z];
    st2 += std::pow(m.p[z], alpha) * m.i2_tsallis[z];
  }
  // Σ_z p(z) Ik(z) = I(V;Z), k = 1, 2, 3 (docs/method.md §4), to 1e-9 relative.
  EXPECT_NEAR(s1, I, 1e-9 * I);
  EXPECT_NEAR(s2, I, 1e-9 * I);
  EXPECT_NEAR(s3, I, 1e-9 * I);
  // Eqs. 5.14 and 5.16 against 5.4 and 5.5 computed without the per-triangle terms.
  EXPECT_NEAR(st1, d.tsallis_mi, 1e-9 * std::fabs(d.tsallis_mi));
  EXPECT_NEAR(st2, d.tsallis_me, 1e-9 * std::fabs(d.tsallis_me));
  EXPECT_NEAR(m.tsallis_mutual_information, d.tsallis_mi, 1e-9 * std::fabs(d.tsallis_mi));
  EXPECT_NEAR(m.tsallis_mutual_entropy, d.tsallis_me, 1e-9 * std::fabs(d.tsallis_me));
  // Σ_v p(v) Ik(v) = I(V;Z) for VMI, I2(v), I3(v).
  double v1 = 0, v2 = 0, v3 = 0, q[3] = {0, 0, 0};
  for (size_t v = 0; v < a.size(); ++v) {
    if (std::isnan(vp.p[v])) continue;
    ExpectRel(d.vmi[v], vp.vmi[v], 1e-10, "VMI");
    ExpectRel(d.i3_v[v], vp.i3[v], 1e-10, "I3(v)");
    ExpectRel(d.vq1[v], vp.vq1[v], 1e-10, "VQ1");
    ExpectRel(d.vq2[v], vp.vq2[v], 1e-10, "VQ2");
    ExpectRel(d.vq3[v], vp.vq3[v], 1e-10, "VQ3");
    v1 += vp.p[v] * vp.vmi[v], v2 += vp.p[v] * vp.i2[v], v3 += vp.p[v] * vp.i3[v];
    q[0] += vp.vq1[v], q[1] += vp.vq2[v], q[2] += vp.vq3[v];
  }
  EXPECT_TRUE(std::isnan(vp.vmi[1]));  // the dropped view
  EXPECT_NEAR(v1, I, 1e-9 * I);
  EXPECT_NEAR(v2, I, 1e-9 * I);
  EXPECT_NEAR(v3, I, 1e-9 * I);
  // Σ_v VQk(v) = Σ_z I'k(z) because Σ_v p(v|z) = 1.
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) continue;
    const double f[3] = {m.i1[z], m.i2[z], m.i3[z]};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], f[k]), hi[k] = std::max(hi[k], f[k]);
  }
  double iq[3] = {0, 0, 0};
  for (size_t z = 0; z < m.p.size(); ++z) {
    if (!m.seen[z]) continue;
    iq[0] += (m.i1[z] - lo[0]) / (hi[0] - lo[0]);
    iq[1] += (m.i2[z] - lo[1]) / (hi[1] - lo[1]);
    iq[2] += 1 - (m.i3[z] - lo[2]) / (hi[2] - lo[2]);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], iq[k], 1e-9 * iq[k]) << "VQ" << k + 1;
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomChannels, ::testing::Range(0, 8));

TEST(Measures, TsallisTendsToShannonInNats) {
  std::mt19937_64 rng(99);
  const Matrix a = RandomChannel(rng, 9, 80, true);
  PolygonalMeasures shannon = Accumulate(a, 0.6);
  for (double alpha : {1.0 - 1e-6, 1.0 + 1e-6}) {
    PolygonalMeasures m = Accumulate(a, alpha);
    const double ln2 = std::log(2.0);
    EXPECT_NEAR(m.tsallis_mutual_information, shannon.mutual_information_bits * ln2, 1e-5);
    EXPECT_NEAR(m.tsallis_mutual_entropy, shannon.mutual_information_bits * ln2, 1e-5);
    for (size_t z = 0; z < m.p.size(); ++z) {
      if (!m.seen[z]) continue;
      EXPECT_NEAR(m.i1_tsallis[z], shannon.i1[z] * ln2, 1e-5);
      EXPECT_NEAR(m.i2_tsallis[z], shannon.i2[z] * ln2, 1e-5);
    }
  }
}

TEST(Measures, RejectsInvalidAlpha) {
  for (double alpha : {1.0, 0.0, -0.5, std::nan("")}) {
    EXPECT_THROW(PolygonalAccumulator(3, alpha), InputError) << alpha;
  }
  try {
    PolygonalAccumulator(3, 1.0);
    ADD_FAILURE() << "alpha 1 did not throw";
  } catch (const FieldError& e) {  // the field, not a command-line flag
    EXPECT_EQ(e.field(), "alpha");
    EXPECT_EQ(std::string(e.what()),
              "alpha 1: expected a Tsallis entropic index > 0 and different from 1");
  }
}

}  // namespace
}  // namespace terrainfo
