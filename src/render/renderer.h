#pragma once
// Offscreen rendering of a mesh from a Camera with OSMesa (Mesa's software renderer, llvmpipe):
// no display, no X, no libGL (docs/render.md).
//
// Contract.
//  - The camera's intrinsics are used exactly: pixel (i, j) of the image is the window pixel whose
//    centre is at pixel coordinates (i + 0.5, j + 0.5) of Camera::Project (x right, y down, row 0
//    at the top), the same sampling convention as the channel's rasterizer. Lens distortion is
//    ignored (a pinhole, like the channel).
//  - Near and far planes come from the scene's depth range in the camera frame (vertices and
//    markers), unless given.
//  - Colour per triangle, in this order: a grey value (RenderScene::triangle_grey, when given);
//    the material's texture at the corner UVs (when the material has an image and the triangle
//    UVs); the vertex colours; the material's diffuse colour; RenderOptions::default_color.
//    (RenderScene::triangle_colors, when given, come right after the grey values.)
//    Colours are shown as they are (no lighting) unless `headlight` is on: a Lambert term of a
//    light at the eye, two-sided, so that measure renders keep their exact grey values by default.
//  - Both sides of every triangle are drawn (no culling).
//  - Textures are uploaded as 8-bit RGB/RGBA with mipmaps (trilinear filtering); one larger than
//    GL_MAX_TEXTURE_SIZE (or RenderOptions::max_texture_side) is downsampled first (OpenImageIO)
//    and a note says so.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/image.h"
#include "src/core/mesh.h"

namespace terrainfo {

// A small sphere drawn in a flat colour (viewpoints in a view-sphere image).
struct RenderMarker {
  Vec3d center;                             // mesh frame, metres
  double radius_m = 1;                      // metres
  std::array<uint8_t, 3> color{255, 0, 0};  // sRGB
};

// What to draw. Pointers are borrowed for the call; empty vectors mean "not given".
struct RenderScene {
  const Mesh* mesh = nullptr;         // required
  std::vector<double> triangle_grey;  // per triangle, [0, 1]; NaN: unseen colour
  std::vector<double> vertex_grey;    // per vertex, [0, 1] (smooth grey), NaN: unseen
  std::vector<std::array<uint8_t, 3>> triangle_colors;  // per triangle, sRGB (flat; after grey)
  std::vector<std::array<uint8_t, 3>> vertex_colors;    // per vertex, sRGB
  std::vector<std::array<float, 2>> uvs;                // (u, v), v up
  std::vector<std::array<uint32_t, 3>> triangle_uvs;    // per triangle corner, into uvs
  std::vector<uint32_t> triangle_material;              // per triangle, 0xFFFFFFFF: none
  std::vector<std::array<uint8_t, 3>> material_colors;  // per material, sRGB
  std::vector<const Image8*> material_textures;         // per material, nullptr: none
  std::vector<RenderMarker> markers;
};

struct RenderOptions {
  std::array<uint8_t, 4> background{255, 255, 255, 255};  // RGBA, sRGB
  std::array<uint8_t, 3> default_color{200, 200, 200};    // triangles with no colour source
  std::array<uint8_t, 3> unseen_color{40, 40, 120};       // grey NaN (triangle never seen)
  bool headlight = false;    // Lambert shading, light at the eye (off: exact colours)
  double near_m = 0;         // near plane, metres (0: from the scene's depth range)
  double far_m = 0;          // far plane, metres (0: from the scene's depth range)
  int max_texture_side = 0;  // textures above this side are downsampled (0: GL_MAX_TEXTURE_SIZE)
  void Check() const;        // InputError naming the wrong field
};

struct RenderResult {
  Image8 image;                    // RGBA, camera width × height, row 0 at the top
  std::vector<std::string> notes;  // e.g. a downsampled texture
  std::string gl_renderer;         // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_version;          // GL_VERSION
  int max_texture_size = 0;        // GL_MAX_TEXTURE_SIZE
  double seconds = 0;              // context, upload, draw and read-back
};

// Renders `scene` from `camera`. Throws InputError for a bad camera (size 0, or larger than the GL
// viewport limit), a scene whose arrays do not match the mesh, or bad options; Error when no
// OSMesa context can be created (see OffscreenAvailable).
RenderResult RenderView(const RenderScene& scene, const Camera& camera,
                        const RenderOptions& options = {});

// Whether an OSMesa context can be created here; the reason when not.
std::optional<std::string> OffscreenUnavailable();

}  // namespace terrainfo
