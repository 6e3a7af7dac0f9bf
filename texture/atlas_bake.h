#pragma once
// Baking an enhancement into a mesh's own texture atlas (docs/method.md §6 "Baking").
//
// Contract. Texel (i, j) (column i, row j, row 0 at the top) has its centre at
// u = (i + ½)/W, v = 1 − (j + ½)/H (v up, as in OBJ). Every triangle is rasterised in UV space:
// a texel whose centre lies inside it (edges included) takes g interpolated barycentrically from
// the triangle's three corner values; where triangles overlap in UV space the one listed last
// wins. Texels no triangle covers take the g of the nearest covered texel (breadth-first over
// the 8-neighbourhood, ties in scan order), so bilinear filtering and every mipmap level at a
// seam blend enhanced texels only: no dark or unenhanced cracks. Then every texel is blended with
// its own texture colour (texture/blend.h); alpha is kept. Deterministic for any thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "src/core/image.h"
#include "texture/blend.h"

namespace terrainfo {

struct AtlasTriangle {
  std::array<std::array<float, 2>, 3> uv;  // (u, v) per corner, v up
  std::array<float, 3> g;                  // grey value per corner, [0, 1]
};

struct BakeOptions {
  BlendOptions blend;  // mode (not equalize), weight, opacity, L
  int threads = 0;     // 0 = all hardware threads
  void Check() const;  // FieldError naming the wrong field
};

struct BakeResult {
  Image8 image;                 // same size and channels as the texture
  uint64_t covered_texels = 0;  // texels whose centre some triangle covers
  uint64_t padded_texels = 0;   // texels filled from their nearest covered texel
};

// The per-texel grey field of the contract (covered and padded), row-major W×H; `covered` gets 1
// for texels some triangle covers. All texels take `fill` when no triangle covers any texel.
std::vector<float> BakeGreyField(int width, int height, const std::vector<AtlasTriangle>& triangles,
                                 int threads, std::vector<uint8_t>& covered, float fill);

// Bakes `triangles` into a copy of `texture` (1 to 4 channels; grey textures blend as grey).
BakeResult BakeAtlas(const Image8& texture, const std::vector<AtlasTriangle>& triangles,
                     const BakeOptions& options);

// Blends a texture with a per-texel grey field (size W×H); used by BakeAtlas and for orthophotos.
// Texels with a NaN grey keep their colour.
Image8 BlendImage(const Image8& texture, const std::vector<float>& grey, const BlendOptions& blend,
                  int threads);

}  // namespace terrainfo
