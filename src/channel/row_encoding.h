#pragma once
// How a channel row's areas are encoded, shared by the in-memory SparseChannelStore and the channel
// file (channel_file.h, docs/bestviews.md): the most compact encoding that decodes to exactly the
// row's values. Ids are always zig-zag varints of the difference to the previous id.
#include <cmath>
#include <cstdint>

#include "src/channel/area_code.h"
#include "src/channel/engine.h"

namespace terrainfo {

enum RowEncoding : uint8_t {
  kRowMultiples = 0,  // varint k per area, area = k·unit (pixel and supersampled counts)
  kRowFloat32 = 1,    // every area exactly a float
  kRowFloat64 = 2,    // raw doubles
  kRowAreaCode = 3,   // u16 area codes (analytic areas, area_code.h)
};

inline uint64_t ZigZag(int64_t d) {
  return (static_cast<uint64_t>(d) << 1) ^ static_cast<uint64_t>(d >> 63);
}
inline int64_t UnZigZag(uint64_t v) {
  return static_cast<int64_t>(v >> 1) ^ -static_cast<int64_t>(v & 1);
}

// Checks the values themselves (flags such as ViewHits::area_codes only pick the order of tests).
inline RowEncoding ChooseRowEncoding(const ViewHits& hits) {
  if (hits.unit == 1.0) {  // pixel counts: no division or rounding call
    bool counts = true;
    for (double a : hits.areas)
      counts = counts && a >= 0 && a < 4294967296.0 && a == double(uint32_t(a));
    if (counts) return kRowMultiples;
  }
  if (hits.area_codes) {
    bool codes = true;
    for (double a : hits.areas) codes &= IsAreaCodeValue(a);  // no branch per entry
    if (codes) return kRowAreaCode;
  }
  bool multiples = hits.unit > 0 && hits.unit != 1.0, floats = true;
  for (double a : hits.areas) {
    if (multiples) {
      const double n = std::round(a / hits.unit);
      multiples = n >= 0 && n < 4294967296.0 && n * hits.unit == a;
    }
    floats = floats && static_cast<double>(static_cast<float>(a)) == a;
    if (!multiples && !floats) return kRowFloat64;
  }
  return multiples ? kRowMultiples : kRowFloat32;
}

}  // namespace terrainfo
