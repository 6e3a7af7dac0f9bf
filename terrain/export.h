#pragma once
// Exports of per-triangle fields: GeoTIFF rasters on a DEM's own grid, and PLY meshes with
// per-face scalar properties. Writers write exactly the path they are given (callers stage them).
#include <string>
#include <utility>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

// Per-cell values of a per-triangle field on a DEM grid: a cell takes the mean of its two
// triangles' values, ignoring NaN (unseen) triangles; NaN when both are NaN or the cell is nodata.
std::vector<double> CellValues(const DemGrid& grid, const std::vector<double>& per_triangle);

// Writes a single-band Float32 Cloud-Optimized GeoTIFF (GDAL's COG driver: 256 x 256 tiles,
// DEFLATE with the floating-point predictor, overviews when the grid exceeds a tile) with the
// grid's size, geotransform and CRS; NaN cells are written as `nodata` and flagged as the band's
// nodata value; `description` is the band's description (the measure's name, e.g. "i2"). Throws
// IoError on failure and then leaves no file.
void WriteGeoTiff(const std::string& path, const DemGrid& grid, const std::vector<double>& cells,
                  double nodata = -9999.0, const std::string& description = "");

struct FaceField {
  std::string name;            // PLY property name, e.g. "i1"
  std::vector<double> values;  // one per triangle (NaN allowed), written as float
};

// Binary little-endian PLY: vertex x,y,z (float, mesh frame) and one float property
// "scalar_NAME" per vertex field (CloudCompare's own naming of scalar fields, which its PLY import
// loads as scalar fields), face vertex_indices (uint32) and one float property "scalar_NAME" per
// face field. `quality`: the name of one vertex field also written as the standard vertex property
// "quality" (MeshLab's per-vertex quality), last; "" for none. Header comments record the frame:
// "comment origin X Y Z", "comment crs NAME", "comment crs_wkt WKT-ON-ONE-LINE", "comment frame
// DESCRIPTION".
void WritePly(const std::string& path, const Mesh& mesh, const std::vector<FaceField>& fields,
              const std::vector<FaceField>& vertex_fields = {}, const std::string& quality = "");

// The PLY property name of a float field: "scalar_" + name.
std::string PlyScalarName(const std::string& name);

// The axes of a mesh file relative to the CRS (docs/terrain.md, "frame.json").
enum class MeshAxes {
  kZUp,  // file (x, y, z) = CRS (x, y, z) - origin (PLY, OBJ, VTP)
  kYUp,  // file (x, y, z) = (x, z, -y) of CRS - origin (glTF; enhance --obj-up y)
};

// frame.json: the georeference of the meshes of an output folder, {"crs_wkt", "crs_name",
// "epsg" (number or null), "origin" [x, y, z] (add to a z-up vertex to get CRS coordinates),
// "local_enu" (and "enu_origin" when true), "frame", "axes" {file: "z-up" | "y-up"},
// "axes_conventions"}. Throws IoError on failure.
void WriteFrameJson(const std::string& path, const Frame& frame,
                    const std::vector<std::pair<std::string, MeshAxes>>& files);

// VTK XML PolyData (.vtp, zlib-compressed appended data) with the same fields as cell data (face
// fields) and point data (vertex fields), and field data "origin" (3 doubles) and "crs" (name,
// WKT, frame description). For ParaView, whose PLY reader ignores custom properties.
void WriteVtp(const std::string& path, const Mesh& mesh, const std::vector<FaceField>& fields,
              const std::vector<FaceField>& vertex_fields = {});

}  // namespace terrainfo
