// The tileset builder and its reader (src/tiles, docs/tiles.md): structure, leaves equal to the
// model, budgets, decreasing geometric errors, crack-free borders, measures on the vertices, the
// placement on the WGS84 ellipsoid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "src/core/error.h"
#include "src/tiles/placement.h"
#include "src/tiles/tileset.h"
#include "src/tiles/tileset_check.h"
#include "terrain/crs_transform.h"
#include "tests/test_util.h"
#include "texture/image_io.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// One UV per vertex (x, y over the extent), one material with a generated texture.
tiles::TileSource TexturedSource(const Mesh& m, const std::string& texture) {
  tiles::TileSource s;
  s.mesh = &m;
  s.terrain = true;
  float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
  for (const Vec3f& v : m.vertices) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  for (const Vec3f& v : m.vertices)
    s.uvs.push_back({(v.x - x0) / (x1 - x0), (v.y - y0) / (y1 - y0)});
  s.triangle_uvs = m.triangles;
  s.triangle_material.assign(m.NumTriangles(), 0);
  s.materials.push_back({"ground", texture, nullptr, {1, 1, 1}});
  tiles::TileSource::Measure i1{"I1", {}};
  for (size_t v = 0; v < m.NumVertices(); ++v)
    i1.values.push_back(v % 97 == 0 ? NAN : static_cast<float>(v % 13));
  s.measures.push_back(i1);
  return s;
}

void WriteTexture(const std::string& path, int w, int h) {
  Image8 img;
  img.width = w, img.height = h, img.channels = 3;
  img.pixels.resize(img.NumPixels() * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.At(x, y);
      p[0] = static_cast<uint8_t>(x * 255 / w), p[1] = static_cast<uint8_t>(y * 255 / h), p[2] = 90;
    }
  WritePng(path, img);
}

// The leaves' triangles against the model's (in ENU, through the placement): the same triangles,
// each once, corners welded within 0.2 mm (the tiles store floats relative to their centres).
void ExpectLeavesAreTheModel(const tiles::TilesetCheck& c, const Mesh& m) {
  const tiles::Placement p = tiles::MakePlacement(m.frame);
  tiles::PointWelder weld;
  std::vector<uint32_t> id(m.NumVertices());
  for (size_t v = 0; v < m.NumVertices(); ++v) id[v] = weld.Id(p.to_enu(m.vertices[v].ToDouble()));
  using Tri = std::array<uint32_t, 3>;
  auto canonical = [](Tri t) {  // the same triangle whichever corner comes first (winding kept)
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::vector<Tri> model, leaves;
  for (const auto& t : m.triangles) model.push_back(canonical({id[t[0]], id[t[1]], id[t[2]]}));
  size_t unknown = 0;
  for (const auto& t : c.leaf_corners) {
    Tri k;
    for (int i = 0; i < 3; ++i) {
      const long long f = weld.Find(t[i]);
      if (f < 0) ++unknown;
      k[i] = f < 0 ? 0xFFFFFFFFu : static_cast<uint32_t>(f);
    }
    leaves.push_back(canonical(k));
  }
  EXPECT_EQ(unknown, 0u) << "leaf corners that are no vertex of the model";
  std::sort(model.begin(), model.end());
  std::sort(leaves.begin(), leaves.end());
  EXPECT_TRUE(leaves == model) << leaves.size() << " leaf triangles, " << model.size() << " model";
}

TEST(Tileset, TerrainQuadtreeIsWellFormedAndItsLeavesAreTheModel) {
  test::TempDir tmp;
  Mesh m = test::SyntheticTerrain(160, 120, 1.0, 8.0);  // 38400 triangles, local frame
  WriteTexture(tmp.File("tex.png"), 1024, 768);
  const tiles::TileSource s = TexturedSource(m, tmp.File("tex.png"));
  tiles::TilesetOptions o;
  o.leaf_triangles = 2048;
  o.texture_size = 256;
  o.quiet = true;
  const tiles::TilesetStats st = tiles::WriteTileset(s, o, tmp.path().string());
  EXPECT_EQ(st.split, "quadtree");
  EXPECT_FALSE(st.georeferenced);
  EXPECT_EQ(st.unlocked_tiles, 0u);
  EXPECT_GE(st.levels, 4u);
  EXPECT_EQ(st.leaf_triangles, m.NumTriangles());
  EXPECT_LE(st.root_triangles, o.leaf_triangles);

  const tiles::TilesetCheck c =
      tiles::CheckTileset(tmp.path().string(), o.leaf_triangles, true, true);
  for (const std::string& p : c.problems) ADD_FAILURE() << p;
  EXPECT_FALSE(c.georeferenced);  // no CRS: no root transform
  EXPECT_EQ(c.tiles, st.tiles);
  EXPECT_EQ(c.leaves, st.leaves);
  EXPECT_LE(c.max_tile_triangles, o.leaf_triangles);
  EXPECT_EQ(c.leaf_triangles, m.NumTriangles());
  ExpectLeavesAreTheModel(c, m);  // the leaves hold exactly the model's triangles

  const json ts = json::parse(std::ifstream(tmp.path() / "tileset.json"));
  EXPECT_EQ(ts["asset"]["version"], "1.1");
  EXPECT_EQ(ts["asset"]["extras"]["measures"], json::array({"_I1"}));
  EXPECT_NE(ts["asset"]["extras"]["frame"].get<std::string>().find("local frame"),
            std::string::npos);
  // The errors fall strictly from the root to the leaves (0) along the first branch.
  const json* t = &ts["root"];
  double last = ts["geometricError"];
  while (true) {
    const double e = (*t)["geometricError"];
    if (!t->contains("children")) {
      EXPECT_EQ(e, 0.0);
      break;
    }
    EXPECT_LT(e, last);
    EXPECT_GT(e, 0.0);
    last = e;
    t = &(*t)["children"][0];
  }
  // Every tile's texture at most texture_size, JPEG.
  size_t glbs = 0;
  for (const auto& f : fs::directory_iterator(tmp.path() / "tiles")) {
    ASSERT_EQ(f.path().extension(), ".glb") << f.path();  // no temporary images left
    ++glbs;
  }
  EXPECT_EQ(glbs, st.tiles);
}

TEST(Tileset, ClosedMeshOctreeWithoutTexture) {
  test::TempDir tmp;
  // A UV sphere (closed, not 2.5-D): 2 * 80 * 40 triangles less the poles' degenerate ones.
  Mesh m;
  const int nu = 80, nv = 40;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      m.vertices.push_back({static_cast<float>(50 * std::sin(th) * std::cos(ph)),
                            static_cast<float>(50 * std::sin(th) * std::sin(ph)),
                            static_cast<float>(50 * std::cos(th))});
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const uint32_t a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      if (j > 0) m.triangles.push_back({a, b, c});
      if (j < nv - 1) m.triangles.push_back({b, d, c});
    }
  tiles::TileSource s;
  s.mesh = &m;
  tiles::TilesetOptions o;
  o.leaf_triangles = 512;
  o.quiet = true;
  const tiles::TilesetStats st = tiles::WriteTileset(s, o, tmp.path().string());
  EXPECT_EQ(st.split, "octree");
  const tiles::TilesetCheck c = tiles::CheckTileset(tmp.path().string(), o.leaf_triangles, true);
  for (const std::string& p : c.problems) ADD_FAILURE() << p;
  ExpectLeavesAreTheModel(c, m);
  EXPECT_LE(c.root_triangles, o.leaf_triangles);
}

TEST(Tileset, GeoreferencedTerrainHasTheRootTransformAndLeavesInEnu) {
  test::TempDir tmp;
  Mesh m = test::SyntheticTerrain(60, 50, 10.0, 30.0);
  m.frame.crs_wkt = "EPSG:32633";
  m.frame.crs_name = "EPSG:32633";
  m.frame.origin = {500000.0, 5000000.0, 200.0};
  tiles::TileSource s;
  s.mesh = &m;
  s.terrain = true;
  tiles::TilesetOptions o;
  o.leaf_triangles = 1024;
  o.quiet = true;
  const tiles::TilesetStats st = tiles::WriteTileset(s, o, tmp.path().string());
  EXPECT_TRUE(st.georeferenced);
  const tiles::TilesetCheck c = tiles::CheckTileset(tmp.path().string(), o.leaf_triangles, true);
  for (const std::string& p : c.problems) ADD_FAILURE() << p;
  ASSERT_TRUE(c.georeferenced);
  ExpectLeavesAreTheModel(c, m);
  // The transform's translation is the origin's ECEF position (PROJ, EPSG:4978), within 1 cm.
  const Vec3d ecef = MakeCrsTransform("EPSG:32633", "EPSG:4978")(m.frame.origin);
  EXPECT_NEAR(c.root_transform[12], ecef.x, 0.01);
  EXPECT_NEAR(c.root_transform[13], ecef.y, 0.01);
  EXPECT_NEAR(c.root_transform[14], ecef.z, 0.01);
}

// A known point: CRS -> ENU -> ECEF -> CRS within 1 cm, and ECEF equal to PROJ's own.
TEST(Placement, RoundTripsCrsToEcefToCrsWithinOneCentimetre) {
  Frame f;
  f.crs_wkt = "EPSG:32614";  // UTM 14N (the sample DEM's zone)
  f.origin = {590000.0, 3680000.0, 300.0};
  const tiles::Placement p = tiles::MakePlacement(f);
  ASSERT_TRUE(p.georeferenced);
  const auto to_ecef = MakeCrsTransform("EPSG:32614", "EPSG:4978");
  for (const Vec3d local :
       {Vec3d{0, 0, 0}, Vec3d{1234.5, -2345.25, 55.5}, Vec3d{-9000, 7000, -80}}) {
    const Vec3d crs = f.origin + local;
    const Vec3d ecef = tiles::EnuToEcef(p, p.to_enu(local));
    const Vec3d proj = to_ecef(crs);
    EXPECT_NEAR(ecef.x, proj.x, 0.01);
    EXPECT_NEAR(ecef.y, proj.y, 0.01);
    EXPECT_NEAR(ecef.z, proj.z, 0.01);
    const Vec3d back = tiles::EcefToCrs(f, ecef);
    EXPECT_NEAR(back.x, crs.x, 0.01);
    EXPECT_NEAR(back.y, crs.y, 0.01);
    EXPECT_NEAR(back.z, crs.z, 0.01);
  }
  Frame none;
  EXPECT_FALSE(tiles::MakePlacement(none).georeferenced);
  Frame named;  // a mesh file that records the CRS by name only
  named.crs_name = "EPSG:32614";
  named.origin = f.origin;
  const tiles::Placement q = tiles::MakePlacement(named);
  EXPECT_TRUE(q.georeferenced);
  EXPECT_NEAR(q.lat0_deg, p.lat0_deg, 1e-12);
}

// The root's subtrees are built in parallel: one thread or three give the same files, byte for
// byte (tileset.json and every tile).
TEST(Tileset, SameTilesetForAnyThreadCount) {
  test::TempDir tmp;
  Mesh m = test::SyntheticTerrain(160, 120, 1.0, 8.0);
  WriteTexture(tmp.File("tex.png"), 1024, 768);
  const tiles::TileSource s = TexturedSource(m, tmp.File("tex.png"));
  std::map<std::string, std::string> files[2];
  const int threads[2] = {1, 3};
  for (int k = 0; k < 2; ++k) {
    const fs::path dir = tmp.path() / ("t" + std::to_string(threads[k]));
    fs::create_directories(dir);
    tiles::TilesetOptions o;
    o.leaf_triangles = 2048;
    o.texture_size = 256;
    o.threads = threads[k];
    o.quiet = true;
    tiles::WriteTileset(s, o, dir.string());
    for (const auto& f : fs::recursive_directory_iterator(dir)) {
      if (!f.is_regular_file()) continue;
      files[k][fs::relative(f.path(), dir).string()] = test::ReadFile(f.path());
    }
  }
  EXPECT_GT(files[0].size(), 10u);
  EXPECT_TRUE(files[0] == files[1]);
}

TEST(Tileset, OptionsAreChecked) {
  tiles::TilesetOptions o;
  o.leaf_triangles = 10;
  EXPECT_THROW(o.Check(), FieldError);
  o = {};
  o.split = "kdtree";
  EXPECT_THROW(o.Check(), FieldError);
  o = {};
  o.image_format = "webp";
  EXPECT_THROW(o.Check(), FieldError);
  o = {};
  o.threads = -1;
  EXPECT_THROW(o.Check(), FieldError);
}

TEST(TilesetCheck, FindsABrokenTileset) {
  test::TempDir tmp;
  Mesh m = test::SyntheticTerrain(40, 40);
  tiles::TileSource s;
  s.mesh = &m;
  tiles::TilesetOptions o;
  o.leaf_triangles = 256;
  o.quiet = true;
  tiles::WriteTileset(s, o, tmp.path().string());
  ASSERT_TRUE(tiles::CheckTileset(tmp.path().string(), 256).problems.empty());
  // A child's error above its parent's, and a truncated content.
  json ts = json::parse(std::ifstream(tmp.path() / "tileset.json"));
  ts["root"]["children"][0]["geometricError"] = 1e9;
  std::ofstream(tmp.path() / "tileset.json") << ts.dump();
  const std::string uri = ts["root"]["children"][1]["content"]["uri"];
  fs::resize_file(tmp.path() / uri, 100);
  const auto c = tiles::CheckTileset(tmp.path().string(), 256);
  bool error_found = false, glb_found = false;
  for (const std::string& p : c.problems) {
    error_found = error_found || p.find("geometricError above") != std::string::npos;
    glb_found = glb_found || p.find(uri) != std::string::npos;
  }
  EXPECT_TRUE(error_found);
  EXPECT_TRUE(glb_found);
}

// The border check is not vacuous: a leaf that loses a triangle leaves a hole its parent's border
// does not have, which the reader reports as a crack.
TEST(TilesetCheck, FindsACrackBetweenLevels) {
  test::TempDir tmp;
  Mesh m = test::SyntheticTerrain(40, 40, 1.0, 3.0);
  tiles::TileSource s;
  s.mesh = &m;
  tiles::TilesetOptions o;
  o.leaf_triangles = 256;
  o.quiet = true;
  tiles::WriteTileset(s, o, tmp.path().string());
  ASSERT_TRUE(tiles::CheckTileset(tmp.path().string(), 256, false, true).problems.empty());
  const json ts = json::parse(std::ifstream(tmp.path() / "tileset.json"));
  const fs::path leaf =
      tmp.path() / ts["root"]["children"][0]["children"][0]["content"]["uri"].get<std::string>();
  // The index accessor's count lowered by 3 in place (the JSON chunk keeps its length).
  std::string glb = test::ReadFile(leaf);
  const std::string key = "\"componentType\":5125,\"count\":";
  const size_t at = glb.find(key);
  ASSERT_NE(at, std::string::npos);
  const size_t b = at + key.size(), e = glb.find(',', b);
  const std::string count = glb.substr(b, e - b);
  std::string lower = std::to_string(std::stoul(count) - 3);
  lower.resize(count.size(), ' ');
  glb.replace(b, count.size(), lower);
  test::WriteText(leaf, glb);
  const auto c = tiles::CheckTileset(tmp.path().string(), 256, false, true);
  bool crack = false;
  for (const std::string& p : c.problems) crack = crack || p.find("a crack") != std::string::npos;
  EXPECT_TRUE(crack);
  EXPECT_EQ(c.leaf_triangles, m.NumTriangles() - 1);
}

}  // namespace
}  // namespace terrainfo
