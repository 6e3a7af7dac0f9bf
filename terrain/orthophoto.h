#pragma once
// Orthophotos on DEMs (GDAL): draping a georeferenced image on a DEM's grid, and writing an
// enhanced orthophoto on the orthophoto's own grid (docs/enhance.md, "DEM + orthophoto").
//
// Contract.
//  - An orthophoto is any raster GDAL reads with 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA)
//    bands of 8-bit unsigned pixels (GDAL Byte); anything else is an unsupported pixel format.
//    Its nodata value and alpha band mark pixels without data.
//  - Both rasters need a CRS, or neither (then they share one); both must be north-up (no
//    rotation terms). When the CRS or the grid differs, GDAL's warper reprojects and resamples
//    (bilinear for colours).
//  - Partial overlap is allowed: where the orthophoto has no data the draped texture is transparent
//    (alpha 0) and counted (FillWithoutData makes it opaque); no overlap at all is an InputError.
//  - The draped texture covers exactly the DEM's extent, north up, at about the orthophoto's own
//    resolution (at most max_texture_side texels a side): DEM corner (col, row) has
//    UV (col / W, 1 − row / H).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "src/core/image.h"
#include "src/core/mesh.h"

namespace terrainfo {

struct OrthoOptions {
  int max_texture_side = 8192;  // texels, 16 to 32768
  bool quiet = true;            // false: the warp's progress on stderr
  void Check() const;
};

struct DrapedTexture {
  Image8 image;         // RGBA, north-up over the DEM's extent
  double coverage = 0;  // share of texels with orthophoto data
  int ortho_width = 0, ortho_height = 0, ortho_bands = 0;
  std::string ortho_crs_name;  // "" when none
  bool reprojected = false;    // the CRS differs from the DEM's
};

// Reads, checks and drapes `path` on the grid. InputError for a missing or unreadable file, an
// unsupported pixel format, a CRS on one side only, a rotated grid, or no overlap.
DrapedTexture DrapeOrthophoto(const std::string& path, const DemGrid& grid,
                              const OrthoOptions& options = {});

// Makes a draped RGBA texture opaque for export: texels without data (alpha 0) become mid-grey
// (128, 128, 128), those at the edge of the data (alpha between) their colour composited over
// mid-grey, so that viewers which ignore alpha (glTF OPAQUE materials, MeshLab, Blender) show no
// black where the orthophoto ends, and an enhancement still shades the terrain there.
void FillWithoutData(Image8& image);

// UVs of a DEM mesh (see the contract): one UV per grid corner, corner (c, r) at index
// r·(W + 1) + c, and the corners of every triangle in the DemGrid's numbering.
void DemUvs(const DemGrid& grid, size_t triangles, std::vector<std::array<float, 2>>& uvs,
            std::vector<std::array<uint32_t, 3>>& triangle_uvs);

struct EnhancedOrtho {
  uint64_t pixels = 0;           // orthophoto pixels
  uint64_t enhanced_pixels = 0;  // pixels the DEM covers (blended)
  uint64_t outside_pixels = 0;   // pixels outside the DEM (or on its nodata), kept as they were
};

// Resamples a grey field given on the DEM's corners (smooth = true: (W + 1)(H + 1) values,
// bilinear) or cells (smooth = false: W·H values, nearest) onto the orthophoto's own grid (NaN
// where the DEM has no value), lets `blend` change the orthophoto's pixels (band-interleaved
// Image8, the grey field row-major on the same grid), and writes a GeoTIFF at `out_path` with the
// orthophoto's size, bands, geotransform, CRS and nodata. Throws InputError / IoError.
EnhancedOrtho WriteEnhancedOrthophoto(
    const std::string& ortho_path, const DemGrid& grid, const std::vector<double>& grey,
    bool smooth, const std::function<void(Image8&, const std::vector<float>&)>& blend,
    const std::string& out_path, bool quiet = true);

}  // namespace terrainfo
