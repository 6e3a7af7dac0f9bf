// Writes samples/helicopter_survey/: a SYNTHETIC oblique helicopter survey over the sample DEM
// (samples/README.md). Three flight lines run parallel to the Pine Mountain front (azimuth 55°)
// north-west of the DEM's centre line (2, 4 and 6 km from it), each at its own height above the
// ground and camera tilt, with the camera looking across the line to the north-west (azimuth
// 325°, away from the centre line), oblique photos at a stand-off. The same 60
// photos are written as
//   poses.csv             generic CSV, WGS84 lat/lon/ellipsoidal h, yaw/pitch/roll (NED), mm focal
//   colmap/*.txt          COLMAP text model (cameras.txt, images.txt, points3D.txt), in the
//                         terrain's local east-north-up frame (the frame `terrainfo` meshes the DEM
//                         in)
//   metashape.xml         Metashape cameras XML, georeferenced chunk (chunk transform to ECEF)
// Usage: terrainfo_make_survey DEM OUT_DIR
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "src/core/rotation.h"
#include "src/core/text.h"
#include "terrain/dem.h"
#include "viewsets/georef.h"
#include "viewsets/orientation.h"
#include "viewsets/raycast.h"

namespace {

using namespace terrainfo;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Line {
  double offset_m;   // across the line, along azimuth 145° (negative: north-west of the centre)
  double height_m;   // above the ground under the camera
  double pitch_deg;  // camera tilt (negative = down)
};

constexpr Line kLines[] = {{-2000, 600, -12}, {-4000, 900, -18}, {-6000, 1200, -24}};
constexpr int kStations = 20;
constexpr double kStepM = 1200;
constexpr int kWidth = 6000, kHeight = 4000;
constexpr double kFocalMm = 35, kSensorWidthMm = 36;

std::string F(double v) { return FormatDouble(v); }

// YPR of a cam_from_world in local ENU (inverse of CamFromWorldYprNed).
std::array<double, 3> ToYpr(const Mat3& cam_from_enu) {
  constexpr Mat3 cam_from_body{0, 1, 0, 0, 0, 1, 1, 0, 0};
  constexpr Mat3 ned_from_enu{0, 1, 0, 1, 0, 0, 0, 0, -1};
  const Mat3 n = Multiply(Multiply(ned_from_enu, Transpose(cam_from_enu)), cam_from_body);
  return {std::atan2(n[3], n[0]) * kDeg, std::asin(-n[6]) * kDeg, std::atan2(n[7], n[8]) * kDeg};
}

// Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd).
std::array<double, 4> Quaternion(const Mat3& r) {
  const double t = r[0] + r[4] + r[8];
  if (t > 0) {
    const double s = 2 * std::sqrt(1 + t);
    return {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
  }
  if (r[0] > r[4] && r[0] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[0] - r[4] - r[8]);
    return {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
  }
  if (r[4] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[4] - r[0] - r[8]);
    return {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
  }
  const double s = 2 * std::sqrt(1 + r[8] - r[0] - r[4]);
  return {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
}

std::vector<Camera> PlanSurvey(const Mesh& mesh) {
  const RayCaster caster(mesh);
  const double along = 55 / kDeg, across = 145 / kDeg;  // azimuths, clockwise from north
  const Vec3d dir{std::sin(along), std::cos(along), 0}, perp{std::sin(across), std::cos(across), 0};
  const double f_px = kFocalMm * kWidth / kSensorWidthMm;
  std::vector<Camera> cams;
  for (size_t l = 0; l < std::size(kLines); ++l) {
    for (int s = 0; s < kStations; ++s) {
      const Vec3d xy = dir * ((s - 0.5 * (kStations - 1)) * kStepM) + perp * kLines[l].offset_m;
      const auto ground = caster.Cast(xy + Vec3d{0, 0, 10000}, {0, 0, -1});
      const double z = (ground ? 10000 - ground->t : 0) + kLines[l].height_m;
      Camera c;
      char name[32];
      std::snprintf(name, sizeof name, "L%zu_%03d.JPG", l + 1, s + 1);
      c.name = name;
      c.center = xy + Vec3d{0, 0, z};
      c.cam_from_world = CamFromWorldYprNed(325, kLines[l].pitch_deg, 0);  // mesh ENU frame
      c.width = kWidth;
      c.height = kHeight;
      c.fx = c.fy = f_px;
      c.cx = 0.5 * kWidth;
      c.cy = 0.5 * kHeight;
      cams.push_back(c);
    }
  }
  return cams;
}

void Write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::string Csv(const std::vector<Camera>& cams, const Frame& frame) {
  std::string s =
      "# SYNTHETIC helicopter survey over samples/jacksboro_fault_dem.tif "
      "(samples/make_survey.cpp); WGS84 lat/lon, height in the DEM's vertical datum\n"
      "name,lat,lon,h,yaw,pitch,roll,focal_mm,sensor_width_mm,width,height\n";
  const Mat3 mesh_from_ecef = EnuFromEcef(frame.enu_lat0_deg, frame.enu_lon0_deg);
  for (const Camera& c : cams) {
    const Vec3d g = MeshToGis(frame, c.center);  // lon, lat, h
    const Mat3 cam_local =
        Multiply(Multiply(c.cam_from_world, mesh_from_ecef), Transpose(EnuFromEcef(g.y, g.x)));
    const auto ypr = ToYpr(cam_local);
    s += c.name + "," + F(g.y) + "," + F(g.x) + "," + F(g.z) + "," + F(ypr[0]) + "," + F(ypr[1]) +
         "," + F(ypr[2]) + "," + F(kFocalMm) + "," + F(kSensorWidthMm) + "," +
         std::to_string(c.width) + "," + std::to_string(c.height) + "\n";
  }
  return s;
}

void WriteColmap(const std::filesystem::path& dir, const std::vector<Camera>& cams) {
  std::filesystem::create_directories(dir);
  const Camera& c0 = cams.front();
  Write(dir / "cameras.txt",
        "# Camera list with one line of data per camera:\n"
        "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n# Number of cameras: 1\n"
        "1 PINHOLE " +
            std::to_string(c0.width) + " " + std::to_string(c0.height) + " " + F(c0.fx) + " " +
            F(c0.fy) + " " + F(c0.cx) + " " + F(c0.cy) + "\n");
  std::string s =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n# Number of images: " +
      std::to_string(cams.size()) + ", mean observations per image: 0\n";
  for (size_t i = 0; i < cams.size(); ++i) {
    const Camera& c = cams[i];
    const auto q = Quaternion(c.cam_from_world);
    const Vec3d t = Apply(c.cam_from_world, c.center) * -1.0;
    s += std::to_string(i + 1) + " " + F(q[0]) + " " + F(q[1]) + " " + F(q[2]) + " " + F(q[3]) +
         " " + F(t.x) + " " + F(t.y) + " " + F(t.z) + " 1 " + c.name + "\n\n";
  }
  Write(dir / "images.txt", s);
  Write(dir / "points3D.txt",
        "# 3D point list with one line of data per point:\n"
        "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, "
        "POINT2D_IDX)\n# Number of points: 0, mean track length: 0\n");
}

// Georeferenced chunk: chunk coordinates = the terrain's ENU frame, chunk transform to ECEF.
std::string Metashape(const std::vector<Camera>& cams, const Frame& frame) {
  const Mat3 ecef_from_enu = Transpose(EnuFromEcef(frame.enu_lat0_deg, frame.enu_lon0_deg));
  const Vec3d x0 = GeodeticToEcef(frame.enu_lat0_deg, frame.enu_lon0_deg, frame.enu_h0_m);
  const Camera& c0 = cams.front();
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- SYNTHETIC helicopter survey over samples/jacksboro_fault_dem.tif "
      "(samples/make_survey.cpp) -->\n"
      "<document version=\"1.5.0\">\n  <chunk label=\"Synthetic survey\" enabled=\"true\">\n"
      "    <sensors next_id=\"1\">\n      <sensor id=\"0\" label=\"35 mm\" type=\"frame\">\n"
      "        <resolution width=\"" +
      std::to_string(c0.width) + "\" height=\"" + std::to_string(c0.height) +
      "\"/>\n"
      "        <property name=\"pixel_width\" value=\"" +
      F(kSensorWidthMm / kWidth) +
      "\"/>\n"
      "        <property name=\"pixel_height\" value=\"" +
      F(kSensorWidthMm / kWidth) +
      "\"/>\n"
      "        <property name=\"focal_length\" value=\"" +
      F(kFocalMm) +
      "\"/>\n"
      "        <calibration type=\"frame\" class=\"adjusted\">\n"
      "          <resolution width=\"" +
      std::to_string(c0.width) + "\" height=\"" + std::to_string(c0.height) +
      "\"/>\n          <f>" + F(c0.fx) +
      "</f>\n"
      "          <cx>0</cx>\n          <cy>0</cy>\n        </calibration>\n      </sensor>\n"
      "    </sensors>\n    <cameras next_id=\"" +
      std::to_string(cams.size()) + "\" next_group_id=\"0\">\n";
  for (size_t i = 0; i < cams.size(); ++i) {
    const Camera& c = cams[i];
    const Mat3 chunk_from_cam = Transpose(c.cam_from_world);  // chunk = ENU frame
    std::string m;
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) m += F(chunk_from_cam[3 * r + k]) + " ";
      m += F(r == 0 ? c.center.x : r == 1 ? c.center.y : c.center.z) + " ";
    }
    s += "      <camera id=\"" + std::to_string(i) + "\" sensor_id=\"0\" label=\"" + c.name +
         "\">\n        <transform>" + m + "0 0 0 1</transform>\n      </camera>\n";
  }
  std::string rot;
  for (double v : ecef_from_enu) rot += F(v) + " ";
  rot.pop_back();
  s += "    </cameras>\n"
       "    <reference>GEOGCS[\"WGS 84\",DATUM[\"World Geodetic System 1984\",SPHEROID[\"WGS 84\","
       "6378137,298.257223563]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]"
       "</reference>\n    <transform>\n      <rotation locked=\"false\">" +
       rot + "</rotation>\n      <translation locked=\"false\">" + F(x0.x) + " " + F(x0.y) + " " +
       F(x0.z) +
       "</translation>\n      <scale locked=\"true\">1</scale>\n    </transform>\n"
       "  </chunk>\n</document>\n";
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DEM OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    const DemResult dem = ImportDem(argv[1]);
    const Frame& frame = dem.mesh.frame;
    if (!frame.local_enu) throw std::runtime_error("expected a geographic DEM (local ENU frame)");
    const std::vector<Camera> cams = PlanSurvey(dem.mesh);
    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    Write(out / "poses.csv", Csv(cams, frame));
    WriteColmap(out / "colmap", cams);
    Write(out / "metashape.xml", Metashape(cams, frame));
    std::fprintf(stderr, "%zu synthetic photos written to %s\n", cams.size(), argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
