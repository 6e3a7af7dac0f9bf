// terrainfo tiles end to end (docs/tiles.md): the command on small DEMs, its folder read back with
// the tileset reader, the measures on the tiles, the Khronos glTF validator on every tile, and bad
// input refused in one line with exit 3 and nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/tiles/tileset_check.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// A 60 x 50 DEM in UTM 14N (10 m cells) with hills, and an RGB orthophoto over it.
void WriteDem(const test::TempDir& tmp) {
  std::vector<float> z(60 * 50);
  for (int r = 0; r < 50; ++r)
    for (int c = 0; c < 60; ++c)
      z[r * 60 + c] = static_cast<float>(300 + 20 * std::sin(c * 0.2) * std::cos(r * 0.15));
  test::WriteRaster(tmp.File("dem.tif"), 60, 50, z, {590000, 10, 0, 3680000, 0, -10}, 32614);
  test::WriteRgbRaster(
      tmp.File("ortho.tif"), 240, 200,
      [](int x, int y) {
        return std::array<uint8_t, 3>{static_cast<uint8_t>(x), static_cast<uint8_t>(y), 120};
      },
      {590000, 2.5, 0, 3680000, 0, -2.5}, 32614);
}

void ExpectBadInput(const test::CliResult& r, const std::string& needle, const fs::path& out) {
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find(needle), std::string::npos) << r.stderr_text;
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  EXPECT_FALSE(fs::exists(out)) << out;
}

std::vector<std::string> Glbs(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& f : fs::directory_iterator(dir / "tiles")) out.push_back(f.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CliTiles, DemWithOrthophotoIsPlacedOnTheEllipsoidAndHasItsViewer) {
  test::TempDir tmp;
  WriteDem(tmp);
  const fs::path out = tmp.path() / "tiles";
  const auto r =
      test::RunCli({"tiles", "--dem", tmp.File("dem.tif"), "--texture", tmp.File("ortho.tif"),
                    "--leaf-triangles", "1024", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("on the WGS84 ellipsoid"), std::string::npos) << r.stderr_text;
  for (const char* f : {"tileset.json", "summary.json", "index.html", "viewer.js",
                        "lib/three/build/three.module.js", "lib/3d-tiles-renderer/src/index.js",
                        "lib/SHA256SUMS", "lib/three/LICENSE", "lib/3d-tiles-renderer/LICENSE"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto c = tiles::CheckTileset(out.string(), 1024);
  for (const std::string& p : c.problems) ADD_FAILURE() << p;
  EXPECT_EQ(c.leaf_triangles, 60u * 50u * 2u);  // two triangles per cell
  EXPECT_TRUE(c.georeferenced);
  EXPECT_GE(c.levels, 3u);
  const json s = json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["command"], "tiles");
  EXPECT_EQ(s["tileset"]["split"], "quadtree");
  EXPECT_EQ(s["tileset"]["tiles"], c.tiles);
  EXPECT_EQ(s["measures"], json::array());
  EXPECT_EQ(s["outputs"][0], "summary.json");
  EXPECT_NE(std::find(s["outputs"].begin(), s["outputs"].end(), "tiles/"), s["outputs"].end());
  // Tile textures are JPEG, embedded.
  const std::string bytes = test::ReadFile(Glbs(out).front());
  EXPECT_NE(bytes.find("image/jpeg"), std::string::npos);
}

TEST(CliTiles, WithViewsEnhanceRunsFirstAndTheMeasuresTravelWithTheTiles) {
  test::TempDir tmp;
  WriteDem(tmp);
  const fs::path out = tmp.path() / "tiles";
  const auto r = test::RunCli({"tiles", "--dem", tmp.File("dem.tif"), "--texture",
                               tmp.File("ortho.tif"), "--views", "hemisphere:12",
                               "--leaf-triangles", "1024", "--out", out.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(fs::exists(out / "enhanced" / "texture_enhanced.png"));
  EXPECT_TRUE(fs::exists(out / "enhanced" / "channel" / "polygonal.csv"));
  const auto c = tiles::CheckTileset(out.string(), 1024);
  for (const std::string& p : c.problems) ADD_FAILURE() << p;
  const json ts = json::parse(std::ifstream(out / "tileset.json"));
  EXPECT_EQ(ts["asset"]["extras"]["measures"], json::array({"_I1", "_I2", "_I3"}));
  const json s = json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["enhanced"], "enhanced");
  // --enhanced reads that folder back: the same tileset structure.
  const fs::path again = tmp.path() / "again";
  ASSERT_EQ(test::RunCli({"tiles", "--enhanced", (out / "enhanced").string(), "--leaf-triangles",
                          "1024", "--out", again.string(), "-q"})
                .exit_code,
            0);
  const auto c2 = tiles::CheckTileset(again.string(), 1024);
  EXPECT_TRUE(c2.problems.empty());
  EXPECT_EQ(c2.tiles, c.tiles);
  EXPECT_EQ(c2.leaf_triangles, c.leaf_triangles);

  // The Khronos validator on every tile (skips, or fails under TERRAINFO_REQUIRE_TEST_DEPS,
  // without node or the npm package).
  const char* dir = std::getenv("TERRAINFO_GLTF_VALIDATOR");
  const char* node = std::getenv("TERRAINFO_NODE");
  if (!dir || !fs::exists(fs::path(dir) / "node_modules" / "gltf-validator" / "package.json") ||
      !node || !fs::exists(node)) {
    TERRAINFO_SKIP_MISSING_DEP("node or gltf-validator missing (npm ci in src/report/web)");
  }
  std::string cmd =
      std::string("'") + node + "' '" + TERRAINFO_SOURCE_DIR + "/tests/cli/validate_glb.js'";
  for (const std::string& f : Glbs(out)) cmd += " '" + f + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(CliTiles, BadInputIsOneLineExitThreeAndNothingWritten) {
  test::TempDir tmp;
  WriteDem(tmp);
  const fs::path out = tmp.path() / "out";
  ExpectBadInput(test::RunCli({"tiles", "--enhanced", tmp.File("nowhere"), "--out", out.string()}),
                 "nowhere", out);
  ExpectBadInput(test::RunCli({"tiles", "--dem", tmp.File("dem.tif"), "--leaf-triangles", "10",
                               "--out", out.string()}),
                 "--leaf-triangles 10", out);
  ExpectBadInput(
      test::RunCli({"tiles", "--dem", tmp.File("dem.tif"), "--split", "kd", "--out", out.string()}),
      "--split kd", out);
  ExpectBadInput(test::RunCli({"tiles", "--dem", tmp.File("nodem.tif"), "--out", out.string()}),
                 "nodem.tif", out);
  ExpectBadInput(test::RunCli({"tiles", "--enhanced", tmp.path().string(), "--texture",
                               tmp.File("ortho.tif"), "--out", out.string()}),
                 "--texture", out);
  // A folder that is not an enhance output.
  test::WriteText(tmp.path() / "ch" / "summary.json", "{\"command\": \"channel\"}\n");
  ExpectBadInput(
      test::RunCli({"tiles", "--enhanced", (tmp.path() / "ch").string(), "--out", out.string()}),
      "expected the output folder of terrainfo enhance", out);
}

}  // namespace
}  // namespace terrainfo
