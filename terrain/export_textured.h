#pragma once
// Exports of an enhanced, textured or vertex-coloured mesh for the users' own tools
// (docs/enhance.md): OBJ + MTL (Blender, MeshLab, CloudCompare), PLY with vertex colours, UVs and
// per-face scalar fields (CloudCompare, MeshLab), and glTF 2.0 binary .glb (Blender, web viewers).
// Writers write exactly the paths they are given (callers stage them) and throw IoError.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/mesh.h"
#include "terrain/export.h"

namespace terrainfo {

struct ExportMaterial {
  std::string name;
  std::array<double, 3> diffuse{0.8, 0.8, 0.8};  // linear RGB
  std::string texture_file;    // image file name beside the exported mesh ("" = untextured)
  bool texture_alpha = false;  // the texture has texels with alpha < 255 (glTF alphaMode BLEND)
};

// What the exporters write. UV and material layout as in ImportedMesh (terrain/mesh_import.h):
// triangle z's corner k uses uvs[triangle_uvs[z][k]] (kNone = no UV); triangle_material[z] indexes
// materials (kNone = none). Empty vectors mean "absent".
struct TexturedMesh {
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  const Mesh* mesh = nullptr;
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::array<uint32_t, 3>> triangle_uvs;
  std::vector<ExportMaterial> materials;
  std::vector<uint32_t> triangle_material;
  std::vector<std::array<uint8_t, 3>> vertex_colors;  // sRGB per vertex
  std::vector<FaceField> face_fields;                 // PLY only
  std::vector<FaceField> vertex_fields;               // PLY only
  std::string quality;  // PLY only: the vertex field also written as vertex "quality" ("" none)
  // True when triangle z has a textured material and UVs on all three corners.
  bool Textured(size_t z) const;
};

// OBJ (vertices relative to the frame origin, recorded with the CRS in '#' comments; vertex
// colours as the common "v x y z r g b" extension when present; vt/usemtl/mtllib when textured)
// and its MTL `mtl_path` (referenced by file name, so both must share a folder). `axes`: z-up
// writes the mesh frame's (x, y, z), y-up writes (x, z, -y) as the .glb (Blender's and most
// viewers' OBJ convention); a comment "# axes ..." says which.
void WriteObj(const std::string& obj_path, const std::string& mtl_path, const TexturedMesh& m,
              MeshAxes axes = MeshAxes::kZUp);

// Binary little-endian PLY: vertex x, y, z (float), red, green, blue (uchar, when coloured), one
// float "scalar_NAME" per vertex field and float "quality" (the vertex field named m.quality, when
// set); face vertex_indices (uint), texcoord (6 floats, MeshLab's layout, when some triangle is
// textured) with texnumber (int) and "comment TextureFile NAME" per texture, and one float
// "scalar_NAME" per face field. Frame comments as WritePly.
void WriteColoredPly(const std::string& path, const TexturedMesh& m);

// glTF 2.0 binary (.glb): one mesh, one primitive per material (TEXCOORD_0 and an embedded PNG
// base-colour texture when textured; COLOR_0 in linear RGB when vertex-coloured), POSITION with
// min/max, uint32 indices; alphaMode BLEND for a material whose texture_alpha is set, else
// OPAQUE. Our z-up frame becomes glTF's y-up (x, z, −y); the origin and CRS go into asset.extras.
// Textures are read from `texture_dir`/texture_file (PNG files).
void WriteGlb(const std::string& path, const TexturedMesh& m, const std::string& texture_dir);

}  // namespace terrainfo
