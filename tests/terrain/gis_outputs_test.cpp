// GIS-native raster outputs: WriteGeoTiff as a Cloud-Optimized GeoTIFF (GDAL's own view and its
// COG validator), the QGIS style beside a measure raster, and the world file and PAM .aux.xml
// that place a PNG on the DEM's grid (read back through GDAL).
#include <cpl_minixml.h>
#include <sys/wait.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>

#include "src/core/error.h"
#include "terrain/export.h"
#include "terrain/gis_sidecars.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

using test::TempDir;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Wkt(int epsg) {
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string s(wkt);
  CPLFree(wkt);
  return s;
}

// A w x h grid (10 m cells, UTM 33N) whose every cell is valid.
DemGrid Grid(int w, int h) {
  DemGrid g;
  g.width = w;
  g.height = h;
  g.geotransform = {512340.0, 10.0, 0.0, 5203410.0, 0.0, -10.0};
  g.crs_wkt = Wkt(32633);
  g.first_triangle.resize(static_cast<size_t>(w) * h);
  for (size_t k = 0; k < g.first_triangle.size(); ++k) g.first_triangle[k] = 2 * k;
  return g;
}

// GDAL's COG validator (python3-gdal); its exit status, or -1 when it is not installed.
int ValidateCog(const std::string& path) {
  const std::string module = "osgeo_utils.samples.validate_cloud_optimized_geotiff";
  if (std::system(("/usr/bin/python3 -c 'import " + module + "' >/dev/null 2>&1").c_str()) != 0)
    return -1;
  const int rc = std::system(("/usr/bin/python3 -m " + module + " -q '" + path + "'").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
}

TEST(CloudOptimizedGeoTiff, TiledCompressedWithOverviewsAndValid) {
  TempDir dir;
  const DemGrid grid = Grid(600, 420);
  std::vector<double> cells(grid.first_triangle.size());
  for (size_t k = 0; k < cells.size(); ++k) cells[k] = std::sin(0.01 * static_cast<double>(k));
  cells[0] = kNaN;
  const std::string path = dir.File("i2.tif");
  WriteGeoTiff(path, grid, cells, -9999.0, "i2");

  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  ASSERT_TRUE(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"));
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  EXPECT_STREQ(ds->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE"), "DEFLATE");
  EXPECT_STREQ(ds->GetMetadataItem("PREDICTOR", "IMAGE_STRUCTURE"), "3");  // floating point
  GDALRasterBand* band = ds->GetRasterBand(1);
  int bx = 0, by = 0;
  band->GetBlockSize(&bx, &by);
  EXPECT_EQ(bx, 256);
  EXPECT_EQ(by, 256);
  EXPECT_GE(band->GetOverviewCount(), 1);  // 600 x 420 > one tile
  EXPECT_EQ(band->GetOverview(0)->GetXSize(), 300);
  EXPECT_STREQ(band->GetDescription(), "i2");
  int has = 0;
  EXPECT_EQ(band->GetNoDataValue(&has), -9999.0);
  EXPECT_TRUE(has);
  std::array<double, 6> gt{};
  ASSERT_EQ(ds->GetGeoTransform(gt.data()), CE_None);
  EXPECT_EQ(gt, grid.geotransform);
  OGRSpatialReference want;
  want.importFromEPSG(32633);
  ASSERT_TRUE(ds->GetSpatialRef());
  EXPECT_TRUE(ds->GetSpatialRef()->IsSame(&want));
  std::vector<float> row(600);
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 1, 600, 1, row.data(), 600, 1, GDT_Float32, 0, 0, nullptr),
            CE_None);
  for (size_t c = 0; c < row.size(); ++c) EXPECT_EQ(row[c], static_cast<float>(cells[600 + c]));
  float first = 0;
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, 1, 1, &first, 1, 1, GDT_Float32, 0, 0, nullptr), CE_None);
  EXPECT_EQ(first, -9999.0f);
  ds.reset();

  const int rc = ValidateCog(path);
  if (rc < 0) {
    TERRAINFO_SKIP_MISSING_DEP("python3-gdal (GDAL's COG validator) is not installed");
  }
  EXPECT_EQ(rc, 0) << "validate_cloud_optimized_geotiff rejects " << path;
}

TEST(CloudOptimizedGeoTiff, SmallGridIsOneTileAndStillValid) {
  TempDir dir;
  const DemGrid grid = Grid(5, 4);
  const std::string path = dir.File("small.tif");
  WriteGeoTiff(path, grid, std::vector<double>(20, 1.5), -9999.0, "i1");
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  EXPECT_EQ(ds->GetRasterBand(1)->GetOverviewCount(), 0);
  ds.reset();
  const int rc = ValidateCog(path);
  if (rc < 0) {
    TERRAINFO_SKIP_MISSING_DEP("python3-gdal (GDAL's COG validator) is not installed");
  }
  EXPECT_EQ(rc, 0);
}

TEST(CloudOptimizedGeoTiff, UnwritablePathThrowsIoErrorNamingIt) {
  TempDir dir;
  const std::string path = dir.File("no/such/folder/x.tif");
  try {
    WriteGeoTiff(path, Grid(3, 3), std::vector<double>(9, 1.0));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
  EXPECT_TRUE(test::ListFiles(dir.path()).empty());
}

// ---- QGIS style -----------------------------------------------------------------------------

struct XmlDeleter {
  void operator()(CPLXMLNode* n) const { CPLDestroyXMLNode(n); }
};

TEST(QgisStyle, SinglebandPseudocolorFromMinToMax) {
  TempDir dir;
  const std::vector<double> cells = {0.3, kNaN, 2.75, 1.0, -0.5};
  const ValueRange range = FiniteRange(cells, true);
  EXPECT_DOUBLE_EQ(range.min, -0.5);
  EXPECT_DOUBLE_EQ(range.max, 2.75);
  const std::string path = dir.File("i1.qml");
  WriteQgisStyle(path, range, "polygonal information i1 <bits> & more");
  std::unique_ptr<CPLXMLNode, XmlDeleter> root(CPLParseXMLString(test::ReadFile(path).c_str()));
  ASSERT_TRUE(root);
  const CPLXMLNode* qgis = CPLGetXMLNode(root.get(), "=qgis");
  ASSERT_TRUE(qgis);
  EXPECT_EQ(std::string(CPLGetXMLValue(qgis, "version", "")).rfind("3.", 0), 0u);
  const CPLXMLNode* renderer = CPLGetXMLNode(qgis, "pipe.rasterrenderer");
  ASSERT_TRUE(renderer);
  EXPECT_STREQ(CPLGetXMLValue(renderer, "type", ""), "singlebandpseudocolor");
  EXPECT_STREQ(CPLGetXMLValue(renderer, "band", ""), "1");
  EXPECT_DOUBLE_EQ(std::stod(CPLGetXMLValue(renderer, "classificationMin", "nan")), -0.5);
  EXPECT_DOUBLE_EQ(std::stod(CPLGetXMLValue(renderer, "classificationMax", "nan")), 2.75);
  const CPLXMLNode* shader = CPLGetXMLNode(renderer, "rastershader.colorrampshader");
  ASSERT_TRUE(shader);
  EXPECT_DOUBLE_EQ(std::stod(CPLGetXMLValue(shader, "minimumValue", "nan")), -0.5);
  EXPECT_DOUBLE_EQ(std::stod(CPLGetXMLValue(shader, "maximumValue", "nan")), 2.75);
  std::vector<double> items;
  for (const CPLXMLNode* n = shader->psChild; n; n = n->psNext) {
    if (n->eType == CXT_Element && std::string(n->pszValue) == "item")
      items.push_back(std::stod(CPLGetXMLValue(n, "value", "nan")));
  }
  ASSERT_EQ(items.size(), 5u);
  EXPECT_DOUBLE_EQ(items.front(), -0.5);
  EXPECT_DOUBLE_EQ(items.back(), 2.75);
  EXPECT_TRUE(std::is_sorted(items.begin(), items.end()));
}

// ---- World file and PAM ---------------------------------------------------------------------

TEST(WorldFile, GdalPlacesThePngOnTheGrid) {
  TempDir dir;
  DemGrid grid = Grid(6, 4);
  grid.geotransform = {-84.41375, 0.000833333333333, 0.0, 36.73291666666667,
                       0.0,       -0.000833333333333};
  grid.crs_wkt = Wkt(4269);  // a geographic CRS: latitude first in EPSG's axis order
  GDALAllRegister();
  const std::string png = dir.File("i2_grey.png");
  {
    GDALDatasetUniquePtr mem(
        GetGDALDriverManager()->GetDriverByName("MEM")->Create("", 6, 4, 1, GDT_Byte, nullptr));
    GDALDatasetUniquePtr out(GetGDALDriverManager()->GetDriverByName("PNG")->CreateCopy(
        png.c_str(), mem.get(), FALSE, nullptr, nullptr, nullptr));
    ASSERT_TRUE(out);
  }
  WriteWorldFile(dir.File("i2_grey.pgw"), grid);
  WritePamAux(dir.File("i2_grey.png.aux.xml"), grid);
  const std::string pgw = test::ReadFile(dir.File("i2_grey.pgw"));
  ASSERT_EQ(std::count(pgw.begin(), pgw.end(), '\n'), 6);

  GDALDatasetUniquePtr ds(GDALDataset::Open(png.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  std::array<double, 6> gt{};
  ASSERT_EQ(ds->GetGeoTransform(gt.data()), CE_None);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(gt[k], grid.geotransform[k], 1e-12) << k;
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  ASSERT_TRUE(srs);
  OGRSpatialReference want;
  want.importFromEPSG(4269);
  want.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // IsSame compares the mapping too
  EXPECT_TRUE(srs->IsSame(&want));
  EXPECT_EQ(srs->GetDataAxisToSRSAxisMapping(), (std::vector<int>{2, 1}));  // x = longitude
}

TEST(WorldFile, SixLinesWithTheCentreOfTheUpperLeftPixel) {
  TempDir dir;
  const DemGrid grid = Grid(3, 2);
  WriteWorldFile(dir.File("a.pgw"), grid);
  EXPECT_EQ(test::ReadFile(dir.File("a.pgw")), "10\n0\n0\n-10\n512345\n5203405\n");
}

}  // namespace
}  // namespace terrainfo
