// Tests for the pose formats that users' tools write as they are (issue 24): CSV as spreadsheets
// save it (byte-order mark, RFC 4180 quoting, ';', decimal commas refused), COLMAP's binary model,
// OpenSfM / OpenDroneMap reconstruction.json, and project folders given as --views DIR.
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/core/rotation.h"
#include "src/core/text.h"
#include "tests/test_util.h"
#include "viewsets/georef.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectMentions(const std::string& error, const std::vector<std::string>& mentions) {
  ASSERT_FALSE(error.empty()) << mentions[0];
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  for (const std::string& m : mentions) EXPECT_NE(error.find(m), std::string::npos) << error;
}

void WriteFile(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

// Every field of two cameras, bit for bit.
void ExpectSameCamera(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.center.x, b.center.x) << a.name;
  EXPECT_EQ(a.center.y, b.center.y) << a.name;
  EXPECT_EQ(a.center.z, b.center.z) << a.name;
  for (int i = 0; i < 9; ++i) EXPECT_EQ(a.cam_from_world[i], b.cam_from_world[i]) << a.name;
  EXPECT_EQ(a.fx, b.fx) << a.name;
  EXPECT_EQ(a.fy, b.fy) << a.name;
  EXPECT_EQ(a.cx, b.cx) << a.name;
  EXPECT_EQ(a.cy, b.cy) << a.name;
  EXPECT_EQ(a.width, b.width) << a.name;
  EXPECT_EQ(a.height, b.height) << a.name;
  EXPECT_EQ(a.distortion.k1, b.distortion.k1) << a.name;
  EXPECT_EQ(a.distortion.k2, b.distortion.k2) << a.name;
  EXPECT_EQ(a.distortion.k3, b.distortion.k3) << a.name;
  EXPECT_EQ(a.distortion.p1, b.distortion.p1) << a.name;
  EXPECT_EQ(a.distortion.p2, b.distortion.p2) << a.name;
}

// The same cameras in the same order, or (by_name) in any order.
void ExpectSameSet(const PoseSet& a, const PoseSet& b, bool by_name = false) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.frame.kind, b.frame.kind);
  EXPECT_EQ(a.frame.crs, b.frame.crs);
  std::vector<Camera> ca = a.cameras, cb = b.cameras;
  if (by_name) {
    const auto name_order = [](const Camera& x, const Camera& y) { return x.name < y.name; };
    std::sort(ca.begin(), ca.end(), name_order);
    std::sort(cb.begin(), cb.end(), name_order);
  }
  for (size_t i = 0; i < ca.size(); ++i) ExpectSameCamera(ca[i], cb[i]);
}

// ---- CSV as spreadsheets save it ----------------------------------------------------------------

const char* kPlainCsv =
    "# crs: EPSG:32617\n"
    "name,x,y,z,omega,phi,kappa,focal_px,width,height\n"
    "IMG_1.JPG,500100.5,4100200.25,812.5,1.5,-2.25,93.125,3650.5,5472,3648\n"
    "IMG_2.JPG,500180.75,4100210.5,813,0.5,1.75,-88.5,3650.5,5472,3648\n";

TEST(CsvSpreadsheet, ByteOrderMarkSemicolonsQuotesAndCrlfReadAsThePlainFile) {
  const PoseSet plain = ParseCsvPoses(kPlainCsv, "plain.csv");
  // As a spreadsheet in a European locale saves it (with decimal points): BOM, ';', every text
  // field quoted, numbers quoted too, CRLF line ends.
  const std::string excel =
      "\xEF\xBB\xBF# crs: EPSG:32617\r\n"
      "\"name\";\"x\";\"y\";\"z\";\"omega\";\"phi\";\"kappa\";\"focal_px\";\"width\";\"height\"\r\n"
      "\"IMG_1.JPG\";500100.5;4100200.25;812.5;1.5;-2.25;93.125;3650.5;5472;3648\r\n"
      "\"IMG_2.JPG\"; \"500180.75\" ;4100210.5;813;0.5;1.75;-88.5;3650.5;\"5472\";3648\r\n";
  const PoseSet from_excel = ParseCsvPoses(excel, "excel.csv");
  ExpectSameSet(plain, from_excel);
  EXPECT_EQ(from_excel.frame.kind, PoseFrameKind::kProjected);
  EXPECT_EQ(from_excel.frame.crs, "EPSG:32617");
}

TEST(CsvSpreadsheet, AQuotedFieldHoldsTheDelimiterAndDoubledQuotes) {
  const std::string csv =
      "name,x,y,z,omega,phi,kappa,focal_px,width,height\n"
      "\"flight 2, \"\"north\"\" strip.jpg\",1,2,3,0,0,0,100,64,48\n"
      "\"plain.jpg\",1,2,3,0,0,0,100,64,48\n";
  const PoseSet set = ParseCsvPoses(csv, "q.csv");
  ASSERT_EQ(set.cameras.size(), 2u);
  EXPECT_EQ(set.cameras[0].name, "flight 2, \"north\" strip.jpg");
  EXPECT_EQ(set.cameras[1].name, "plain.jpg");
  EXPECT_EQ(set.cameras[0].center.z, 3);
  // In a ';' file, a quoted name may hold ';'.
  const PoseSet semi = ParseCsvPoses(
      "name;x;y;z;omega;phi;kappa;focal_px;width;height\n\"a;b.jpg\";1;2;3;0;0;0;100;64;48\n",
      "s.csv");
  EXPECT_EQ(semi.cameras[0].name, "a;b.jpg");
}

TEST(CsvSpreadsheet, TheSeparatorIsTheHeadersMostFrequentOutsideQuotes) {
  // A ';' header with a free-text column whose quoted name holds commas.
  const std::string csv =
      "name;\"notes, free text, ignored\";x;y;z;omega;phi;kappa;focal_px;width;height\n"
      "a.jpg;\"one, two\";1.5;2;3;0;0;0;100;64;48\n";
  const PoseSet set = ParseCsvPoses(csv, "n.csv");
  ASSERT_EQ(set.cameras.size(), 1u);
  EXPECT_EQ(set.cameras[0].center.x, 1.5);
  // Tabs as before.
  const PoseSet tabs = ParseCsvPoses(
      "name\tx\ty\tz\tomega\tphi\tkappa\tfocal_px\twidth\theight\nt."
      "jpg\t4\t5\t6\t0\t0\t0\t100\t64\t48\n",
      "t.csv");
  EXPECT_EQ(tabs.cameras[0].center.y, 5);
}

TEST(CsvSpreadsheet, ADecimalCommaIsRefusedNamingFileLineAndColumn) {
  ExpectMentions(ErrorOf([] {
                   ParseCsvPoses(
                       "name;x;y;z;omega;phi;kappa;focal_px;width;height\n"
                       "a.jpg;1.5;2;3;0;0;0;100;64;48\n"
                       "b.jpg;123,45;2;3;0;0;0;100;64;48\n",
                       "comma.csv");
                 }),
                 {"comma.csv:3", "x (column 2)", "'123,45' has a decimal comma",
                  "expected a decimal point (123.45)"});
  // Quoted in a ',' file, the same message; and in the focal length.
  ExpectMentions(ErrorOf([] {
                   ParseCsvPoses(
                       "name,x,y,z,omega,phi,kappa,focal_px,width,height\n"
                       "a.jpg,1,2,3,0,0,0,\"3650,5\",64,48\n",
                       "q.csv");
                 }),
                 {"q.csv:2", "focal_px (column 8)", "decimal comma", "(3650.5)"});
  // Other malformed numbers keep their message.
  ExpectMentions(ErrorOf([] {
                   ParseCsvPoses(
                       "name;x;y;z;omega;phi;kappa;focal_px;width;height\n"
                       "a.jpg;1,2,3;2;3;0;0;0;100;64;48\n",
                       "m.csv");
                 }),
                 {"m.csv:2", "x", "'1,2,3' is not a number"});
}

TEST(CsvSpreadsheet, MalformedQuotesNameTheLineAndTheField) {
  const std::string header = "name,x,y,z,omega,phi,kappa,focal_px,width,height\n";
  ExpectMentions(
      ErrorOf([&] { ParseCsvPoses(header + "\"a.jpg,1,2,3,0,0,0,100,64,48\n", "u.csv"); }),
      {"u.csv:2", "field 1", "not closed"});
  ExpectMentions(
      ErrorOf([&] { ParseCsvPoses(header + "\"a\"b.jpg,1,2,3,0,0,0,100,64,48\n", "t.csv"); }),
      {"t.csv:2", "field 1", "text after the closing quote"});
}

TEST(CsvSpreadsheet, AByteOrderMarkedSemicolonFileIsDetectedAsCsv) {
  test::TempDir dir;
  const fs::path p = dir.path() / "export.csv";
  std::string text = kPlainCsv;
  for (char& c : text) c = c == ',' ? ';' : c;
  WriteFile(p, "\xEF\xBB\xBF" + text);
  const PoseSet set = ReadPoses(p.string());
  EXPECT_EQ(set.format, "csv");
  ExpectSameSet(ParseCsvPoses(kPlainCsv, "plain.csv"), set);
}

// ---- COLMAP binary ------------------------------------------------------------------------------

fs::path Fixture(const std::string& rel) {
  return fs::path(TERRAINFO_SOURCE_DIR) / "tests" / "data" / "colmap_small" / rel;
}

// The fixture tests/data/colmap_small was made with Debian's COLMAP 3.8 from a hand-written text
// model T0 (three cameras: SIMPLE_RADIAL, OPENCV, PINHOLE; three images, points and a 3-D point):
//   colmap model_converter --input_path T0 --output_path bin --output_type BIN
//   colmap model_converter --input_path bin --output_path txt --output_type TXT
// so txt/ and bin/ are the same model as COLMAP holds it, written in its two forms. COLMAP writes
// each form in its hash map's order (here images 3, 2, 1 in images.bin, 1, 2, 3 in images.txt), and
// each reader keeps its file's order.
TEST(ColmapBinary, TheFixtureReadsAsTheSameCamerasInTextAndBinary) {
  const PoseSet text = ReadPoses(Fixture("txt").string());
  const PoseSet bin = ReadPoses(Fixture("bin").string());
  ASSERT_EQ(text.cameras.size(), 3u);
  ExpectSameSet(text, bin, /*by_name=*/true);
  EXPECT_EQ(bin.source, Fixture("bin/images.bin").string());
  ASSERT_EQ(bin.cameras.size(), 3u);
  EXPECT_EQ(bin.cameras[0].name, "sub/IMG_0003.png");  // file order
  EXPECT_EQ(bin.cameras[1].name, "DSC_0002.jpg");
  EXPECT_EQ(bin.cameras[2].name, "IMG_0001.JPG");
  EXPECT_EQ(bin.cameras[1].distortion.p1, 0.0007);
  EXPECT_EQ(bin.cameras[2].distortion.k1, -0.0123456789);
  // The files themselves and the FORMAT: prefix find the same model.
  ExpectSameSet(bin, ReadPoses(Fixture("bin/cameras.bin").string()));
  ExpectSameSet(bin, ReadPoses("colmap:" + Fixture("bin/images.bin").string()));
  ExpectSameSet(text, ReadPoses("colmap:" + Fixture("txt").string()));
}

// A binary model written here, byte by byte, after COLMAP's layout (little-endian).
struct BinWriter {
  std::string bytes;
  template <typename T>
  BinWriter& Put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the test machines are little-endian (x86-64, arm64)
    bytes.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  BinWriter& Name(const std::string& s) {
    bytes += s;
    bytes += '\0';
    return *this;
  }
};

std::string CamerasBin(int32_t model_id, const std::vector<double>& params, uint64_t width = 640,
                       uint64_t count = 1) {
  BinWriter w;
  w.Put<uint64_t>(count).Put<int32_t>(1).Put<int32_t>(model_id).Put<uint64_t>(width).Put<uint64_t>(
      480);
  for (double p : params) w.Put<double>(p);
  return w.bytes;
}

std::string ImagesBin(uint64_t num_points = 2, uint64_t count = 1, int32_t camera_id = 1) {
  BinWriter w;
  w.Put<uint64_t>(count).Put<int32_t>(7);
  for (double v : {0.5, 0.5, -0.5, 0.5, 1.25, -2.5, 30.0}) w.Put<double>(v);
  w.Put<int32_t>(camera_id).Name("frame 7.jpg").Put<uint64_t>(num_points);
  for (int i = 0; i < 2; ++i) w.Put<double>(10.5 + i).Put<double>(20.25).Put<int64_t>(i - 1);
  return w.bytes;
}

TEST(ColmapBinary, AWrittenModelEqualsItsTextForm) {
  const PoseSet bin =
      ParseColmapBinaryPoses(CamerasBin(4, {500, 501, 320, 240, -0.1, 0.01, 1e-3, -2e-3}),
                             "cameras.bin", ImagesBin(), "images.bin");
  const PoseSet text = ParseColmapPoses(
      "1 OPENCV 640 480 500 501 320 240 -0.1 0.01 0.001 -0.002\n", "cameras.txt",
      "7 0.5 0.5 -0.5 0.5 1.25 -2.5 30 1 frame 7.jpg\n10.5 20.25 -1 11.5 20.25 0\n", "images.txt");
  ExpectSameSet(text, bin);
  EXPECT_EQ(bin.cameras[0].name, "frame 7.jpg");
}

TEST(ColmapBinary, MalformedFilesAreRefusedWithTheTextReadersMessages) {
  const std::string good_cams = CamerasBin(1, {500, 500, 320, 240});
  // Every truncation of either file is an error naming the file, never a crash.
  for (size_t n = 0; n < good_cams.size(); ++n) {
    ExpectMentions(ErrorOf([&] {
                     ParseColmapBinaryPoses(good_cams.substr(0, n), "c.bin", ImagesBin(), "i.bin");
                   }),
                   {"c.bin"});
  }
  const std::string good_images = ImagesBin();
  for (size_t n = 0; n < good_images.size(); ++n) {
    ExpectMentions(ErrorOf([&] {
                     ParseColmapBinaryPoses(good_cams, "c.bin", good_images.substr(0, n), "i.bin");
                   }),
                   {"i.bin"});
  }
  // Counts beyond the file size are refused before anything is allocated.
  ExpectMentions(ErrorOf([&] {
                   ParseColmapBinaryPoses(CamerasBin(1, {500, 500, 320, 240}, 640, 1ULL << 60),
                                          "c.bin", ImagesBin(), "i.bin");
                 }),
                 {"c.bin", "num_cameras", "do not fit"});
  ExpectMentions(
      ErrorOf([&] { ParseColmapBinaryPoses(good_cams, "c.bin", ImagesBin(~0ULL), "i.bin"); }),
      {"i.bin", "image 1: num_points2D", "do not fit"});
  ExpectMentions(ErrorOf([&] {
                   ParseColmapBinaryPoses(good_cams, "c.bin", ImagesBin(2, 1ULL << 40), "i.bin");
                 }),
                 {"i.bin", "num_images", "do not fit"});
  // The models the text reader refuses, with its messages.
  ExpectMentions(
      ErrorOf([&] { ParseColmapBinaryPoses(CamerasBin(99, {}), "c.bin", ImagesBin(), "i.bin"); }),
      {"c.bin", "camera 1: model_id", "unknown camera model 99"});
  const std::string equirect_text = ErrorOf(
      [] { ParseColmapPoses("1 EQUIRECTANGULAR 640 480 640 480\n", "c.txt", "", "i.txt"); });
  const std::string equirect_bin = ErrorOf([&] {
    ParseColmapBinaryPoses(CamerasBin(17, {640, 480}), "c.bin", ImagesBin(), "i.bin");
  });
  ExpectMentions(equirect_bin,
                 {"c.bin", "camera 1: MODEL", "EQUIRECTANGULAR is not a perspective"});
  EXPECT_EQ(equirect_text.substr(equirect_text.find("EQUIRECTANGULAR")),
            equirect_bin.substr(equirect_bin.find("EQUIRECTANGULAR")));
  ExpectMentions(
      ErrorOf([&] {
        ParseColmapBinaryPoses(CamerasBin(1, {-5, 500, 320, 240}), "c.bin", ImagesBin(), "i.bin");
      }),
      {"c.bin", "camera 1: PARAMS[0]", "focal length must be positive"});
  ExpectMentions(
      ErrorOf([&] { ParseColmapBinaryPoses(good_cams, "c.bin", ImagesBin(2, 1, 3), "i.bin"); }),
      {"i.bin", "image 1: CAMERA_ID", "3 is not in c.bin"});
  ExpectMentions(
      ErrorOf([&] { ParseColmapBinaryPoses(good_cams + "x", "c.bin", ImagesBin(), "i.bin"); }),
      {"c.bin", "1 bytes after the last of 1 cameras"});
  ExpectMentions(ErrorOf([&] {
                   ParseColmapBinaryPoses(CamerasBin(1, {500, 500, 320, 240}, 0), "c.bin",
                                          ImagesBin(), "i.bin");
                 }),
                 {"c.bin", "camera 1: width", "out of range"});
}

// ---- project folders ----------------------------------------------------------------------------

TEST(PoseFolders, ColmapProjectsOdmProjectsAndOpenSfmFoldersAreRecognised) {
  test::TempDir dir;
  // A COLMAP project: the model in sparse/0 (binary, as COLMAP leaves it).
  const fs::path project = dir.path() / "colmap_project";
  fs::create_directories(project / "sparse" / "0");
  fs::create_directories(project / "images");
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) {
    fs::copy_file(Fixture(std::string("bin/") + f), project / "sparse" / "0" / f);
  }
  const PoseSet from_project = ReadPoses(project.string());
  ExpectSameSet(ReadPoses(Fixture("bin").string()), from_project);
  ExpectSameSet(from_project, ReadPoses("colmap:" + project.string()));
  EXPECT_TRUE(IsPoseSpec(project.string()));

  const std::string recon =
      R"([{"cameras": {"c": {"projection_type": "perspective", "width": 640, "height": 480,
           "focal": 0.9}},
          "shots": {"a.jpg": {"camera": "c", "rotation": [0.1, 0.2, 0.3],
                              "translation": [1, 2, 3]}}}])";
  WriteFile(dir.path() / "odm" / "opensfm" / "reconstruction.json", recon);
  WriteFile(dir.path() / "osfm" / "reconstruction.json", recon);
  const PoseSet odm = ReadPoses((dir.path() / "odm").string());
  const PoseSet osfm = ReadPoses((dir.path() / "osfm").string());
  EXPECT_EQ(odm.format, "opensfm");
  EXPECT_EQ(odm.source, (dir.path() / "odm" / "opensfm" / "reconstruction.json").string());
  ExpectSameSet(odm, osfm);
  ExpectSameSet(odm, ReadPoses("opensfm:" + (dir.path() / "osfm").string()));
  ExpectSameSet(odm, ReadPoses((dir.path() / "osfm" / "reconstruction.json").string()));

  fs::create_directories(dir.path() / "empty" / "sparse");
  ExpectMentions(ErrorOf([&] { ReadPoses((dir.path() / "empty").string()); }),
                 {(dir.path() / "empty").string(), "no camera poses found", "cameras.bin",
                  "sparse/0", "reconstruction.json", "opensfm/reconstruction.json"});
}

// ---- OpenSfM / OpenDroneMap ---------------------------------------------------------------------

// Angle-axis of a rotation matrix (the inverse of Rodrigues' formula; 0 < angle < pi).
Vec3d AngleAxisOf(const Mat3& r) {
  const double angle = std::acos(std::clamp((r[0] + r[4] + r[8] - 1) / 2, -1.0, 1.0));
  const Vec3d axis = Vec3d{r[7] - r[5], r[2] - r[6], r[3] - r[1]} * (1 / (2 * std::sin(angle)));
  return axis * angle;
}

std::string J(double v) { return FormatDouble(v); }
std::string J(const Vec3d& v) { return "[" + J(v.x) + ", " + J(v.y) + ", " + J(v.z) + "]"; }

struct Shot {
  std::string name, camera;
  Vec3d center_enu, target_enu;  // the camera looks at the target, image top towards +up / north
};

const double kLat = 46.8423, kLon = 7.1571, kAlt = 612.5;  // reference_lla

// The shots' world→camera rotations in ENU, built from where they look (LookAtCamera), not from
// anything the reader computes.
Mat3 ShotRotation(const Shot& s) {
  return LookAtCamera(s.name, s.center_enu, s.target_enu, {0, 1, 0.3}, 50, 100, 100).cam_from_world;
}

std::string Reconstruction(const std::vector<Shot>& shots, bool with_reference) {
  std::string j = R"([{"cameras": {
      "v2 sony dsc-rx100 4000 3000 perspective 0.85": {"projection_type": "perspective",
          "width": 4000, "height": 3000, "focal": 0.85, "k1": -0.021, "k2": 0.0045},
      "v2 dji fc6310 5472 3648 brown 0.7": {"projection_type": "brown", "width": 5472,
          "height": 3648, "focal_x": 0.7, "focal_y": 0.7012, "c_x": 0.0125, "c_y": -0.0075,
          "k1": -0.1, "k2": 0.02, "k3": -0.003, "p1": 0.0011, "p2": -0.0007}},
    "shots": {)";
  for (size_t i = 0; i < shots.size(); ++i) {
    const Mat3 r = ShotRotation(shots[i]);
    const Vec3d t = Apply(r, shots[i].center_enu) * -1.0;
    j += (i ? ",\n" : "\n") + std::string("\"") + shots[i].name + "\": {\"camera\": \"" +
         shots[i].camera + "\", \"rotation\": " + J(AngleAxisOf(r)) + ", \"translation\": " + J(t) +
         R"(, "capture_time": 1.6e9, "gps_dop": 5.0, "orientation": 1})";
  }
  j += "},\n \"points\": {\"1\": {\"color\": [1, 2, 3], \"coordinates\": [0, 0, 0]}}";
  if (with_reference) {
    j += ", \"reference_lla\": {\"latitude\": " + J(kLat) + ", \"longitude\": " + J(kLon) +
         ", \"altitude\": " + J(kAlt) + "}";
  }
  return j + "}, {\"cameras\": {}, \"shots\": {}}]";
}

const std::vector<Shot> kShots = {
    {"DJI_0001.JPG", "v2 dji fc6310 5472 3648 brown 0.7", {-120, 40, 95}, {10, 60, 0}},
    {"DJI_0002.JPG", "v2 dji fc6310 5472 3648 brown 0.7", {-60, 45, 96}, {-40, -70, 5}},
    {"R0001.jpg", "v2 sony dsc-rx100 4000 3000 perspective 0.85", {30, -80, 150}, {60, 20, -10}},
};

TEST(OpenSfmPoses, TopocentricShotsBecomeGeocentricCamerasAtTheirTrueCentresAndDirections) {
  const PoseSet set = ParseOpenSfmPoses(Reconstruction(kShots, true), "reconstruction.json");
  EXPECT_EQ(set.format, "opensfm");
  EXPECT_EQ(set.frame.kind, PoseFrameKind::kGeocentric);
  ASSERT_EQ(set.cameras.size(), 3u);
  ASSERT_EQ(set.notes.size(), 1u);  // the second (empty) reconstruction
  EXPECT_NE(set.notes[0].find("1 further reconstruction"), std::string::npos) << set.notes[0];
  // The expected ECEF positions from GeographicLib's own topocentric frame.
  const GeographicLib::LocalCartesian enu(kLat, kLon, kAlt, GeographicLib::Geocentric::WGS84());
  const auto ecef = [&](const Vec3d& p) {
    double lat, lon, h;
    enu.Reverse(p.x, p.y, p.z, lat, lon, h);
    Vec3d out;
    GeographicLib::Geocentric::WGS84().Forward(lat, lon, h, out.x, out.y, out.z);
    return out;
  };
  for (size_t i = 0; i < kShots.size(); ++i) {
    const Camera& c = set.cameras[i];
    EXPECT_EQ(c.name, kShots[i].name);  // file order
    const Vec3d want = ecef(kShots[i].center_enu);
    EXPECT_LT((c.center - want).Norm(), 1e-6) << c.name;
    const Vec3d dir = (ecef(kShots[i].target_enu) - want).Normalized();
    EXPECT_LT((c.Forward() - dir).Norm(), 1e-9) << c.name;
    // The image's right-hand direction too (so the roll about the axis is right).
    const Vec3d right_enu = Row(ShotRotation(kShots[i]), 0);
    const Vec3d right = (ecef(kShots[i].center_enu + right_enu * 100.0) - want) * 0.01;
    EXPECT_LT((Row(c.cam_from_world, 0) - right).Norm(), 1e-9) << c.name;
  }
  // Intrinsics: OpenSfM's normalised focal lengths and principal-point offsets times max(w, h).
  const Camera& brown = set.cameras[0];
  EXPECT_EQ(brown.width, 5472);
  EXPECT_EQ(brown.height, 3648);
  EXPECT_NEAR(brown.fx, 0.7 * 5472, 1e-9);
  EXPECT_NEAR(brown.fy, 0.7012 * 5472, 1e-9);
  EXPECT_NEAR(brown.cx, 2736 + 0.0125 * 5472, 1e-9);
  EXPECT_NEAR(brown.cy, 1824 - 0.0075 * 5472, 1e-9);
  EXPECT_EQ(brown.distortion.k3, -0.003);
  EXPECT_EQ(brown.distortion.p1, 0.0011);
  EXPECT_EQ(brown.distortion.p2, -0.0007);
  const Camera& persp = set.cameras[2];
  EXPECT_NEAR(persp.fx, 3400, 1e-9);
  EXPECT_NEAR(persp.fy, 3400, 1e-9);
  EXPECT_EQ(persp.cx, 2000);
  EXPECT_EQ(persp.cy, 1500);
  EXPECT_EQ(persp.distortion.k1, -0.021);
  EXPECT_EQ(persp.distortion.k2, 0.0045);
}

TEST(OpenSfmPoses, IntoALocalEnuTerrainThroughTheGeoreferencing) {
  const PoseSet set = ParseOpenSfmPoses(Reconstruction(kShots, true), "reconstruction.json");
  // A terrain whose ENU frame is 2 km east and 1 km south of the reference, 40 m lower.
  Frame frame;
  frame.local_enu = true;
  const GeographicLib::LocalCartesian ref(kLat, kLon, kAlt, GeographicLib::Geocentric::WGS84());
  double lat0, lon0, h0;
  ref.Reverse(2000, -1000, -40, lat0, lon0, h0);
  frame.enu_lat0_deg = lat0;
  frame.enu_lon0_deg = lon0;
  frame.enu_h0_m = h0;
  const GeorefResult geo = PosesToMeshFrame(set, frame, {});
  const GeographicLib::LocalCartesian terrain(lat0, lon0, h0, GeographicLib::Geocentric::WGS84());
  const auto to_terrain = [&](const Vec3d& p) {
    double lat, lon, h;
    ref.Reverse(p.x, p.y, p.z, lat, lon, h);
    Vec3d out;
    terrain.Forward(lat, lon, h, out.x, out.y, out.z);
    return out;
  };
  ASSERT_EQ(geo.cameras.size(), 3u);
  for (size_t i = 0; i < kShots.size(); ++i) {
    const Vec3d want = to_terrain(kShots[i].center_enu);
    EXPECT_LT((geo.cameras[i].center - want).Norm(), 1e-6) << i;
    const Vec3d dir = (to_terrain(kShots[i].target_enu) - want).Normalized();
    EXPECT_LT((geo.cameras[i].Forward() - dir).Norm(), 1e-9) << i;
  }
  // The terrain at the reference itself: the shots' own ENU coordinates.
  Frame same;
  same.local_enu = true;
  same.enu_lat0_deg = kLat;
  same.enu_lon0_deg = kLon;
  same.enu_h0_m = kAlt;
  const GeorefResult at_ref = PosesToMeshFrame(set, same, {});
  for (size_t i = 0; i < kShots.size(); ++i) {
    EXPECT_LT((at_ref.cameras[i].center - kShots[i].center_enu).Norm(), 1e-6) << i;
  }
}

TEST(OpenSfmPoses, WithoutAReferenceTheShotsAreLocalAndOdmsReferenceFileIsUsed) {
  const PoseSet local = ParseOpenSfmPoses(Reconstruction(kShots, false), "r.json");
  EXPECT_EQ(local.frame.kind, PoseFrameKind::kLocal);
  for (size_t i = 0; i < kShots.size(); ++i) {
    EXPECT_LT((local.cameras[i].center - kShots[i].center_enu).Norm(), 1e-9) << i;
    const Vec3d dir = (kShots[i].target_enu - kShots[i].center_enu).Normalized();
    EXPECT_LT((local.cameras[i].Forward() - dir).Norm(), 1e-12) << i;
  }
  // ODM: opensfm/reference_lla.json beside a reconstruction without its own reference.
  test::TempDir dir;
  WriteFile(dir.path() / "opensfm" / "reconstruction.json", Reconstruction(kShots, false));
  WriteFile(dir.path() / "opensfm" / "reference_lla.json", "{\"latitude\": " + J(kLat) +
                                                               ", \"longitude\": " + J(kLon) +
                                                               ", \"altitude\": " + J(kAlt) + "}");
  const PoseSet odm = ReadPoses(dir.path().string());
  EXPECT_EQ(odm.source, (dir.path() / "opensfm" / "reconstruction.json").string());
  const PoseSet embedded = ParseOpenSfmPoses(Reconstruction(kShots, true), "x");
  EXPECT_EQ(odm.frame.kind, PoseFrameKind::kGeocentric);
  ASSERT_EQ(odm.cameras.size(), embedded.cameras.size());
  for (size_t i = 0; i < odm.cameras.size(); ++i) {
    ExpectSameCamera(odm.cameras[i], embedded.cameras[i]);
  }
  // A georeferenced ODM project: reconstruction.topocentric.json is the topocentric model (ODM
  // replaced reconstruction.json by a copy in projected coordinates), and is the one read.
  std::vector<Shot> moved = kShots;
  for (Shot& s : moved) {
    s.center_enu = s.center_enu + Vec3d{500000, 4000000, 0};
    s.target_enu = s.target_enu + Vec3d{500000, 4000000, 0};
  }
  WriteFile(dir.path() / "opensfm" / "reconstruction.json", Reconstruction(moved, true));
  WriteFile(dir.path() / "opensfm" / "reconstruction.topocentric.json",
            Reconstruction(kShots, true));
  const PoseSet georeferenced = ReadPoses(dir.path().string());
  EXPECT_EQ(georeferenced.source,
            (dir.path() / "opensfm" / "reconstruction.topocentric.json").string());
  ASSERT_EQ(georeferenced.cameras.size(), embedded.cameras.size());
  for (size_t i = 0; i < embedded.cameras.size(); ++i) {
    ExpectSameCamera(georeferenced.cameras[i], embedded.cameras[i]);
  }
  ExpectSameSet(georeferenced, ReadPoses("opensfm:" + (dir.path() / "opensfm").string()));
}

TEST(OpenSfmPoses, MalformedReconstructionsNameTheField) {
  const auto one = [](const std::string& camera, const std::string& shot) {
    return "[{\"cameras\": {\"c\": " + camera + "}, \"shots\": {\"a.jpg\": " + shot + "}}]";
  };
  const std::string cam = R"({"projection_type": "perspective", "width": 64, "height": 48,
                              "focal": 1})";
  const std::string shot = R"({"camera": "c", "rotation": [0, 0, 0], "translation": [0, 0, 0]})";
  EXPECT_EQ(ParseOpenSfmPoses(one(cam, shot), "r.json").cameras.size(), 1u);
  ExpectMentions(ErrorOf([] { ParseOpenSfmPoses("[{\"cameras\": ", "r.json"); }),
                 {"r.json", "not valid JSON"});
  ExpectMentions(ErrorOf([] { ParseOpenSfmPoses("{}", "r.json"); }),
                 {"r.json", "not a list of reconstructions"});
  ExpectMentions(
      ErrorOf([&] {
        ParseOpenSfmPoses(
            one(R"({"projection_type": "spherical", "width": 64, "height": 32})", shot), "r.json");
      }),
      {"r.json", "cameras['c'].projection_type", "'spherical' is not a perspective camera"});
  ExpectMentions(ErrorOf([&] {
                   ParseOpenSfmPoses(one(R"({"projection_type": "perspective", "width": 64,
                                             "height": 48})",
                                         shot),
                                     "r.json");
                 }),
                 {"r.json", "cameras['c'].focal", "missing; expected a number"});
  ExpectMentions(ErrorOf([&] {
                   ParseOpenSfmPoses(one(cam, R"({"camera": "d", "rotation": [0, 0, 0],
                                                 "translation": [0, 0, 0]})"),
                                     "r.json");
                 }),
                 {"r.json", "shots['a.jpg'].camera", "'d' is not in the reconstruction's cameras"});
  ExpectMentions(ErrorOf([&] {
                   ParseOpenSfmPoses(one(cam, R"({"camera": "c", "rotation": [0, 0],
                                                 "translation": [0, 0, 0]})"),
                                     "r.json");
                 }),
                 {"r.json", "shots['a.jpg'].rotation", "list of 3 numbers"});
  const PoseSet fisheye = ParseOpenSfmPoses(
      one(R"({"projection_type": "fisheye", "width": 64, "height": 48, "focal": 1, "k1": 0.1})",
          shot),
      "r.json");
  ASSERT_EQ(fisheye.notes.size(), 1u);
  EXPECT_NE(fisheye.notes[0].find("fisheye projection rendered as a pinhole"), std::string::npos);
  EXPECT_TRUE(fisheye.cameras[0].distortion.IsZero());
}

}  // namespace
}  // namespace terrainfo
