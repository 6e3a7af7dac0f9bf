#pragma once
// The triangle mesh every module exchanges, with the frame its coordinates live in.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/geometry.h"

namespace terrainfo {

// How mesh coordinates relate to the input's coordinate reference system (docs/method.md §1).
// CRS coordinates of a vertex = origin + vertex (in double). For geographic input the mesh is in a
// local east-north-up frame and crs_wkt stays the input's geographic CRS; enu_* say where the local
// tangent plane touches the WGS84 ellipsoid.
struct Frame {
  Vec3d origin;            // origin shift, metres, in the projected CRS (or 0 for local ENU)
  std::string crs_wkt;     // WKT of the input CRS ("" when the input has none)
  std::string crs_name;    // short name, e.g. "EPSG:32633" or "WGS 84"; "" when unknown
  bool local_enu = false;  // true: vertices are ENU metres around (enu_lat0, enu_lon0, enu_h0)
  double enu_lat0_deg = 0, enu_lon0_deg = 0, enu_h0_m = 0;
  // One human-readable line describing the frame (for PLY comments and summaries).
  std::string Describe() const;
};

struct Mesh {
  std::vector<Vec3f> vertices;                     // metres, relative to frame.origin
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from the front side
  Frame frame;

  size_t NumTriangles() const { return triangles.size(); }
  size_t NumVertices() const { return vertices.size(); }
};

// Per-vertex values of a per-triangle field for smooth display (docs/method.md §6): the
// area-weighted mean over the vertex's incident triangles whose value is finite; NaN when there is
// none.
std::vector<double> VertexValues(const Mesh& mesh, const std::vector<double>& per_triangle);

// The mesh of the triangles flagged in `keep` (one flag a triangle), in the same frame, with only
// the vertices they use (in first-use order); `kept` gets the index in `mesh` of each triangle
// kept.
Mesh SubMesh(const Mesh& mesh, const std::vector<uint8_t>& keep, std::vector<size_t>& kept);

// Where a DEM-derived mesh came from: the raster grid, and which triangles each cell produced.
// A valid cell k (row-major) owns triangles first_triangle[k] and first_triangle[k] + 1; a nodata
// cell holds kNoCell. Per-triangle fields map back onto the DEM grid through this.
struct DemGrid {
  static constexpr uint32_t kNoCell = 0xFFFFFFFFu;
  int width = 0, height = 0;
  std::array<double, 6>
      geotransform{};  // GDAL affine: x = g0 + col*g1 + row*g2, y = g3 + col*g4 + row*g5
  std::string crs_wkt;
  std::vector<uint32_t> first_triangle;  // size width*height
};

}  // namespace terrainfo
