// ImportDem: hand-computed meshes, frames, orientation and every bad-input path (docs/terrain.md).
#include "terrain/dem.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>

#include "src/core/error.h"
#include "test_config.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using test::TempDir;
using test::WriteRaster;

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kTol = 1e-3;  // 1 mm

std::array<double, 6> NorthUp(double x0, double y0, double cell) {
  return {x0, cell, 0, y0, 0, -cell};
}

Vec3d World(const Mesh& m, uint32_t v) { return m.frame.origin + m.vertices[v].ToDouble(); }

double NormalZ(const Mesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  const Vec3d a = m.vertices[tri[0]].ToDouble(), b = m.vertices[tri[1]].ToDouble(),
              c = m.vertices[tri[2]].ToDouble();
  return (b - a).Cross(c - a).z;
}

void ExpectAllCcw(const Mesh& m) {
  for (size_t t = 0; t < m.NumTriangles(); ++t) ASSERT_GT(NormalZ(m, t), 0) << "triangle " << t;
}

// Runs ImportDem expecting an InputError whose one-line message names `path` and says `phrase`;
// also checks that the failed import wrote nothing next to the input.
void ExpectInputError(const std::string& path, const std::string& phrase,
                      const DemOptions& options = {}) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const auto before = test::ListFiles(dir);
  try {
    ImportDem(path, options);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(phrase), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  EXPECT_EQ(test::ListFiles(dir), before);
}

// ---- Hand-computed meshes -------------------------------------------------------------------

// 3 x 2 cells, 10 m, UTM 33N at coordinates where float alone would lose decimetres.
class SmallUtmGrid : public ::testing::Test {
 protected:
  static constexpr double kX0 = 512345.678, kY0 = 5123456.789;
  void SetUp() override {
    path_ = dir_.File("small.tif");
    WriteRaster(path_, 3, 2, {1, 2, 3, 4, 5, 6}, NorthUp(kX0, kY0, 10), 32633);
  }
  // Corner (col, row) of the raster in CRS metres.
  static double X(int col) { return kX0 + 10.0 * col; }
  static double Y(int row) { return kY0 - 10.0 * row; }
  TempDir dir_;
  std::string path_;
};

TEST_F(SmallUtmGrid, CountsFrameAndOrigin) {
  const DemResult r = ImportDem(path_);
  EXPECT_EQ(r.mesh.NumTriangles(), 12u);
  EXPECT_EQ(r.mesh.NumVertices(), 12u);
  EXPECT_EQ(r.valid_cells, 6u);
  EXPECT_FALSE(r.geographic);
  EXPECT_FALSE(r.mesh.frame.local_enu);
  EXPECT_EQ(r.mesh.frame.crs_name, "EPSG:32633");
  EXPECT_NE(r.mesh.frame.crs_wkt.find("UTM zone 33N"), std::string::npos);
  EXPECT_EQ(r.grid.crs_wkt, r.mesh.frame.crs_wkt);
  // Origin: grid centre (col 1.5, row 1) at the minimum elevation, exactly, in double.
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.x, kX0 + 15.0);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.y, kY0 - 10.0);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.z, 1.0);
  EXPECT_EQ(r.grid.width, 3);
  EXPECT_EQ(r.grid.height, 2);
  EXPECT_EQ(r.grid.geotransform, NorthUp(kX0, kY0, 10));
}

TEST_F(SmallUtmGrid, CornerElevationsAreMeansOfSharingCells) {
  const DemResult r = ImportDem(path_);
  // Corner rows 0..2, cols 0..3: hand-computed means of the cells around each corner.
  const double expected[3][4] = {{1, 1.5, 2.5, 3}, {2.5, 3, 4, 4.5}, {4, 4.5, 5.5, 6}};
  for (uint32_t v = 0; v < r.mesh.NumVertices(); ++v) {
    const Vec3d p = World(r.mesh, v);
    const double col = (p.x - kX0) / 10.0, row = (kY0 - p.y) / 10.0;
    const int c = static_cast<int>(std::lround(col)), rr = static_cast<int>(std::lround(row));
    ASSERT_NEAR(p.x, X(c), kTol) << "vertex " << v;  // CRS coordinates back to < 1 mm
    ASSERT_NEAR(p.y, Y(rr), kTol) << "vertex " << v;
    ASSERT_TRUE(c >= 0 && c <= 3 && rr >= 0 && rr <= 2);
    EXPECT_NEAR(p.z, expected[rr][c], 1e-6) << "corner " << c << "," << rr;
  }
}

TEST_F(SmallUtmGrid, TrianglesFollowNumberingAndAreCcw) {
  const DemResult r = ImportDem(path_);
  ExpectAllCcw(r.mesh);
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(r.grid.first_triangle[k], 2u * k);
    const int c = k % 3, row = k / 3;
    const auto& t0 = r.mesh.triangles[2 * k];
    const auto& t1 = r.mesh.triangles[2 * k + 1];
    // first = (NW, SW, SE), second = (NW, SE, NE)
    const std::array<std::array<int, 2>, 3> want0{{{c, row}, {c, row + 1}, {c + 1, row + 1}}};
    const std::array<std::array<int, 2>, 3> want1{{{c, row}, {c + 1, row + 1}, {c + 1, row}}};
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(World(r.mesh, t0[i]).x, X(want0[i][0]), kTol);
      EXPECT_NEAR(World(r.mesh, t0[i]).y, Y(want0[i][1]), kTol);
      EXPECT_NEAR(World(r.mesh, t1[i]).x, X(want1[i][0]), kTol);
      EXPECT_NEAR(World(r.mesh, t1[i]).y, Y(want1[i][1]), kTol);
    }
  }
}

TEST(ImportDem, NoCrsIsTakenAsMetres) {
  TempDir dir;
  const std::string path = dir.File("nocrs.tif");
  WriteRaster(path, 2, 2, {5, 6, 7, 8}, NorthUp(100, 200, 2), 0);
  const DemResult r = ImportDem(path);
  EXPECT_EQ(r.mesh.frame.crs_name, "");
  EXPECT_EQ(r.mesh.frame.crs_wkt, "");
  EXPECT_FALSE(r.geographic);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.x, 102);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.y, 198);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.z, 5);
  EXPECT_EQ(r.mesh.NumTriangles(), 8u);
  ExpectAllCcw(r.mesh);
}

TEST(ImportDem, ZScaleMultipliesElevations) {
  TempDir dir;
  const std::string path = dir.File("feet.tif");
  WriteRaster(path, 2, 2, {10, 10, 10, 20}, NorthUp(500000, 5000000, 10), 32633);
  DemOptions options;
  options.z_scale = 0.3048;
  const DemResult r = ImportDem(path, options);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.z, 3.048);
  float top = -1;
  for (const Vec3f& v : r.mesh.vertices) top = std::max(top, v.z);
  EXPECT_NEAR(top + r.mesh.frame.origin.z, 20 * 0.3048, 1e-5);  // the SE corner: its cell only
}

// ---- Invalid cells --------------------------------------------------------------------------

TEST(ImportDem, NodataAndNaNCellsMakeNoTrianglesAndAreIgnoredInMeans) {
  TempDir dir;
  const std::string path = dir.File("holes.tif");
  const float nd = -9999;
  // 4 x 3 cells; cell 0 is nodata, cell 5 is NaN.
  WriteRaster(path, 4, 3, {nd, 2, 3, 4, 5, kNaNf, 7, 8, 9, 10, 11, 12},
              NorthUp(500000, 5000000, 10), 32633, true, nd);
  const DemResult r = ImportDem(path);
  EXPECT_TRUE(r.has_nodata);
  EXPECT_EQ(r.nodata, -9999.0);
  EXPECT_EQ(r.valid_cells, 10u);
  EXPECT_EQ(r.mesh.NumTriangles(), 20u);
  EXPECT_EQ(r.mesh.NumVertices(), 19u);  // corner (0,0) touches only the nodata cell
  const uint32_t no = DemGrid::kNoCell;
  const std::vector<uint32_t> want{no, 0, 2, 4, 6, no, 8, 10, 12, 14, 16, 18};
  EXPECT_EQ(r.grid.first_triangle, want);
  EXPECT_DOUBLE_EQ(r.mesh.frame.origin.z, 2.0);
  ExpectAllCcw(r.mesh);
  // Corner elevations next to the holes, keyed by (col, row).
  const std::map<std::pair<int, int>, double> means{
      {{1, 0}, 2.0}, {{1, 1}, 3.5}, {{2, 1}, 4.0}, {{2, 2}, 28.0 / 3}, {{1, 2}, 8.0}};
  int found = 0;
  for (uint32_t v = 0; v < r.mesh.NumVertices(); ++v) {
    const Vec3d p = World(r.mesh, v);
    const int c = static_cast<int>(std::lround((p.x - 500000) / 10));
    const int row = static_cast<int>(std::lround((5000000 - p.y) / 10));
    EXPECT_FALSE(c == 0 && row == 0) << "corner used by no valid cell was created";
    if (auto it = means.find({c, row}); it != means.end()) {
      EXPECT_NEAR(p.z, it->second, 1e-5) << c << "," << row;
      ++found;
    }
  }
  EXPECT_EQ(found, 5);
}

// DemOptions::nodata: a file that declares no nodata (0 marks the holes, as in many LiDAR
// exports) or declares the wrong one; the given value replaces the file's.
TEST(ImportDem, GivenNodataReplacesTheFiles) {
  TempDir dir;
  const std::string none = dir.File("zero_holes.tif");
  WriteRaster(none, 4, 3, {0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0}, NorthUp(500000, 5000000, 10),
              32633);
  EXPECT_EQ(ImportDem(none).valid_cells, 12u);
  DemOptions zero;
  zero.nodata = 0.0;
  const DemResult r = ImportDem(none, zero);
  EXPECT_EQ(r.valid_cells, 10u);
  EXPECT_EQ(r.mesh.NumTriangles(), 20u);
  EXPECT_TRUE(r.has_nodata);
  EXPECT_EQ(r.nodata, 0.0);
  EXPECT_EQ(r.grid.first_triangle[0], DemGrid::kNoCell);
  EXPECT_EQ(r.grid.first_triangle[11], DemGrid::kNoCell);
  // A file declaring -9999 whose holes are really 0: with 0 given, the 0 cell is a hole and the
  // -9999 cell an elevation (within the importer's 100 km bound).
  const std::string wrong = dir.File("wrong_nodata.tif");
  WriteRaster(wrong, 4, 3, {0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, -9999}, NorthUp(500000, 5000000, 10),
              32633, true, -9999);
  EXPECT_EQ(ImportDem(wrong).grid.first_triangle[11], DemGrid::kNoCell);
  const DemResult w = ImportDem(wrong, zero);
  EXPECT_EQ(w.valid_cells, 11u);
  EXPECT_EQ(w.grid.first_triangle[0], DemGrid::kNoCell);
  EXPECT_NE(w.grid.first_triangle[11], DemGrid::kNoCell);
}

// Nodata metadata is often a rounded decimal; a Float32 band must still match it in float.
TEST(ImportDem, Float32NodataMatchesInFloat) {
  TempDir dir;
  const std::string path = dir.File("f32nodata.tif");
  const double nd = -3.40282e+38;
  const float ndf = static_cast<float>(nd);
  WriteRaster(path, 3, 3, {1, 2, 3, 4, 5, 6, 7, 8, ndf}, NorthUp(500000, 5000000, 10), 32633, true,
              nd);
  const DemResult r = ImportDem(path);
  EXPECT_EQ(r.valid_cells, 8u);
  EXPECT_EQ(r.grid.first_triangle[8], DemGrid::kNoCell);
}

// ---- Orientation under other geotransforms --------------------------------------------------

void ExpectCcwWithGeotransform(const std::array<double, 6>& gt) {
  TempDir dir;
  const std::string path = dir.File("gt.tif");
  WriteRaster(path, 3, 3, {1, 2, 3, 2, 5, 1, 4, 2, 3}, gt, 32633);
  const DemResult r = ImportDem(path);
  ASSERT_EQ(r.mesh.NumTriangles(), 18u);
  ExpectAllCcw(r.mesh);
  // Every corner sits where the full affine geotransform puts it.
  for (int k = 0; k < 9; ++k) {
    const int c = k % 3, row = k / 3;
    const Vec3d nw = World(r.mesh, r.mesh.triangles[r.grid.first_triangle[k]][0]);
    EXPECT_NEAR(nw.x, gt[0] + c * gt[1] + row * gt[2], kTol);
    EXPECT_NEAR(nw.y, gt[3] + c * gt[4] + row * gt[5], kTol);
  }
}

TEST(ImportDem, SouthUpRasterStaysCcw) {
  ExpectCcwWithGeotransform({500000, 10, 0, 5000000, 0, 10});
}
TEST(ImportDem, MirroredRasterStaysCcw) {
  ExpectCcwWithGeotransform({500000, -10, 0, 5000000, 0, -10});
}
TEST(ImportDem, RotatedRasterStaysCcw) {
  const double a = 30 * std::numbers::pi / 180;
  ExpectCcwWithGeotransform(
      {500000, 10 * std::cos(a), 10 * std::sin(a), 5000000, 10 * std::sin(a), -10 * std::cos(a)});
}

// ---- Geographic input -----------------------------------------------------------------------

TEST(ImportDem, GeographicDemBecomesLocalEnuMetres) {
  TempDir dir;
  const std::string path = dir.File("wgs84.tif");
  // 3 x 3 cells of 0.001 degrees centred on (45 N, 10.0015 E), flat at 100 m.
  WriteRaster(path, 3, 3, std::vector<float>(9, 100.0f), NorthUp(10, 45.0015, 0.001), 4326);
  const DemResult r = ImportDem(path);
  EXPECT_TRUE(r.geographic);
  const Frame& f = r.mesh.frame;
  EXPECT_TRUE(f.local_enu);
  EXPECT_EQ(f.crs_name, "EPSG:4326");
  EXPECT_FALSE(f.crs_wkt.empty());
  EXPECT_DOUBLE_EQ(f.origin.x, 0);
  EXPECT_DOUBLE_EQ(f.origin.z, 0);
  EXPECT_NEAR(f.enu_lat0_deg, 45.0, 1e-12);
  EXPECT_NEAR(f.enu_lon0_deg, 10.0015, 1e-12);
  EXPECT_DOUBLE_EQ(f.enu_h0_m, 100.0);
  ExpectAllCcw(r.mesh);
  // Centre cell: (NW, SW, SE). SW->SE runs east, NW->SW runs south.
  const auto& t = r.mesh.triangles[r.grid.first_triangle[4]];
  const Vec3d nw = World(r.mesh, t[0]), sw = World(r.mesh, t[1]), se = World(r.mesh, t[2]);
  const double east = (se - sw).Norm(), north = (nw - sw).Norm();
  EXPECT_NEAR(east, 78.8, 78.8 * 0.005);
  EXPECT_NEAR(north, 111.1, 111.1 * 0.005);
  EXPECT_GT(se.x - sw.x, 78.0);               // east is +x
  EXPECT_GT(nw.y - sw.y, 110.0);              // north is +y
  EXPECT_NEAR(nw.x, 0.0 - 78.85 * 0.5, 0.5);  // centred on the grid centre
}

// The bundled sample (samples/README.md): NAD83 geographic, row 0 north, 403 x 344 cells.
TEST(ImportDem, JacksboroSample) {
  const DemResult r = ImportDem(std::string(TERRAINFO_SAMPLES_DIR) + "/jacksboro_fault_dem.tif");
  EXPECT_TRUE(r.geographic);
  EXPECT_EQ(r.mesh.frame.crs_name, "EPSG:4269");
  EXPECT_EQ(r.grid.width, 403);
  EXPECT_EQ(r.grid.height, 344);
  EXPECT_EQ(r.valid_cells, 403u * 344u);
  EXPECT_EQ(r.mesh.NumTriangles(), 2u * 403 * 344);
  EXPECT_EQ(r.mesh.NumVertices(), 404u * 345);
  EXPECT_LT(r.grid.geotransform[5], 0);  // north-up
  ExpectAllCcw(r.mesh);
  float xmin = 1e9f, xmax = -1e9f, ymin = 1e9f, ymax = -1e9f;
  for (const Vec3f& v : r.mesh.vertices) {
    xmin = std::min(xmin, v.x), xmax = std::max(xmax, v.x);
    ymin = std::min(ymin, v.y), ymax = std::max(ymax, v.y);
  }
  // 403 x 3" of longitude at 36.6 N is about 30.0 km; 344 x 3" of latitude about 31.8 km.
  EXPECT_NEAR(xmax - xmin, 30000, 300);
  EXPECT_NEAR(ymax - ymin, 31800, 300);
}

// ---- Formats --------------------------------------------------------------------------------

TEST(ImportDem, EsriAsciiGridReadsLikeGeoTiff) {
  TempDir dir;
  const std::vector<float> z{1, 2, 3, 4, 5, -9999, 7, 8, 9, 10.5f, 11, 12};
  const auto gt = NorthUp(500000, 5000000, 10);
  WriteRaster(dir.File("a.tif"), 4, 3, z, gt, 32633, true, -9999);
  WriteRaster(dir.File("a.asc"), 4, 3, z, gt, 32633, true, -9999, "AAIGrid");
  const DemResult tif = ImportDem(dir.File("a.tif"));
  const DemResult asc = ImportDem(dir.File("a.asc"));
  EXPECT_EQ(asc.grid.first_triangle, tif.grid.first_triangle);
  EXPECT_EQ(asc.grid.geotransform, tif.grid.geotransform);
  EXPECT_EQ(asc.mesh.triangles, tif.mesh.triangles);
  ASSERT_EQ(asc.mesh.NumVertices(), tif.mesh.NumVertices());
  for (size_t v = 0; v < tif.mesh.NumVertices(); ++v) {
    EXPECT_FLOAT_EQ(asc.mesh.vertices[v].x, tif.mesh.vertices[v].x);
    EXPECT_FLOAT_EQ(asc.mesh.vertices[v].y, tif.mesh.vertices[v].y);
    EXPECT_FLOAT_EQ(asc.mesh.vertices[v].z, tif.mesh.vertices[v].z);
  }
  EXPECT_DOUBLE_EQ(asc.mesh.frame.origin.x, tif.mesh.frame.origin.x);
  EXPECT_DOUBLE_EQ(asc.mesh.frame.origin.y, tif.mesh.frame.origin.y);
  EXPECT_DOUBLE_EQ(asc.mesh.frame.origin.z, tif.mesh.frame.origin.z);
  EXPECT_EQ(asc.valid_cells, 11u);
}

// ---- Bad input ------------------------------------------------------------------------------

TEST(ImportDemErrors, MissingFile) {
  TempDir dir;
  ExpectInputError(dir.File("nope.tif"), "file not found");
}

TEST(ImportDemErrors, Folder) {
  TempDir dir;
  std::filesystem::create_directory(dir.path() / "sub");
  ExpectInputError(dir.File("sub"), "is a folder");
}

TEST(ImportDemErrors, TextFile) {
  TempDir dir;
  const std::string path = dir.File("notes.txt");
  std::ofstream(path) << "this is not a DEM\njust some notes\n";
  ExpectInputError(path, "is not a raster GDAL can read");
}

TEST(ImportDemErrors, TruncatedGeoTiff) {
  TempDir dir;
  const std::string path = dir.File("cut.tif");
  std::vector<float> z(128 * 128);
  for (size_t i = 0; i < z.size(); ++i) z[i] = static_cast<float>(i % 97);
  WriteRaster(path, 128, 128, z, NorthUp(500000, 5000000, 10), 32633);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  ExpectInputError(path, "cannot read row");
}

TEST(ImportDemErrors, NoGeotransform) {
  TempDir dir;
  const std::string path = dir.File("plain.tif");
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDatasetUniquePtr ds(drv->Create(path.c_str(), 3, 3, 1, GDT_Float32, nullptr));
  ds.reset();
  ExpectInputError(path, "has no georeferencing (geotransform)");
}

TEST(ImportDemErrors, AllNodata) {
  TempDir dir;
  const std::string path = dir.File("empty.tif");
  WriteRaster(path, 3, 2, {-1, -1, -1, kNaNf, -1, -1}, NorthUp(500000, 5000000, 10), 32633, true,
              -1);
  ExpectInputError(path, "all 3 x 2 cells are nodata or NaN");
}

TEST(ImportDemErrors, SingleRowOfCells) {
  TempDir dir;
  const std::string path = dir.File("row.tif");
  WriteRaster(path, 5, 1, {1, 2, 3, 4, 5}, NorthUp(500000, 5000000, 10), 32633);
  ExpectInputError(path, "no 2 x 2 block of valid cells (5 valid of 5 x 1 cells)");
}

TEST(ImportDemErrors, CheckerboardHasNo2x2Block) {
  TempDir dir;
  const std::string path = dir.File("checker.tif");
  std::vector<float> z(16);
  for (int i = 0; i < 16; ++i) z[i] = ((i % 4) + (i / 4)) % 2 ? 1.0f : kNaNf;
  WriteRaster(path, 4, 4, z, NorthUp(500000, 5000000, 10), 32633);
  ExpectInputError(path, "no 2 x 2 block of valid cells (8 valid of 4 x 4 cells)");
}

TEST(ImportDemErrors, AbsurdSizeIsRefusedBeforeReading) {
  TempDir dir;
  const std::string path = dir.File("huge.vrt");
  std::ofstream(path) << R"(<VRTDataset rasterXSize="2000000" rasterYSize="2000000">
  <GeoTransform>500000, 10, 0, 5000000, 0, -10</GeoTransform>
  <VRTRasterBand dataType="Float32" band="1"/>
</VRTDataset>
)";
  ExpectInputError(path, "grid of 2000000 x 2000000 cells is too large");
}

// A header-only VRT: GDAL opens it without allocating the grid.
std::string WriteEmptyVrt(const TempDir& dir, int64_t w, int64_t h) {
  const std::string path = dir.File("big.vrt");
  std::ofstream(path) << "<VRTDataset rasterXSize=\"" << w << "\" rasterYSize=\"" << h << "\">\n"
                      << "  <GeoTransform>500000, 10, 0, 5000000, 0, -10</GeoTransform>\n"
                      << "  <VRTRasterBand dataType=\"Float32\" band=\"1\"/>\n</VRTDataset>\n";
  return path;
}

TEST(ImportDemErrors, TooManyCellsForTriangleIds) {
  TempDir dir;
  DemOptions options;
  options.max_cells = std::numeric_limits<uint64_t>::max();
  ExpectInputError(WriteEmptyVrt(dir, 1'000'000, 2'200), "the most 32-bit triangle ids hold",
                   options);
}

TEST(ImportDemErrors, MoreMemoryThanThisMachineHas) {
  const double ram = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
  if (ram <= 0 || ram > 200e9) GTEST_SKIP() << "needs a machine with under 200 GB of RAM";
  TempDir dir;
  DemOptions options;
  options.max_cells = std::numeric_limits<uint64_t>::max();
  ExpectInputError(WriteEmptyVrt(dir, 1'000'000, 2'000), "more than 80% of this machine's",
                   options);
}

TEST(ImportDemErrors, MaxCellsOption) {
  TempDir dir;
  const std::string path = dir.File("small.tif");
  WriteRaster(path, 3, 2, {1, 2, 3, 4, 5, 6}, NorthUp(500000, 5000000, 10), 32633);
  DemOptions options;
  options.max_cells = 5;
  ExpectInputError(path, "3 x 2 = 6 cells exceeds max_cells = 5", options);
}

TEST(ImportDemErrors, BandOutOfRange) {
  TempDir dir;
  const std::string path = dir.File("small.tif");
  WriteRaster(path, 3, 2, {1, 2, 3, 4, 5, 6}, NorthUp(500000, 5000000, 10), 32633);
  DemOptions options;
  options.band = 2;
  ExpectInputError(path, "has 1 band(s); band 2 does not exist", options);
}

TEST(ImportDemErrors, FootBasedProjectedCrs) {
  TempDir dir;
  const std::string path = dir.File("feet.tif");
  // NAD83 / California zone 5 (ftUS)
  WriteRaster(path, 2, 2, {1, 2, 3, 4}, NorthUp(6500000, 1800000, 30), 2229);
  ExpectInputError(path, "needs a metre-based CRS");
}

TEST(DemOptions, CheckNamesTheField) {
  auto expect = [](const std::function<void(DemOptions&)>& set, const std::string& field) {
    DemOptions o;
    set(o);
    try {
      o.Check();
      FAIL() << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect([](DemOptions& o) { o.band = 0; }, "band");
  expect([](DemOptions& o) { o.max_cells = 0; }, "max_cells");
  expect([](DemOptions& o) { o.z_scale = 0; }, "z_scale");
  expect([](DemOptions& o) { o.z_scale = std::numeric_limits<double>::infinity(); }, "z_scale");
  expect([](DemOptions& o) { o.z_scale = std::nan(""); }, "z_scale");
  expect([](DemOptions& o) { o.nodata = std::nan(""); }, "nodata");
  EXPECT_NO_THROW(DemOptions{}.Check());
}

}  // namespace
}  // namespace terrainfo
