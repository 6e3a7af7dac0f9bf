// Tests for the pose readers (viewsets/poses.h) and georeferencing (viewsets/georef.h): for each
// format, known cameras are written in the format's own conventions (computed here, independently
// of the reader) and known 3-D points must reproject to the same pixels to under 1e-6 px. Also the
// classic pitfalls, geographic round trips, locale independence and the malformed-file messages.
#include <gtest/gtest.h>

#include <cmath>
#include <locale>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/core/rotation.h"
#include "src/core/text.h"
#include "viewsets/georef.h"
#include "viewsets/orientation.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

constexpr double kPx = 1e-6;  // reprojection tolerance, pixels
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr Mat3 kFlipYZ{1, 0, 0, 0, -1, 0, 0, 0, -1};

std::string F(double v) { return FormatDouble(v); }

// A general oblique camera: off-centre principal point, fx != fy, non-square image.
Camera KnownCamera(const std::string& name, const Vec3d& center, double yaw, double pitch,
                   double roll) {
  Camera c;
  c.name = name;
  c.center = center;
  c.cam_from_world = CamFromWorldYprNed(yaw, pitch, roll);
  c.width = 6000;
  c.height = 4000;
  c.fx = 4512.25;
  c.fy = 4498.5;
  c.cx = 3011.75;
  c.cy = 1987.5;
  return c;
}

// Points in front of the camera, spread over (and beyond) its image, at 50 to 900 m.
std::vector<Vec3d> PointsSeenBy(const Camera& c, int n = 40) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 1.2), d(50, 900);
  std::vector<Vec3d> pts;
  for (int i = 0; i < n; ++i) {
    const Vec3d ray = c.RayDirection(u(rng) * c.width, u(rng) * c.height);
    pts.push_back(c.center + ray * d(rng));
  }
  return pts;
}

// Largest pixel distance between the two cameras' projections of the points (distorted when asked).
double MaxReprojection(const Camera& a, const Camera& b, const std::vector<Vec3d>& pts,
                       bool distorted = false) {
  double worst = 0;
  for (const Vec3d& p : pts) {
    const auto pa = distorted ? a.ProjectDistorted(p) : a.Project(p);
    const auto pb = distorted ? b.ProjectDistorted(p) : b.Project(p);
    if (!pa || !pb) return 1e30;
    worst = std::max(worst, std::hypot((*pa)[0] - (*pb)[0], (*pa)[1] - (*pb)[1]));
  }
  return worst;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- orientation conventions (hand-computed cases) --------------------------------------------

TEST(Orientation, OpkZeroLooksDownWithNorthUp) {
  const Mat3 r = CamFromWorldOpk(0, 0, 0);
  // camera x = east, camera y (image down) = south, camera z (forward) = down.
  EXPECT_NEAR(Row(r, 0).x, 1, 1e-15);
  EXPECT_NEAR(Row(r, 1).y, -1, 1e-15);
  EXPECT_NEAR(Row(r, 2).z, -1, 1e-15);
}

TEST(Orientation, YprLevelLooksNorthAndPitchMinus90IsNadir) {
  const Mat3 level = CamFromWorldYprNed(0, 0, 0);
  EXPECT_NEAR(Row(level, 2).y, 1, 1e-15);   // forward = north
  EXPECT_NEAR(Row(level, 0).x, 1, 1e-15);   // right = east
  EXPECT_NEAR(Row(level, 1).z, -1, 1e-15);  // image down = world down
  const Mat3 east = CamFromWorldYprNed(90, 0, 0);
  EXPECT_NEAR(Row(east, 2).x, 1, 1e-15);  // yaw clockwise from north: 90 = east
  const Mat3 up = CamFromWorldYprNed(0, 30, 0);
  EXPECT_GT(Row(up, 2).z, 0.49);  // pitch positive = nose up
  const Mat3 right_down = CamFromWorldYprNed(0, 0, 20);
  EXPECT_LT(Row(right_down, 0).z, -0.3);  // roll positive = right side down
  const Mat3 nadir = CamFromWorldYprNed(0, -90, 0), opk = CamFromWorldOpk(0, 0, 0);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(nadir[i], opk[i], 1e-15) << i;
}

// OPK and YPR angles of a known cam_from_world in ENU (the inverse of the readers' formulas).
std::array<double, 3> ToOpk(const Mat3& cam_from_world) {
  const Mat3 m = Multiply(Transpose(cam_from_world), kFlipYZ);  // world_from_image
  return {std::atan2(-m[5], m[8]) * kDeg, std::asin(m[2]) * kDeg, std::atan2(-m[1], m[0]) * kDeg};
}
std::array<double, 3> ToYpr(const Mat3& cam_from_world) {
  constexpr Mat3 cam_from_body{0, 1, 0, 0, 0, 1, 1, 0, 0};
  constexpr Mat3 ned_from_enu{0, 1, 0, 1, 0, 0, 0, 0, -1};
  const Mat3 n = Multiply(Multiply(ned_from_enu, Transpose(cam_from_world)), cam_from_body);
  return {std::atan2(n[3], n[0]) * kDeg, std::asin(-n[6]) * kDeg, std::atan2(n[7], n[8]) * kDeg};
}

std::string CsvLine(const Camera& c, const std::array<double, 3>& angles, const Vec3d& pos) {
  return c.name + "," + F(pos.x) + "," + F(pos.y) + "," + F(pos.z) + "," + F(angles[0]) + "," +
         F(angles[1]) + "," + F(angles[2]) + "," + F(c.fx) + "," + std::to_string(c.width) + "," +
         std::to_string(c.height) + "," + F(c.cx) + "," + F(c.cy) + "\n";
}

// ---- CSV ---------------------------------------------------------------------------------

TEST(CsvPoses, OpkAndYprGiveTheSameCameraInAProjectedCrs) {
  const Vec3d origin{502340, 5203410, 250};
  Frame frame;
  frame.origin = origin;
  frame.crs_name = "EPSG:32633";
  frame.crs_wkt = "PROJCS[...]";
  std::vector<Camera> known = {KnownCamera("a.jpg", {502900.5, 5203100.25, 1210.125}, 37, -25, 3),
                               KnownCamera("b.jpg", {501000, 5204000, 900}, 250, -60, -8),
                               KnownCamera("c.jpg", {503000, 5202000, 700}, 359, -89.5, 0)};
  for (Camera& c : known) c.fy = c.fx;  // the CSV has one focal length
  std::string opk = "# crs: EPSG:32633\nname,x,y,z,omega,phi,kappa,focal_px,width,height,cx,cy\n";
  std::string ypr = "# crs: epsg:32633\nname,x,y,z,yaw,pitch,roll,focal_px,width,height,cx,cy\n";
  for (const Camera& c : known) {
    opk += CsvLine(c, ToOpk(c.cam_from_world), c.center);
    ypr += CsvLine(c, ToYpr(c.cam_from_world), c.center);
  }
  for (const std::string& text : {opk, ypr}) {
    const PoseSet set = ParseCsvPoses(text, "poses.csv");
    ASSERT_EQ(set.cameras.size(), 3u);
    EXPECT_EQ(set.frame.kind, PoseFrameKind::kProjected);
    const GeorefResult geo = PosesToMeshFrame(set, frame, nullptr);
    for (size_t i = 0; i < known.size(); ++i) {
      Camera k = known[i];
      k.center = k.center - origin;
      EXPECT_EQ(geo.cameras[i].name, k.name);
      EXPECT_LT(MaxReprojection(geo.cameras[i], k, PointsSeenBy(k)), kPx) << text;
    }
  }
}

TEST(CsvPoses, FocalInMillimetresWithSensorSize) {
  const PoseSet set = ParseCsvPoses(
      "name;x;y;z;omega;phi;kappa;focal_mm;sensor_width_mm;sensor_height_mm;image_width;image_"
      "height\n"
      "p1;0;0;100;0;0;0;35;36;24;6000;4000\n",
      "mm.csv");
  ASSERT_EQ(set.cameras.size(), 1u);
  EXPECT_DOUBLE_EQ(set.cameras[0].fx, 35.0 * 6000 / 36);
  EXPECT_DOUBLE_EQ(set.cameras[0].fy, 35.0 * 4000 / 24);
  EXPECT_DOUBLE_EQ(set.cameras[0].cx, 3000);
  EXPECT_EQ(set.frame.kind, PoseFrameKind::kLocal);
}

// A camera known in a local ENU terrain frame, written as lat/lon/h with YPR relative to the ENU
// frame at the camera (true north there), must come back as the same camera.
TEST(CsvPoses, GeographicPositionsAndTrueNorthYawInALocalEnuFrame) {
  Frame frame;
  frame.local_enu = true;
  frame.enu_lat0_deg = 36.59;
  frame.enu_lon0_deg = -84.25;
  frame.enu_h0_m = 300;
  frame.crs_name = "NAD83";
  std::string csv = "name,lat,lon,h,yaw,pitch,roll,focal_px,width,height,cx,cy\n";
  std::vector<Camera> known;
  const Vec3d centers[] = {{-9000, 12000, 1500}, {14000, -15000, 900}, {50, 20, 650}};
  int i = 0;
  for (const Vec3d& c : centers) {
    Camera k = KnownCamera("v" + std::to_string(i), c, 40.0 + 60 * i, -30.0 - 10 * i, 2.0 * i);
    k.fy = k.fx;
    ++i;
    const Vec3d g = MeshToGis(frame, c);  // lon, lat, h
    // cam_from_local_enu(at camera) = cam_from_mesh · mesh_from_ecef · ecef_from_local.
    const Mat3 mesh_from_ecef = EnuFromEcef(frame.enu_lat0_deg, frame.enu_lon0_deg);
    const Mat3 local_from_ecef = EnuFromEcef(g.y, g.x);
    const Mat3 cam_local =
        Multiply(Multiply(k.cam_from_world, mesh_from_ecef), Transpose(local_from_ecef));
    csv += CsvLine(k, ToYpr(cam_local), {g.y, g.x, g.z});
    known.push_back(k);
  }
  const PoseSet set = ParseCsvPoses(csv, "geo.csv");
  EXPECT_EQ(set.frame.kind, PoseFrameKind::kGeocentric);
  const GeorefResult geo = PosesToMeshFrame(set, frame, nullptr);
  for (size_t k = 0; k < known.size(); ++k) {
    EXPECT_LT((geo.cameras[k].center - known[k].center).Norm(), 1e-6);
    EXPECT_LT(MaxReprojection(geo.cameras[k], known[k], PointsSeenBy(known[k])), kPx) << k;
  }
}

TEST(Geodesy, GeographicToLocalToGeographicWithinAMillimetre) {
  Frame frame;
  frame.local_enu = true;
  frame.enu_lat0_deg = 36.59;
  frame.enu_lon0_deg = -84.25;
  frame.enu_h0_m = 300;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dlat(-0.3, 0.3), h(-100, 3000);
  for (int i = 0; i < 200; ++i) {
    const double lat = 36.59 + dlat(rng), lon = -84.25 + dlat(rng), hh = h(rng);
    const Vec3d local = GeodeticToMesh(frame, lat, lon, hh);
    const Vec3d back = MeshToGis(frame, local);
    const double north_m = (back.y - lat) / kDeg * 6.37e6;
    const double east_m = (back.x - lon) / kDeg * 6.37e6 * std::cos(lat / kDeg);
    EXPECT_LT(std::hypot(north_m, east_m), 1e-3);
    EXPECT_LT(std::abs(back.z - hh), 1e-3);
    const Vec3d ecef = GeodeticToEcef(lat, lon, hh), g = EcefToGeodetic(ecef);
    EXPECT_NEAR(g.x, lat, 1e-10);
    EXPECT_NEAR(g.z, hh, 1e-4);
  }
}

// ---- COLMAP ------------------------------------------------------------------------------

// Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method).
std::array<double, 4> Quaternion(const Mat3& r) {
  const double t = r[0] + r[4] + r[8];
  std::array<double, 4> q;
  if (t > 0) {
    const double s = 2 * std::sqrt(1 + t);
    q = {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
  } else if (r[0] > r[4] && r[0] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[0] - r[4] - r[8]);
    q = {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
  } else if (r[4] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[4] - r[0] - r[8]);
    q = {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
  } else {
    const double s = 2 * std::sqrt(1 + r[8] - r[0] - r[4]);
    q = {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
  }
  return q;
}

std::string ImagesLine(int id, const Camera& c, int camera_id) {
  const auto q = Quaternion(c.cam_from_world);
  const Vec3d t = Apply(c.cam_from_world, c.center) * -1.0;  // t = −R·C
  return std::to_string(id) + " " + F(q[0]) + " " + F(q[1]) + " " + F(q[2]) + " " + F(q[3]) + " " +
         F(t.x) + " " + F(t.y) + " " + F(t.z) + " " + std::to_string(camera_id) + " " + c.name +
         "\n";
}

TEST(ColmapPoses, WorldToCameraQuaternionAndEveryBrownModel) {
  const Camera base = KnownCamera("IMG_0001.JPG", {12.5, -30.25, 80}, 120, -35, 4);
  std::string cameras = "# Camera list with one line of data per camera:\n";
  cameras += "1 PINHOLE 6000 4000 " + F(base.fx) + " " + F(base.fy) + " " + F(base.cx) + " " +
             F(base.cy) + "\n";
  cameras += "2 SIMPLE_RADIAL 6000 4000 4500 3000.5 2000.25 -0.05\n";
  cameras += "3 OPENCV 6000 4000 4500 4490 3001 1999 -0.1 0.02 0.001 -0.0005\n";
  cameras += "4 FULL_OPENCV 6000 4000 4500 4490 3001 1999 -0.1 0.02 0.001 -0.0005 0.003 0 0 0\n";
  cameras += "5 RADIAL 6000 4000 4500 3000 2000 -0.1 0.01\n";
  cameras += "6 SIMPLE_PINHOLE 6000 4000 4500 3000 2000\n";
  std::string images = "# Image list with two lines of data per image:\n";
  std::vector<Camera> known;
  for (int k = 1; k <= 6; ++k) {
    Camera c = KnownCamera("IMG_000" + std::to_string(k) + ".JPG",
                           base.center + Vec3d{k * 3.0, 0, 0}, 120.0 + 7 * k, -35, 4);
    images += ImagesLine(k, c, k);
    images += k % 2 ? "100.5 200.25 -1 300 400 7\n" : "\n";  // POINTS2D, or none
    known.push_back(c);
  }
  const PoseSet set = ParseColmapPoses(cameras, "cameras.txt", images, "images.txt");
  ASSERT_EQ(set.cameras.size(), 6u);
  // Each model's own projection, written out here from COLMAP's definitions.
  const auto colmap_project = [](int model, const Camera& pose, const Vec3d& p) {
    const Vec3d c = pose.ToCamera(p);
    const double x = c.x / c.z, y = c.y / c.z, r2 = x * x + y * y;
    switch (model) {
      case 1: return std::array<double, 2>{pose.fx * x + pose.cx, pose.fy * y + pose.cy};
      case 2: {
        const double s = 1 - 0.05 * r2;
        return std::array<double, 2>{4500 * s * x + 3000.5, 4500 * s * y + 2000.25};
      }
      case 3:
      case 4: {
        const double k1 = -0.1, k2 = 0.02, p1 = 0.001, p2 = -0.0005, k3 = model == 4 ? 0.003 : 0;
        const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
        const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
        const double yd = y * radial + 2 * p2 * x * y + p1 * (r2 + 2 * y * y);
        return std::array<double, 2>{4500 * xd + 3001, 4490 * yd + 1999};
      }
      case 5: {
        const double s = 1 - 0.1 * r2 + 0.01 * r2 * r2;
        return std::array<double, 2>{4500 * s * x + 3000, 4500 * s * y + 2000};
      }
      default: return std::array<double, 2>{4500 * x + 3000, 4500 * y + 2000};
    }
  };
  for (int k = 0; k < 6; ++k) {
    const Camera& got = set.cameras[k];
    EXPECT_EQ(got.name, known[k].name);
    EXPECT_LT((got.center - known[k].center).Norm(), 1e-9);
    double worst = 0;
    for (const Vec3d& p : PointsSeenBy(known[k])) {
      const auto a = got.ProjectDistorted(p);
      const auto b = colmap_project(k + 1, known[k], p);
      ASSERT_TRUE(a);
      worst = std::max(worst, std::hypot((*a)[0] - b[0], (*a)[1] - b[1]));
    }
    EXPECT_LT(worst, kPx) << "camera model " << k + 1;
  }
}

TEST(ColmapPoses, HandComputedQuaternion) {
  // 90° about camera-frame z: q = (cos 45°, 0, 0, sin 45°); world x maps to camera y.
  const double h = std::sqrt(0.5);
  const std::string images = "1 " + F(h) + " 0 0 " + F(h) + " 1 2 3 1 a.png\n\n";
  const PoseSet set =
      ParseColmapPoses("1 SIMPLE_PINHOLE 100 100 50 50 50\n", "c.txt", images, "i.txt");
  const Camera& c = set.cameras[0];
  EXPECT_NEAR(c.ToCamera(c.center + Vec3d{1, 0, 0}).y, 1, 1e-15);
  // C = −Rᵀt: R maps (x,y,z) → (−y, x, z), so Rᵀt = (2, −1, 3) and C = (−2, 1, −3).
  EXPECT_NEAR(c.center.x, -2, 1e-15);
  EXPECT_NEAR(c.center.y, 1, 1e-15);
  EXPECT_NEAR(c.center.z, -3, 1e-15);
}

TEST(ColmapPoses, EveryModelParsesAndFisheyeIsNoted) {
  const char* models[] = {"SIMPLE_PINHOLE 3",
                          "PINHOLE 4",
                          "SIMPLE_RADIAL 4",
                          "RADIAL 5",
                          "OPENCV 8",
                          "OPENCV_FISHEYE 8",
                          "FULL_OPENCV 12",
                          "FOV 5",
                          "SIMPLE_RADIAL_FISHEYE 4",
                          "RADIAL_FISHEYE 5",
                          "THIN_PRISM_FISHEYE 12",
                          "RAD_TAN_THIN_PRISM_FISHEYE 16",
                          "SIMPLE_DIVISION 4",
                          "DIVISION 5",
                          "SIMPLE_FISHEYE 3",
                          "FISHEYE 4",
                          "EUCM 6"};
  for (const std::string m : models) {
    const std::string name = m.substr(0, m.find(' '));
    const int n = std::stoi(m.substr(m.find(' ') + 1));
    std::string line = "7 " + name + " 640 480";
    for (int i = 0; i < n; ++i) line += i == 0 ? " 500" : i < 4 ? " 300" : " 0.01";
    const PoseSet set =
        ParseColmapPoses(line + "\n", "cameras.txt", "1 1 0 0 0 0 0 0 7 x.jpg\n\n", "images.txt");
    EXPECT_GT(set.cameras[0].fx, 0) << name;
    if (name.find("FISHEYE") != std::string::npos) {
      EXPECT_FALSE(set.notes.empty()) << name;
    }
  }
}

// ---- Metashape ---------------------------------------------------------------------------

// A camera with OpenCV-convention distortion, as Metashape XML with a chunk transform.
std::string MetashapeXml(const Camera& c, const Mat3& chunk_rot, const Vec3d& chunk_t, double s,
                         const std::string& reference) {
  // Camera → chunk: rotation R_cᵀ·world_from_cam, centre R_cᵀ(C − T)/s.
  const Mat3 chunk_from_cam = Multiply(Transpose(chunk_rot), Transpose(c.cam_from_world));
  const Vec3d cc = Apply(Transpose(chunk_rot), c.center - chunk_t) * (1.0 / s);
  std::string m;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) m += F(chunk_from_cam[3 * r + k]) + " ";
    m += F(r == 0 ? cc.x : r == 1 ? cc.y : cc.z) + " ";
  }
  m += "0 0 0 1";
  std::string rot;
  for (double v : chunk_rot) rot += F(v) + " ";
  const Distortion& d = c.distortion;
  // Metashape's P1 is OpenCV's p2 and its P2 OpenCV's p1; cx, cy from the image centre.
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<document version=\"1.5.0\">\n"
         "  <chunk label=\"Chunk 1\" enabled=\"true\">\n    <sensors next_id=\"1\">\n"
         "      <sensor id=\"0\" label=\"cam\" type=\"frame\">\n"
         "        <resolution width=\"6000\" height=\"4000\"/>\n"
         "        <calibration type=\"frame\" class=\"adjusted\">\n"
         "          <resolution width=\"6000\" height=\"4000\"/>\n"
         "          <f>" +
         F(c.fy) + "</f>\n          <cx>" + F(c.cx - 3000) +
         "</cx>\n"
         "          <cy>" +
         F(c.cy - 2000) + "</cy>\n          <b1>" + F(c.fx - c.fy) +
         "</b1>\n"
         "          <k1>" +
         F(d.k1) + "</k1>\n          <k2>" + F(d.k2) +
         "</k2>\n"
         "          <k3>" +
         F(d.k3) + "</k3>\n          <p1>" + F(d.p2) +
         "</p1>\n"
         "          <p2>" +
         F(d.p1) +
         "</p2>\n        </calibration>\n      </sensor>\n"
         "    </sensors>\n    <cameras next_id=\"2\" next_group_id=\"0\">\n"
         "      <camera id=\"0\" sensor_id=\"0\" label=\"" +
         c.name +
         "\">\n"
         "        <transform>" +
         m +
         "</transform>\n      </camera>\n"
         "      <camera id=\"1\" sensor_id=\"0\" label=\"unaligned\"/>\n"
         "    </cameras>\n" +
         reference + "    <transform>\n      <rotation locked=\"false\">" + rot +
         "</rotation>\n"
         "      <translation locked=\"false\">" +
         F(chunk_t.x) + " " + F(chunk_t.y) + " " + F(chunk_t.z) +
         "</translation>\n      <scale locked=\"true\">" + F(s) +
         "</scale>\n"
         "    </transform>\n  </chunk>\n</document>\n";
}

TEST(MetashapePoses, ChunkTransformCentreOffsetsAndSwappedTangentialTerms) {
  Camera known = KnownCamera("DSC01234", {120, -40, 95}, 200, -40, 5);
  known.distortion = {-0.08, 0.015, -0.001, 0.0007, -0.0004};
  const Mat3 chunk_rot = Multiply(RotZ(0.7), RotX(-0.3));
  const std::string xml = MetashapeXml(known, chunk_rot, {1000, -2000, 50}, 2.5, "");
  const PoseSet set = ParseMetashapePoses(xml, "cams.xml");
  ASSERT_EQ(set.cameras.size(), 1u);
  EXPECT_EQ(set.frame.kind, PoseFrameKind::kLocal);
  EXPECT_FALSE(set.notes.empty());  // the unaligned camera
  const Camera& got = set.cameras[0];
  EXPECT_LT(MaxReprojection(got, known, PointsSeenBy(known), true), kPx);
  // Metashape's own projection formula, from the XML's values (P1 = OpenCV p2, P2 = OpenCV p1).
  const double P1 = known.distortion.p2, P2 = known.distortion.p1, f = known.fy,
               b1 = known.fx - known.fy;
  double worst = 0;
  for (const Vec3d& p : PointsSeenBy(known)) {
    const Vec3d c = known.ToCamera(p);
    const double x = c.x / c.z, y = c.y / c.z, r2 = x * x + y * y;
    const double radial = 1 + r2 * (-0.08 + r2 * (0.015 + r2 * -0.001));
    const double xd = x * radial + P1 * (r2 + 2 * x * x) + 2 * P2 * x * y;
    const double yd = y * radial + P2 * (r2 + 2 * y * y) + 2 * P1 * x * y;
    const double u = 3000 + (known.cx - 3000) + xd * (f + b1),
                 v = 2000 + (known.cy - 2000) + yd * f;
    const auto q = got.ProjectDistorted(p);
    worst = std::max(worst, std::hypot((*q)[0] - u, (*q)[1] - v));
  }
  EXPECT_LT(worst, kPx);
}

TEST(MetashapePoses, GeoreferencedChunkIsGeocentric) {
  Frame frame;
  frame.local_enu = true;
  frame.enu_lat0_deg = 60.1;
  frame.enu_lon0_deg = 5.3;
  frame.enu_h0_m = 0;
  frame.crs_name = "WGS 84";
  Camera known = KnownCamera("heli_001", {300, 400, 250}, 80, -20, 0);
  // The chunk frame is ENU at the origin, scaled; world = ECEF.
  const Vec3d ecef0 = GeodeticToEcef(60.1, 5.3, 0);
  const Mat3 ecef_from_enu = Transpose(EnuFromEcef(60.1, 5.3));
  Camera in_ecef = known;
  in_ecef.center = ecef0 + Apply(ecef_from_enu, known.center);
  in_ecef.cam_from_world = Multiply(known.cam_from_world, Transpose(ecef_from_enu));
  const std::string ref =
      "    <reference>GEOGCS[\"WGS 84\",DATUM[\"World Geodetic System 1984\","
      "SPHEROID[\"WGS 84\",6378137,298.257223563]]]</reference>\n";
  const PoseSet set =
      ParseMetashapePoses(MetashapeXml(in_ecef, ecef_from_enu, ecef0, 0.5, ref), "g.xml");
  EXPECT_EQ(set.frame.kind, PoseFrameKind::kGeocentric);
  const GeorefResult geo = PosesToMeshFrame(set, frame, nullptr);
  EXPECT_LT((geo.cameras[0].center - known.center).Norm(), 1e-6);
  EXPECT_LT(MaxReprojection(geo.cameras[0], known, PointsSeenBy(known)), kPx);
}

// ---- Bundler -----------------------------------------------------------------------------

TEST(BundlerPoses, CameraLooksDownMinusZWithYUp) {
  Camera known = KnownCamera("IMG_10.jpg", {5, 6, 70}, 10, -50, 0);
  known.fy = known.fx;
  known.cx = 3000;
  known.cy = 2000;
  known.distortion = {-0.02, 0.004, 0, 0, 0};
  const Mat3 rb = Multiply(kFlipYZ, known.cam_from_world);  // Bundler's R
  const Vec3d t = Apply(rb, known.center) * -1.0;
  std::string out = "# Bundle file v0.3\n2 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n";
  out += F(known.fx) + " -0.02 0.004\n";
  for (int r = 0; r < 3; ++r)
    out += F(rb[3 * r]) + " " + F(rb[3 * r + 1]) + " " + F(rb[3 * r + 2]) + "\n";
  out += F(t.x) + " " + F(t.y) + " " + F(t.z) + "\n";
  const PoseSet set =
      ParseBundlerPoses(out, "bundle.out", "images/IMG_09.jpg\nimages/IMG_10.jpg 0 4500\n",
                        "list.txt", [](const std::string&) {
                          return std::optional<std::array<int, 2>>({6000, 4000});
                        });
  ASSERT_EQ(set.cameras.size(), 1u);  // the first is unregistered (f = 0)
  const Camera& got = set.cameras[0];
  EXPECT_EQ(got.name, "IMG_10.jpg");
  double worst = 0;
  for (const Vec3d& p : PointsSeenBy(known)) {
    // Bundler: P = R·X + t, p = −P/P_z, (u, v) = f·r(p)·p from the centre with y up.
    const Vec3d P = Apply(rb, p) + t;
    const double px = -P.x / P.z, py = -P.y / P.z, n2 = px * px + py * py;
    const double r = 1 - 0.02 * n2 + 0.004 * n2 * n2;
    const double u = 3000 + known.fx * r * px, v = 2000 - known.fx * r * py;
    const auto q = got.ProjectDistorted(p);
    ASSERT_TRUE(q);
    worst = std::max(worst, std::hypot((*q)[0] - u, (*q)[1] - v));
  }
  EXPECT_LT(worst, kPx);
}

// ---- anchor ------------------------------------------------------------------------------

TEST(AnchorPoses, CornerRaysGiveThePinholeBack) {
  Camera known = KnownCamera("v12", {10, 20, 300}, 33, -45, 6);
  known.width = 1024;
  known.height = 683;
  known.fx = known.fy = 800;
  known.cx = 530.25;
  known.cy = 330.5;
  std::string text = "name, C, UL, UR, LR, LL\n" + known.name + ", " + F(known.center.x) + ", " +
                     F(known.center.y) + ", " + F(known.center.z);
  const double w = known.width, h = known.height, dist[4] = {100, 250, 37, 1000};
  const std::array<double, 2> corners[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};  // clockwise from UL
  for (int k = 0; k < 4; ++k) {
    const Vec3d p = known.center + known.RayDirection(corners[k][0], corners[k][1]) * dist[k];
    text += ", " + F(p.x) + ", " + F(p.y) + ", " + F(p.z);
  }
  const PoseSet set = ParseAnchorPoses(text + "\n", "views.txt", 1024);
  ASSERT_EQ(set.cameras.size(), 1u);
  const Camera& got = set.cameras[0];
  EXPECT_EQ(got.width, 1024);
  EXPECT_EQ(got.height, 683);
  EXPECT_LT(MaxReprojection(got, known, PointsSeenBy(known)), kPx);
  // The corner rays project exactly onto the image corners.
  for (int k = 0; k < 4; ++k) {
    const auto q = got.Project(known.center + known.RayDirection(corners[k][0], corners[k][1]));
    EXPECT_NEAR((*q)[0], corners[k][0], kPx);
    EXPECT_NEAR((*q)[1], corners[k][1], kPx);
  }
}

// ---- errors ------------------------------------------------------------------------------

TEST(PoseErrors, MalformedFilesNameTheLineAndTheField) {
  const std::string header = "name,x,y,z,omega,phi,kappa,focal_px,width,height\n";
  struct Case {
    std::function<void()> read;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {[&] {
         ParseCsvPoses(header + "a,1,2,3,0,0,0,100,64,48\nb,1,2,3,zero,0,0,100,64,48\n", "p.csv");
       },
       {"p.csv:3", "omega", "'zero' is not a number"}},
      {[&] { ParseCsvPoses(header + "a,1,2,3,0,0,0,100,64\n", "p.csv"); },
       {"p.csv:2", "row", "9 fields", "expected 10"}},
      {[&] { ParseCsvPoses("name,x,y,z,omega,phi,focal_px,width,height\n", "p.csv"); },
       {"p.csv:1", "header", "missing column 'kappa'"}},
      {[&] { ParseCsvPoses(header + "a,1,2,3,0,0,0,-5,64,48\n", "p.csv"); },
       {"p.csv:2", "focal_px", "must be positive"}},
      {[&] {
         ParseCsvPoses(header + "a,1,2,3,0,0,0,100,64,48\na,1,2,3,0,0,0,100,64,48\n", "p.csv");
       },
       {"p.csv", "'a' appears twice"}},
      {[&] {
         ParseColmapPoses("1 PINHOLE 640 480 500 500 320\n", "cameras.txt", "", "images.txt");
       },
       {"cameras.txt:1", "PARAMS", "PINHOLE takes 4 parameters"}},
      {[&] {
         ParseColmapPoses("1 PINHOLE 640 480 500 500 320 240\n", "cameras.txt",
                          "# c\n1 1 0 0 0 0 0 0 2 a.jpg\n\n", "images.txt");
       },
       {"images.txt:2", "CAMERA_ID", "2 is not in cameras.txt"}},
      {[&] {
         ParseColmapPoses("1 PINHOLE 640 480 500 500 320 240\n", "cameras.txt",
                          "1 1 0 0 x 0 0 0 1 a.jpg\n\n", "images.txt");
       },
       {"images.txt:1", "QZ", "'x' is not a number"}},
      {[&] {
         ParseColmapPoses("1 PINHOLE 640 480 500 500 320 240\n", "cameras.txt",
                          "1 1 0 0 0 0 0 0 1 a.jpg\n\n2 1 0 0 0 0 0 1 1 a.jpg\n\n", "images.txt");
       },
       {"images.txt", "'a.jpg' appears twice"}},
      {[&] { ParseMetashapePoses("<document><chunk>\n<cameras>\n<camera", "m.xml"); },
       {"m.xml:3", "XML"}},
      {[&] {
         ParseMetashapePoses(
             "<document><chunk><sensors><sensor id=\"0\"><resolution width=\"10\" "
             "height=\"10\"/><calibration><f>5</f></calibration></sensor></sensors>\n"
             "<cameras>\n<camera id=\"0\" sensor_id=\"0\" label=\"a\">\n"
             "<transform>1 0 0 0 0 1 0 0 0 0 1</transform></camera></cameras>"
             "</chunk></document>",
             "m.xml");
       },
       {"m.xml:4", "transform", "11 numbers; expected 16"}},
      {[&] {
         ParseBundlerPoses("# Bundle file v0.3\n1 0\n100 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0\n", "b.out",
                           "a.jpg\n", "list.txt", {});
       },
       {"b.out:7", "camera 0 t", "2 numbers; expected 3"}},
      {[&] { ParseBundlerPoses("# Bundle file v0.3\n2 0\n", "b.out", "a.jpg\n", "list.txt", {}); },
       {"list.txt", "1 image lines for 2 cameras"}},
      {[&] { ParseAnchorPoses("header\nv1, 0, 0, 0, 1, 1, 1\n", "a.txt"); },
       {"a.txt:2", "row", "7 fields; expected 16"}},
      {[&] { ParseAnchorPoses("header\nv1,0,0,0,-1,1,-1,1,1,-1,1,-1,-1,-1,-1,x\n", "a.txt"); },
       {"a.txt:2", "LLz", "'x' is not a number"}},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf(c.read);
    ASSERT_FALSE(e.empty()) << c.mentions[0];
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    for (const std::string& m : c.mentions)
      EXPECT_NE(e.find(m), std::string::npos) << e << " / " << m;
  }
}

// A global C++ locale with a decimal comma must not change what is read.
struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
};

TEST(PoseParsing, IndependentOfTheGlobalLocale) {
  const std::string csv =
      "name,x,y,z,omega,phi,kappa,focal_px,width,height\nq,1.5,2.25,3e2,0.5,0,0,1000.5,64,48\n";
  const PoseSet before = ParseCsvPoses(csv, "p.csv");
  const std::locale old =
      std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  const PoseSet after = ParseCsvPoses(csv, "p.csv");
  const std::string err = ErrorOf([] {
    ParseColmapPoses("1 PINHOLE 640 480 500,5 500 320 240\n", "cameras.txt", "", "images.txt");
  });
  std::locale::global(old);
  EXPECT_EQ(after.cameras[0].center.x, 1.5);
  EXPECT_EQ(after.cameras[0].center.z, 300);
  EXPECT_EQ(after.cameras[0].fx, before.cameras[0].fx);
  EXPECT_NE(err.find("'500,5' is not a number"), std::string::npos) << err;
}

TEST(PoseSpec, GeneratedSpecsAreNotPoseFiles) {
  EXPECT_FALSE(IsPoseSpec("hemisphere:642"));
  EXPECT_FALSE(IsPoseSpec("cube:12"));
  EXPECT_TRUE(IsPoseSpec("csv:anything"));
  EXPECT_TRUE(IsPoseSpec("poses.csv"));
  EXPECT_TRUE(IsPoseSpec("flight/bundle.out"));
}

// A format without a file: a FieldError of the view spec, naming no command-line flag.
TEST(PoseSpec, AFormatWithoutAFileIsAFieldErrorOfTheViewSpec) {
  try {
    ReadPoses("csv:");
    ADD_FAILURE() << "csv: did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "view_spec");
    EXPECT_EQ(e.value(), "csv:");
    EXPECT_EQ(std::string(e.what()), "view_spec csv:: missing file name after the format");
  }
}

}  // namespace
}  // namespace terrainfo
