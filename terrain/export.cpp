// Per-triangle field exports on the DEM's own grid: GeoTIFF (GDAL). The PLY writer is in
// export_ply.cpp. Contracts in terrain/export.h and docs/terrain.md.
#include "terrain/export.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

#include "src/core/error.h"
#include "src/core/text.h"
#include "terrain/gdal_scope.h"

namespace terrainfo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void ThrowIo(const std::string& path, const std::string& what) {
  throw IoError(path + ": " + what);
}

}  // namespace

// ---- CellValues -----------------------------------------------------------------------------

std::vector<double> CellValues(const DemGrid& grid, const std::vector<double>& per_triangle) {
  const size_t cells = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  if (grid.first_triangle.size() != cells) {
    throw Error("CellValues: grid index has " + std::to_string(grid.first_triangle.size()) +
                " entries for " + std::to_string(cells) + " cells");
  }
  std::vector<double> out(cells, kNaN);
  for (size_t k = 0; k < cells; ++k) {
    const uint32_t t = grid.first_triangle[k];
    if (t == DemGrid::kNoCell) continue;
    if (static_cast<size_t>(t) + 1 >= per_triangle.size()) {
      throw Error("CellValues: field has " + std::to_string(per_triangle.size()) +
                  " values but cell " + std::to_string(k) + " owns triangle " +
                  std::to_string(t + 1));
    }
    const double a = per_triangle[t], b = per_triangle[t + 1];
    if (std::isnan(a)) {
      out[k] = b;  // NaN when both are
    } else {
      out[k] = std::isnan(b) ? a : 0.5 * (a + b);
    }
  }
  return out;
}

// ---- GeoTIFF --------------------------------------------------------------------------------

namespace {

GDALDatasetUniquePtr CreateGeoTiff(const std::string& path, const DemGrid& grid,
                                   gdal::ErrorScope& errors) {
  gdal::EnsureRegistered();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) ThrowIo(path, "GDAL has no GTiff driver");
  CPLStringList create_options;
  create_options.SetNameValue("COMPRESS", "DEFLATE");
  create_options.SetNameValue("PREDICTOR", "3");  // floating-point predictor: better DEFLATE
  create_options.SetNameValue("BIGTIFF", "IF_SAFER");
  GDALDatasetUniquePtr ds(
      driver->Create(path.c_str(), grid.width, grid.height, 1, GDT_Float32, create_options.List()));
  if (!ds) ThrowIo(path, "cannot create GeoTIFF" + errors.Suffix());
  return ds;
}

void SetGeoreferencing(const std::string& path, GDALDataset& ds, const DemGrid& grid,
                       gdal::ErrorScope& errors) {
  std::array<double, 6> gt = grid.geotransform;
  if (ds.SetGeoTransform(gt.data()) != CE_None) {
    ThrowIo(path, "cannot set the geotransform" + errors.Suffix());
  }
  if (!grid.crs_wkt.empty() && ds.SetProjection(grid.crs_wkt.c_str()) != CE_None) {
    ThrowIo(path, "cannot set the CRS" + errors.Suffix());
  }
}

// Rows go out one at a time as float, NaN replaced by the nodata value.
void WriteRows(const std::string& path, GDALRasterBand& band, const DemGrid& grid,
               const std::vector<double>& cells, double nodata, gdal::ErrorScope& errors) {
  const size_t w = static_cast<size_t>(grid.width);
  std::vector<float> row(w);
  for (int r = 0; r < grid.height; ++r) {
    const double* src = cells.data() + static_cast<size_t>(r) * w;
    for (size_t c = 0; c < w; ++c) {
      row[c] = static_cast<float>(std::isnan(src[c]) ? nodata : src[c]);
    }
    if (band.RasterIO(GF_Write, 0, r, grid.width, 1, row.data(), grid.width, 1, GDT_Float32, 0, 0,
                      nullptr) != CE_None) {
      ThrowIo(path, "cannot write row " + std::to_string(r) + errors.Suffix());
    }
  }
}

}  // namespace

void WriteGeoTiff(const std::string& path, const DemGrid& grid, const std::vector<double>& cells,
                  double nodata, const std::string& description) {
  const size_t n = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  if (n == 0 || cells.size() != n) {
    throw Error("WriteGeoTiff: " + std::to_string(cells.size()) + " values for a " +
                std::to_string(grid.width) + " x " + std::to_string(grid.height) + " grid");
  }
  gdal::ErrorScope errors;
  GDALDatasetUniquePtr ds = CreateGeoTiff(path, grid, errors);
  try {
    SetGeoreferencing(path, *ds, grid, errors);
    GDALRasterBand& band = *ds->GetRasterBand(1);
    band.SetNoDataValue(nodata);
    if (!description.empty()) band.SetDescription(description.c_str());
    WriteRows(path, band, grid, cells, nodata, errors);
    ds.reset();  // flushes and closes; GDAL reports write failures through the handler
    if (errors.HadFailure()) ThrowIo(path, "cannot write GeoTIFF" + errors.Suffix());
  } catch (...) {
    ds.reset();
    VSIUnlink(path.c_str());  // never leave a half-written raster behind
    throw;
  }
}

}  // namespace terrainfo
