// End-to-end tests of `terrainfo enhance` through the real binary ($TERRAINFO_CLI): a textured
// OBJ with two materials and textures (channel, then enhance --channel; and enhance running the
// channel itself), a DEM with a reprojected, partly overlapping orthophoto, obscurances, and bad
// inputs (exit 3, one line, nothing written).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using test::WriteText;
using json = nlohmann::json;

void WriteImage(const fs::path& p, int w, int h, int channels, OIIO::TypeDesc type, uint8_t value) {
  fs::create_directories(p.parent_path());
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, channels, type);
  std::vector<float> px(static_cast<size_t>(w) * h * channels, value / 255.0f);
  ASSERT_TRUE(out->open(p.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  out->close();
}

// A 6 x 5 grid of hills at UTM coordinates, UVs over [0, 1]², two materials with textures.
void WriteHill(const fs::path& dir, OIIO::TypeDesc type = OIIO::TypeDesc::UINT8) {
  WriteImage(dir / "tex" / "a.png", 64, 32, 3, OIIO::TypeDesc::UINT8, 90);
  WriteImage(dir / "tex" / (type == OIIO::TypeDesc::UINT8 ? "b.png" : "b.exr"), 32, 32, 3, type,
             120);
  WriteText(dir / "hill.mtl", std::string("newmtl a\nmap_Kd tex/a.png\nnewmtl b\nmap_Kd tex/") +
                                  (type == OIIO::TypeDesc::UINT8 ? "b.png" : "b.exr") + "\n");
  std::string s = "mtllib hill.mtl\n";
  char line[160];
  const int w = 6, h = 5;
  for (int r = 0; r <= h; ++r) {
    for (int c = 0; c <= w; ++c) {
      const double z = 100 + 3.0 * ((c * 7 + r * 3) % 5) + (c == 3 && r == 2 ? 8 : 0);
      std::snprintf(line, sizeof line, "v %.3f %.3f %.3f\nvt %g %g\n", 512000.25 + 10 * c,
                    5123000.75 + 10 * r, z, c / 6.0, r / 5.0);
      s += line;
    }
  }
  for (int r = 0; r < h; ++r) {
    s += r < 2 ? "usemtl a\n" : "usemtl b\n";
    for (int c = 0; c < w; ++c) {
      const int v00 = r * (w + 1) + c + 1, v10 = v00 + 1, v01 = v00 + w + 1, v11 = v01 + 1;
      std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d %d/%d\n", v00, v00, v10, v10, v11, v11,
                    v01, v01);
      s += line;
    }
  }
  WriteText(dir / "hill.obj", s);
}

std::vector<std::string> Channel(const fs::path& mesh, const fs::path& out) {
  return {"channel", "--mesh",        mesh.string(),  "--out", out.string(),
          "--views", "hemisphere:42", "--resolution", "96",    "--quiet"};
}

void ExpectBadInput(const test::CliResult& r, const std::string& needle, const fs::path& out) {
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find(needle), std::string::npos) << r.stderr_text;
  EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
  EXPECT_FALSE(fs::exists(out)) << out;
}

TEST(CliEnhance, TexturedObjFromAChannelFolder) {
  test::TempDir tmp;
  WriteHill(tmp.path() / "model");
  ASSERT_EQ(test::RunCli(Channel(tmp.path() / "model" / "hill.obj", tmp.path() / "ch")).exit_code,
            0);
  const fs::path out = tmp.path() / "enh";
  const auto r = test::RunCli({"enhance", "--channel", (tmp.path() / "ch").string(), "--out",
                               out.string(), "--measure", "i1", "--mode", "grey", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json s = json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(s["command"], "enhance");
  EXPECT_EQ(s["measure"], "i1");
  EXPECT_EQ(s["textures"].size(), 2u);
  EXPECT_GT(s["mean_grey"].get<double>(), 0.0);
  for (const char* f : {"enhanced.obj", "enhanced.mtl", "enhanced.ply", "enhanced.glb",
                        "a_enhanced.png", "b_enhanced.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  auto in = OIIO::ImageInput::open((out / "a_enhanced.png").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 64);
  EXPECT_EQ(in->spec().height, 32);
  EXPECT_NE(ReadFile(out / "enhanced.mtl").find("map_Kd b_enhanced.png"), std::string::npos);
  // The exported OBJ is itself a valid terrainfo input with the same triangles.
  const fs::path again = tmp.path() / "again";
  const auto r2 = test::RunCli(Channel(out / "enhanced.obj", again));
  ASSERT_EQ(r2.exit_code, 0) << r2.stderr_text;
  const json s2 = json::parse(ReadFile(again / "summary.json"));
  EXPECT_EQ(s2["triangles"], 60);
  EXPECT_EQ(s2["input"]["textures"].size(), 2u);
}

TEST(CliEnhance, RunsTheChannelItselfAndEveryMode) {
  test::TempDir tmp;
  WriteHill(tmp.path() / "model");
  for (const char* mode :
       {"thermal", "multiply", "overlay", "softlight", "luminosity", "equalize"}) {
    const fs::path out = tmp.path() / mode;
    const auto r =
        test::RunCli({"enhance", "--mesh", (tmp.path() / "model" / "hill.obj").string(), "--views",
                      "hemisphere:12", "--resolution", "64", "--mode", mode, "--interpolation",
                      "face", "--opacity", "0.7", "--out", out.string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << mode << r.stderr_text;
    EXPECT_TRUE(fs::exists(out / "channel" / "polygonal.csv"));
    EXPECT_TRUE(fs::exists(out / "b_enhanced.png"));
    EXPECT_EQ(json::parse(ReadFile(out / "summary.json"))["mode"], mode);
  }
}

void WriteOrthoRgb(const std::string& path, int w, int h, const std::array<double, 6>& gt,
                   int epsg) {
  test::WriteRgbRaster(
      path, w, h,
      [](int, int) {
        return std::array<uint8_t, 3>{120, 120, 120};
      },
      gt, epsg);
}

// A DEM corner (500000, 5000200) and the orthophoto over the western part only (UTM 32N).
void MakeDemAndOrtho(const test::TempDir& tmp) {
  std::vector<float> z(30 * 20);
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 30; ++c)
      z[static_cast<size_t>(r * 30 + c)] = float(100 + 20 * std::sin(c / 4.0) * std::cos(r / 3.0));
  }
  test::WriteRaster(tmp.File("dem.tif"), 30, 20, z, {500000, 10, 0, 5000200, 0, -10}, 32633);
  WriteOrthoRgb(tmp.File("ortho.tif"), 120, 120, {971500, 2, 0, 5017800, 0, -2}, 32632);
}

std::vector<std::array<double, 3>> ObjVertices(const std::string& obj) {
  std::vector<std::array<double, 3>> v;
  std::istringstream in(obj);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream ls(line.substr(2));
    std::array<double, 3> p{};
    ls >> p[0] >> p[1] >> p[2];
    v.push_back(p);
  }
  return v;
}

TEST(CliEnhance, DemWithAReprojectedOrthophotoAndObscurances) {
  test::TempDir tmp;
  std::vector<float> z(30 * 20);
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 30; ++c)
      z[static_cast<size_t>(r * 30 + c)] = float(100 + 20 * std::sin(c / 4.0) * std::cos(r / 3.0));
  }
  test::WriteRaster(tmp.File("dem.tif"), 30, 20, z, {500000, 10, 0, 5000200, 0, -10}, 32633);
  // UTM 32N over the western part of the DEM (another CRS: reprojected; partial overlap).
  WriteOrthoRgb(tmp.File("ortho.tif"), 120, 120, {971500, 2, 0, 5017800, 0, -2}, 32632);
  const fs::path ch = tmp.path() / "ch";
  auto r =
      test::RunCli({"channel", "--dem", tmp.File("dem.tif"), "--texture", tmp.File("ortho.tif"),
                    "--views", "hemisphere:12", "--resolution", "64", "--out", ch.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json cs = json::parse(ReadFile(ch / "summary.json"));
  ASSERT_TRUE(cs["input"].contains("texture"));
  EXPECT_TRUE(cs["input"]["texture"]["reprojected"].get<bool>());
  const double coverage = cs["input"]["texture"]["coverage"];
  EXPECT_GT(coverage, 0.05);
  EXPECT_LT(coverage, 0.999);
  const fs::path out = tmp.path() / "enh";
  r = test::RunCli({"enhance", "--channel", ch.string(), "--measure", "obscurance",
                    "--obscurance-rays", "16", "--out", out.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json s = json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(s["obscurance"]["rays_per_triangle"], 16);
  EXPECT_GT(s["orthophoto"]["enhanced_pixels"].get<double>(), 0);
  GDALDataset* ds = GDALDataset::Open((out / "orthophoto_enhanced.tif").string().c_str(),
                                      GDAL_OF_RASTER | GDAL_OF_READONLY);
  ASSERT_NE(ds, nullptr);
  double gt[6];
  ds->GetGeoTransform(gt);
  EXPECT_EQ(gt[0], 971500);
  EXPECT_EQ(gt[1], 2);
  EXPECT_EQ(ds->GetRasterXSize(), 120);
  EXPECT_NE(std::string(ds->GetProjectionRef()).find("32632"), std::string::npos);
  GDALClose(ds);
  EXPECT_TRUE(fs::exists(out / "texture_enhanced.png"));
}

TEST(CliEnhance, UntexturedMeshGetsVertexColours) {
  test::TempDir tmp;
  WriteText(tmp.path() / "plain.obj",
            "v 0 0 0\nv 10 0 0\nv 10 10 1\nv 0 10 0\nv 5 5 4\n"
            "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n");
  const fs::path out = tmp.path() / "enh";
  const auto r = test::RunCli({"enhance", "--mesh", (tmp.path() / "plain.obj").string(),
                               "--measure", "obscurance", "--obscurance-rays", "8", "--mode",
                               "thermal", "--out", out.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string ply = ReadFile(out / "enhanced.ply");
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);  // untextured: colours carry it
  EXPECT_NE(ply.find("property float scalar_obscurance"), std::string::npos);
  EXPECT_NE(ply.find("property float scalar_grey\nproperty float quality\nelement face"),
            std::string::npos);
  const std::string obj = ReadFile(out / "enhanced.obj");
  EXPECT_NE(obj.find("\nv 5 5 4 "), std::string::npos);  // v x y z r g b
}

TEST(CliEnhance, BadInputsWriteNothing) {
  test::TempDir tmp;
  WriteHill(tmp.path() / "model");
  const std::string mesh = (tmp.path() / "model" / "hill.obj").string();
  const fs::path out = tmp.path() / "out" / "enh";
  ExpectBadInput(test::RunCli({"enhance", "--mesh", mesh, "--measure", "obscurance", "--mode",
                               "screen", "--out", out.string(), "-q"}),
                 "--mode screen: expected grey, thermal", out);
  ExpectBadInput(
      test::RunCli({"enhance", "--mesh", mesh, "--measure", "i9", "--out", out.string(), "-q"}),
      "--measure i9", out);
  ExpectBadInput(test::RunCli({"enhance", "--mesh", mesh, "--measure", "obscurance", "--weight",
                               "2", "--out", out.string(), "-q"}),
                 "--weight 2", out);
  ExpectBadInput(test::RunCli({"enhance", "--mesh", mesh, "--views", "hemisphere:12", "--texture",
                               tmp.File("x.tif"), "--out", out.string(), "-q"}),
                 "drapes an orthophoto on a DEM", out);
  ExpectBadInput(
      test::RunCli({"enhance", "--channel", tmp.File("nowhere"), "--out", out.string(), "-q"}),
      "channel folder not found", out);
  ExpectBadInput(test::RunCli({"enhance", "--mesh", mesh, "--out", out.string(), "-q"}),
                 "--views: a view set is required", out);
  // A corrupt OBJ line and an index out of range.
  WriteText(tmp.path() / "bad.obj", "v 0 0 0\nv 1 0 x\nf 1 2 3\n");
  ExpectBadInput(test::RunCli({"enhance", "--mesh", tmp.File("bad.obj"), "--measure", "obscurance",
                               "--out", out.string(), "-q"}),
                 "bad.obj:2", out);
  WriteText(tmp.path() / "range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
  ExpectBadInput(test::RunCli({"enhance", "--mesh", tmp.File("range.obj"), "--measure",
                               "obscurance", "--out", out.string(), "-q"}),
                 "out of range", out);
  // A zero-area mesh.
  WriteText(tmp.path() / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  ExpectBadInput(test::RunCli({"enhance", "--mesh", tmp.File("flat.obj"), "--measure", "obscurance",
                               "--out", out.string(), "-q"}),
                 "degenerate", out);
  // Equalisation needs a texture or vertex colours.
  WriteText(tmp.path() / "plain.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  ExpectBadInput(test::RunCli({"enhance", "--mesh", tmp.File("plain.obj"), "--measure",
                               "obscurance", "--mode", "equalize", "--out", out.string(), "-q"}),
                 "neither a texture", out);
  EXPECT_FALSE(fs::exists(tmp.path() / "out"));
}

TEST(CliEnhance, UnsupportedTexturePixelFormatAndMissingTexture) {
  test::TempDir tmp;
  WriteHill(tmp.path() / "model", OIIO::TypeDesc::HALF);  // b.exr: half floats
  const fs::path out = tmp.path() / "enh";
  ExpectBadInput(
      test::RunCli({"enhance", "--mesh", (tmp.path() / "model" / "hill.obj").string(), "--measure",
                    "obscurance", "--obscurance-rays", "4", "--out", out.string(), "-q"}),
      "unsupported pixel format (half", out);
  fs::remove(tmp.path() / "model" / "tex" / "b.exr");
  ExpectBadInput(test::RunCli({"enhance", "--mesh", (tmp.path() / "model" / "hill.obj").string(),
                               "--measure", "obscurance", "--out", out.string(), "-q"}),
                 "not found", out);
}

TEST(CliEnhance, NonAsciiPaths) {
  test::TempDir tmp;
  const fs::path dir = tmp.path() / "modèle ünï";
  WriteHill(dir);
  const fs::path out = tmp.path() / "sortie é";
  const auto r =
      test::RunCli({"enhance", "--mesh", (dir / "hill.obj").string(), "--measure", "obscurance",
                    "--obscurance-rays", "4", "--out", out.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(fs::exists(out / "a_enhanced.png"));
}

// The Khronos validator accepts our .glb files (textured and vertex-coloured). CMake passes
// TERRAINFO_GLTF_VALIDATOR (src/report/web, where npm ci installs the devDependency
// gltf-validator) and TERRAINFO_NODE; without them the test skips, or fails under
// TERRAINFO_REQUIRE_TEST_DEPS (bash setup.sh test installs both).
TEST(CliEnhance, GltfValidatorAcceptsTheGlb) {
  const char* dir = std::getenv("TERRAINFO_GLTF_VALIDATOR");
  const char* node_env = std::getenv("TERRAINFO_NODE");
  const std::string node = node_env ? node_env : "";
  if (!dir || !fs::exists(fs::path(dir) / "node_modules" / "gltf-validator" / "package.json")) {
    TERRAINFO_SKIP_MISSING_DEP(
        "the glTF validator is missing (npm ci in src/report/web installs gltf-validator; "
        "TERRAINFO_GLTF_VALIDATOR names that folder)");
  }
  if (node.empty() || !fs::exists(node)) {
    TERRAINFO_SKIP_MISSING_DEP("node not found (apt-get install nodejs; TERRAINFO_NODE names it)");
  }
  test::TempDir tmp;
  WriteHill(tmp.path() / "model");
  const fs::path out = tmp.path() / "enh";
  ASSERT_EQ(
      test::RunCli({"enhance", "--mesh", (tmp.path() / "model" / "hill.obj").string(), "--measure",
                    "obscurance", "--obscurance-rays", "4", "--out", out.string(), "-q"})
          .exit_code,
      0);
  WriteText(tmp.path() / "plain.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  const fs::path out2 = tmp.path() / "plain";
  ASSERT_EQ(test::RunCli({"enhance", "--mesh", (tmp.path() / "plain.obj").string(), "--measure",
                          "obscurance", "--obscurance-rays", "4", "--out", out2.string(), "-q"})
                .exit_code,
            0);
  // A DEM with a partly overlapping orthophoto: the filled, opaque draped texture.
  MakeDemAndOrtho(tmp);
  const fs::path out3 = tmp.path() / "dem";
  ASSERT_EQ(test::RunCli({"enhance", "--dem", tmp.File("dem.tif"), "--texture",
                          tmp.File("ortho.tif"), "--measure", "obscurance", "--obscurance-rays",
                          "4", "--out", out3.string(), "-q"})
                .exit_code,
            0);
  const std::string cmd = "'" + node + "' '" + TERRAINFO_SOURCE_DIR +
                          "/tests/cli/validate_glb.js' '" + (out / "enhanced.glb").string() +
                          "' '" + (out2 / "enhanced.glb").string() + "' '" +
                          (out3 / "enhanced.glb").string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// What the users' tools read in enhanced.ply of a textured mesh: the texture alone carries the
// enhancement (no vertex colours, which MeshLab would multiply with it), the grey factor as the
// vertex quality and as CloudCompare-style scalar fields.
TEST(CliEnhance, TexturedPlyHasNoVertexColoursAndGreyAsQuality) {
  test::TempDir tmp;
  WriteHill(tmp.path() / "model");
  const fs::path out = tmp.path() / "enh";
  const auto r =
      test::RunCli({"enhance", "--mesh", (tmp.path() / "model" / "hill.obj").string(), "--measure",
                    "obscurance", "--obscurance-rays", "4", "--out", out.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string ply = ReadFile(out / "enhanced.ply");
  const std::string header = ply.substr(0, ply.find("end_header\n"));
  for (const char* c : {"red", "green", "blue"}) {
    EXPECT_EQ(header.find(std::string("property uchar ") + c), std::string::npos) << c;
  }
  EXPECT_NE(header.find("element vertex 42\nproperty float x\nproperty float y\nproperty float "
                        "z\nproperty float scalar_grey\nproperty float quality\n"),
            std::string::npos)
      << header;
  EXPECT_NE(header.find("property float scalar_obscurance\nproperty float scalar_grey\n"),
            std::string::npos)
      << header;
  EXPECT_NE(header.find("comment TextureFile a_enhanced.png"), std::string::npos);
  // The OBJ carries no vertex colours either (v x y z only).
  const std::string obj = ReadFile(out / "enhanced.obj");
  const size_t v = obj.find("\nv ");
  ASSERT_NE(v, std::string::npos);
  std::istringstream line(obj.substr(v + 3, obj.find('\n', v + 1) - v - 3));
  std::vector<double> values;
  for (double x; line >> x;) values.push_back(x);
  EXPECT_EQ(values.size(), 3u);
}

// The draped texture of a partly covered DEM is opaque (no black strip where the orthophoto
// ends) and the glTF material says OPAQUE; frame.json georeferences the meshes (origin + vertex =
// the DEM's north-west corner in its CRS); --obj-up y writes (x, z, -y) as the .glb.
TEST(CliEnhance, DrapedTextureOpaqueFrameJsonAndObjUp) {
  test::TempDir tmp;
  MakeDemAndOrtho(tmp);
  const fs::path zup = tmp.path() / "zup", yup = tmp.path() / "yup";
  auto r = test::RunCli({"enhance", "--dem", tmp.File("dem.tif"), "--texture",
                         tmp.File("ortho.tif"), "--measure", "obscurance", "--obscurance-rays", "4",
                         "--out", zup.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  r = test::RunCli({"enhance", "--dem", tmp.File("dem.tif"), "--texture", tmp.File("ortho.tif"),
                    "--measure", "obscurance", "--obscurance-rays", "4", "--obj-up", "y", "--out",
                    yup.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json s = json::parse(ReadFile(zup / "summary.json"));
  EXPECT_LT(s["drape"]["coverage"].get<double>(), 0.95);  // the orthophoto covers part only
  EXPECT_NE(std::find(s["outputs"].begin(), s["outputs"].end(), "frame.json"), s["outputs"].end());
  // No transparent texel in the draped, enhanced texture.
  auto in = OIIO::ImageInput::open((zup / "texture_enhanced.png").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec spec = in->spec();
  std::vector<uint8_t> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data()));
  in->close();
  ASSERT_TRUE(spec.nchannels == 3 || spec.nchannels == 4) << spec.nchannels;
  if (spec.nchannels == 4) {
    size_t transparent = 0;
    for (size_t k = 3; k < px.size(); k += 4) transparent += px[k] < 255;
    EXPECT_EQ(transparent, 0u);
  }
  // The glTF material: OPAQUE.
  const std::string glb = ReadFile(zup / "enhanced.glb");
  uint32_t json_len = 0;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const json gltf = json::parse(glb.substr(20, json_len));
  ASSERT_EQ(gltf["materials"].size(), 1u);
  EXPECT_EQ(gltf["materials"][0]["alphaMode"], "OPAQUE");
  // frame.json: origin + vertex = CRS coordinates; the DEM's north-west corner is a vertex.
  const json f = json::parse(ReadFile(zup / "frame.json"));
  EXPECT_EQ(f["epsg"], 32633);
  EXPECT_EQ(f["crs_name"], "EPSG:32633");
  EXPECT_NE(f["crs_wkt"].get<std::string>().find("UTM zone 33N"), std::string::npos);
  EXPECT_EQ(f["axes"]["enhanced.obj"], "z-up");
  EXPECT_EQ(f["axes"]["enhanced.ply"], "z-up");
  EXPECT_EQ(f["axes"]["enhanced.glb"], "y-up");
  const std::array<double, 3> o = {f["origin"][0], f["origin"][1], f["origin"][2]};
  const auto vz = ObjVertices(ReadFile(zup / "enhanced.obj"));
  const auto vy = ObjVertices(ReadFile(yup / "enhanced.obj"));
  ASSERT_EQ(vz.size(), 31u * 21u);
  ASSERT_EQ(vy.size(), vz.size());
  bool corner = false;
  for (const auto& v : vz) {
    corner =
        corner || (std::abs(o[0] + v[0] - 500000) < 1e-3 && std::abs(o[1] + v[1] - 5000200) < 1e-3);
  }
  EXPECT_TRUE(corner) << "no vertex at the DEM's north-west corner";
  // y-up: (x, z, -y) of the z-up vertex; its frame.json says so.
  double zmin = 1e300, zmax = -1e300;
  for (size_t k = 0; k < vz.size(); ++k) {
    EXPECT_NEAR(vy[k][0], vz[k][0], 1e-4);
    EXPECT_NEAR(vy[k][1], vz[k][2], 1e-4);
    EXPECT_NEAR(vy[k][2], -vz[k][1], 1e-4);
    zmin = std::min(zmin, vz[k][2]), zmax = std::max(zmax, vz[k][2]);
  }
  EXPECT_GT(zmax - zmin, 10.0);  // the relief (up) is the OBJ's z, then y
  EXPECT_EQ(json::parse(ReadFile(yup / "frame.json"))["axes"]["enhanced.obj"], "y-up");
  EXPECT_NE(ReadFile(yup / "enhanced.obj").find("# axes y-up"), std::string::npos);
  ExpectBadInput(test::RunCli({"enhance", "--dem", tmp.File("dem.tif"), "--measure", "obscurance",
                               "--obj-up", "x", "--out", (tmp.path() / "bad").string(), "-q"}),
                 "--obj-up x: expected z or y", tmp.path() / "bad");
}

TEST(CliEnhance, UsageErrors) {
  test::TempDir tmp;
  EXPECT_EQ(test::RunCli({"enhance", "--out", tmp.File("o")}).exit_code, 2);
  EXPECT_EQ(
      test::RunCli({"enhance", "--channel", "x", "--dem", "y", "--out", tmp.File("o")}).exit_code,
      2);
  const auto help = test::RunCli({"enhance", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* o : {"--channel", "--measure", "--mode", "--power", "--weight", "--opacity",
                        "--interpolation", "--texture", "--obscurance-rays"}) {
    EXPECT_NE(help.stdout_text.find(o), std::string::npos) << o;
  }
}

}  // namespace
}  // namespace terrainfo
