#pragma once
// An 8-bit interleaved image, row-major, row 0 at the top: the core type texture images, draped
// orthophotos and baked atlases are exchanged in between modules (no OpenImageIO or GDAL types).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace terrainfo {

struct Image8 {
  int width = 0, height = 0;
  int channels = 0;             // 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA (sRGB-coded colour)
  std::vector<uint8_t> pixels;  // width * height * channels

  size_t NumPixels() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  uint8_t* At(int x, int y) {
    return pixels.data() +
           (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
               static_cast<size_t>(channels);
  }
  const uint8_t* At(int x, int y) const {
    return pixels.data() +
           (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
               static_cast<size_t>(channels);
  }
  bool HasAlpha() const { return channels == 2 || channels == 4; }
};

}  // namespace terrainfo
