#pragma once
// Sidecar files that let GIS tools read Terrainfo's rasters natively: a QGIS layer style (.qml,
// which QGIS loads with the raster of the same name) and, for a plain image on a DEM's grid, its
// world file and GDAL PAM .aux.xml with the CRS (QGIS and gdalinfo then place the image).
// Writers write exactly the paths they are given (callers stage them); docs/terrain.md.
#include <string>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

struct ValueRange {
  double min = 0, max = 0;  // both 0 when no value is finite
};

// The smallest and largest finite value; as_float: of the values rounded to float, as a Float32
// raster holds them.
ValueRange FiniteRange(const std::vector<double>& values, bool as_float = false);

// A QGIS 3 style for a single-band raster: singleband pseudocolor on band 1, the viridis ramp
// (interpolated, 5 stops) from range.min to range.max, nodata transparent. `label` names the
// layer's values in the legend. Throws IoError on failure.
void WriteQgisStyle(const std::string& path, const ValueRange& range, const std::string& label);

// The world file of an image on the grid (6 lines: pixel size x, row rotation, column rotation,
// pixel size y (negative for north up), x and y of the centre of the upper-left pixel), e.g.
// i2_grey.pgw beside i2_grey.png. Throws IoError on failure.
void WriteWorldFile(const std::string& path, const DemGrid& grid);

// The GDAL PAM file of an image on the grid, e.g. i2_grey.png.aux.xml: <PAMDataset> with the SRS
// (the grid's CRS as WKT, axis mapping in GIS order; no SRS when the grid has no CRS). The world
// file carries the geotransform. Throws IoError on failure.
void WritePamAux(const std::string& path, const DemGrid& grid);

}  // namespace terrainfo
