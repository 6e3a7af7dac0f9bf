// The channel file (src/channel/channel_file.h): exact round trip of every area encoding, its
// size, and a clear InputError for a corrupt, truncated, foreign, newer or mismatched file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <random>

#include "src/channel/channel_file.h"
#include "src/core/error.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

std::vector<ViewHits> Rows(std::mt19937_64& rng, size_t nz) {
  std::vector<ViewHits> rows(4);
  for (size_t v = 0; v < rows.size(); ++v) {
    ViewHits& h = rows[v];
    for (uint32_t z = 0; z < nz; ++z) {
      if (rng() % 3 != 0) continue;
      h.ids.push_back(static_cast<uint32_t>((z * 7919u) % nz));  // not sorted: negative deltas
      const double k = double(1 + rng() % 300);
      h.areas.push_back(v == 0   ? k
                        : v == 1 ? k * 0.25
                        : v == 2 ? static_cast<float>(k / 7)
                                 : k / 7);
      h.total += h.areas.back();
    }
    h.unit = v == 0 ? 1.0 : v == 1 ? 0.25 : 0.0;
  }
  rows[3].ids.clear(), rows[3].areas.clear(), rows[3].total = 0;  // a view that saw nothing
  return rows;
}

ChannelFileHeader Header(size_t nz, size_t nv, const Mesh* mesh = nullptr) {
  ChannelFileHeader h;
  h.num_triangles = nz;
  h.num_views = nv;
  h.mesh_fingerprint = mesh ? MeshFingerprint(*mesh) : 12345;
  h.metadata_json = R"({"cameras":[]})";
  return h;
}

std::string WriteFile(const std::string& path, const std::vector<ViewHits>& rows, size_t nz,
                      size_t* row_bytes = nullptr) {
  ChannelFileWriter w(path, Header(nz, rows.size()));
  for (const ViewHits& r : rows) w.Append(r);
  w.Finish();
  if (row_bytes) *row_bytes = w.row_bytes();
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Overwrite(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadChannelFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ChannelFile, RoundTripIsExactForEveryEncoding) {
  std::mt19937_64 rng(3);
  const test::TempDir dir;
  const std::vector<ViewHits> rows = Rows(rng, 500);
  WriteFile(dir.File("c.tfc"), rows, 500);
  const ChannelFile f = ReadChannelFile(dir.File("c.tfc"));
  EXPECT_EQ(f.header.num_triangles, 500u);
  EXPECT_EQ(f.header.metadata_json, R"({"cameras":[]})");
  ASSERT_EQ(f.channel.NumViews(), rows.size());
  ViewHits got;
  for (size_t v = 0; v < rows.size(); ++v) {
    f.channel.GetRow(v, got);
    EXPECT_EQ(got.ids, rows[v].ids);
    EXPECT_EQ(got.areas, rows[v].areas);  // bitwise
    EXPECT_EQ(got.total, rows[v].total);
  }
}

TEST(ChannelFile, PixelCountsCostAtMostFourBytesPerNonzero) {
  // Rows in scan order (ids mostly increasing by small steps), counts below 128.
  ViewHits h;
  for (uint32_t z = 0; z < 100000; z += 1 + z % 3) {
    h.ids.push_back(z);
    h.areas.push_back(double(1 + z % 100));
  }
  h.unit = 1;
  const test::TempDir dir;
  size_t row_bytes = 0;
  WriteFile(dir.File("c.tfc"), {h}, 100000, &row_bytes);
  EXPECT_LE(double(row_bytes) / double(h.ids.size()), 2.01);
}

TEST(ChannelFile, CorruptTruncatedAndForeignFilesAreRejected) {
  std::mt19937_64 rng(5);
  const test::TempDir dir;
  const std::string path = dir.File("c.tfc");
  const std::string good = WriteFile(path, Rows(rng, 300), 300);
  std::string bad = good;
  bad[bad.size() / 2] ^= 0x10;  // a bit flip inside a row
  Overwrite(path, bad);
  EXPECT_NE(ErrorOf(path).find("corrupt: checksum mismatch in the row of view"), std::string::npos)
      << ErrorOf(path);
  EXPECT_NE(ErrorOf(path).find(path), std::string::npos);
  Overwrite(path, good.substr(0, good.size() - 30));
  EXPECT_NE(ErrorOf(path).find("truncated"), std::string::npos) << ErrorOf(path);
  Overwrite(path, good.substr(0, 20));
  EXPECT_NE(ErrorOf(path).find("truncated"), std::string::npos) << ErrorOf(path);
  Overwrite(path, "P3\n# not a channel\n" + good.substr(20));
  EXPECT_NE(ErrorOf(path).find("not a terrainfo channel file"), std::string::npos) << ErrorOf(path);
  bad = good;
  bad[8] = 2;  // version 2
  Overwrite(path, bad);
  EXPECT_NE(ErrorOf(path).find("channel file version 2"), std::string::npos) << ErrorOf(path);
  bad = good;
  bad[30] ^= 1;  // header field
  Overwrite(path, bad);
  EXPECT_NE(ErrorOf(path).find("header's checksum"), std::string::npos) << ErrorOf(path);
  Overwrite(path, good + "x");
  EXPECT_NE(ErrorOf(path).find("after the footer"), std::string::npos) << ErrorOf(path);
  EXPECT_NE(ErrorOf(dir.File("missing.tfc")).find("cannot open"), std::string::npos);
}

TEST(ChannelFile, AnotherMeshIsRejected) {
  const Mesh mesh = test::SyntheticTerrain(4, 4);
  Mesh moved = mesh;
  moved.vertices[3].z += 0.5f;
  const ChannelFileHeader h = Header(mesh.NumTriangles(), 1, &mesh);
  EXPECT_NO_THROW(CheckChannelMesh("c.tfc", h, mesh));
  try {
    CheckChannelMesh("c.tfc", h, moved);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.tfc: written for another mesh"), std::string::npos);
  }
  EXPECT_THROW(CheckChannelMesh("c.tfc", h, test::SyntheticTerrain(5, 4)), InputError);
}

TEST(ChannelFile, Crc32IsZlibs) {
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);                // the standard check value
  EXPECT_EQ(Crc32("6789", 4, Crc32("12345", 5)), 0xCBF43926u);  // continued from a running sum
}

}  // namespace
}  // namespace terrainfo
