#pragma once
// Private to terrain/: what each format reader produces before the shared finishing steps of
// mesh_import.cpp (degenerate triangles, vertex compaction, origin shift, orientation).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "src/core/geometry.h"
#include "terrain/mesh_import.h"

namespace terrainfo::mesh_import {

constexpr uint32_t kNone = ImportedMesh::kNone;

// A file as read: positions in double (world: file coordinates plus any origin the file records),
// polygons already fanned into triangles.
struct RawMesh {
  explicit RawMesh(std::string file, uint64_t max_triangles, bool print_warnings = true)
      : path(std::move(file)), print_warnings_(print_warnings), max_triangles_(max_triangles) {}

  std::string path;  // as given, for messages
  std::string format_detail;
  std::vector<Vec3d> positions;
  std::vector<std::array<uint8_t, 3>> colors;  // empty or one per position
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<std::array<uint32_t, 3>> triangle_uvs;  // empty or one per triangle
  std::vector<uint32_t> triangle_material;            // empty or one per triangle
  std::vector<MeshMaterial> materials;
  std::vector<std::string> warnings;
  uint64_t polygons = 0;
  std::string crs_name, crs_wkt;

  // Fans polygon v[0..n) (uv: the corners' UV indices, or nullptr) into n - 2 triangles. Refuses
  // (InputError naming `where`) polygons of fewer than 3 corners and meshes over max_triangles.
  void AddPolygon(const uint32_t* v, const uint32_t* uv, size_t n, uint32_t material,
                  const std::string& where);
  // Prints the warning and records it for the summary.
  void Warning(const std::string& message);

 private:
  bool print_warnings_ = true;
  uint64_t max_triangles_;
};

// Readers: each fills a RawMesh or throws InputError.
void ReadObj(RawMesh& raw, const MeshImportOptions& options);
void ReadPly(RawMesh& raw, const MeshImportOptions& options);
void ReadVtp(RawMesh& raw);

// A file a model refers to (MTL, texture): `text` as written, backslashes read as '/', relative
// to `base`; when missing, a file of that name in any letter case in the same folder is taken.
struct FileRef {
  std::filesystem::path path;
  bool found = false;    // an existing regular file
  bool outside = false;  // not inside model_dir (after resolving symbolic links)
};
FileRef ResolveReference(std::string_view text, const std::filesystem::path& base,
                         const std::filesystem::path& model_dir);
// The rules for such files: outside model_dir is an InputError unless allow_outside_textures
// (then a warning); missing is an InputError unless allow_missing_textures (then a warning and
// false: go on without it). `where` is FILE:LINE, `what` the statement, `kind` the file's role.
bool AcceptReference(RawMesh& raw, const FileRef& ref, const MeshImportOptions& options,
                     const std::string& where, const std::string& what, const char* kind,
                     const std::filesystem::path& model_dir);

// The whole file as bytes; InputError when missing, a folder or unreadable, or when holding it
// (times `bytes_per_byte` for what gets built from it) would take most of this machine's memory.
std::string ReadWholeFile(const std::string& path, double bytes_per_byte);
// InputError when `need_bytes` exceeds 80 % of the physical memory ("what" says what needs it).
void CheckMemory(const std::string& path, double need_bytes, const std::string& what);

// For each vertex, the lowest index of a vertex at exactly the same position (itself if none).
std::vector<uint32_t> WeldByPosition(const std::vector<Vec3d>& positions);
// Orientation across shared edges of `triangles`, vertices identified through `weld`.
OrientationReport CheckOrientation(const std::vector<Vec3d>& positions,
                                   const std::vector<uint32_t>& weld,
                                   const std::vector<std::array<uint32_t, 3>>& triangles);
// Orients consistently (CGAL orient_polygon_soup), then turns each edge-connected part outward
// (closed parts: positive volume) or up (open parts: positive z of the summed area vector).
// Returns one flag per triangle, 1 where the triangle must be reversed.
std::vector<uint8_t> RepairOrientation(const std::vector<Vec3d>& positions,
                                       const std::vector<uint32_t>& weld,
                                       const std::vector<std::array<uint32_t, 3>>& triangles);

// Text helpers shared by the OBJ and PLY readers.
std::string_view Trim(std::string_view s);
// Splits on blanks (spaces, tabs); empty fields are skipped.
std::vector<std::string_view> Fields(std::string_view s);
std::string Quote(std::string_view s);  // 'text' with control characters shown as '?'

}  // namespace terrainfo::mesh_import
