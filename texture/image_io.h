#pragma once
// Texture images in and out (OpenImageIO): 8-bit sRGB-coded pixels in core Image8.
#include <string>

#include "src/core/image.h"

namespace terrainfo {

// Reads any image OpenImageIO reads (PNG, JPEG, TIFF, ...) with 1 to 4 channels of 8- or 16-bit
// unsigned integers (16-bit is scaled to 8-bit). InputError "FILE: what is wrong" for a missing or
// unreadable file and for an unsupported pixel format (floating point, signed, more than 4
// channels), naming the format found.
Image8 ReadImage(const std::string& path);
// The largest texture ReadImage accepts, in pixels (16384 x 16384); also within the memory budget.
constexpr double kMaxTexturePixels = 16384.0 * 16384.0;

// Writes an 8-bit PNG (any channel count 1 to 4). IoError on failure.
void WritePng(const std::string& path, const Image8& image);
// Writes an 8-bit JPEG (1 or 3 channels) at `quality` (1 to 100). IoError on failure.
void WriteJpeg(const std::string& path, const Image8& image, int quality = 90);

// The image scaled down (OpenImageIO's filtered resize) so that its longer side is at most
// max_side, keeping the aspect ratio; a copy when it already fits.
Image8 DownsampleToFit(const Image8& image, int max_side);

}  // namespace terrainfo
