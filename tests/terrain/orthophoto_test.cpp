// Orthophotos on DEMs (terrain/orthophoto.h): draping with reprojection and partial overlap,
// UVs of DEM meshes, the enhanced orthophoto's georeferencing, and refusals.
#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <vector>

#include "src/core/error.h"
#include "terrain/dem.h"
#include "terrain/orthophoto.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

// An 8-bit RGB orthophoto: colour (r, g, b) = (column-dependent, 100, 200), in `epsg` with `gt`.
void WriteOrtho(const std::string& path, int w, int h, const std::array<double, 6>& gt, int epsg,
                GDALDataType type = GDT_Byte, int bands = 3) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(path.c_str(), w, h, bands, type, nullptr);
  std::array<double, 6> g = gt;
  ds->SetGeoTransform(g.data());
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  ds->SetProjection(wkt);
  CPLFree(wkt);
  std::vector<uint8_t> px(static_cast<size_t>(w) * h);
  for (int b = 1; b <= bands; ++b) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        px[static_cast<size_t>(y) * w + x] = b == 1 ? uint8_t(x % 256) : b == 2 ? 100 : 200;
    }
    EXPECT_EQ(ds->GetRasterBand(b)->RasterIO(GF_Write, 0, 0, w, h, px.data(), w, h, GDT_Byte, 0, 0,
                                             nullptr),
              CE_None);
  }
  GDALClose(ds);
}

// A 20 x 10-cell DEM in UTM 33N, 10 m cells, origin (500000, 5000100).
DemResult Dem(const test::TempDir& tmp) {
  std::vector<float> z(200);
  for (size_t k = 0; k < z.size(); ++k) z[k] = 100.0f + float(k % 20);
  test::WriteRaster(tmp.File("dem.tif"), 20, 10, z, {500000, 10, 0, 5000100, 0, -10}, 32633);
  return ImportDem(tmp.File("dem.tif"));
}

TEST(Orthophoto, SameCrsHalfOverlapIsDrapedAndFlagged) {
  test::TempDir tmp;
  const DemResult dem = Dem(tmp);
  // 1 m pixels over the western half of the DEM only (x 500000..500100).
  WriteOrtho(tmp.File("o.tif"), 100, 100, {500000, 1, 0, 5000100, 0, -1}, 32633);
  const DrapedTexture d = DrapeOrthophoto(tmp.File("o.tif"), dem.grid);
  EXPECT_FALSE(d.reprojected);
  EXPECT_EQ(d.ortho_crs_name, "EPSG:32633");
  EXPECT_EQ(d.image.width, 200);  // the DEM's 200 m at the orthophoto's 1 m
  EXPECT_EQ(d.image.height, 100);
  EXPECT_NEAR(d.coverage, 0.5, 0.02);
  // West: data with the orthophoto's colours (x = 50.5 m -> red about 50); east: transparent, and
  // opaque mid-grey once filled for export.
  const uint8_t* west = d.image.At(50, 10);
  EXPECT_EQ(west[3], 255);
  EXPECT_NEAR(west[0], 50, 1);
  EXPECT_EQ(west[1], 100);
  EXPECT_EQ(west[2], 200);
  EXPECT_EQ(d.image.At(150, 10)[3], 0);
  Image8 filled = d.image;
  FillWithoutData(filled);
  EXPECT_EQ(std::vector<uint8_t>(filled.At(50, 10), filled.At(50, 10) + 4),
            std::vector<uint8_t>(west, west + 4));
  const uint8_t* east = filled.At(150, 10);
  EXPECT_EQ(east[3], 255);
  EXPECT_EQ(east[0], 128);
  EXPECT_EQ(east[1], 128);
  EXPECT_EQ(east[2], 128);
  for (size_t k = 0; k < filled.NumPixels(); ++k) ASSERT_EQ(filled.pixels[4 * k + 3], 255) << k;
}

// A grey + alpha orthophoto whose alpha is partial: filled, its colour composited over mid-grey.
TEST(Orthophoto, PartialAlphaIsCompositedOverGrey) {
  test::TempDir tmp;
  const DemResult dem = Dem(tmp);
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(tmp.File("ga.tif").c_str(), 200, 100, 2, GDT_Byte, nullptr);
  std::array<double, 6> g = {500000, 1, 0, 5000100, 0, -1};
  ds->SetGeoTransform(g.data());
  OGRSpatialReference srs;
  srs.importFromEPSG(32633);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  ds->SetProjection(wkt);
  CPLFree(wkt);
  ds->GetRasterBand(2)->SetColorInterpretation(GCI_AlphaBand);
  std::vector<uint8_t> grey(200 * 100, 228), alpha(200 * 100, 255);
  for (size_t k = 0; k < alpha.size(); ++k) alpha[k] = k % 200 < 100 ? 255 : 51;  // east: 20 %
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, 200, 100, grey.data(), 200, 100,
                                           GDT_Byte, 0, 0, nullptr),
            CE_None);
  ASSERT_EQ(ds->GetRasterBand(2)->RasterIO(GF_Write, 0, 0, 200, 100, alpha.data(), 200, 100,
                                           GDT_Byte, 0, 0, nullptr),
            CE_None);
  GDALClose(ds);
  DrapedTexture d = DrapeOrthophoto(tmp.File("ga.tif"), dem.grid);
  FillWithoutData(d.image);
  EXPECT_EQ(d.image.At(50, 50)[0], 228);
  // 228 · 0.2 + 128 · 0.8 = 148.
  EXPECT_NEAR(d.image.At(150, 50)[0], 148, 1);
  EXPECT_EQ(d.image.At(150, 50)[1], d.image.At(150, 50)[0]);
  for (size_t k = 0; k < d.image.NumPixels(); ++k) ASSERT_EQ(d.image.pixels[4 * k + 3], 255) << k;
}

TEST(Orthophoto, OtherCrsIsReprojected) {
  test::TempDir tmp;
  const DemResult dem = Dem(tmp);
  // The same area in geographic coordinates (EPSG:4326, lat/lon order handled by GDAL): around
  // 15 E, 45.154 N; 0.00001 degree pixels cover about 0.8 x 1.1 m.
  WriteOrtho(tmp.File("geo.tif"), 600, 300, {14.999, 0.00001, 0, 45.1545, 0, -0.00001}, 4326);
  const DrapedTexture d = DrapeOrthophoto(tmp.File("geo.tif"), dem.grid);
  EXPECT_TRUE(d.reprojected);
  EXPECT_GT(d.coverage, 0.0);
}

TEST(Orthophoto, RefusesNoOverlapAndUnsupportedPixels) {
  test::TempDir tmp;
  const DemResult dem = Dem(tmp);
  WriteOrtho(tmp.File("far.tif"), 10, 10, {600000, 1, 0, 5000100, 0, -1}, 32633);
  try {
    DrapeOrthophoto(tmp.File("far.tif"), dem.grid);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not overlap the DEM"), std::string::npos);
  }
  WriteOrtho(tmp.File("u16.tif"), 10, 10, {500000, 1, 0, 5000100, 0, -1}, 32633, GDT_UInt16);
  try {
    DrapeOrthophoto(tmp.File("u16.tif"), dem.grid);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported pixel format (UInt16"), std::string::npos);
  }
  EXPECT_THROW(DrapeOrthophoto(tmp.File("missing.tif"), dem.grid), InputError);
}

TEST(Orthophoto, DemUvsFollowTheGrid) {
  test::TempDir tmp;
  const DemResult dem = Dem(tmp);
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::array<uint32_t, 3>> tri;
  DemUvs(dem.grid, dem.mesh.NumTriangles(), uvs, tri);
  ASSERT_EQ(tri.size(), dem.mesh.NumTriangles());
  // Cell (col 3, row 2): triangle (NW, SW, SE) has UVs (3/20, 1 − 2/10), (3/20, 1 − 3/10), (4/20, 1
  // − 3/10).
  const uint32_t t = dem.grid.first_triangle[2 * 20 + 3];
  EXPECT_FLOAT_EQ(uvs[tri[t][0]][0], 0.15f);
  EXPECT_FLOAT_EQ(uvs[tri[t][0]][1], 0.8f);
  EXPECT_FLOAT_EQ(uvs[tri[t][2]][0], 0.2f);
  EXPECT_FLOAT_EQ(uvs[tri[t][2]][1], 0.7f);
  // UV u follows the vertex x (the mesh is in CRS metres minus the origin).
  const Vec3f v = dem.mesh.vertices[dem.mesh.triangles[t][2]];
  EXPECT_NEAR((v.x + dem.mesh.frame.origin.x - 500000) / 200.0, uvs[tri[t][2]][0], 1e-6);
}

TEST(Orthophoto, EnhancedGeoTiffKeepsTheOrthophotosGeoreferencing) {
  test::TempDir tmp;
  const DemResult dem = Dem(tmp);
  const std::array<double, 6> gt = {499950, 2, 0, 5000120, 0, -2};  // larger than the DEM
  WriteOrtho(tmp.File("o.tif"), 150, 80, gt, 32633);
  const std::vector<double> grey(200, 0.5);  // per cell
  const EnhancedOrtho r = WriteEnhancedOrthophoto(
      tmp.File("o.tif"), dem.grid, grey, false,
      [](Image8& im, const std::vector<float>& g) {
        for (size_t k = 0; k < g.size(); ++k) {
          if (!std::isnan(g[k])) im.pixels[3 * k + 1] = 7;  // mark enhanced pixels
        }
      },
      tmp.File("e.tif"));
  EXPECT_EQ(r.pixels, 150u * 80u);
  EXPECT_EQ(r.enhanced_pixels, 100u * 50u);  // the DEM's 200 x 100 m at 2 m
  GDALDataset* ds = GDALDataset::Open(tmp.File("e.tif").c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
  ASSERT_NE(ds, nullptr);
  double back[6];
  ds->GetGeoTransform(back);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(back[k], gt[k]);
  OGRSpatialReference srs;
  srs.importFromWkt(ds->GetProjectionRef());
  EXPECT_STREQ(srs.GetAuthorityCode(nullptr), "32633");
  EXPECT_EQ(ds->GetRasterCount(), 3);
  ASSERT_TRUE(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"));
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");  // terrain/cog.h
  uint8_t inside = 0, outside = 0;
  EXPECT_EQ(
      ds->GetRasterBand(2)->RasterIO(GF_Read, 50, 30, 1, 1, &inside, 1, 1, GDT_Byte, 0, 0, nullptr),
      CE_None);
  EXPECT_EQ(
      ds->GetRasterBand(2)->RasterIO(GF_Read, 5, 5, 1, 1, &outside, 1, 1, GDT_Byte, 0, 0, nullptr),
      CE_None);
  EXPECT_EQ(inside, 7);
  EXPECT_EQ(outside, 100);  // outside the DEM: as it was
  GDALClose(ds);
}

// The library names the OrthoOptions field, never a command-line flag.
TEST(Orthophoto, BadTextureSideIsAFieldError) {
  OrthoOptions o;
  o.max_texture_side = 8;
  try {
    o.Check();
    ADD_FAILURE() << "8 texels did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "max_texture_side");
    EXPECT_EQ(std::string(e.what()), "max_texture_side 8: expected 16 to 32768 texels");
  }
}

}  // namespace
}  // namespace terrainfo
