// CellValues, WriteGeoTiff (read back with GDAL) and WritePly (header and body parsed here).
#include "terrain/export.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/dem.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using test::TempDir;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A 4 x 3 UTM DEM with one nodata cell (cell 5), imported: 11 valid cells, 22 triangles.
DemResult SmallDem(const TempDir& dir) {
  const std::string path = dir.File("dem.tif");
  test::WriteRaster(path, 4, 3, {1, 2, 3, 4, 5, -9999, 7, 8, 9, 10, 11, 12},
                    {512345.5, 10, 0, 5123456.25, 0, -10}, 32633, true, -9999);
  return ImportDem(path);
}

// ---- CellValues -----------------------------------------------------------------------------

TEST(CellValues, MeanOfTwoTrianglesIgnoringNaN) {
  DemGrid grid;
  grid.width = 4;
  grid.height = 1;
  grid.first_triangle = {0, DemGrid::kNoCell, 2, 4};
  const std::vector<double> cells = CellValues(grid, {1, 3, kNaN, kNaN, kNaN, 5});
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_DOUBLE_EQ(cells[0], 2.0);    // mean of both
  EXPECT_TRUE(std::isnan(cells[1]));  // nodata cell
  EXPECT_TRUE(std::isnan(cells[2]));  // both triangles unseen
  EXPECT_DOUBLE_EQ(cells[3], 5.0);    // the one seen triangle
}

TEST(CellValues, FieldTooShortThrows) {
  DemGrid grid;
  grid.width = 2;
  grid.height = 1;
  grid.first_triangle = {0, 2};
  EXPECT_THROW(CellValues(grid, {1, 2, 3}), Error);
}

TEST(CellValues, MapsImportedDemCells) {
  TempDir dir;
  const DemResult dem = SmallDem(dir);
  std::vector<double> field(dem.mesh.NumTriangles());
  for (size_t t = 0; t < field.size(); ++t) field[t] = static_cast<double>(t);
  const std::vector<double> cells = CellValues(dem.grid, field);
  for (size_t k = 0; k < cells.size(); ++k) {
    const uint32_t t = dem.grid.first_triangle[k];
    if (t == DemGrid::kNoCell) {
      EXPECT_TRUE(std::isnan(cells[k]));
    } else {
      EXPECT_DOUBLE_EQ(cells[k], t + 0.5);
    }
  }
}

// ---- GeoTIFF --------------------------------------------------------------------------------

TEST(WriteGeoTiff, ReadsBackWithGridGeoreferencing) {
  TempDir dir;
  const DemResult dem = SmallDem(dir);
  std::vector<double> cells(12);
  for (int k = 0; k < 12; ++k) cells[k] = 0.25 * k;
  cells[5] = kNaN;
  cells[7] = kNaN;
  const std::string out = dir.File("i1.tif");
  WriteGeoTiff(out, dem.grid, cells, -9999.0, "i1_bits");

  GDALDatasetUniquePtr ds(GDALDataset::Open(out.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetRasterXSize(), 4);
  EXPECT_EQ(ds->GetRasterYSize(), 3);
  std::array<double, 6> gt{};
  ASSERT_EQ(ds->GetGeoTransform(gt.data()), CE_None);
  EXPECT_EQ(gt, dem.grid.geotransform);
  EXPECT_EQ(std::string(ds->GetProjectionRef()), dem.grid.crs_wkt);
  OGRSpatialReference want;
  want.importFromEPSG(32633);
  ASSERT_TRUE(ds->GetSpatialRef());
  EXPECT_TRUE(ds->GetSpatialRef()->IsSame(&want));
  GDALRasterBand* band = ds->GetRasterBand(1);
  EXPECT_EQ(band->GetRasterDataType(), GDT_Float32);
  int has = 0;
  EXPECT_EQ(band->GetNoDataValue(&has), -9999.0);
  EXPECT_TRUE(has);
  EXPECT_STREQ(band->GetDescription(), "i1_bits");
  const char* compression = ds->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE");
  ASSERT_TRUE(compression);
  EXPECT_STREQ(compression, "DEFLATE");
  std::vector<float> back(12);
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, 4, 3, back.data(), 4, 3, GDT_Float32, 0, 0), CE_None);
  for (int k = 0; k < 12; ++k) {
    EXPECT_FLOAT_EQ(back[k], std::isnan(cells[k]) ? -9999.0f : static_cast<float>(cells[k]));
  }
}

TEST(WriteGeoTiff, UnwritablePathThrowsIoErrorAndWritesNothing) {
  TempDir dir;
  const DemResult dem = SmallDem(dir);
  const auto before = test::ListFiles(dir.path());
  EXPECT_THROW(
      WriteGeoTiff(dir.File("no/such/folder/x.tif"), dem.grid, std::vector<double>(12, 1.0)),
      IoError);
  EXPECT_EQ(test::ListFiles(dir.path()), before);
}

TEST(WriteGeoTiff, WrongSizeThrows) {
  TempDir dir;
  const DemResult dem = SmallDem(dir);
  EXPECT_THROW(WriteGeoTiff(dir.File("x.tif"), dem.grid, std::vector<double>(11, 1.0)), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.tif")));
}

// ---- PLY ------------------------------------------------------------------------------------

struct ParsedPly {
  std::vector<std::string> header;  // lines, without the newline
  std::string body;
};

ParsedPly ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  const std::string end = "end_header\n";
  const size_t pos = all.find(end);
  ParsedPly p;
  if (pos == std::string::npos) return p;
  std::istringstream head(all.substr(0, pos + end.size()));
  for (std::string line; std::getline(head, line);) p.header.push_back(line);
  p.body = all.substr(pos + end.size());
  return p;
}

template <typename T>
T Get(const std::string& body, size_t& at) {
  T v;
  std::memcpy(&v, body.data() + at, sizeof(T));  // the test host is little-endian (x86/arm64)
  at += sizeof(T);
  return v;
}

std::string FindComment(const ParsedPly& p, const std::string& key) {
  const std::string prefix = "comment " + key;
  for (const std::string& line : p.header) {
    if (line.rfind(prefix + " ", 0) == 0) return line.substr(prefix.size() + 1);
    if (line == prefix) return "";
  }
  return "<missing>";
}

TEST(WritePly, HeaderAndBinaryBodyReadBack) {
  TempDir dir;
  const DemResult dem = SmallDem(dir);
  const Mesh& mesh = dem.mesh;
  const size_t nt = mesh.NumTriangles();
  FaceField i1{"i1", std::vector<double>(nt)}, i2{"i2", std::vector<double>(nt)};
  for (size_t t = 0; t < nt; ++t) {
    i1.values[t] = 0.5 * static_cast<double>(t);
    i2.values[t] = t % 3 == 0 ? kNaN : -1.0 * static_cast<double>(t);
  }
  const std::string out = dir.File("mesh.ply");
  WritePly(out, mesh, {i1, i2});

  const ParsedPly p = ReadPly(out);
  ASSERT_GE(p.header.size(), 10u);
  EXPECT_EQ(p.header[0], "ply");
  EXPECT_EQ(p.header[1], "format binary_little_endian 1.0");
  const std::vector<std::string> elements{"element vertex " + std::to_string(mesh.NumVertices()),
                                          "property float x",
                                          "property float y",
                                          "property float z",
                                          "element face " + std::to_string(nt),
                                          "property list uchar uint vertex_indices",
                                          "property float scalar_i1",
                                          "property float scalar_i2",
                                          "end_header"};
  ASSERT_GE(p.header.size(), elements.size());
  EXPECT_EQ(std::vector<std::string>(p.header.end() - elements.size(), p.header.end()), elements);

  // The origin comment reads back to the exact doubles.
  std::istringstream origin(FindComment(p, "origin"));
  std::string xs, ys, zs;
  origin >> xs >> ys >> zs;
  EXPECT_EQ(ParseDouble(xs), mesh.frame.origin.x);
  EXPECT_EQ(ParseDouble(ys), mesh.frame.origin.y);
  EXPECT_EQ(ParseDouble(zs), mesh.frame.origin.z);
  EXPECT_EQ(FindComment(p, "crs"), "EPSG:32633");
  std::string wkt_line = mesh.frame.crs_wkt;
  for (char& c : wkt_line) c = c == '\n' ? ' ' : c;
  EXPECT_EQ(FindComment(p, "crs_wkt"), wkt_line);
  EXPECT_EQ(FindComment(p, "frame"), mesh.frame.Describe());

  ASSERT_EQ(p.body.size(), 12 * mesh.NumVertices() + (1 + 12 + 8) * nt);
  size_t at = 0;
  for (const Vec3f& v : mesh.vertices) {
    EXPECT_EQ(Get<float>(p.body, at), v.x);
    EXPECT_EQ(Get<float>(p.body, at), v.y);
    EXPECT_EQ(Get<float>(p.body, at), v.z);
  }
  for (size_t t = 0; t < nt; ++t) {
    ASSERT_EQ(Get<uint8_t>(p.body, at), 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(Get<uint32_t>(p.body, at), mesh.triangles[t][k]);
    EXPECT_EQ(Get<float>(p.body, at), static_cast<float>(i1.values[t]));
    const float f2 = Get<float>(p.body, at);
    if (std::isnan(i2.values[t])) {
      EXPECT_TRUE(std::isnan(f2));
    } else {
      EXPECT_EQ(f2, static_cast<float>(i2.values[t]));
    }
  }
}

// CloudCompare loads PLY properties named scalar_* as scalar fields (its own naming); MeshLab reads
// the vertex "quality". The vertex fields come first, then quality (a copy of the one named).
TEST(WritePly, ScalarNamesAndVertexQuality) {
  TempDir dir;
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
  const std::string out = dir.File("q.ply");
  WritePly(out, mesh, {{"i1", {1, 2}}, {"i2", {3, 4}}},
           {{"i1", {0.5, 1.5, 2.5, 3.5}}, {"i2", {-1, -2, -3, -4}}}, "i2");
  const ParsedPly p = ReadPly(out);
  const std::vector<std::string> elements{"element vertex 4",
                                          "property float x",
                                          "property float y",
                                          "property float z",
                                          "property float scalar_i1",
                                          "property float scalar_i2",
                                          "property float quality",
                                          "element face 2",
                                          "property list uchar uint vertex_indices",
                                          "property float scalar_i1",
                                          "property float scalar_i2",
                                          "end_header"};
  ASSERT_GE(p.header.size(), elements.size());
  EXPECT_EQ(std::vector<std::string>(p.header.end() - elements.size(), p.header.end()), elements);
  ASSERT_EQ(p.body.size(), 4 * 6 * 4 + 2 * (1 + 12 + 8));
  size_t at = 0;
  for (size_t v = 0; v < 4; ++v) {
    at += 12;
    EXPECT_EQ(Get<float>(p.body, at), 0.5f + static_cast<float>(v));
    EXPECT_EQ(Get<float>(p.body, at), -1.0f - static_cast<float>(v));
    EXPECT_EQ(Get<float>(p.body, at), -1.0f - static_cast<float>(v));  // quality = i2
  }
  for (size_t t = 0; t < 2; ++t) {
    at += 13;
    EXPECT_EQ(Get<float>(p.body, at), 1.0f + static_cast<float>(t));
    EXPECT_EQ(Get<float>(p.body, at), 3.0f + static_cast<float>(t));
  }
  EXPECT_THROW(WritePly(dir.File("bad.ply"), mesh, {}, {}, "i3"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.ply")));
}

// frame.json: the CRS (with its EPSG code), the origin as exact doubles, the axes per file.
TEST(WriteFrameJson, CrsOriginAndAxes) {
  TempDir dir;
  const DemResult dem = SmallDem(dir);
  const std::string out = dir.File("frame.json");
  WriteFrameJson(out, dem.mesh.frame, {{"a.ply", MeshAxes::kZUp}, {"a.glb", MeshAxes::kYUp}});
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["epsg"], 32633);
  EXPECT_EQ(j["crs_name"], "EPSG:32633");
  EXPECT_EQ(j["crs_wkt"], dem.mesh.frame.crs_wkt);
  EXPECT_EQ(j["origin"][0].get<double>(), dem.mesh.frame.origin.x);
  EXPECT_EQ(j["origin"][1].get<double>(), dem.mesh.frame.origin.y);
  EXPECT_EQ(j["origin"][2].get<double>(), dem.mesh.frame.origin.z);
  EXPECT_EQ(j["axes"]["a.ply"], "z-up");
  EXPECT_EQ(j["axes"]["a.glb"], "y-up");
  EXPECT_FALSE(j["local_enu"].get<bool>());
  Mesh none;
  WriteFrameJson(dir.File("none.json"), none.frame, {});
  std::ifstream in2(dir.File("none.json"));
  EXPECT_TRUE(nlohmann::json::parse(in2)["epsg"].is_null());
}

TEST(WritePly, MultiLineWktIsCollapsedToOneLine) {
  TempDir dir;
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.frame.crs_wkt = "PROJCS[\"x\",\n  GEOGCS[\"y\"]]";
  const std::string out = dir.File("t.ply");
  WritePly(out, mesh, {});
  const ParsedPly p = ReadPly(out);
  EXPECT_EQ(FindComment(p, "crs_wkt"), "PROJCS[\"x\",   GEOGCS[\"y\"]]");
  EXPECT_EQ(FindComment(p, "crs"), "none");
  EXPECT_EQ(p.body.size(), 3u * 12 + 13);
}

TEST(WritePly, BadFieldsThrowAndWriteNothing) {
  TempDir dir;
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_THROW(WritePly(dir.File("a.ply"), mesh, {{"i1", {1.0, 2.0}}}), Error);
  EXPECT_THROW(WritePly(dir.File("b.ply"), mesh, {{"two words", {1.0}}}), Error);
  EXPECT_TRUE(test::ListFiles(dir.path()).empty());
}

TEST(WritePly, UnwritablePathThrowsIoError) {
  TempDir dir;
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_THROW(WritePly(dir.File("no/such/folder/m.ply"), mesh, {}), IoError);
}

}  // namespace
}  // namespace terrainfo
