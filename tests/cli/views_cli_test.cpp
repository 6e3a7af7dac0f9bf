// End-to-end tests of flight-path view sets through the real binary: terrainfo views (cameras.json,
// frusta.ply, footprints.geojson), cameras dropped by name, bad pose files (exit 3, one line,
// nothing written), and channel on a pose file at the photo's aspect ratio.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// 30×25 cells of 10 m in UTM 33N around (502490, 5203285), heights 300 ± 20 m.
void WriteDem(const std::string& path) {
  std::vector<float> z;
  for (int r = 0; r < 25; ++r) {
    for (int c = 0; c < 30; ++c)
      z.push_back(static_cast<float>(300 + 20 * std::sin(0.4 * c) * std::cos(0.3 * r)));
  }
  test::WriteRaster(path, 30, 25, z, {502340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0}, 32633);
}

const char* kHeader = "# crs: EPSG:32633\nname,x,y,z,yaw,pitch,roll,focal_px,width,height\n";

// One camera south of the DEM looking north and down, one under the terrain, one at the sky.
std::string Poses() {
  return std::string(kHeader) +
         "good.jpg,502490.25,5203000.5,600,0,-45,0,500,640,480\n"
         "under.jpg,502490,5203285,100,0,-45,0,500,640,480\n"
         "sky.jpg,502490,5203285,800,0,60,0,500,640,480\n";
}

struct Fixture {
  test::TempDir tmp;
  std::string dem = tmp.File("dem.tif"), poses = tmp.File("poses.csv"), out = tmp.File("out");
  Fixture() {
    WriteDem(dem);
    Write(poses, Poses());
  }
};

TEST(ViewsCli, ExportsCamerasFrustaAndFootprintsAndDropsBadCamerasByName) {
  Fixture f;
  const auto r =
      test::RunCli({"views", "--dem", f.dem, "--views", f.poses, "--out", f.out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("'under.jpg' dropped: inside or below the terrain"),
            std::string::npos)
      << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("'sky.jpg' dropped: looks away"), std::string::npos)
      << r.stderr_text;
  const json cams = json::parse(Read(fs::path(f.out) / "cameras.json"));
  ASSERT_EQ(cams.size(), 1u);
  const json& c = cams[0];
  EXPECT_EQ(c.at("name"), "good.jpg");
  // World coordinates with the origin added back (UTM metres), as given.
  EXPECT_NEAR(c.at("center")[0].get<double>(), 502490.25, 1e-6);
  EXPECT_NEAR(c.at("center")[1].get<double>(), 5203000.5, 1e-6);
  EXPECT_NEAR(c.at("center")[2].get<double>(), 600, 1e-6);
  // Row 3 of R is the optical axis: north and 45° down.
  EXPECT_NEAR(c.at("R")[6].get<double>(), 0, 1e-12);
  EXPECT_NEAR(c.at("R")[7].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c.at("R")[8].get<double>(), -std::sqrt(0.5), 1e-12);
  for (const char* k : {"fx", "fy", "cx", "cy", "width", "height", "k1", "k2", "k3", "p1", "p2"}) {
    EXPECT_TRUE(c.contains(k)) << k;
  }
  EXPECT_EQ(c.at("width"), 640);
  const json fc = json::parse(Read(fs::path(f.out) / "footprints.geojson"));
  EXPECT_EQ(fc.at("crs").at("properties").at("name"), "urn:ogc:def:crs:EPSG::32633");
  ASSERT_EQ(fc.at("features").size(), 1u);
  const json& ring = fc.at("features")[0].at("geometry").at("coordinates")[0];
  ASSERT_GE(ring.size(), 4u);
  EXPECT_EQ(ring.front(), ring.back());
  for (const json& p : ring) {  // on the DEM, in UTM
    EXPECT_GE(p[0].get<double>(), 502340 - 1e-6);
    EXPECT_LE(p[0].get<double>(), 502640 + 1e-6);
    EXPECT_GE(p[1].get<double>(), 5203160 - 1e-6);
    EXPECT_LE(p[1].get<double>(), 5203410 + 1e-6);
  }
  const std::string ply = Read(fs::path(f.out) / "frusta.ply");
  EXPECT_NE(ply.find("element vertex 5\n"), std::string::npos);
  EXPECT_NE(ply.find("element edge 8\n"), std::string::npos);
  const json summary = json::parse(Read(fs::path(f.out) / "summary.json"));
  EXPECT_EQ(summary.at("views_dropped").size(), 2u);
  EXPECT_EQ(summary.at("format"), "csv");
}

TEST(ViewsCli, GeneratedSetsAndPosesWithoutTerrain) {
  Fixture f;
  const auto gen =
      test::RunCli({"views", "--dem", f.dem, "--views", "hemisphere:12", "--out", f.out, "-q"});
  ASSERT_EQ(gen.exit_code, 0) << gen.stderr_text;
  EXPECT_EQ(json::parse(Read(fs::path(f.out) / "cameras.json")).size(), 6u);
  const auto bare = test::RunCli({"views", "--views", f.poses, "--out", f.tmp.File("bare"), "-q"});
  ASSERT_EQ(bare.exit_code, 0) << bare.stderr_text;
  EXPECT_EQ(json::parse(Read(fs::path(f.tmp.File("bare")) / "cameras.json")).size(), 3u);
  EXPECT_FALSE(fs::exists(fs::path(f.tmp.File("bare")) / "footprints.geojson"));
  const auto usage = test::RunCli({"views", "--views", "sphere:12", "--out", f.tmp.File("x")});
  EXPECT_EQ(usage.exit_code, 2) << usage.stderr_text;
}

// exit 3, one line naming the file, line and field; no output folder, no staging folder.
void ExpectBadPoses(const std::string& text, const std::vector<std::string>& mentions) {
  Fixture f;
  Write(f.poses, text);
  for (const char* cmd : {"views", "channel"}) {
    const auto r = test::RunCli({cmd, "--dem", f.dem, "--views", f.poses, "--out", f.out, "-q"});
    EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
    EXPECT_EQ(std::count(r.stderr_text.begin(), r.stderr_text.end(), '\n'), 1) << r.stderr_text;
    for (const std::string& m : mentions)
      EXPECT_NE(r.stderr_text.find(m), std::string::npos) << r.stderr_text;
    EXPECT_EQ(test::ListFiles(f.tmp.path()), (std::vector<std::string>{"dem.tif", "poses.csv"}));
  }
}

TEST(ViewsCli, BadPoseFilesWriteNothing) {
  ExpectBadPoses(std::string(kHeader) + "a,1,2,3,0,0,0,500,640,480\na,1,2,3,0,0,0,500,640,480\n",
                 {"poses.csv", "'a' appears twice"});
  ExpectBadPoses(std::string(kHeader) + "a,1,2,3,0,-4x,0,500,640,480\n",
                 {"poses.csv:3", "pitch", "'-4x' is not a number"});
  ExpectBadPoses(std::string(kHeader) + "under.jpg,502490,5203285,100,0,-45,0,500,640,480\n",
                 {"poses.csv", "no camera can see the terrain", "under.jpg"});
}

TEST(ViewsCli, ChannelRendersPhotosAtTheirAspectRatio) {
  Fixture f;
  const auto r = test::RunCli({"channel", "--dem", f.dem, "--views", f.poses, "--out", f.out,
                               "--resolution", "full", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("'under.jpg' dropped"), std::string::npos) << r.stderr_text;
  const json s = json::parse(Read(fs::path(f.out) / "summary.json"));
  EXPECT_EQ(s.at("views_in_set"), 1);
  EXPECT_EQ(s.at("views"), 1);
  EXPECT_EQ(s.at("resolution"), 640);
  EXPECT_GT(s.at("seen_triangles").get<int>(), 100);
  // The channel's cameras.json: the cameras it used, as terrainfo views writes them.
  const auto v = test::RunCli(
      {"views", "--dem", f.dem, "--views", f.poses, "--out", f.tmp.File("v"), "--quiet"});
  ASSERT_EQ(v.exit_code, 0) << v.stderr_text;
  EXPECT_EQ(Read(fs::path(f.out) / "cameras.json"),
            Read(fs::path(f.tmp.File("v")) / "cameras.json"));
  const auto d = test::RunCli({"channel", "--dem", f.dem, "--views", "csv:" + f.poses, "--out",
                               f.tmp.File("o2"), "--quiet"});
  ASSERT_EQ(d.exit_code, 0) << d.stderr_text;
  EXPECT_EQ(json::parse(Read(fs::path(f.tmp.File("o2")) / "summary.json")).at("resolution"), 1024);
  const auto bad = test::RunCli({"channel", "--dem", f.dem, "--views", "hemisphere:12", "--out",
                                 f.tmp.File("o3"), "--resolution", "full", "--quiet"});
  EXPECT_EQ(bad.exit_code, 3) << bad.stderr_text;
  EXPECT_NE(bad.stderr_text.find("--resolution full"), std::string::npos) << bad.stderr_text;
}

}  // namespace
}  // namespace terrainfo
