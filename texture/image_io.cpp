// OpenImageIO reading and writing of 8-bit texture images (texture/image_io.h).
#include "texture/image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

#include <filesystem>

#include "core/error.h"

namespace terrainfo {

Image8 ReadImage(const std::string& path) {
  if (!std::filesystem::exists(path)) ThrowInput(path, "texture image not found");
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    ThrowInput(path, "is not an image OpenImageIO can read (expected PNG, JPEG or TIFF) (" +
                         OIIO::geterror() + ")");
  }
  const OIIO::ImageSpec& spec = in->spec();
  const OIIO::TypeDesc f = spec.format;
  const bool integer8 = f == OIIO::TypeDesc::UINT8, integer16 = f == OIIO::TypeDesc::UINT16;
  if (!(integer8 || integer16) || spec.nchannels < 1 || spec.nchannels > 4) {
    ThrowInput(path, std::string("unsupported pixel format (") + f.c_str() + ", " +
                         std::to_string(spec.nchannels) +
                         " channels); expected 8- or 16-bit unsigned grey, grey+alpha, RGB or RGBA");
  }
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
    ThrowInput(path, "unsupported image shape (expected a 2-D image)");
  }
  Image8 image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(image.NumPixels() * static_cast<size_t>(image.channels));
  if (!in->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    ThrowInput(path, "cannot read the image's pixels (corrupt or truncated file?) (" +
                         in->geterror() + ")");
  }
  in->close();
  return image;
}

void WritePng(const std::string& path, const Image8& image) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError(path + ": cannot create a PNG writer");
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !out->close()) {
    throw IoError(path + ": cannot write the PNG (" + out->geterror() + ")");
  }
}

void WriteJpeg(const std::string& path, const Image8& image, int quality) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError(path + ": cannot create a JPEG writer");
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  spec.attribute("Compression", "jpeg:" + std::to_string(quality));
  if (!out->open(path, spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !out->close()) {
    throw IoError(path + ": cannot write the JPEG (" + out->geterror() + ")");
  }
}

Image8 DownsampleToFit(const Image8& in, int max_side) {
  if (std::max(in.width, in.height) <= max_side) return in;
  const double s = static_cast<double>(max_side) / std::max(in.width, in.height);
  const int w = std::max(1, static_cast<int>(std::lround(in.width * s)));
  const int h = std::max(1, static_cast<int>(std::lround(in.height * s)));
  const OIIO::ImageSpec spec(in.width, in.height, in.channels, OIIO::TypeDesc::UINT8);
  const OIIO::ImageBuf buf(spec, const_cast<uint8_t*>(in.pixels.data()));
  OIIO::ImageBuf small(OIIO::ImageSpec(w, h, in.channels, OIIO::TypeDesc::UINT8));
  if (!OIIO::ImageBufAlgo::resize(small, buf)) throw Error("downsampling an image failed: " + small.geterror());
  Image8 out{w, h, in.channels, std::vector<uint8_t>(static_cast<size_t>(w) * static_cast<size_t>(h) *
                                                      static_cast<size_t>(in.channels))};
  small.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, out.pixels.data());
  return out;
}

}  // namespace terrainfo
