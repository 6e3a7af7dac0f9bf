#pragma once
// What the in-process tests of the jobs (tests/app) share.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "src/app/channel_job.h"
#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo::test {

// run() must throw a FieldError of `field` whose message holds `needle` and names no flag, and
// leave nothing at `out`.
template <typename Run>
void ExpectFieldError(Run run, const std::string& out, const std::string& field,
                      const std::string& needle) {
  try {
    run();
    ADD_FAILURE() << "no error for " << field;
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
}

// A small DEM (40 x 30 cells, 10 m) with relief, in UTM zone 17N, written as dir/dem.tif.
inline std::string SmallDem(const TempDir& dir) {
  const int w = 40, h = 30;
  std::vector<float> z(w * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      z[y * w + x] = float(30 * std::sin(x * 0.3) * std::cos(y * 0.25) + 0.5 * x);
  }
  const std::string path = dir.File("dem.tif");
  WriteRaster(path, w, h, z, {500000, 10, 0, 4100000, 0, -10}, 32617);
  return path;
}

// A quick channel job on SmallDem(dir): hemisphere:42 at 64 px on 2 threads, quiet, into `out`
// ("" for none).
inline app::ChannelJobOptions SmallChannelJob(const TempDir& dir, const std::string& out = "") {
  app::ChannelJobOptions o;
  o.input.dem = SmallDem(dir);
  o.views = "hemisphere:42";
  o.resolution_px = 64;
  o.threads = 2;
  o.quiet = true;
  o.out = out;
  return o;
}

}  // namespace terrainfo::test
