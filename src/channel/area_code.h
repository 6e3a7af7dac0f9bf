#pragma once
// 16-bit area codes for analytic areas (docs/method.md §3; docs/channel.md "Area modes").
//
// An analytic area a_z(v) is a positive number of square pixels from ~1e-9 (a sliver) to the whole
// image (≤ 2^28 at 16384²). Analytic mode rounds every area to 11 significant bits — a 6-bit binary
// exponent (2^-31 to 2^32) and a 10-bit mantissa, relative rounding error ≤ 2^-11 ≈ 0.05 %, far
// below the 1/256-pixel vertex snapping error of a sub-pixel triangle — so that the channel's
// rows store each area in 2 bytes. The channel then uses exactly these rounded values everywhere:
// pass 1, pass 2 and kept channel files see the same numbers.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace terrainfo {

constexpr int kAreaCodeMinExponent = -31, kAreaCodeMaxExponent = 32;

// The area-code value nearest to a (ties away from zero); 0 for a below the smallest code value
// 2^-31 (or NaN), the largest code value for a above it.
inline double QuantizeArea(double a) {
  if (!(a > 0)) return 0.0;
  uint64_t bits = std::bit_cast<uint64_t>(a);
  bits =
      (bits + (uint64_t{1} << 41)) & ~((uint64_t{1} << 42) - 1);  // round the mantissa to 10 bits
  const int exponent = static_cast<int>(bits >> 52) - 1023;
  if (exponent < kAreaCodeMinExponent) return 0.0;
  if (exponent > kAreaCodeMaxExponent) {
    bits = (uint64_t(kAreaCodeMaxExponent + 1023) << 52) | (uint64_t{0x3FF} << 42);
  }
  return std::bit_cast<double>(bits);
}

// True when q is exactly an area-code value (QuantizeArea(q) == q and q > 0): positive, its low 42
// mantissa bits zero and its exponent in range — bit tests only, cheap enough to check every entry
// of a row (a negative q has the sign bit in its exponent field, NaN and ∞ the largest exponent,
// zero and subnormals the smallest: all out of range).
inline bool IsAreaCodeValue(double q) {
  const uint64_t bits = std::bit_cast<uint64_t>(q);
  const int exponent = static_cast<int>(bits >> 52) - 1023;
  return ((bits & ((uint64_t{1} << 42) - 1)) == 0) & (exponent >= kAreaCodeMinExponent) &
         (exponent <= kAreaCodeMaxExponent);
}

// The code of an area-code value q (requires IsAreaCodeValue(q)).
inline uint16_t AreaToCode(double q) {
  const uint64_t bits = std::bit_cast<uint64_t>(q);
  const int exponent = static_cast<int>(bits >> 52) - 1023;
  // (Unsigned arithmetic: defined for any q, so a caller may encode first and discard.)
  return static_cast<uint16_t>((static_cast<uint32_t>(exponent - kAreaCodeMinExponent) << 10) |
                               ((bits >> 42) & 0x3FF));
}

// log2(1 + m/1024) for the 1024 mantissas of the area codes.
inline const std::array<double, 1024>& AreaCodeLog2Mantissas() {
  static const std::array<double, 1024> table = [] {
    std::array<double, 1024> t{};
    for (int m = 0; m < 1024; ++m) t[m] = std::log2(1.0 + m / 1024.0);
    return t;
  }();
  return table;
}

// log2 q of an area-code value q, from its exponent and the mantissa table (the one definition
// that every sum of a·log2 a over analytic areas uses). For q = 0 it gives −1023, so that
// 0 · AreaCodeLog2(0) = −0 adds nothing to a sum. Loops pass the table, fetched once.
inline double AreaCodeLog2(double q, const std::array<double, 1024>& mantissas) {
  const uint64_t bits = std::bit_cast<uint64_t>(q);
  return (static_cast<int>(bits >> 52) - 1023) + mantissas[(bits >> 42) & 0x3FF];
}

inline double CodeToArea(uint16_t code) {
  const int exponent = (code >> 10) + kAreaCodeMinExponent;
  return std::bit_cast<double>((uint64_t(exponent + 1023) << 52) | (uint64_t(code & 0x3FF) << 42));
}

}  // namespace terrainfo
