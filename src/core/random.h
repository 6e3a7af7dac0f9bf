#pragma once
// SplitMix64: a small, fast, well-mixed generator of 64-bit numbers (Steele, Lea and Flood,
// "Fast splittable pseudorandom number generators", 2014). Hand-written rather than <random>
// because its output for a given seed is fixed by the algorithm, on every standard library, and
// one generator is one word of state: a stream per triangle or per view costs nothing.
#include <cstdint>

namespace terrainfo {

struct SplitMix {
  uint64_t state;
  uint64_t Next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
};

}  // namespace terrainfo
