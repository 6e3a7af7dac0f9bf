#pragma once
// Private to terrain/: Cloud-Optimized GeoTIFF output through GDAL's COG driver. Never include
// from a public header (no GDAL types in public headers).
#include <gdal_priv.h>

#include <string>

#include "terrain/gdal_scope.h"

namespace terrainfo {

// Copies `src` (typically a MEM dataset holding the whole raster, its geotransform, CRS, nodata,
// band descriptions and colour interpretations) to `path` as a Cloud-Optimized GeoTIFF: 256 x 256
// tiles, DEFLATE with the predictor that suits the data type (floating point for Float32),
// overviews (OVERVIEWS=AUTO, AVERAGE resampling; none for a raster within one tile), BIGTIFF when
// needed. On failure removes whatever was written and throws IoError naming `path`.
void WriteCog(GDALDataset& src, const std::string& path, gdal::ErrorScope& errors);

// A MEM dataset of w x h pixels, `bands` bands of `type`, with the geotransform and the CRS (WKT,
// "" for none). Throws Error when GDAL cannot allocate it.
GDALDatasetUniquePtr MemRaster(int w, int h, int bands, GDALDataType type, const double* gt,
                               const std::string& crs_wkt, gdal::ErrorScope& errors);

}  // namespace terrainfo
