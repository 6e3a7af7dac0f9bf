// make_synthetic_dem W H OUT.tif — a W×H-cell synthetic DEM (10 m cells, UTM zone 33N) with the
// hills and valleys of test::SyntheticTerrain, for end-to-end timings (docs/performance.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_util.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: make_synthetic_dem WIDTH HEIGHT OUT.tif\n");
    return 2;
  }
  const int w = std::atoi(argv[1]), h = std::atoi(argv[2]);
  if (w < 2 || h < 2) return 2;
  std::vector<float> z(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double u = (c + 0.5) / w, v = 1.0 - (r + 0.5) / h;
      z[static_cast<size_t>(r) * w + c] = static_cast<float>(
          500.0 + 0.3 * w * 10.0 *
                      (0.25 * std::sin(6.0 * u) * std::cos(5.0 * v) +
                       0.08 * std::sin(23.0 * u + 3.0 * v) + 0.05 * std::cos(31.0 * v - 7.0 * u)));
    }
  }
  terrainfo::test::WriteRaster(argv[3], w, h, z, {500000.0, 10.0, 0.0, 5100000.0, 0.0, -10.0},
                               32633);
  std::printf("%s: %d x %d cells, %zu triangles\n", argv[3], w, h, 2 * z.size());
  return 0;
}
