#pragma once
// Hillshade of a DEM mesh for display (the report's raster background, docs/report.md).
#include <cstdint>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

// Lambertian shade in [0, 1] per DEM cell (row-major, grid.width × grid.height) under a sun from
// the north-west, 45° up, from the upward normal of each cell's first triangle. `valid` gets 1 for
// cells with a triangle and a non-degenerate normal, 0 (shade 0) for the others.
std::vector<double> Hillshade(const Mesh& mesh, const DemGrid& grid, std::vector<uint8_t>& valid);

}  // namespace terrainfo
