#pragma once
// The grey field of an enhancement (docs/method.md §6, docs/enhance.md): the display grey g of a
// measure per triangle and per vertex, its area-weighted mean L, and what the bakes and exports
// take from it (atlas triangles, vertex colours, greys on a UV grid).
#include <array>
#include <cstdint>
#include <vector>

#include "src/core/mesh.h"
#include "texture/atlas_bake.h"
#include "texture/blend.h"

namespace terrainfo {

// Grey per triangle, bright = open: g = (1 − s)^power of the measure scaled with `clip` (display
// quantiles c/2, 1 − c/2). Obscurances W are already "1 = open": they are scaled as 1 − W so that
// the same g applies. Unseen (NaN) triangles take g = 0.
std::vector<double> TriangleGrey(const std::vector<double>& values, bool obscurance, double power,
                                 double clip);

struct GreyField {
  std::vector<double> face;    // g per triangle
  std::vector<double> vertex;  // g per vertex (area-weighted mean of incident triangles; 0 if none)
  bool smooth = true;          // corners take the vertex values (else the triangle's own)
  double mean = 0;             // L, area-weighted over the surface as displayed
  // The grey of triangle z's corner k as displayed.
  float Corner(const Mesh& m, size_t z, int k) const {
    return static_cast<float>(smooth ? vertex[m.triangles[z][static_cast<size_t>(k)]] : face[z]);
  }
};

// The field of per-triangle greys `g`; `smooth` = vertex interpolation, else per face.
GreyField MakeGreyField(const Mesh& mesh, std::vector<double> g, bool smooth);

// The atlas triangles (texture/atlas_bake.h) of `triangles`: corner k of triangle z at
// uvs[triangle_uvs[z][k]] with the field's corner grey.
std::vector<AtlasTriangle> AtlasTriangles(const Mesh& mesh, const GreyField& field,
                                          const std::vector<std::array<float, 2>>& uvs,
                                          const std::vector<std::array<uint32_t, 3>>& triangle_uvs,
                                          const std::vector<uint32_t>& triangles);

// Per-vertex colours (sRGB): each vertex's `given` colour blended with its g; without given
// colours a vertex takes the mean grey L as its colour (so grey mode with weight 1 shows g
// itself). Equalize equalises the given colours alone (none when there are none).
std::vector<std::array<uint8_t, 3>> VertexColours(const std::vector<std::array<uint8_t, 3>>& given,
                                                  const GreyField& field,
                                                  const BlendOptions& blend);

// The field's corner greys on `uv_count` UV points (e.g. a DEM's grid corners): point
// triangle_uvs[z][k] takes the grey of triangle z's corner k (the last one written wins); NaN
// where no corner lands.
std::vector<double> UvPointGreys(const Mesh& mesh, const GreyField& field,
                                 const std::vector<std::array<uint32_t, 3>>& triangle_uvs,
                                 size_t uv_count);

}  // namespace terrainfo
