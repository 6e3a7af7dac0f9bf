// End-to-end tests of `terrainfo channel --keep-channel` and `terrainfo bestviews` through the
// real binary: the outputs are read back (CSV, PLY header, GeoTIFF with GDAL, PNG with
// OpenImageIO), bestviews.csv is re-derived by the independent Python reader of the documented
// format (tests/select/read_channel.py), and bad channel files fail with exit 3 and no output.
#include <OpenImageIO/imageio.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::string Shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  pclose(p);
  return out;
}

class BestviewsCli : public ::testing::Test {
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
    for (const auto& [name, views] : {std::pair<std::string, std::string>{"hemi", "hemisphere:42"},
                                      {"cap", "cap:42:30:90:0:180"}}) {
      const auto r = test::RunCli({"channel", "--dem", tmp_->File("dem.tif"), "--views", views,
                                   "--resolution", "64", "--area", "pixels", "--keep-channel",
                                   "--out", tmp_->File(name), "-q"});
      ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    }
  }
  static void TearDownTestSuite() { delete tmp_; }
  static test::TempDir* tmp_;
};
test::TempDir* BestviewsCli::tmp_ = nullptr;

TEST_F(BestviewsCli, KeepChannelChangesNoMeasure) {
  const auto r =
      test::RunCli({"channel", "--dem", tmp_->File("dem.tif"), "--views", "hemisphere:42",
                    "--resolution", "64", "--area", "pixels", "--out", tmp_->File("plain"), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(Read(tmp_->File("plain") + "/polygonal.csv"),
            Read(tmp_->File("hemi") + "/polygonal.csv"));
  EXPECT_EQ(Read(tmp_->File("plain") + "/viewpoints.csv"),
            Read(tmp_->File("hemi") + "/viewpoints.csv"));
  const auto s = nlohmann::json::parse(Read(tmp_->File("hemi") + "/summary.json"));
  EXPECT_LE(s["channel_file"]["bytes_per_nonzero"].get<double>(), 4.0);  // pixel counts
  EXPECT_TRUE(fs::exists(tmp_->File("hemi") + "/channel.tfc"));
}

TEST_F(BestviewsCli, OutputsAndAnIndependentReaderAgree) {
  const std::string out = tmp_->File("bv");
  const auto r =
      test::RunCli({"bestviews", "--channel", tmp_->File("hemi"), "--score", "vq2", "--n", "8",
                    "--criterion", "quality:0.5", "--coverage", "0.97", "--chapter5",
                    "--candidates", "cap:162:40:90:0:360", "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  for (const char* f : {"bestviews.csv", "bestviews.svg", "bestviews.png", "assignment.ply",
                        "uncovered.ply", "coverage.tif", "summary.json", "selection_i1.csv",
                        "selection_ei1_i2.csv", "selection_ei1_i3.csv", "tour_ei1_i2.csv",
                        "tour_ei1_i3.csv", "candidates.csv", "candidates.geojson"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  const std::vector<std::string> csv = Lines(Read(out + "/bestviews.csv"));
  // One render per selected view, named by rank and view, listed in summary.json (when OSMesa
  // gives a context; otherwise summary.json says why there are none).
  const nlohmann::json renders = nlohmann::json::parse(Read(out + "/summary.json")).at("renders");
  if (renders.is_array()) {
    EXPECT_EQ(renders.size(), csv.size() - 1);
    for (size_t k = 0; k < renders.size(); ++k) {
      const std::string file = renders[k].at("file").get<std::string>();
      EXPECT_EQ(renders[k].at("rank").get<size_t>(), k + 1);
      EXPECT_EQ(file.rfind("render_" + std::to_string(k + 1) + "_", 0), 0u) << file;
      EXPECT_GT(fs::file_size(out + "/" + file), 1000u) << file;
    }
  }
  ASSERT_GE(csv.size(), 2u);
  EXPECT_EQ(csv[0], "rank,view,name,gain,cumulative_gain,coverage");
  // The documented format, read by Python, gives the same CSV.
  const std::string py =
      Shell("python3 " + std::string(TERRAINFO_TESTS_DIR) + "/select/read_channel.py " +
            tmp_->File("hemi") +
            "/channel.tfc --score vq2 --n 8 --criterion quality:0.5 --coverage 0.97");
  const std::vector<std::string> pyl = Lines(py);
  ASSERT_EQ(pyl.size(), csv.size()) << py;
  for (size_t k = 0; k < csv.size(); ++k) {
    std::vector<std::string> a, b;
    std::stringstream sa(csv[k]), sb(pyl[k]);
    for (std::string f; std::getline(sa, f, ',');) a.push_back(f);
    for (std::string f; std::getline(sb, f, ',');) b.push_back(f);
    ASSERT_EQ(a.size(), 6u);
    ASSERT_EQ(b.size(), 6u);
    EXPECT_EQ(a[1], b[1]) << "rank " << k;
    EXPECT_EQ(a[2], b[2]);
    if (k == 0) continue;
    for (int c = 3; c < 6; ++c)
      EXPECT_NEAR(std::stod(a[c]), std::stod(b[c]), 1e-9 * (1 + std::abs(std::stod(b[c]))));
  }
  // Coverage never decreases; the last row is the first at the target (or N / no view left).
  const auto s = nlohmann::json::parse(Read(out + "/summary.json"));
  if (s["stop_reason"] == "coverage" && csv.size() > 2) {
    EXPECT_LT(std::stod(csv[csv.size() - 2].substr(csv[csv.size() - 2].rfind(',') + 1)), 0.97);
  }
  EXPECT_EQ(s["candidates"]["candidate_views"].get<int>() > 0, true);
  // assignment.ply: the per-face fields named as CloudCompare names scalar fields, one face per
  // triangle; quality and importance also per vertex (area-weighted means of the incident faces,
  // NaN ignored) with the vertex quality again as MeshLab's "quality"; the integer-like fields
  // per face only.
  const std::string ply = Read(out + "/assignment.ply");
  EXPECT_EQ(ply.rfind("ply\n", 0), 0u);
  const size_t nt = s["triangles"].get<size_t>();
  const size_t vpos = ply.find("element vertex "), fpos = ply.find("element face ");
  ASSERT_NE(vpos, std::string::npos);
  ASSERT_NE(fpos, std::string::npos);
  const size_t nv = std::stoul(ply.substr(vpos + 15));
  EXPECT_NE(ply.find("property float z\nproperty float scalar_quality\nproperty float "
                     "scalar_importance\nproperty float quality\nelement face " +
                     std::to_string(nt) + "\n"),
            std::string::npos);
  EXPECT_NE(ply.find("vertex_indices\nproperty float scalar_best_view\nproperty float "
                     "scalar_best_rank\nproperty float scalar_quality\nproperty float "
                     "scalar_covered\nproperty float scalar_seen\nproperty float "
                     "scalar_importance\nend_header\n"),
            std::string::npos);
  const size_t body = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size(), body + nv * 24 + nt * (13 + 24));
  auto f32 = [&ply](size_t at) {
    float v;
    std::memcpy(&v, ply.data() + at, 4);
    return v;
  };
  std::vector<std::array<float, 3>> xyz(nv);
  std::vector<float> vq(nv), vquality(nv);
  for (size_t v = 0; v < nv; ++v) {
    const size_t at = body + 24 * v;
    xyz[v] = {f32(at), f32(at + 4), f32(at + 8)};
    vq[v] = f32(at + 12);
    vquality[v] = f32(at + 20);
  }
  std::vector<double> sum(nv, 0.0), weight(nv, 0.0);
  for (size_t t = 0; t < nt; ++t) {
    const size_t at = body + 24 * nv + 37 * t;
    uint32_t idx[3];
    std::memcpy(idx, ply.data() + at + 1, 12);
    const float q = f32(at + 13 + 8);  // scalar_quality
    if (!std::isfinite(q)) continue;
    const auto &a = xyz[idx[0]], &b = xyz[idx[1]], &c = xyz[idx[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double area = 0.5 * std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                                         u[0] * w[1] - u[1] * w[0]);
    for (uint32_t k : idx) sum[k] += area * q, weight[k] += area;
  }
  size_t finite = 0;
  for (size_t v = 0; v < nv; ++v) {
    EXPECT_TRUE(vquality[v] == vq[v] || (std::isnan(vquality[v]) && std::isnan(vq[v]))) << v;
    if (weight[v] == 0) {
      EXPECT_TRUE(std::isnan(vq[v])) << v;
      continue;
    }
    ++finite;
    EXPECT_NEAR(vq[v], sum[v] / weight[v], 1e-5 * std::max(1.0, std::abs(sum[v] / weight[v]))) << v;
  }
  EXPECT_GT(finite, 0u);
  // The same fields as VTK XML PolyData (cell and point data), and the georeference.
  for (const char* vtp : {"/assignment.vtp", "/uncovered.vtp"}) {
    const std::string x = Read(out + vtp);
    EXPECT_NE(x.find("<CellData"), std::string::npos) << vtp;
    EXPECT_NE(x.find("Name=\"quality\""), std::string::npos) << vtp;
  }
  EXPECT_NE(Read(out + "/assignment.vtp").find("Name=\"best_view\""), std::string::npos);
  const auto frame = nlohmann::json::parse(Read(out + "/frame.json"));
  EXPECT_EQ(frame["axes"]["assignment.ply"], "z-up");
  EXPECT_EQ(frame["origin"].size(), 3u);
  EXPECT_NE(Read(out + "/uncovered.ply").find("property float scalar_triangle\n"),
            std::string::npos);
  // coverage.tif opens in GDAL on the DEM's grid.
  GDALAllRegister();
  GDALDataset* ds =
      static_cast<GDALDataset*>(GDALOpen((out + "/coverage.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), 30);
  EXPECT_EQ(ds->GetRasterYSize(), 25);
  GDALClose(ds);
  auto png = OIIO::ImageInput::open(out + "/bestviews.png");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->spec().width, 760);
}

TEST_F(BestviewsCli, CompareWritesOneFigureWithBothSets) {
  const std::string out = tmp_->File("cmp");
  const auto r = test::RunCli({"bestviews", "--compare", tmp_->File("hemi"), tmp_->File("cap"),
                               "--n", "6", "--criterion", "any", "--out", out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string csv = Read(out + "/compare.csv");
  EXPECT_NE(csv.find("\nA,1,"), std::string::npos);
  EXPECT_NE(csv.find("\nB,1,"), std::string::npos);
  const std::string svg = Read(out + "/compare.svg");
  EXPECT_NE(svg.find("hemisphere:42: coverage"), std::string::npos);
  EXPECT_NE(svg.find("cap:42:30:90:0:180: coverage"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/compare.png"));
}

TEST_F(BestviewsCli, BadChannelFilesFailWithExit3AndNoOutput) {
  const std::string bad = tmp_->File("bad");
  fs::create_directories(bad);
  std::string bytes = Read(tmp_->File("hemi") + "/channel.tfc");
  bytes[bytes.size() - 100] ^= 0x40;
  std::ofstream(bad + "/channel.tfc", std::ios::binary) << bytes;
  auto r = test::RunCli({"bestviews", "--channel", bad, "--out", tmp_->File("o1"), "-q"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.stderr_text.find("corrupt"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp_->File("o1")));
  std::ofstream(bad + "/channel.tfc", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  r = test::RunCli({"bestviews", "--channel", bad, "--out", tmp_->File("o2"), "-q"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.stderr_text.find("truncated"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp_->File("o2")));
  // Another terrain than the one the channel was computed on.
  std::vector<float> z(20 * 20, 5.0f);
  test::WriteRaster(tmp_->File("other.tif"), 20, 20, z, {0, 1, 0, 20, 0, -1}, 32633);
  r = test::RunCli({"bestviews", "--channel", tmp_->File("hemi"), "--dem", tmp_->File("other.tif"),
                    "--out", tmp_->File("o3"), "-q"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.stderr_text.find("written for a mesh of"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(fs::exists(tmp_->File("o3")));
  r = test::RunCli(
      {"bestviews", "--channel", tmp_->File("hemi"), "--score", "vq9", "--out", tmp_->File("o4")});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.stderr_text.find("--score vq9"), std::string::npos);
  r = test::RunCli({"bestviews", "--out", tmp_->File("o5")});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace terrainfo
