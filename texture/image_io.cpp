// OpenImageIO reading and writing of 8-bit texture images (texture/image_io.h).
#include "texture/image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <filesystem>
#include <memory>
#include <vector>

#include "src/core/error.h"
#include "src/core/memory_budget.h"

namespace terrainfo {

namespace {
// libpng and libjpeg print their own "libpng error: ..." lines on stderr before OpenImageIO returns
// the error, which we report in one line of our own: stderr is closed around the decoder's calls.
// (Textures are read on the main thread; nothing else prints meanwhile.)
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// A PNG's chunks, walked by their headers only: a chunk longer than what is left of the file
// makes libpng allocate its declared length (found by fuzz_image: 383 bytes asked for 1.9 GB), so
// it is refused before the decoder sees the file. Returns "" or what is wrong.
std::string PngChunkProblem(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, f) != 8 || std::memcmp(sig, "\x89PNG\r\n\x1a\n", 8) != 0) {
    std::fclose(f);
    return "";  // not a PNG: the decoder says what it is
  }
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  long at = 8;
  std::string problem;
  while (at + 12 <= size) {
    unsigned char h[8];
    std::fseek(f, at, SEEK_SET);
    if (std::fread(h, 1, 8, f) != 8) break;
    const uint64_t len = uint64_t{h[0]} << 24 | uint64_t{h[1]} << 16 | uint64_t{h[2]} << 8 | h[3];
    const std::string type(reinterpret_cast<const char*>(h + 4), 4);
    if (len > 0x7FFFFFFFu || static_cast<uint64_t>(at) + 12 + len > static_cast<uint64_t>(size)) {
      problem = "chunk '" + type + "' at byte " + std::to_string(at) + " declares " +
                std::to_string(len) + " bytes, more than the file holds (corrupt or truncated)";
      break;
    }
    at += static_cast<long>(12 + len);
    if (type == "IEND") break;
  }
  std::fclose(f);
  return problem;
}

// The JPEG with its metadata segments left out (APP1 Exif/XMP, APP3-APP13 such as IPTC, COM),
// which a texture does not need and which OpenImageIO 2.4's metadata decoders read out of bounds on
// malformed input (found by fuzz_image: a heap-buffer-overflow in decode_iptc_iim). APP0 (JFIF),
// APP2 (ICC) and APP14 (Adobe colour transform) are kept. Empty when `bytes` is not a JPEG; throws
// InputError for a segment that runs past the file.
std::vector<unsigned char> JpegWithoutMetadata(const std::string& path,
                                               const std::vector<unsigned char>& b) {
  std::vector<unsigned char> out;
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return out;
  out.insert(out.end(), b.begin(), b.begin() + 2);
  size_t at = 2;
  while (at + 1 < b.size()) {
    if (b[at] != 0xFF) ThrowInput(path, "corrupt JPEG: no marker at byte " + std::to_string(at));
    size_t m = at + 1;
    while (m < b.size() && b[m] == 0xFF) ++m;  // fill bytes
    if (m >= b.size()) break;
    const unsigned char marker = b[m];
    if (marker == 0xD9 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      out.insert(out.end(), {0xFF, marker});
      at = m + 1;
      if (marker == 0xD9) break;
      continue;
    }
    if (m + 2 >= b.size())
      ThrowInput(path, "corrupt or truncated JPEG: marker segment past the end of the file");
    const size_t len = size_t{b[m + 1]} << 8 | b[m + 2];
    if (len < 2 || m + 1 + len > b.size()) {
      ThrowInput(path, "corrupt or truncated JPEG: a marker segment at byte " + std::to_string(at) +
                           " runs past the end of the file");
    }
    if (marker == 0xDA) {  // start of scan: the entropy-coded data and the rest, as they are
      out.push_back(0xFF);
      out.insert(out.end(), b.begin() + static_cast<long>(m), b.end());
      return out;
    }
    const bool metadata =
        marker == 0xE1 || (marker >= 0xE3 && marker <= 0xED) || marker == 0xEF || marker == 0xFE;
    if (!metadata) {
      out.push_back(0xFF);
      out.insert(out.end(), b.begin() + static_cast<long>(m),
                 b.begin() + static_cast<long>(m + 1 + len));
    }
    at = m + 1 + len;
  }
  return out;
}

// A whole JPEG ends with the end-of-image marker FF D9 (trailing zero padding allowed).
bool EndsWithJpegEoi(const std::vector<unsigned char>& b) {
  size_t n = b.size();
  while (n > 0 && (b[n - 1] == '\0' || b[n - 1] == '\n' || b[n - 1] == '\r' || b[n - 1] == ' '))
    --n;
  return n >= 2 && b[n - 2] == 0xFF && b[n - 1] == 0xD9;
}
}  // namespace

Image8 ReadImage(const std::string& path) {
  if (!std::filesystem::exists(path)) ThrowInput(path, "texture image not found");
  if (const std::string problem = PngChunkProblem(path); !problem.empty())
    ThrowInput(path, problem);
  // JPEGs reach the decoder from memory, without their metadata segments (see JpegWithoutMetadata).
  std::vector<unsigned char> jpeg;
  bool jpeg_whole = true;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    unsigned char head[2] = {0, 0};
    const bool is_jpeg = f && std::fread(head, 1, 2, f) == 2 && head[0] == 0xFF && head[1] == 0xD8;
    if (is_jpeg) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(path, ec);
      if (!ec && double(size) > double(MemoryBudgetBytes()))
        ThrowInput(path, "file larger than " + MemoryBudgetText());
      std::vector<unsigned char> bytes(ec ? 0 : size);
      std::fseek(f, 0, SEEK_SET);
      bytes.resize(std::fread(bytes.data(), 1, bytes.size(), f));
      jpeg = JpegWithoutMetadata(path, bytes);
      jpeg_whole = EndsWithJpegEoi(bytes);
    }
    if (f) std::fclose(f);
  }
  OIIO::Filesystem::IOMemReader memory(jpeg.data(), jpeg.size());
  std::unique_ptr<OIIO::ImageInput> in;
  {
    QuietStderr quiet;
    in = jpeg.empty() ? OIIO::ImageInput::open(path)
                      : OIIO::ImageInput::open(path, nullptr, &memory);
  }
  if (!in) {
    ThrowInput(path, "is not an image OpenImageIO can read (expected PNG, JPEG or TIFF) (" +
                         OIIO::geterror() + ")");
  }
  const OIIO::ImageSpec& spec = in->spec();
  const OIIO::TypeDesc f = spec.format;
  const bool integer8 = f == OIIO::TypeDesc::UINT8, integer16 = f == OIIO::TypeDesc::UINT16;
  if (!(integer8 || integer16) || spec.nchannels < 1 || spec.nchannels > 4) {
    ThrowInput(path,
               std::string("unsupported pixel format (") + f.c_str() + ", " +
                   std::to_string(spec.nchannels) +
                   " channels); expected 8- or 16-bit unsigned grey, grey+alpha, RGB or RGBA");
  }
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
    ThrowInput(path, "unsupported image shape (expected a 2-D image)");
  }
  // The header's size is checked before anything is allocated (docs/cli.md, "Limits").
  const double pixels = double(spec.width) * double(spec.height);
  const double bytes = pixels * spec.nchannels;
  const std::string size = std::to_string(spec.width) + " x " + std::to_string(spec.height);
  if (pixels > kMaxTexturePixels) {
    ThrowInput(path, "the header says " + size + " pixels, above the texture limit of " +
                         std::to_string(kMaxTexturePixels) + " pixels (16384 x 16384)");
  }
  if (bytes > double(MemoryBudgetBytes())) {
    ThrowInput(path, "the header says " + size + " pixels (" + FormatBytes(bytes) + "), above " +
                         MemoryBudgetText());
  }
  std::error_code ec;
  const double file_bytes = double(std::filesystem::file_size(path, ec));
  // Deflate cannot compress by more than about 1032:1: a PNG smaller than that is not whole.
  if (!ec && std::string(in->format_name()) == "png" &&
      file_bytes * 1032.0 < bytes * (integer16 ? 2 : 1)) {
    ThrowInput(path, "the header says " + size + " pixels, but the file holds only " +
                         std::to_string(static_cast<long long>(file_bytes)) +
                         " bytes (corrupt or truncated)");
  }
  Image8 image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(image.NumPixels() * static_cast<size_t>(image.channels));
  bool read = false;
  {
    QuietStderr quiet;
    read = in->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data()) &&
           !in->has_error();
  }
  if (!read) {
    ThrowInput(path, "cannot read the image's pixels (corrupt or truncated file) (" +
                         in->geterror() + ")");
  }
  const std::string format = in->format_name();
  in->close();
  // libjpeg takes a JPEG that ends early for a warning and fills the rest with grey: refused.
  if (format == "jpeg" && !jpeg_whole) {
    ThrowInput(path, "truncated JPEG (no end-of-image marker): part of the image is missing");
  }
  return image;
}

void WritePng(const std::string& path, const Image8& image) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError(path + ": cannot create a PNG writer");
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) ||
      !out->close()) {
    throw IoError(path + ": cannot write the PNG (" + out->geterror() + ")");
  }
}

void WriteJpeg(const std::string& path, const Image8& image, int quality) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError(path + ": cannot create a JPEG writer");
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  spec.attribute("Compression", "jpeg:" + std::to_string(quality));
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) ||
      !out->close()) {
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
  if (!OIIO::ImageBufAlgo::resize(small, buf))
    throw Error("downsampling an image failed: " + small.geterror());
  Image8 out{w, h, in.channels,
             std::vector<uint8_t>(static_cast<size_t>(w) * static_cast<size_t>(h) *
                                  static_cast<size_t>(in.channels))};
  small.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, out.pixels.data());
  return out;
}

}  // namespace terrainfo
