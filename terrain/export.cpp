// Per-triangle field exports on the DEM's own grid: Cloud-Optimized GeoTIFF (GDAL). The PLY writer
// is in export_ply.cpp. Contracts in terrain/export.h and docs/terrain.md.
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
#include "terrain/cog.h"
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

void WriteGeoTiff(const std::string& path, const DemGrid& grid, const std::vector<double>& cells,
                  double nodata, const std::string& description) {
  const size_t n = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  if (n == 0 || cells.size() != n) {
    throw Error("WriteGeoTiff: " + std::to_string(cells.size()) + " values for a " +
                std::to_string(grid.width) + " x " + std::to_string(grid.height) + " grid");
  }
  gdal::ErrorScope errors;
  // The whole raster in memory first (float, NaN replaced by the nodata value), then copied
  // through the COG driver, which tiles it and builds the overviews.
  std::vector<float> values(n);
  for (size_t k = 0; k < n; ++k)
    values[k] = static_cast<float>(std::isnan(cells[k]) ? nodata : cells[k]);
  GDALDatasetUniquePtr mem;
  try {
    mem = MemRaster(grid.width, grid.height, 1, GDT_Float32, grid.geotransform.data(), grid.crs_wkt,
                    errors);
  } catch (const Error& e) {
    ThrowIo(path, e.what());
  }
  GDALRasterBand& band = *mem->GetRasterBand(1);
  band.SetNoDataValue(nodata);
  if (!description.empty()) band.SetDescription(description.c_str());
  if (band.RasterIO(GF_Write, 0, 0, grid.width, grid.height, values.data(), grid.width, grid.height,
                    GDT_Float32, 0, 0, nullptr) != CE_None) {
    ThrowIo(path, "cannot fill the raster" + errors.Suffix());
  }
  WriteCog(*mem, path, errors);
}

}  // namespace terrainfo
