// 16-bit area codes of analytic areas: every code round-trips, quantisation picks the nearest code
// value within 2^-11 relative, and the sparse store keeps coded rows in 2 bytes per area.
#include "src/channel/area_code.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <random>

#include "src/channel/measures.h"
#include "src/channel/sparse_store.h"

namespace terrainfo {
namespace {

TEST(AreaCode, EveryCodeRoundTripsAndValuesIncrease) {
  double previous = 0;
  for (uint32_t c = 0; c < 65536; ++c) {
    const double a = CodeToArea(static_cast<uint16_t>(c));
    ASSERT_TRUE(IsAreaCodeValue(a)) << c;
    ASSERT_EQ(AreaToCode(a), c);
    ASSERT_GT(a, previous) << c;
    previous = a;
  }
  EXPECT_EQ(CodeToArea(0), std::ldexp(1.0, kAreaCodeMinExponent));
  EXPECT_EQ(CodeToArea(0xFFFF), std::ldexp(2.0 - 1.0 / 1024, kAreaCodeMaxExponent));
  // Whole pixel counts up to 2048 are code values: pixel-sized areas stay exact.
  for (int n = 1; n <= 2048; ++n) EXPECT_TRUE(IsAreaCodeValue(n)) << n;
  EXPECT_FALSE(IsAreaCodeValue(2049));
}

TEST(AreaCode, TheBitTestIsTheDefinition) {
  // IsAreaCodeValue(q) tests bits; by definition it is q > 0 && QuantizeArea(q) == q.
  const auto definition = [](double q) { return q > 0 && QuantizeArea(q) == q; };
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> exponent(-40, 40);
  for (int k = 0; k < 200000; ++k) {
    const double a = (k % 2 ? -1 : 1) * std::exp2(exponent(rng));
    ASSERT_EQ(IsAreaCodeValue(a), definition(a)) << a;
    const double q = QuantizeArea(a);  // a code value (or 0)
    ASSERT_EQ(IsAreaCodeValue(q), definition(q)) << q;
    ASSERT_EQ(IsAreaCodeValue(-q), definition(-q)) << -q;
  }
  for (const double q : std::initializer_list<double>{
           0.0, -0.0, NAN, -NAN, INFINITY, -INFINITY, 5e-324, std::ldexp(1.0, -31),
           std::ldexp(1.0, -32), std::ldexp(1.0, 32), std::ldexp(1.0, 33), CodeToArea(0xFFFF),
           std::nextafter(CodeToArea(0xFFFF), INFINITY)}) {
    EXPECT_EQ(IsAreaCodeValue(q), definition(q)) << q;
  }
}

TEST(AreaCode, QuantisationIsNearestWithinHalfASpacing) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-30.9, 32.9);
  for (int k = 0; k < 200000; ++k) {
    const double a = std::exp2(exponent(rng));
    const double q = QuantizeArea(a);
    ASSERT_TRUE(IsAreaCodeValue(q)) << a;
    EXPECT_LE(std::fabs(q - a), std::ldexp(a, -11)) << a;
    // No other code value is nearer: check both neighbours of q.
    const uint16_t c = AreaToCode(q);
    if (c > 0) {
      EXPECT_GE(std::fabs(CodeToArea(c - 1) - a), std::fabs(q - a)) << a;
    }
    if (c < 0xFFFF) {
      EXPECT_GE(std::fabs(CodeToArea(c + 1) - a), std::fabs(q - a)) << a;
    }
  }
  EXPECT_EQ(QuantizeArea(1.0 + 1.0 / 2048), 1.0 + 1.0 / 1024);  // a tie rounds away from zero
  EXPECT_EQ(QuantizeArea(2049.0), 2050.0);
  EXPECT_EQ(QuantizeArea(0.0), 0.0);
  EXPECT_EQ(QuantizeArea(-1.0), 0.0);
  EXPECT_EQ(QuantizeArea(NAN), 0.0);
  EXPECT_EQ(QuantizeArea(std::ldexp(1.0, -33)), 0.0);                // below the smallest code
  EXPECT_EQ(QuantizeArea(std::ldexp(1.0, 40)), CodeToArea(0xFFFF));  // clamped
  EXPECT_EQ(QuantizeArea(std::ldexp(1.0 - 1e-9, -31)),
            std::ldexp(1.0, -31));  // rounds up into range
}

TEST(AreaCode, SparseStoreKeepsCodedRowsInTwoBytesPerArea) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> area(1e-4, 50);
  ViewHits h;
  for (uint32_t z = 7; z < 200007; z += 1 + z % 3) {
    h.ids.push_back(z);
    h.areas.push_back(QuantizeArea(area(rng)));
    h.total += h.areas.back();
  }
  h.area_codes = true;
  SparseChannelStore store(size_t{1} << 30);
  ASSERT_TRUE(store.Append(h));
  EXPECT_LE(static_cast<double>(store.bytes()) / h.size(), 3.0);  // 1-byte id deltas + 2 bytes
  ViewHits back;
  store.Decode(0, back);
  EXPECT_EQ(back.ids, h.ids);
  EXPECT_EQ(back.areas, h.areas);
  EXPECT_EQ(back.total, h.total);
  EXPECT_TRUE(back.area_codes);
}

// Rows of area codes take log2 a and a^α from tables: the same values as libm to an ulp or two.
TEST(AreaCode, PreparedLogarithmsAndPowersMatchLibm) {
  const double alpha = 0.6;
  PolygonalAccumulator acc(1, alpha);
  ViewHits h;
  for (uint32_t c = 0; c < 65536; c += 7) h.areas.push_back(CodeToArea(static_cast<uint16_t>(c)));
  h.ids.assign(h.areas.size(), 0);
  h.area_codes = true;
  acc.Prepare(h);
  ASSERT_EQ(h.log2_areas.size(), h.areas.size());
  for (size_t k = 0; k < h.areas.size(); ++k) {
    const double a = h.areas[k];
    EXPECT_NEAR(h.log2_areas[k], std::log2(a), 4e-16 * std::max(1.0, std::fabs(std::log2(a)))) << a;
    EXPECT_NEAR(h.pow_areas[k], std::pow(a, alpha), 8e-16 * std::pow(a, alpha)) << a;
  }
}

}  // namespace
}  // namespace terrainfo
