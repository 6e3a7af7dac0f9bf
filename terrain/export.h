#pragma once
// Exports of per-triangle fields: GeoTIFF rasters on a DEM's own grid, and PLY meshes with
// per-face scalar properties. Writers write exactly the path they are given (callers stage them).
#include <string>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

// Per-cell values of a per-triangle field on a DEM grid: a cell takes the mean of its two
// triangles' values, ignoring NaN (unseen) triangles; NaN when both are NaN or the cell is nodata.
std::vector<double> CellValues(const DemGrid& grid, const std::vector<double>& per_triangle);

// Writes a single-band Float32 GeoTIFF with the grid's size, geotransform and CRS; NaN cells are
// written as `nodata` and flagged as the band's nodata value. Throws IoError on failure.
void WriteGeoTiff(const std::string& path, const DemGrid& grid, const std::vector<double>& cells,
                  double nodata = -9999.0, const std::string& description = "");

struct FaceField {
  std::string name;            // PLY property name, e.g. "i1"
  std::vector<double> values;  // one per triangle (NaN allowed), written as float
};

// Binary little-endian PLY: vertex x,y,z (float, mesh frame) and one float property per vertex
// field (values per vertex: tools such as CloudCompare show these as scalar fields), face
// vertex_indices (uint32) and one float property per face field. Header comments record the frame:
// "comment origin X Y Z", "comment crs NAME", "comment crs_wkt WKT-ON-ONE-LINE", "comment frame
// DESCRIPTION".
void WritePly(const std::string& path, const Mesh& mesh, const std::vector<FaceField>& fields,
              const std::vector<FaceField>& vertex_fields = {});

// VTK XML PolyData (.vtp, zlib-compressed appended data) with the same fields as cell data (face
// fields) and point data (vertex fields), and field data "origin" (3 doubles) and "crs" (name,
// WKT, frame description). For ParaView, whose PLY reader ignores custom properties.
void WriteVtp(const std::string& path, const Mesh& mesh, const std::vector<FaceField>& fields,
              const std::vector<FaceField>& vertex_fields = {});

}  // namespace terrainfo
