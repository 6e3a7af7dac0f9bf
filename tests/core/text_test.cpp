// Tests for core/text.h: exact double round trips and strict, locale-independent parsing.
#include "src/core/text.h"

#include <gtest/gtest.h>

#include <bit>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

namespace terrainfo {
namespace {

void ExpectRoundTrip(double x) {
  const std::string s = FormatDouble(x);
  const auto back = ParseDouble(s);
  ASSERT_TRUE(back) << s;
  EXPECT_EQ(std::bit_cast<uint64_t>(*back), std::bit_cast<uint64_t>(x)) << s;
}

TEST(FormatDouble, RandomBitPatternsRoundTripExactly) {
  std::mt19937_64 rng(2024);
  int tested = 0;
  while (tested < 20000) {
    const double x = std::bit_cast<double>(rng());
    if (!std::isfinite(x)) continue;
    ExpectRoundTrip(x);
    ++tested;
  }
}

TEST(FormatDouble, OrdinaryAndEdgeValuesRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1e7, 1e7);
  for (int i = 0; i < 5000; ++i) ExpectRoundTrip(coord(rng));
  for (double x :
       {0.0, -0.0, 0.1, 1.0 / 3.0, 1e-300, 6.02214076e23, std::numeric_limits<double>::max(),
        std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::epsilon()}) {
    ExpectRoundTrip(x);
  }
}

TEST(FormatDouble, SeventeenDigitsAndSpecialValues) {
  EXPECT_EQ(FormatDouble(0.1), "0.10000000000000001");
  EXPECT_EQ(FormatDouble(2.5), "2.5");
  EXPECT_EQ(FormatDouble(-1e-20), "-9.9999999999999995e-21");
  EXPECT_EQ(FormatDouble(std::nan("")), "nan");
  EXPECT_EQ(FormatDouble(-std::nan("")), "nan");
  EXPECT_EQ(FormatDouble(HUGE_VAL), "inf");
  EXPECT_EQ(FormatDouble(-HUGE_VAL), "-inf");
  std::string out = "x=";
  AppendDouble(out, 0.5);
  EXPECT_EQ(out, "x=0.5");
}

TEST(ParseDouble, AcceptsSignsAndExponents) {
  EXPECT_EQ(ParseDouble("+3"), 3.0);
  EXPECT_EQ(ParseDouble("-2.5e3"), -2500.0);
  EXPECT_EQ(ParseDouble("1E-2"), 0.01);
  EXPECT_EQ(ParseDouble("0"), 0.0);
  EXPECT_EQ(ParseDouble("+0.25"), 0.25);
}

TEST(ParseDouble, RejectsJunk) {
  for (const char* junk : {"1.5x", "", " 2", "2 ", "+", "-", "+-3", "++3", "1,5", "1e", "abc",
                           "0x10", "1.5.2", "1e400"}) {
    EXPECT_FALSE(ParseDouble(junk)) << '"' << junk << '"';
  }
}

TEST(ParseDouble, IgnoresTheGlobalLocale) {
  // Only C locales are guaranteed to exist; where a comma-decimal locale exists, use it.
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8"}) {
    if (std::setlocale(LC_NUMERIC, name)) break;
  }
  EXPECT_EQ(ParseDouble("1.5"), 1.5);
  EXPECT_FALSE(ParseDouble("1,5"));
  EXPECT_EQ(FormatDouble(1.5), "1.5");
  std::setlocale(LC_NUMERIC, saved.c_str());
}

TEST(ParseInt, AcceptsSignsRejectsJunk) {
  EXPECT_EQ(ParseInt("+3"), 3);
  EXPECT_EQ(ParseInt("-42"), -42);
  EXPECT_EQ(ParseInt("0"), 0);
  EXPECT_EQ(ParseInt("9223372036854775807"), std::numeric_limits<long long>::max());
  for (const char* junk :
       {"1.5", "1.5x", "", " 2", "2 ", "+", "+-3", "12a", "1e3", "9223372036854775808"}) {
    EXPECT_FALSE(ParseInt(junk)) << '"' << junk << '"';
  }
}

}  // namespace
}  // namespace terrainfo
