#pragma once
// The channel file (`channel.tfc`, written by `terrainfo channel --keep-channel`): every view's
// row of the visibility channel — the triangles it sees and their areas a_z(v) — stored compactly,
// versioned and checksummed, so that `terrainfo bestviews` (and any independent reader) works
// from exactly the numbers the channel pass measured. The byte layout is documented in
// docs/bestviews.md ("The channel file"); tests/select/read_channel.py reads it independently.
//
// Layout (little-endian): a header (magic "TFCHANNL", version, triangle and view counts, a mesh
// fingerprint, a JSON metadata block, CRC-32), one row per view in view order (nonzero count,
// area encoding, a_t(v), unit, payload length, ids as zig-zag delta varints, areas as varint
// multiples of the unit / float32 / float64, CRC-32), and a footer (magic "TFCHEND.", nonzero
// count, CRC-32). Reading fails with an InputError naming the file and what is wrong (not a
// channel file, unsupported version, truncated, corrupt row, another mesh).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "src/channel/engine.h"
#include "src/core/mesh.h"

namespace terrainfo {

inline constexpr uint32_t kChannelFileVersion = 1;

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32), continued from `crc`.
uint32_t Crc32(const void* data, size_t bytes, uint32_t crc = 0);

// FNV-1a 64 over: vertex count (u64), every vertex's x, y, z float32 bits, triangle count (u64),
// every triangle's three uint32 indices, all little-endian. Identifies the mesh a channel belongs
// to.
uint64_t MeshFingerprint(const Mesh& mesh);

struct ChannelFileHeader {
  uint64_t num_triangles = 0;
  uint64_t num_views = 0;
  uint64_t mesh_fingerprint = 0;
  std::string metadata_json;  // UTF-8 JSON object (cameras, input, view set, area mode; docs)
};

// Streams rows into a file (a staged path: the caller commits it). Rows must come in view order,
// exactly num_views of them, then Finish(). Throws IoError when writing fails.
class ChannelFileWriter {
 public:
  ChannelFileWriter(const std::string& path, const ChannelFileHeader& header);
  ~ChannelFileWriter();
  ChannelFileWriter(const ChannelFileWriter&) = delete;
  ChannelFileWriter& operator=(const ChannelFileWriter&) = delete;

  void Append(const ViewHits& hits);
  void Finish();
  size_t bytes() const { return bytes_; }          // written so far (whole file after Finish)
  size_t row_bytes() const { return row_bytes_; }  // bytes of the rows only
  size_t nonzeros() const { return nonzeros_; }

 private:
  void Write(const void* data, size_t n);
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t views_expected_ = 0, views_written_ = 0;
  size_t bytes_ = 0, row_bytes_ = 0, nonzeros_ = 0;
  std::vector<uint8_t> buffer_;
};

// The whole channel in memory, rows in compressed-sparse-row form.
struct SparseChannel {
  size_t num_triangles = 0;
  std::vector<uint64_t> row_begin{0};  // row v is [row_begin[v], row_begin[v + 1])
  std::vector<uint32_t> ids;           // triangle ids, in the stored order
  std::vector<double> areas;           // a_z(v), exactly as stored
  std::vector<double> totals;          // a_t(v) as stored

  size_t NumViews() const { return totals.size(); }
  size_t NumNonzeros() const { return ids.size(); }
  size_t RowSize(size_t v) const { return row_begin[v + 1] - row_begin[v]; }
  // Appends a row (ids must be < num_triangles).
  void AppendRow(const ViewHits& hits);
  // Row v as ViewHits (ids, areas, total; unit 0).
  void GetRow(size_t v, ViewHits& out) const;
};

struct ChannelFile {
  ChannelFileHeader header;
  SparseChannel channel;
  size_t file_bytes = 0;
};

// Reads and verifies a whole channel file. InputError "PATH: what is wrong" for a file that is not
// a channel file, has another version, is truncated or corrupt (checksum), or holds ids out of
// range.
ChannelFile ReadChannelFile(const std::string& path);

// The same reading and checks, but `channel` keeps only the rows v with keep(v) (in view order;
// its NumViews() is then their number; no `keep`: all rows), and every row, kept or not, is shown
// to visit(header, v, row) in view order as it is read (no `visit`: none). For distributed
// bestviews (docs/mpi.md): each rank keeps its own views and still sees every row once.
using ChannelRowVisitor = std::function<void(const ChannelFileHeader&, size_t, const ViewHits&)>;
ChannelFile ReadChannelFileRows(const std::string& path, const std::function<bool(size_t)>& keep,
                                const ChannelRowVisitor& visit);

// Throws InputError "PATH: ..." when the file was written for another mesh (triangle count or
// fingerprint differ).
void CheckChannelMesh(const std::string& path, const ChannelFileHeader& header, const Mesh& mesh);

}  // namespace terrainfo
