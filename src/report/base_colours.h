#pragma once
// The model's own colours for the report's viewer (docs/report.md, "Original texture").
//
// A file:// page cannot upload its image files to WebGL (Chromium taints them as cross-origin),
// and decimation discards UVs, so the viewer shows the texture as per-vertex colours: each
// triangle's mean colour is computed here at full resolution, carried through decimation as a
// per-triangle field, and averaged to the vertices by area.
#include <array>
#include <cstdint>
#include <vector>

#include "src/core/image.h"
#include "src/core/mesh.h"

namespace terrainfo {

// Where a triangle's colour comes from, in this order (as `terrainfo render`): the texture of its
// material at its corners' UVs, the vertex colours, the material's Kd.
struct ColourSources {
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::array<float, 2>> uvs;              // (u, v), v up; repeat outside [0, 1]
  std::vector<std::array<uint32_t, 3>> triangle_uvs;  // per triangle (kNone: corner has none)
  std::vector<uint32_t> triangle_material;         // per triangle, into the two below (kNone: none)
  std::vector<const Image8*> material_images;      // per material; nullptr: no texture
  std::vector<std::array<double, 3>> material_kd;  // per material, 0..1
  std::vector<bool> material_has_kd;               // per material: Kd was given (defined material)
  std::vector<std::array<uint8_t, 3>> vertex_colors;  // sRGB 0..255 per vertex; empty when none
};

// Bilinear sample (texel centres at (i + ½)/W, row 0 at v = 1, repeat wrap) of an 8-bit image:
// r, g, b premultiplied by alpha (sRGB-coded, 0..1) and alpha in 0..1 (1 without an alpha
// channel); the colour is {r, g, b} / alpha.
std::array<double, 4> SampleBilinear(const Image8& image, double u, double v);

// Mean sRGB colour (0..1) of every triangle: for a textured triangle the alpha-weighted mean of 7
// bilinear samples — the corners (weight 3/60 each), the edge midpoints (8/60) and the centroid
// (27/60), the 7-point rule that integrates cubic fields exactly over a triangle — else the mean of
// its vertex colours, else its material's Kd. NaN (all three) where none applies or every
// texture sample is transparent (an orthophoto's no-data). Returns {r, g, b} as three fields.
std::array<std::vector<double>, 3> TriangleColours(const Mesh& mesh, const ColourSources& sources);

// The viewer's geometry for a model shown with its real textures (meshes within the viewer's
// budget): a mesh vertex is split into one viewer vertex per distinct (vertex, UV corner) it is
// used with, so that UVs can be per vertex, and triangles are grouped by texture image.
struct TexturedViewerMesh {
  struct Group {
    uint32_t first_triangle = 0, count = 0;
    int texture = -1;  // index into the distinct images; -1: no texture (per-vertex colours)
  };
  std::vector<uint32_t> source_vertex;             // per viewer vertex: the mesh vertex it copies
  std::vector<std::array<float, 2>> uvs;           // per viewer vertex ((0, 0) when untextured)
  std::vector<uint8_t> textured;                   // per viewer vertex: 1 when its triangles are
  std::vector<std::array<uint32_t, 3>> triangles;  // in viewer vertices, group by group
  std::vector<uint32_t> source_triangle;           // per viewer triangle: the mesh triangle
  std::vector<Group> groups;                       // in increasing texture order, -1 last
  std::vector<const Image8*> images;               // the distinct images, as indexed by groups
};
// `coloured` (optional, per triangle): false keeps a triangle out of the textured groups (e.g. one
// entirely on an orthophoto's no-data, which the viewer then shows with the tint).
TexturedViewerMesh SplitForTextures(const Mesh& mesh, const ColourSources& sources,
                                    const std::vector<bool>& coloured = {});

}  // namespace terrainfo
