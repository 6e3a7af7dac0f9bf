// ReadImage on hostile files (texture/image_io.h): sizes from the header checked before anything is
// allocated, truncated files refused (docs/cli.md, "Limits").
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/core/image.h"
#include "test_config.h"
#include "tests/test_util.h"
#include "texture/image_io.h"

namespace terrainfo {
namespace {

namespace fs = std::filesystem;

// A PNG chunk: length, type, data, CRC-32 (computed here: no zlib needed for IHDR/IEND).
std::string Chunk(const std::string& type, const std::string& data) {
  auto be32 = [](uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : type + data) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return be32(static_cast<uint32_t>(data.size())) + type + data + be32(~crc);
}

// A zlib stream of no bytes (the IDAT of the files below).
const std::string kEmptyZlib("\x78\x9c\x03\x00\x00\x00\x00\x01", 8);

std::string Message(const std::string& path) {
  try {
    ReadImage(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Image8 Checker(int w, int h) {
  Image8 im;
  im.width = w, im.height = h, im.channels = 3;
  im.pixels.resize(size_t(w) * h * 3);
  for (size_t k = 0; k < im.pixels.size(); ++k)
    im.pixels[k] = static_cast<uint8_t>((k * 7919) % 251);
  return im;
}

TEST(ImageLimits, AHugeHeaderIsRefusedBeforeAnyAllocation) {
  test::TempDir tmp;
  // 65 bytes claiming 65535 x 65535 RGB (12.9 GB).
  const std::string ihdr =
      std::string{0, 0, char(0xFF), char(0xFF), 0, 0, char(0xFF), char(0xFF), 8, 2, 0, 0, 0};
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + Chunk("IHDR", ihdr) +
                          Chunk("IDAT", kEmptyZlib) + Chunk("IEND", "");
  ASSERT_EQ(png.size(), 65u);
  test::WriteText(tmp.path() / "huge.png", png);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string m = Message(tmp.File("huge.png"));
  EXPECT_NE(m.find("the header says 65535 x 65535 pixels, above the texture limit"),
            std::string::npos)
      << m;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(ImageLimits, APngTooSmallForItsHeaderIsRefused) {
  test::TempDir tmp;
  // 8000 x 8000 RGB (192 MB) cannot come from a 65-byte file: deflate compresses at most ~1032:1.
  const std::string ihdr = std::string{0, 0, 0x1F, 0x40, 0, 0, 0x1F, 0x40, 8, 2, 0, 0, 0};
  test::WriteText(tmp.path() / "small.png", std::string("\x89PNG\r\n\x1a\n", 8) +
                                                Chunk("IHDR", ihdr) + Chunk("IDAT", kEmptyZlib) +
                                                Chunk("IEND", ""));
  const std::string m = Message(tmp.File("small.png"));
  EXPECT_NE(m.find("but the file holds only"), std::string::npos) << m;
}

TEST(ImageLimits, TheMemoryBudgetBoundsTheImage) {
  test::TempDir tmp;
  WritePng(tmp.File("a.png"), Checker(1024, 1024));
  ::setenv("TERRAINFO_MAX_MEMORY_MB", "1", 1);
  const std::string m = Message(tmp.File("a.png"));
  ::unsetenv("TERRAINFO_MAX_MEMORY_MB");
  EXPECT_NE(m.find("1024 x 1024 pixels (3 MB), above the memory budget of 1 MB"), std::string::npos)
      << m;
  EXPECT_EQ(Message(tmp.File("a.png")), "");  // within the default budget
}

TEST(ImageLimits, TruncatedImagesAreErrorsNotGrey) {
  test::TempDir tmp;
  WriteJpeg(tmp.File("a.jpg"), Checker(256, 256), 90);
  WritePng(tmp.File("a.png"), Checker(256, 256));
  for (const char* name : {"a.jpg", "a.png"}) {
    const std::string whole = test::ReadFile(tmp.path() / name);
    test::WriteText(tmp.path() / (std::string("cut_") + name),
                    whole.substr(0, whole.size() * 3 / 4));
    EXPECT_EQ(Message(tmp.File(name)), "") << name;
    const std::string m = Message(tmp.File(std::string("cut_") + name));
    EXPECT_NE(m.find("truncated"), std::string::npos) << name << ": " << m;
  }
}

// A fuzzing pass in every test run (tests/fuzz/fuzz_image.cpp is the coverage-guided one): random
// byte flips, insertions and truncations of real PNG, JPEG and TIFF files. Each must be read or
// refused with InputError; anything else (a crash, another exception, a sanitizer report in the
// sanitizer build) fails.
TEST(ImageLimits, MutatedImagesAreReadOrRefusedNeverCrash) {
  test::TempDir tmp;
  const std::vector<std::string> seeds = {
      std::string(TERRAINFO_TESTS_DIR) + "/fuzz/corpus/image/checker.png",
      std::string(TERRAINFO_TESTS_DIR) + "/fuzz/corpus/image/checker.jpg",
      std::string(TERRAINFO_TESTS_DIR) + "/fuzz/corpus/image/rgba16.tif"};
  std::mt19937 rng(20261220);
  int read = 0, refused = 0;
  ::setenv("TERRAINFO_MAX_MEMORY_MB", "256", 1);
  for (const std::string& seed : seeds) {
    const std::string original = test::ReadFile(seed);
    ASSERT_FALSE(original.empty()) << seed;
    for (int trial = 0; trial < 300; ++trial) {
      std::string m = original;
      const int edits = 1 + static_cast<int>(rng() % 8);
      for (int e = 0; e < edits && !m.empty(); ++e) {
        const size_t at = rng() % m.size();
        switch (rng() % 4) {
          case 0: m[at] = static_cast<char>(rng()); break;                       // flip a byte
          case 1: m[at] = static_cast<char>(m[at] ^ (1 << (rng() % 8))); break;  // flip a bit
          case 2: m.insert(at, std::string(1 + rng() % 16, static_cast<char>(rng()))); break;
          default: m.resize(at); break;  // truncate
        }
      }
      const std::string path =
          tmp.File("m" + std::to_string(trial) + fs::path(seed).extension().string());
      test::WriteText(path, m);
      try {
        const Image8 im = ReadImage(path);
        EXPECT_EQ(im.pixels.size(), im.NumPixels() * static_cast<size_t>(im.channels));
        ++read;
      } catch (const InputError&) {
        ++refused;
      }
      fs::remove(path);
    }
  }
  ::unsetenv("TERRAINFO_MAX_MEMORY_MB");
  std::printf("900 mutated images: %d read, %d refused with InputError\n", read, refused);
  EXPECT_GT(refused, 0);
}

// An input fuzz_image found (kept in tests/fuzz/corpus/image): a PNG chunk declaring 1.9 GB in a
// 383-byte file, which libpng allocated. Refused from the chunk headers, quickly.
TEST(ImageLimits, APngChunkLongerThanTheFileIsRefused) {
  const std::string dir = std::string(TERRAINFO_TESTS_DIR) + "/fuzz/corpus/image/";
  const auto t0 = std::chrono::steady_clock::now();
  const std::string m = Message(dir + "regress_chunk_length.png");
  EXPECT_NE(m.find("declares 1879048305 bytes, more than the file holds"), std::string::npos) << m;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

// JPEGs are decoded without their metadata segments (fuzz_image found OpenImageIO 2.4's IPTC
// decoder reading past its buffer): the same pixels with Exif, IPTC and comment segments as
// without, and a segment that runs past the file is refused.
TEST(ImageLimits, JpegMetadataIsLeftOutNotDecoded) {
  test::TempDir tmp;
  WriteJpeg(tmp.File("a.jpg"), Checker(64, 48), 90);
  const std::string plain = test::ReadFile(tmp.path() / "a.jpg");
  const auto segment = [](unsigned char marker, const std::string& body) {
    const size_t n = body.size() + 2;
    return std::string{char(0xFF), char(marker), char(n >> 8), char(n & 0xFF)} + body;
  };
  const std::string iptc = std::string("Photoshop 3.0\0", 14) + "8BIM\x04\x04" +
                           std::string(2, '\0') + std::string("\0\0\0\x4b", 4) +
                           "\x1c\x02\x78\x00\x46" + "short";
  const std::string with = plain.substr(0, 2) + segment(0xE1, std::string("Exif\0\0MM", 8)) +
                           segment(0xED, iptc) + segment(0xFE, "a comment") + plain.substr(2);
  test::WriteText(tmp.path() / "meta.jpg", with);
  const Image8 a = ReadImage(tmp.File("a.jpg")), b = ReadImage(tmp.File("meta.jpg"));
  EXPECT_EQ(a.width, b.width);
  EXPECT_TRUE(a.pixels == b.pixels);
  test::WriteText(tmp.path() / "long.jpg", plain.substr(0, 2) +
                                               std::string{char(0xFF), char(0xED), char(0x7F), 0} +
                                               "x" + plain.substr(2));
  EXPECT_NE(Message(tmp.File("long.jpg")).find("runs past the end of the file"), std::string::npos);
}

}  // namespace
}  // namespace terrainfo
