// End-to-end tests of `terrainfo report` through the real binary ($TERRAINFO_CLI): the folder's
// contents, the embedded buffers read back against the channel's mesh, decimation under a small
// budget, and bad inputs (exit 3, one line, nothing written).
#include <gtest/gtest.h>

#include <cstdlib>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/report/report_files.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using json = nlohmann::json;

// data.js parsed: "window.TERRAINFO_DATA = {...};" holds one JSON object.
json ReadData(const fs::path& dir) {
  const std::string s = ReadFile(dir / "data.js");
  const size_t a = s.find("window.TERRAINFO_DATA = "), b = s.rfind("};");
  EXPECT_NE(a, std::string::npos);
  return json::parse(s.substr(a + 24, b + 1 - (a + 24)));
}

template <typename T>
std::vector<T> Decode(const json& data, const std::string& name) {
  const auto bytes = report::Base64Decode(data["buffers"][name]["base64"].get<std::string>());
  std::vector<T> v(bytes.size() / sizeof(T));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
  return v;
}

class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir();
    std::vector<float> z(30 * 25);
    for (int r = 0; r < 25; ++r) {
      for (int c = 0; c < 30; ++c)
        z[r * 30 + c] = float(40 * std::sin(c * 0.4) * std::cos(r * 0.3) + 3 * c);
    }
    test::WriteRaster(tmp_->File("dem.tif"), 30, 25, z,
                      {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"channel", "--dem", tmp_->File("dem.tif"), "--views",
                                   "hemisphere:42", "--resolution", "64", "--area", "pixels",
                                   "--keep-channel", "--out", tmp_->File("ch"), "-q"},
          {"channel", "--dem", tmp_->File("dem.tif"), "--views", "cap:42:30:90:0:180",
           "--resolution", "64", "--area", "pixels", "--keep-channel", "--out", tmp_->File("cap"),
           "-q"},
          {"bestviews", "--channel", tmp_->File("ch"), "--n", "3", "--out", tmp_->File("bv"), "-q"},
          {"bestviews", "--compare", tmp_->File("ch"), tmp_->File("cap"), "--n", "3", "--out",
           tmp_->File("cmp"), "-q"},
          {"enhance", "--channel", tmp_->File("ch"), "--out", tmp_->File("en"), "-q"}}) {
      const auto r = test::RunCli(args);
      ASSERT_EQ(r.exit_code, 0) << args[0] << ": " << r.stderr_text;
    }
  }
  static void TearDownTestSuite() { delete tmp_; }
  static test::TempDir* tmp_;
};
test::TempDir* ReportCli::tmp_ = nullptr;

TEST_F(ReportCli, FolderContentsAndBuffers) {
  const std::string out = tmp_->File("report");
  const auto r =
      test::RunCli({"report", "--channel", tmp_->File("ch"), "--enhance", tmp_->File("en"),
                    "--bestviews", tmp_->File("bv"), "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find((fs::absolute(out) / "index.html").string()), std::string::npos);
  for (const char* f : {"index.html", "viewer.js", "report.css", "data.js", "report.json",
                        "img/hillshade.png", "img/i1.png", "img/i2.png", "img/i3.png"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  }
  const json report = json::parse(ReadFile(fs::path(out) / "report.json"));
  // The libraries are vendored (src/report/web/vendor): every report has them.
  EXPECT_TRUE(report["libraries"].get<bool>());
  for (const char* f : {"lib/three.min.js", "lib/chart.umd.js", "lib/LICENSE.three.txt",
                        "lib/LICENSE.chart.js.md"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  }
  const json data = ReadData(out);
  const json& meta = data["meta"];
  const json channel = json::parse(ReadFile(fs::path(tmp_->File("ch")) / "summary.json"));
  EXPECT_EQ(meta["mesh"]["triangles"], channel["triangles"]);
  EXPECT_EQ(meta["mesh"]["viewer_triangles"], channel["triangles"]);
  EXPECT_FALSE(meta["mesh"]["decimated"].get<bool>());
  EXPECT_EQ(meta["channel"]["mutual_information_bits"], channel["mutual_information_bits"]);
  EXPECT_EQ(meta["enhance"]["command"], "enhance");
  EXPECT_GE(meta["bestviews"]["sets"][0]["views"].size(), 1u);
  // terrainfo bestviews' renders are copied into img/ and listed by rank.
  for (const auto& [rank, file] : meta["bestviews"]["renders"].items()) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / file.get<std::string>())) << rank;
  }

  const auto pos = Decode<float>(data, "positions");
  const auto idx = Decode<uint32_t>(data, "indices");
  const size_t nv = meta["mesh"]["viewer_vertices"].get<size_t>();
  ASSERT_EQ(pos.size(), 3 * nv);
  ASSERT_EQ(idx.size(), 3 * channel["triangles"].get<size_t>());
  for (uint32_t k : idx) ASSERT_LT(k, nv);
  for (const char* f : {"s_i1", "s_i2", "s_i3"}) {
    const auto s = Decode<float>(data, f);
    ASSERT_EQ(s.size(), nv) << f;
    for (float v : s) ASSERT_TRUE(v >= 0 && v <= 1) << f;
  }
  // The DEM is 30 x 25 cells of 10 m: the model spans 300 m east-west (cell corners).
  float xlo = 1e30f, xhi = -1e30f;
  for (size_t k = 0; k < nv; ++k) xlo = std::min(xlo, pos[3 * k]), xhi = std::max(xhi, pos[3 * k]);
  EXPECT_NEAR(xhi - xlo, 300, 1.0);
  const auto vp = Decode<float>(data, "viewpoints");
  EXPECT_EQ(vp.size(), 3 * meta["viewpoints"]["names"].size());
  // The channel's cameras.json, in view order, centres in the viewer's frame (that of the
  // viewpoints and positions: the same origin subtracted).
  const json cams = json::parse(ReadFile(fs::path(tmp_->File("ch")) / "cameras.json"));
  ASSERT_EQ(meta["cameras"].size(), cams.size());
  ASSERT_EQ(cams.size(), meta["viewpoints"]["names"].size());
  for (size_t k = 0; k < cams.size(); ++k) {
    EXPECT_EQ(meta["cameras"][k]["R"], cams[k]["R"]);
    EXPECT_EQ(meta["cameras"][k]["fy"], cams[k]["fy"]);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(meta["cameras"][k]["center"][i].get<double>(), vp[3 * k + i], 1e-2);
      EXPECT_NEAR(
          cams[k]["center"][i].get<double>() - meta["cameras"][k]["center"][i].get<double>(),
          cams[0]["center"][i].get<double>() - meta["cameras"][0]["center"][i].get<double>(), 1e-6);
    }
  }
  EXPECT_EQ(meta["histograms"]["i2"]["counts"].size(), 40u);
  uint64_t counted = 0;
  for (const auto& c : meta["histograms"]["i2"]["counts"]) counted += c.get<uint64_t>();
  EXPECT_EQ(counted, channel["seen_triangles"].get<uint64_t>());
}

// The DEM's orthophoto as its real texture: one texture image, UVs that follow the positions, the
// same bytes embedded as written into img/; obscurances in [0, 1]; and without rays, none.
TEST_F(ReportCli, OrthophotoTextureAndObscurance) {
  // A constant-colour orthophoto reaching 50 m beyond the DEM on every side.
  const std::string ortho = tmp_->File("ortho.tif");
  test::WriteRgbRaster(
      ortho, 40, 35,
      [](int, int) {
        return std::array<uint8_t, 3>{200, 100, 50};
      },
      {502290.0, 10.0, 0.0, 5203460.0, 0.0, -10.0}, 32633);
  const std::string out = tmp_->File("tex_report");
  const auto r = test::RunCli(
      {"report", "--channel", tmp_->File("ch"), "--texture", ortho, "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json data = ReadData(out);
  const json& meta = data["meta"];
  EXPECT_EQ(meta["base_colours"]["kind"], "orthophoto");
  ASSERT_TRUE(meta.contains("textured_mesh"));
  const json& tm = meta["textured_mesh"];
  ASSERT_EQ(tm["textures"].size(), 1u);
  ASSERT_EQ(tm["groups"].size(), 1u);  // every triangle of a DEM has the orthophoto
  const size_t triangles = meta["mesh"]["triangles"].get<size_t>();
  EXPECT_EQ(tm["groups"][0], json::array({0, triangles, 0}));
  const std::string file = tm["textures"][0]["file"].get<std::string>();
  const auto embedded = Decode<uint8_t>(data, tm["textures"][0]["buffer"].get<std::string>());
  EXPECT_EQ(std::string(embedded.begin(), embedded.end()), ReadFile(fs::path(out) / file));

  const auto pos = Decode<float>(data, "positions");
  const auto uv = Decode<float>(data, "uv");
  const auto rgba = Decode<uint8_t>(data, "base_rgba");
  const auto textured = Decode<uint8_t>(data, "textured");
  const size_t nv = pos.size() / 3;
  ASSERT_EQ(uv.size(), 2 * nv);
  ASSERT_EQ(rgba.size(), 4 * nv);
  ASSERT_EQ(textured.size(), nv);
  // A DEM's UVs are one per grid corner: no vertex is split, and u, v follow x, y.
  EXPECT_EQ(nv, 31u * 26u);
  float xlo = 1e30f, xhi = -1e30f, ylo = 1e30f, yhi = -1e30f;
  for (size_t k = 0; k < nv; ++k) {
    xlo = std::min(xlo, pos[3 * k]), xhi = std::max(xhi, pos[3 * k]);
    ylo = std::min(ylo, pos[3 * k + 1]), yhi = std::max(yhi, pos[3 * k + 1]);
  }
  for (size_t k = 0; k < nv; ++k) {
    EXPECT_NEAR(uv[2 * k], (pos[3 * k] - xlo) / (xhi - xlo), 1e-4) << k;
    EXPECT_NEAR(uv[2 * k + 1], (pos[3 * k + 1] - ylo) / (yhi - ylo), 1e-4) << k;
    EXPECT_EQ(textured[k], 1);
    // Every triangle's mean colour is the orthophoto's one colour.
    EXPECT_EQ(rgba[4 * k], 200);
    EXPECT_EQ(rgba[4 * k + 1], 100);
    EXPECT_EQ(rgba[4 * k + 2], 50);
    EXPECT_EQ(rgba[4 * k + 3], 255);
  }
  EXPECT_EQ(meta["obscurance"]["rays_per_triangle"], 32);
  const auto obs = Decode<float>(data, "s_obscurance");
  ASSERT_EQ(obs.size(), nv);
  float lo = 1, hi = 0;
  for (float v : obs) {
    ASSERT_TRUE(v >= 0 && v <= 1);
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  EXPECT_LT(lo, hi);  // hills and valleys: not one value

  const std::string none = tmp_->File("no_obscurance");
  ASSERT_EQ(test::RunCli({"report", "--channel", tmp_->File("ch"), "--obscurance-rays", "0",
                          "--out", none, "-q"})
                .exit_code,
            0);
  const json plain = ReadData(none);
  EXPECT_FALSE(plain["buffers"].contains("s_obscurance"));
  EXPECT_TRUE(plain["meta"]["obscurance"].is_null());
  EXPECT_TRUE(plain["meta"]["base_colours"].is_null());  // no orthophoto in ch's runs
  EXPECT_FALSE(plain["buffers"].contains("base_rgba"));

  // Decimated, the texture travels as per-vertex colours only.
  const std::string small = tmp_->File("tex_small");
  ASSERT_EQ(test::RunCli({"report", "--channel", tmp_->File("ch"), "--texture", ortho,
                          "--max-triangles", "300", "--out", small, "-q"})
                .exit_code,
            0);
  const json dec = ReadData(small);
  EXPECT_TRUE(dec["meta"]["mesh"]["decimated"].get<bool>());
  EXPECT_FALSE(dec["meta"].contains("textured_mesh"));
  const auto drgba = Decode<uint8_t>(dec, "base_rgba");
  ASSERT_EQ(drgba.size(), 4 * dec["meta"]["mesh"]["viewer_vertices"].get<size_t>());
  for (size_t k = 0; k < drgba.size(); k += 4) {
    EXPECT_EQ(drgba[k], 200);
    EXPECT_EQ(drgba[k + 3], 255);
  }
}

// A mesh with a textured material (a quad) and a plain one (Kd): the viewer gets the texture with
// the OBJ's UVs, the plain triangle its Kd as vertex colour, shared vertices split between them.
TEST_F(ReportCli, MeshTexturesAndMaterials) {
  test::TempDir dir;
  test::WriteText(dir.path() / "tex.ppm", "P3\n2 2\n255\n255 0 0  0 255 0\n0 0 255  255 255 255\n");
  test::WriteText(dir.path() / "m.mtl",
                  "newmtl photo\nKd 1 1 1\nmap_Kd tex.ppm\nnewmtl rock\nKd 0.2 0.4 0.6\n");
  test::WriteText(dir.path() / "m.obj",
                  "mtllib m.mtl\n"
                  "v 0 0 0\nv 10 0 0\nv 10 10 1\nv 0 10 1\nv 5 15 4\n"
                  "vt 0.25 0.25\nvt 0.75 0.25\nvt 0.75 0.75\nvt 0.25 0.75\n"
                  "usemtl photo\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
                  "usemtl rock\nf 4 3 5\n");
  const auto ch =
      test::RunCli({"channel", "--mesh", (dir.path() / "m.obj").string(), "--views", "sphere:12",
                    "--resolution", "32", "--cull", "none", "--out", dir.File("ch"), "-q"});
  ASSERT_EQ(ch.exit_code, 0) << ch.stderr_text;
  const auto r =
      test::RunCli({"report", "--channel", dir.File("ch"), "--out", dir.File("rep"), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json data = ReadData(dir.File("rep"));
  const json& meta = data["meta"];
  EXPECT_EQ(meta["base_colours"]["kind"], "textures");
  const json& tm = meta["textured_mesh"];
  ASSERT_EQ(tm["textures"].size(), 1u);
  EXPECT_EQ(tm["textures"][0]["width"], 2);
  EXPECT_EQ(tm["groups"], json::parse("[[0, 2, 0], [2, 1, -1]]"));
  const auto pos = Decode<float>(data, "positions");
  const auto uv = Decode<float>(data, "uv");
  const auto idx = Decode<uint32_t>(data, "indices");
  const auto textured = Decode<uint8_t>(data, "textured");
  const auto rgba = Decode<uint8_t>(data, "base_rgba");
  // Vertices 3 and 4 (1-based) serve both materials: 4 textured + 3 plain viewer vertices.
  ASSERT_EQ(pos.size(), 3u * 7u);
  ASSERT_EQ(idx.size(), 9u);
  const float obj_uv[4][2] = {{0.25f, 0.25f}, {0.75f, 0.25f}, {0.75f, 0.75f}, {0.25f, 0.75f}};
  const float obj_xy[5][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 15}};
  for (size_t c = 0; c < 9; ++c) {
    const uint32_t v = idx[c];
    // The position's OBJ vertex (relative to the frame origin: compare differences to vertex 1).
    const float x = pos[3 * v] - pos[3 * idx[0]], y = pos[3 * v + 1] - pos[3 * idx[0] + 1];
    int obj = -1;
    for (int k = 0; k < 5; ++k) {
      if (std::abs(x - obj_xy[k][0]) < 1e-4 && std::abs(y - obj_xy[k][1]) < 1e-4) obj = k;
    }
    ASSERT_GE(obj, 0) << c;
    if (c < 6) {  // the textured quad: the OBJ's vt of that vertex (vt k for v k)
      EXPECT_EQ(textured[v], 1);
      EXPECT_FLOAT_EQ(uv[2 * v], obj_uv[obj][0]) << c;
      EXPECT_FLOAT_EQ(uv[2 * v + 1], obj_uv[obj][1]) << c;
    } else {  // the rock triangle: Kd 0.2 0.4 0.6
      EXPECT_EQ(textured[v], 0);
      EXPECT_EQ(rgba[4 * v], 51);
      EXPECT_EQ(rgba[4 * v + 1], 102);
      EXPECT_EQ(rgba[4 * v + 2], 153);
      EXPECT_EQ(rgba[4 * v + 3], 255);
    }
  }
}

TEST_F(ReportCli, DecimatesOverBudget) {
  const std::string out = tmp_->File("small");
  const auto r = test::RunCli(
      {"report", "--channel", tmp_->File("ch"), "--max-triangles", "300", "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json meta = ReadData(out)["meta"];
  EXPECT_TRUE(meta["mesh"]["decimated"].get<bool>());
  EXPECT_LE(meta["mesh"]["viewer_triangles"].get<size_t>(), 300u);
  EXPECT_EQ(Decode<uint32_t>(ReadData(out), "indices").size(),
            3 * meta["mesh"]["viewer_triangles"].get<size_t>());
}

TEST_F(ReportCli, CompareGivesTwoSets) {
  const std::string out = tmp_->File("cmp_report");
  const auto r = test::RunCli({"report", "--channel", tmp_->File("ch"), "--bestviews",
                               tmp_->File("cmp"), "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const json bv = ReadData(out)["meta"]["bestviews"];
  EXPECT_TRUE(bv["compare"].get<bool>());
  ASSERT_EQ(bv["sets"].size(), 2u);
  for (const auto& set : bv["sets"]) EXPECT_GE(set["views"].size(), 1u);
}

TEST_F(ReportCli, WithoutItsLibrariesTheReportSaysSoEvenWhenQuiet) {
  // A web folder without vendor/ (as a damaged install would have).
  const fs::path web =
      fs::path(std::getenv("TERRAINFO_CLI")).parent_path() / ".." / "share" / "terrainfo" / "web";
  ASSERT_TRUE(fs::is_regular_file(web / "vendor" / "three.min.js")) << web;
  const fs::path bare = tmp_->File("web-without-vendor");
  fs::create_directories(bare);
  for (const char* f : {"index.html", "viewer.js", "report.css"}) fs::copy_file(web / f, bare / f);
  ::setenv("TERRAINFO_REPORT_WEB", bare.c_str(), 1);
  const std::string out = tmp_->File("report-bare");
  const auto r = test::RunCli({"report", "--channel", tmp_->File("ch"), "--out", out, "-q"});
  ::unsetenv("TERRAINFO_REPORT_WEB");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find(
                "warning: report: " + (bare / "vendor").string() +
                ": three.min.js, LICENSE.three.txt, chart.umd.js, LICENSE.chart.js.md missing"),
            std::string::npos)
      << r.stderr_text;
  const json report = json::parse(ReadFile(fs::path(out) / "report.json"));
  EXPECT_FALSE(report["libraries"].get<bool>());
  EXPECT_FALSE(fs::exists(fs::path(out) / "lib"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "index.html"));
}

TEST_F(ReportCli, BadInputsWriteNothing) {
  test::TempDir bad;
  fs::create_directories(bad.path() / "notchannel");
  std::ofstream(bad.path() / "notchannel" / "summary.json") << "{\"command\": \"enhance\"}";
  fs::create_directories(bad.path() / "broken");
  for (const char* f : {"summary.json", "polygonal.ply", "viewpoints.csv"}) {
    fs::copy_file(fs::path(tmp_->File("ch")) / f, bad.path() / "broken" / f);
  }
  std::ofstream(bad.path() / "broken" / "polygonal.csv")
      << "triangle,seen,p,i1,i2,i3,i1_tsallis,i2_tsallis\n0,1,x\n";
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--channel", bad.File("missing")}, "no summary.json"},
      {{"--channel", bad.File("notchannel")}, "field command"},
      {{"--channel", bad.File("broken")}, "polygonal.csv"},
      {{"--channel", tmp_->File("ch"), "--bestviews", tmp_->File("en")}, "field command"},
      {{"--channel", tmp_->File("ch"), "--texture", bad.File("none.tif")}, "--texture"},
      {{"--channel", tmp_->File("ch"), "--obscurance-rays", "-1"}, "obscurance"},
      {{"--channel", tmp_->File("cap"), "--bestviews", tmp_->File("bv")}, "viewpoints.csv"}};
  for (const auto& [args, message] : cases) {
    std::vector<std::string> full = {"report"};
    full.insert(full.end(), args.begin(), args.end());
    full.insert(full.end(), {"--out", bad.File("out"), "-q"});
    const auto r = test::RunCli(full);
    EXPECT_EQ(r.exit_code, 3) << message << ": " << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(message), std::string::npos) << r.stderr_text;
    EXPECT_FALSE(fs::exists(bad.path() / "out")) << message;
  }
  // Out-of-range budgets are usage errors naming the flag (no wrap of -1 to 2^64 - 1).
  for (const char* n : {"0", "-1", "99", "1e12"}) {
    const auto r = test::RunCli({"report", "--channel", tmp_->File("ch"), "--max-triangles", n,
                                 "--out", bad.File("out"), "-q"});
    EXPECT_EQ(r.exit_code, 2) << n << ": " << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("--max-triangles"), std::string::npos) << r.stderr_text;
    EXPECT_FALSE(fs::exists(bad.path() / "out")) << n;
  }
}

}  // namespace
}  // namespace terrainfo
