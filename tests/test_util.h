#pragma once
// Shared fixtures for the tests: temporary folders, small rasters written with GDAL, meshes.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo::test {

// A fresh, empty temporary folder removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Writes a single-band Float32 raster with GDAL (driver "GTiff", "AAIGrid", ...). `values` is
// row-major, width×height. epsg = 0 writes no CRS. nodata is set when has_nodata.
void WriteRaster(const std::string& path, int width, int height, const std::vector<float>& values,
                 const std::array<double, 6>& geotransform, int epsg, bool has_nodata = false,
                 double nodata = -9999.0, const std::string& driver = "GTiff");

// Writes an 8-bit RGB GeoTIFF (an orthophoto): pixel (x, y) gets colour(x, y); epsg as above.
void WriteRgbRaster(const std::string& path, int width, int height,
                    const std::function<std::array<uint8_t, 3>(int x, int y)>& colour,
                    const std::array<double, 6>& geotransform, int epsg);

// A synthetic terrain mesh: a width×height grid of unit cells (cell_m metres) with heights from a
// smooth multi-frequency function (hills and valleys that occlude one another), two triangles per
// cell, counter-clockwise from above.
Mesh SyntheticTerrain(int width, int height, double cell_m = 1.0, double relief_m = 0.3);

// The whole file, as bytes ("" when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);
// Writes `text` to `path` (binary), creating its parent folders.
void WriteText(const std::filesystem::path& path, const std::string& text);

// Names of all files (recursively) under a folder, sorted; used to assert "nothing written".
std::vector<std::string> ListFiles(const std::filesystem::path& dir);

// Runs the CLI (path from $TERRAINFO_CLI) with arguments; returns exit code, captures stderr.
struct CliResult {
  int exit_code = -1;
  std::string stderr_text;
  std::string stdout_text;
};
CliResult RunCli(const std::vector<std::string>& args);

// True when $TERRAINFO_REQUIRE_TEST_DEPS is 1 (CMake -DTERRAINFO_REQUIRE_TEST_DEPS=ON, which
// `bash setup.sh test` sets): a missing dependency that setup.sh installs is then a failure.
bool RequireTestDeps();

}  // namespace terrainfo::test

// Skips the test with the reason (`why` may stream: "no GL: " << *reason), or fails it when the
// set-up is responsible for the dependency (RequireTestDeps()), so that such a test never vanishes.
// Use it inside braces: `if (missing) { TERRAINFO_SKIP_MISSING_DEP(...); }`.
#define TERRAINFO_SKIP_MISSING_DEP(why)                                       \
  if (::terrainfo::test::RequireTestDeps()) {                                 \
    FAIL() << "a dependency bash setup.sh test installs is missing: " << why; \
  } else                                                                      \
    GTEST_SKIP() << why
