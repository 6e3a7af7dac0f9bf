// make_synthetic_dem W H OUT.tif [smooth|rough|gentle] — a W×H-cell synthetic DEM (10 m cells, UTM
// zone 33N; 2 m for gentle) for end-to-end timings and the convergence study (docs/performance.md,
// docs/convergence.md).
//  smooth  the hills and valleys of test::SyntheticTerrain (a few long wavelengths)
//  rough   fractal relief: 48 random-direction sine waves with amplitude ∝ wavelength^1.3 (a
//          red spectrum, as real mountain DEMs have), wavelengths from the grid size down to 3
//          cells; fixed seed, so the file is the same on every run
//  gentle  lowland relief as a 2 m LiDAR DTM shows it: a low dynamic range (about 12 m over the
//          whole grid: a 0.2 % regional slope and a few broad swells), subtle periodic features
//          (ridge and furrow of 0.15 m at a 9 m period in alternate fields, 0.8 m deep drainage
//          ditches every 120 m), 4 cm of surface noise; fixed seed
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace {

struct Wave {
  double kx, ky, phase, amplitude;
};

std::vector<Wave> RoughWaves(int w, int h) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(0, 1);
  const double cell = 10.0, largest = std::max(w, h) * cell, smallest = 3 * cell;
  std::vector<Wave> waves;
  for (int k = 0; k < 48; ++k) {
    const double wavelength = largest * std::pow(smallest / largest, k / 47.0);
    const double angle = 2 * std::numbers::pi * u(rng), kk = 2 * std::numbers::pi / wavelength;
    waves.push_back({kk * std::cos(angle), kk * std::sin(angle), 2 * std::numbers::pi * u(rng),
                     0.03 * wavelength * std::pow(wavelength / largest, 0.3) * (0.5 + u(rng))});
  }
  return waves;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: make_synthetic_dem WIDTH HEIGHT OUT.tif [smooth|rough]\n");
    return 2;
  }
  const int w = std::atoi(argv[1]), h = std::atoi(argv[2]);
  const bool rough = argc == 5 && std::strcmp(argv[4], "rough") == 0;
  const bool gentle = argc == 5 && std::strcmp(argv[4], "gentle") == 0;
  if (w < 2 || h < 2 || (argc == 5 && !rough && !gentle && std::strcmp(argv[4], "smooth") != 0))
    return 2;
  const double cell = gentle ? 2.0 : 10.0;
  std::mt19937_64 noise_rng(20261221);
  std::normal_distribution<double> noise(0, 0.04);
  const std::vector<Wave> waves = RoughWaves(w, h);
  std::vector<float> z(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      double value;
      if (gentle) {
        const double x = (c + 0.5) * cell, y = (h - r - 0.5) * cell;
        value = 20.0 + 0.002 * (0.8 * x + 0.6 * y) + 2.5 * std::sin(x / 310.0 + 1.3) *
                                                         std::cos(y / 270.0 - 0.4) +
                1.2 * std::sin((x + 0.4 * y) / 95.0);
        // Fields of 120 m: ditches along their borders, ridge and furrow in every other one.
        const double fx = std::fmod(x, 120.0), fy = std::fmod(y, 120.0);
        const double ditch = std::min(std::min(fx, 120.0 - fx), 3.0) / 3.0;
        value -= 0.8 * (1 - ditch * ditch);
        if ((static_cast<int>(x / 120.0) + static_cast<int>(y / 120.0)) % 2 == 0)
          value += 0.15 * std::sin(2 * std::numbers::pi * fy / 9.0);
        value += noise(noise_rng);
      } else if (rough) {
        const double x = (c + 0.5) * 10.0, y = (h - r - 0.5) * 10.0;
        value = 1500.0;
        for (const Wave& wave : waves)
          value += wave.amplitude * std::sin(wave.kx * x + wave.ky * y + wave.phase);
      } else {
        const double u = (c + 0.5) / w, v = 1.0 - (r + 0.5) / h;
        value =
            500.0 + 0.3 * w * 10.0 *
                        (0.25 * std::sin(6.0 * u) * std::cos(5.0 * v) +
                         0.08 * std::sin(23.0 * u + 3.0 * v) + 0.05 * std::cos(31.0 * v - 7.0 * u));
      }
      z[static_cast<size_t>(r) * w + c] = static_cast<float>(value);
    }
  }
  terrainfo::test::WriteRaster(argv[3], w, h, z, {500000.0, cell, 0.0, 5100000.0, 0.0, -cell},
                               32633);
  std::printf("%s: %d x %d cells, %zu triangles (%s)\n", argv[3], w, h, 2 * z.size(),
              gentle ? "gentle" : rough ? "rough" : "smooth");
  return 0;
}
