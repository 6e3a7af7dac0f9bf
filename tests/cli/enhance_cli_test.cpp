// End-to-end tests of `terrainfo enhance` through the real binary ($TERRAINFO_CLI): a textured
// OBJ with two materials and textures (channel, then enhance --channel; and enhance running the
// channel itself), a DEM with a reprojected, partly overlapping orthophoto, obscurances, and bad
// inputs (exit 3, one line, nothing written).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cstdlib>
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
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);
  EXPECT_NE(ply.find("property float obscurance"), std::string::npos);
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

// The Khronos validator accepts our .glb files (textured and vertex-coloured); skipped unless
// TERRAINFO_GLTF_VALIDATOR names a folder where `npm install gltf-validator` was run.
TEST(CliEnhance, GltfValidatorAcceptsTheGlb) {
  const char* dir = std::getenv("TERRAINFO_GLTF_VALIDATOR");
  if (!dir) GTEST_SKIP() << "set TERRAINFO_GLTF_VALIDATOR to run the Khronos glTF validator";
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
  const std::string cmd = std::string("node '") + TERRAINFO_SOURCE_DIR +
                          "/tests/cli/validate_glb.js' '" + (out / "enhanced.glb").string() +
                          "' '" + (out2 / "enhanced.glb").string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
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
