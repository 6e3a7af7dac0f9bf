#pragma once
// DEM import (GDAL): any raster GDAL reads, band 1, meshed cell by cell (docs/terrain.md).
//
// Meshing contract. Vertices sit on the DEM's cell corners; a corner's elevation is the mean of the
// valid cells that share it. Every valid cell (row-major index k) becomes two triangles, split
// along its NW–SE diagonal: first_triangle[k] = (NW, SW, SE) and first_triangle[k]+1 = (NW, SE,
// NE), both counter-clockwise seen from above (+z), so back-face culling keeps the top side. Nodata
// and NaN cells produce no triangles. Each output raster therefore maps 1:1 onto the DEM's own
// cells.
//
// Frames. A projected CRS is kept: vertices are CRS metres minus Frame::origin (the grid centre at
// the minimum elevation, in double). A geographic CRS is converted with GeographicLib's
// LocalCartesian to east-north-up metres around the grid centre; degrees are never used as metres.
#include <cstdint>
#include <optional>
#include <string>

#include "src/core/mesh.h"

namespace terrainfo {

struct DemOptions {
  int band = 1;                      // raster band to read (1-based)
  uint64_t max_cells = 200'000'000;  // refuse grids with more cells than this (absurd size)
  double z_scale = 1.0;              // elevation multiplier (e.g. 0.3048 for feet)
  // Cells equal to this value are holes, in place of the band's own nodata (set: a file that
  // declares none, or declares the wrong one). Compared as the band stores it (float for Float32).
  std::optional<double> nodata;
  void Check() const;  // throws InputError naming the wrong field
};

struct DemResult {
  Mesh mesh;
  DemGrid grid;
  uint64_t valid_cells = 0;
  bool geographic = false;  // input CRS was geographic (mesh is local ENU)
  double nodata = 0;        // the band's nodata value, if has_nodata
  bool has_nodata = false;
};

// The band's nodata is options.nodata where set, else the file's.
// Throws InputError ("FILE: what is wrong") for a missing, non-raster or corrupt file, a grid with
// all cells nodata, fewer than 2×2 valid cells, or an absurd grid size. Writes nothing.
DemResult ImportDem(const std::string& path, const DemOptions& options = {});

}  // namespace terrainfo
