#pragma once
// Mesh import: OBJ (+ MTL), PLY (ascii, binary little/big endian) and VTK XML PolyData (.vtp),
// triangulated into the core Mesh with what texturing needs later (docs/terrain.md, "Mesh import").
//
// Contract.
//  - Format by extension (case-insensitive): .obj, .ply, .vtp.
//  - Polygons are triangulated as a fan from their first corner (exact for convex polygons; a
//    concave polygon may get overlapping triangles). Triangles keep the polygon's winding, so a
//    counter-clockwise polygon gives counter-clockwise triangles. Triangle z of the result is the
//    z-th kept triangle in file order (faces in order, fan triangles in order within a face).
//  - Degenerate triangles (a repeated vertex index, or zero area: twice the area at most 1e-12 of
//    the squared longest edge) are dropped and counted. Vertices no kept triangle uses are dropped
//    and counted; vertices at the same position as another are kept and counted.
//  - Coordinates are parsed in double (locale-independent) and shifted by Frame::origin (double):
//    the bounding-box centre rounded to whole metres, or (0, 0, 0) when every coordinate is within
//    10 km of 0 (float then keeps them to 0.5 mm). World = origin + vertex.
//  - Orientation is checked across shared edges (vertices welded by exact position): an edge that
//    two triangles use in the same direction is inconsistent. Without `repair` a warning suggests
//    --repair or --cull none; with it CGAL orients the triangles consistently and every connected
//    part is then turned to face outward (closed parts) or so that most of its area faces up (+z).
//  - Every refusal is an InputError "FILE[:LINE]: what is wrong", nothing is written.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/mesh.h"

namespace terrainfo {

struct MeshImportOptions {
  bool allow_missing_textures = false;  // missing MTL or texture: warn and go on (default: error)
  bool allow_outside_textures = false;  // a texture or MTL outside the model's folder: warn and use
                                        // it (default: InputError; it is never used silently)
  bool repair = false;                  // orient consistently with CGAL (see the contract above)
  uint64_t max_triangles = 2'147'483'647;  // refuse more triangles than this (32-bit triangle ids)
  bool print_warnings = true;  // false: warnings only in ImportedMesh::warnings (a re-read)
  void Check() const;          // throws InputError naming the wrong field
};

enum class MeshFormat { kObj, kPly, kVtp };
const char* MeshFormatName(MeshFormat format);  // "obj", "ply", "vtp"

// A material of an OBJ's MTL (or a PLY's "comment TextureFile"): what texturing needs.
struct MeshMaterial {
  std::string name;
  std::array<double, 3> diffuse{0.8, 0.8, 0.8};  // Kd, linear RGB in [0, 1]
  std::string texture;                           // map_Kd as written in the file ("" when none)
  std::string texture_path;      // resolved against the MTL's folder, backslashes read as '/'
  bool texture_found = false;    // texture_path is an existing file
  bool texture_outside = false;  // texture_path lies outside the model's folder
  bool defined = true;           // false: used by usemtl but defined in no MTL
};

// Orientation across shared edges (vertices welded by exact position).
struct OrientationReport {
  uint64_t shared_edges = 0;        // edges used by exactly two triangles
  uint64_t inconsistent_edges = 0;  // of those, used twice in the same direction
  uint64_t boundary_edges = 0;      // edges of one triangle
  uint64_t non_manifold_edges = 0;  // edges of three or more triangles
  uint64_t components = 0;          // edge-connected parts (through two-triangle edges)
  double up_area_fraction = 0;      // share of the area whose normal has z > 0
  // Share of the area in parts that face away: closed parts turned inward (negative volume), open
  // parts whose summed area vector points down (-z). Parts: joined through two-triangle edges.
  double facing_away_fraction = 0;
  bool repair_requested = false;
  bool repaired = false;             // repair changed something (flipped_triangles > 0)
  uint64_t flipped_triangles = 0;    // triangles the repair reversed
  uint64_t inconsistent_before = 0;  // inconsistent_edges before the repair
  bool consistent() const { return inconsistent_edges == 0; }
  // "consistent", "inconsistent" or "repaired" (repair changed something and left it consistent)
  std::string Status() const;
};

struct ImportedMesh {
  static constexpr uint32_t kNone = 0xFFFFFFFFu;  // no UV corner / no material

  Mesh mesh;  // vertices relative to mesh.frame.origin, triangles as in the contract
  MeshFormat format = MeshFormat::kObj;
  std::string format_detail;  // e.g. "obj", "ply binary_little_endian", "vtp"
  // Texture coordinates: triangle z's corners k = 0..2 use uvs[triangle_uvs[z][k]] (kNone: this
  // corner has none). triangle_uvs is empty when the file has no UVs; uvs are (u, v), v up.
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::array<uint32_t, 3>> triangle_uvs;
  // Materials and each triangle's index into them (kNone: no material); empty when none.
  std::vector<MeshMaterial> materials;
  std::vector<uint32_t> triangle_material;
  // Per-vertex colours (sRGB 0..255), empty when the file has none.
  std::vector<std::array<uint8_t, 3>> vertex_colors;

  uint64_t polygons = 0;            // faces read (before triangulation)
  uint64_t degenerate_dropped = 0;  // triangles dropped as degenerate
  uint64_t vertices_read = 0;       // vertices in the file
  uint64_t unused_vertices = 0;     // vertices no kept triangle uses (dropped)
  uint64_t duplicate_vertices = 0;  // kept vertices at the position of another kept vertex
  OrientationReport orientation;
  std::vector<std::string> warnings;  // also printed with Warn() as they arise
};

// Reads `path` (see the contract above). Throws InputError for a missing or unreadable file, an
// unknown extension, a corrupt line or field (with its line number), an index out of range, a
// missing MTL or texture (unless allowed), a texture outside the model folder (unless allowed), a
// file with no non-degenerate triangle, or one too large for this machine's memory.
ImportedMesh ImportMesh(const std::string& path, const MeshImportOptions& options = {});

}  // namespace terrainfo
