// A real COLMAP 3.8 reconstruction (tests/viewsets/colmap_real, made by its make_model.sh) read
// through `terrainfo views` in two of the formats `colmap model_converter` writes (TXT and
// Bundler): the cameras.json of both must be the same cameras, and must reproject every
// triangulated 3-D point onto its observed keypoints with exactly the per-point mean reprojection
// error COLMAP reports in points3D.txt. The reconstruction is of renders of the sample survey, so
// its cameras must also match the survey's true poses up to a similarity.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Cam {
  std::array<double, 9> R{};
  std::array<double, 3> c{};
  double fx = 0, fy = 0, cx = 0, cy = 0, k1 = 0, k2 = 0, k3 = 0, p1 = 0, p2 = 0;
  int width = 0, height = 0;
};

std::map<std::string, Cam> ReadCameras(const fs::path& file) {
  std::map<std::string, Cam> out;
  for (const json& j : json::parse(test::ReadFile(file))) {
    Cam c;
    for (int k = 0; k < 9; ++k)
      c.R[static_cast<size_t>(k)] = j.at("R")[static_cast<size_t>(k)].get<double>();
    for (int k = 0; k < 3; ++k)
      c.c[static_cast<size_t>(k)] = j.at("center")[static_cast<size_t>(k)].get<double>();
    c.fx = j.at("fx"), c.fy = j.at("fy"), c.cx = j.at("cx"), c.cy = j.at("cy");
    c.k1 = j.at("k1"), c.k2 = j.at("k2"), c.k3 = j.at("k3"), c.p1 = j.at("p1"), c.p2 = j.at("p2");
    c.width = j.at("width"), c.height = j.at("height");
    out[j.at("name").get<std::string>()] = c;
  }
  return out;
}

// OpenCV-convention projection (cameras.json's documented model), pixel centres at +0.5 as COLMAP.
std::array<double, 2> Project(const Cam& c, const std::array<double, 3>& X) {
  const double d[3] = {X[0] - c.c[0], X[1] - c.c[1], X[2] - c.c[2]};
  double q[3];
  for (int r = 0; r < 3; ++r)
    q[r] = c.R[3 * r] * d[0] + c.R[3 * r + 1] * d[1] + c.R[3 * r + 2] * d[2];
  const double x = q[0] / q[2], y = q[1] / q[2], r2 = x * x + y * y;
  const double radial = 1 + c.k1 * r2 + c.k2 * r2 * r2 + c.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

struct Model {
  std::map<int, std::string> image_name;
  std::map<int, std::vector<std::array<double, 2>>> keypoints;
  struct Point {
    std::array<double, 3> X;
    double error;
    std::vector<std::pair<int, int>> track;  // (IMAGE_ID, POINT2D_IDX)
  };
  std::vector<Point> points;
};

// Our own reading of COLMAP's text model, independent of viewsets/pose_colmap.cpp.
Model ReadModel(const fs::path& dir) {
  Model m;
  std::ifstream images(dir / "images.txt");
  std::string line;
  std::vector<std::string> data;
  while (std::getline(images, line)) {
    if (line.empty() || line[0] != '#') data.push_back(line);
  }
  for (size_t i = 0; i + 1 < data.size(); i += 2) {
    std::istringstream head(data[i]);
    int id = 0, camera = 0;
    double skip = 0;
    std::string name;
    head >> id;
    for (int k = 0; k < 7; ++k) head >> skip;
    head >> camera >> name;
    m.image_name[id] = name;
    std::istringstream pts(data[i + 1]);
    double u = 0, v = 0;
    long long point = 0;
    while (pts >> u >> v >> point) m.keypoints[id].push_back({u, v});
  }
  std::ifstream points(dir / "points3D.txt");
  while (std::getline(points, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    long long id = 0;
    int rgb = 0;
    Model::Point p{};
    in >> id >> p.X[0] >> p.X[1] >> p.X[2];
    for (int k = 0; k < 3; ++k) in >> rgb;
    in >> p.error;
    int image = 0, idx = 0;
    while (in >> image >> idx) p.track.emplace_back(image, idx);
    m.points.push_back(p);
  }
  return m;
}

class ColmapReal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir();
    const std::string cmd = std::string("cd '") + tmp_->File("") + "' && '" +
                            TERRAINFO_CMAKE_COMMAND + "' -E tar xf '" + TERRAINFO_TESTS_DIR +
                            "/viewsets/colmap_real/model.tar.xz'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static fs::path Dir() { return fs::path(tmp_->File("")); }
  static std::map<std::string, Cam> Views(const std::vector<std::string>& extra,
                                          const std::string& out) {
    std::vector<std::string> args = {"views"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--out", (Dir() / out).string(), "--quiet"});
    const test::CliResult r = test::RunCli(args);
    EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
    return ReadCameras(Dir() / out / "cameras.json");
  }
  static test::TempDir* tmp_;
};
test::TempDir* ColmapReal::tmp_ = nullptr;

TEST_F(ColmapReal, TxtAndBundlerGiveTheSameCamerasAndReproduceColmapsReprojectionErrors) {
  const auto txt = Views({"--views", "colmap:" + (Dir() / "colmap_txt").string()}, "txt");
  // model_converter's Bundler export: PREFIX.bundle.out beside PREFIX.list.txt, no image sizes.
  const auto bundler = Views(
      {"--views", (Dir() / "bundler" / "bundle.bundle.out").string(), "--image-size", "1024x683"},
      "bundler_views");
  ASSERT_EQ(txt.size(), 33u);
  ASSERT_EQ(bundler.size(), txt.size());
  for (const auto& [name, a] : txt) {
    ASSERT_TRUE(bundler.count(name)) << name;
    const Cam& b = bundler.at(name);
    for (size_t k = 0; k < 9; ++k) EXPECT_NEAR(a.R[k], b.R[k], 1e-12) << name;
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(a.c[k], b.c[k], 1e-12) << name;
    EXPECT_DOUBLE_EQ(a.fx, b.fx);
    EXPECT_DOUBLE_EQ(a.fy, b.fy);
    EXPECT_DOUBLE_EQ(a.cx, b.cx);
    EXPECT_DOUBLE_EQ(a.cy, b.cy);
    EXPECT_DOUBLE_EQ(a.k1, b.k1);
    EXPECT_EQ(a.k2, b.k2);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
  }

  const Model model = ReadModel(Dir() / "colmap_txt");
  ASSERT_EQ(model.points.size(), 2177u);
  for (const auto* cams : {&txt, &bundler}) {
    double max_diff = 0, ours_sum = 0, colmap_sum = 0;
    size_t observations = 0;
    for (const Model::Point& p : model.points) {
      double e = 0;
      for (const auto& [image, idx] : p.track) {
        const Cam& c = cams->at(model.image_name.at(image));
        const std::array<double, 2> uv = Project(c, p.X);
        const std::array<double, 2>& kp = model.keypoints.at(image).at(static_cast<size_t>(idx));
        e += std::hypot(uv[0] - kp[0], uv[1] - kp[1]);
      }
      observations += p.track.size();
      e /= static_cast<double>(p.track.size());
      max_diff = std::max(max_diff, std::abs(e - p.error));
      ours_sum += e;
      colmap_sum += p.error;
    }
    const double n = static_cast<double>(model.points.size());
    EXPECT_EQ(observations, 8679u);
    // COLMAP's model_analyzer "Mean reprojection error" (mean of the per-point errors): 0.2512 px.
    EXPECT_NEAR(colmap_sum / n, 0.251234, 1e-6);
    EXPECT_NEAR(ours_sum / n, colmap_sum / n, 1e-9);
    EXPECT_LT(max_diff, 1e-9);
  }
}

// The photos were rendered from the sample survey's true cameras (samples/helicopter_survey), so
// COLMAP's cameras equal them up to a similarity X_colmap = s·Q·X_true + T: R_colmap = R_true·Qᵀ
// for every view, and the centres map with one s, Q, T.
TEST_F(ColmapReal, CamerasMatchTheTrueSurveyPosesUpToASimilarity) {
  const auto rec = Views({"--views", "colmap:" + (Dir() / "colmap_txt").string()}, "rec");
  const auto truth = Views(
      {"--views", "colmap:" + std::string(TERRAINFO_SAMPLES_DIR) + "/helicopter_survey/colmap"},
      "truth");
  ASSERT_EQ(rec.size(), 33u);
  auto mul_t = [](const std::array<double, 9>& a, const std::array<double, 9>& b) {  // aᵀ·b
    std::array<double, 9> m{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          m[static_cast<size_t>(3 * i + j)] +=
              a[static_cast<size_t>(3 * k + i)] * b[static_cast<size_t>(3 * k + j)];
    return m;
  };
  const std::array<double, 9> Q = mul_t(rec.begin()->second.R, truth.at(rec.begin()->first).R);
  std::array<double, 3> mr{}, mt{};
  for (const auto& [name, c] : rec) {
    const Cam& t = truth.at(name);
    const std::array<double, 9> d = mul_t(Q, mul_t(c.R, t.R));  // Qᵀ·(R_recᵀ·R_true): identity
    const double angle =
        std::acos(std::clamp((d[0] + d[4] + d[8] - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
    EXPECT_LT(angle, 1.0) << name;
    for (size_t k = 0; k < 3; ++k) mr[k] += c.c[k] / 33, mt[k] += t.c[k] / 33;
    // COLMAP's focal length against the true one scaled to 1024 px (5833.33 px at 6000 px): 1 %.
    EXPECT_NEAR(c.fx, t.fx * 1024 / t.width, 0.01 * t.fx * 1024 / t.width) << name;
  }
  std::vector<std::array<double, 3>> qt, dr;
  double num = 0, den = 0;
  for (const auto& [name, c] : rec) {
    const Cam& t = truth.at(name);
    std::array<double, 3> q{}, d{};
    for (size_t i = 0; i < 3; ++i) {
      d[i] = c.c[i] - mr[i];
      for (size_t k = 0; k < 3; ++k) q[i] += Q[3 * i + k] * (t.c[k] - mt[k]);
      num += d[i] * q[i];
      den += q[i] * q[i];
    }
    qt.push_back(q), dr.push_back(d);
  }
  const double s = num / den;
  double sq = 0;
  for (size_t v = 0; v < qt.size(); ++v) {
    for (size_t i = 0; i < 3; ++i) sq += std::pow((dr[v][i] - s * qt[v][i]) / s, 2);
  }
  const double rms_m = std::sqrt(sq / static_cast<double>(qt.size()));
  // Cameras 2 and 4 km from the mountain front along 23 km of flight line: measured 13.5 m RMS.
  EXPECT_LT(rms_m, 30.0);
}

}  // namespace
}  // namespace terrainfo
