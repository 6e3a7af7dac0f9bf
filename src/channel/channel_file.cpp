#include "src/channel/channel_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string_view>

#include <zlib.h>

#include "src/channel/area_code.h"
#include "src/channel/row_encoding.h"
#include "src/core/error.h"
#include "src/core/memory_budget.h"
#include "src/core/parallel_for.h"
#include "src/core/tasks.h"

namespace terrainfo {

namespace {

constexpr char kMagic[8] = {'T', 'F', 'C', 'H', 'A', 'N', 'N', 'L'};
constexpr char kEndMagic[8] = {'T', 'F', 'C', 'H', 'E', 'N', 'D', '.'};

void PutVarint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

template <class T>
void PutRaw(std::vector<uint8_t>& out, T value) {  // little-endian hosts (checked in Crc32 users)
  uint8_t b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  out.insert(out.end(), b, b + sizeof(T));
}

// A bounds-checked cursor over the file's bytes; every failure names the file and the place.
class Cursor {
 public:
  Cursor(const std::string& path, const uint8_t* data, size_t size)
      : path_(path), data_(data), size_(size) {}
  size_t pos() const { return pos_; }
  size_t left() const { return size_ - pos_; }
  const uint8_t* at(size_t p) const { return data_ + p; }
  void Need(size_t n, const std::string& where) const {
    if (left() < n) {
      ThrowInput(path_, "truncated: the file ends inside " + where + " (" + std::to_string(size_) +
                            " bytes; written by an interrupted run?)");
    }
  }
  template <class T>
  T Raw(const std::string& where) {
    Need(sizeof(T), where);
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  uint64_t Varint(const std::string& where) {
    uint64_t v = 0;
    if (left() >= 10) {  // room for the longest varint: no bounds check per byte
      for (int shift = 0; shift < 64; shift += 7) {
        const uint8_t b = data_[pos_++];
        v |= static_cast<uint64_t>(b & 0x7F) << shift;
        if (!(b & 0x80)) return v;
      }
      ThrowInput(path_, "corrupt: an over-long number in " + where);
    }
    for (int shift = 0; shift < 64; shift += 7) {
      Need(1, where);
      const uint8_t b = data_[pos_++];
      v |= static_cast<uint64_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) return v;
    }
    ThrowInput(path_, "corrupt: an over-long number in " + where);
  }
  void Skip(size_t n, const std::string& where) {
    Need(n, where);
    pos_ += n;
  }

 private:
  const std::string& path_;
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    ThrowInput(path, "cannot open the channel file (write it with terrainfo channel " +
                         OptionName("keep_channel") + ")");
  const std::streamoff size = in.tellg();
  std::vector<uint8_t> data;
  ResizeOnHugePages(data, static_cast<size_t>(size > 0 ? size : 0));
  in.seekg(0);
  // 64 MiB at a time, with a stop check between (core/stop.h): a channel file can hold gigabytes.
  constexpr size_t kChunk = size_t{64} << 20;
  for (size_t at = 0; at < data.size(); at += kChunk) {
    const size_t n = std::min(kChunk, data.size() - at);
    if (!in.read(reinterpret_cast<char*>(data.data() + at), static_cast<std::streamsize>(n))) {
      throw IoError(path + ": read failed");
    }
    CheckStop();
  }
  return data;
}

ChannelFileHeader ReadHeader(const std::string& path, Cursor& c) {
  if (c.left() < sizeof kMagic || std::memcmp(c.at(0), kMagic, sizeof kMagic) != 0) {
    ThrowInput(path, "not a terrainfo channel file (no TFCHANNL signature)");
  }
  c.Skip(sizeof kMagic, "the header");
  const uint32_t version = c.Raw<uint32_t>("the header");
  if (version != kChannelFileVersion) {
    ThrowInput(path, "channel file version " + std::to_string(version) +
                         "; this terrainfo reads version " + std::to_string(kChannelFileVersion) +
                         " (rewrite it with terrainfo channel " + OptionName("keep_channel") + ")");
  }
  ChannelFileHeader h;
  h.num_triangles = c.Raw<uint64_t>("the header");
  h.num_views = c.Raw<uint64_t>("the header");
  h.mesh_fingerprint = c.Raw<uint64_t>("the header");
  const uint32_t meta = c.Raw<uint32_t>("the header");
  c.Need(meta, "the header's metadata");
  h.metadata_json.assign(reinterpret_cast<const char*>(c.at(c.pos())), meta);
  c.Skip(meta, "the header's metadata");
  const size_t header_end = c.pos();
  const uint32_t crc = c.Raw<uint32_t>("the header");
  if (Crc32(c.at(0), header_end) != crc)
    ThrowInput(path, "corrupt: the header's checksum does not match");
  if (h.num_triangles > 0xFFFFFFFFull) ThrowInput(path, "corrupt: triangle count out of range");
  return h;
}

// A row as its fixed fields describe it; its bytes [start, end) are checksummed by crc.
struct RowHead {
  uint64_t count = 0;
  uint8_t encoding = 0;
  double total = 0, unit = 0;
  size_t start = 0, payload_start = 0, end = 0;
  uint32_t crc = 0;
};

std::string RowPlace(size_t v) { return "the row of view " + std::to_string(v); }

// Reads a row's fixed fields and steps over it. The checksum is verified here only when the fields
// are impossible (so that a damaged row is reported as damaged), else by DecodeRow.
RowHead ReadRowHead(const std::string& path, Cursor& c, size_t v) {
  const std::string where = RowPlace(v);
  RowHead h;
  h.start = c.pos();
  h.count = c.Varint(where);
  h.encoding = c.Raw<uint8_t>(where);
  h.total = c.Raw<double>(where);
  h.unit = c.Raw<double>(where);
  const uint64_t payload = c.Varint(where);
  c.Need(payload, where);
  h.payload_start = c.pos();
  c.Skip(payload, where);
  h.end = c.pos();
  h.crc = c.Raw<uint32_t>(where);
  if (h.encoding > kRowAreaCode || h.count > payload) {
    if (Crc32(c.at(h.start), h.end - h.start) != h.crc)
      ThrowInput(path, "corrupt: checksum mismatch in " + where);
    ThrowInput(path, "corrupt: bad encoding in " + where);
  }
  return h;
}

// Verifies a row's checksum and decodes its count ids and areas into ids[] and areas[].
void DecodeRow(const std::string& path, const uint8_t* file, const RowHead& h, size_t v,
               uint64_t num_triangles, uint32_t* ids, double* areas) {
  if (Crc32(file + h.start, h.end - h.start) != h.crc)
    ThrowInput(path, "corrupt: checksum mismatch in " + RowPlace(v));
  // The payload's bytes are checksummed: parse it with its own bounds.
  Cursor p(path, file + h.payload_start, h.end - h.payload_start);
  const std::string where = RowPlace(v);
  int64_t previous = 0;
  for (uint64_t k = 0; k < h.count; ++k) {
    previous += UnZigZag(p.Varint(where));
    if (previous < 0 || static_cast<uint64_t>(previous) >= num_triangles) {
      ThrowInput(path,
                 "corrupt: triangle id " + std::to_string(previous) + " out of range in " + where);
    }
    ids[k] = static_cast<uint32_t>(previous);
  }
  for (uint64_t k = 0; k < h.count; ++k) {
    if (h.encoding == kRowMultiples) {
      areas[k] = static_cast<double>(p.Varint(where)) * h.unit;
    } else if (h.encoding == kRowFloat32) {
      areas[k] = p.Raw<float>(where);
    } else if (h.encoding == kRowAreaCode) {
      areas[k] = CodeToArea(p.Raw<uint16_t>(where));
    } else {
      areas[k] = p.Raw<double>(where);
    }
  }
  if (p.left() != 0) ThrowInput(path, "corrupt: " + where + " has trailing bytes");
}

// Decodes a row at the end of `ch`.
void AppendRow(const std::string& path, const uint8_t* file, const RowHead& h, size_t v,
               SparseChannel& ch) {
  const size_t first = ch.ids.size();
  ch.ids.resize(first + h.count);
  ch.areas.resize(first + h.count);
  DecodeRow(path, file, h, v, ch.num_triangles, ch.ids.data() + first, ch.areas.data() + first);
  ch.totals.push_back(h.total);
  ch.row_begin.push_back(ch.ids.size());
}

// Decodes every row into `ch` (sized for them) on a few threads; a failure is that of the first
// failing row, whatever the threads' timing.
void DecodeRowsInParallel(const std::string& path, const uint8_t* file,
                          const std::vector<RowHead>& heads, SparseChannel& ch) {
  const size_t views = heads.size();
  ch.row_begin.assign(views + 1, 0);
  ch.totals.resize(views);
  for (size_t v = 0; v < views; ++v) {
    ch.row_begin[v + 1] = ch.row_begin[v] + heads[v].count;
    ch.totals[v] = heads[v].total;
  }
  ResizeOnHugePages(ch.ids, ch.row_begin[views]);
  ResizeOnHugePages(ch.areas, ch.row_begin[views]);
  std::vector<std::exception_ptr> errors(views);
  ParallelFor(views, std::min(ResolveThreads(0), 8), [&](size_t v) {
    try {
      DecodeRow(path, file, heads[v], v, ch.num_triangles, ch.ids.data() + ch.row_begin[v],
                ch.areas.data() + ch.row_begin[v]);
    } catch (...) {
      errors[v] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace

// zlib's CRC-32 (polynomial 0xEDB88320, reflected, initial and final XOR ~0): the same sum as
// the table-per-byte loop it replaced, several times faster.
uint32_t Crc32(const void* data, size_t bytes, uint32_t crc) {
  return static_cast<uint32_t>(crc32_z(crc, static_cast<const Bytef*>(data), bytes));
}

uint64_t MeshFingerprint(const Mesh& mesh) {
  uint64_t h = 14695981039346656037ull;
  const auto mix = [&h](const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  const uint64_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  mix(&nv, sizeof nv);
  for (const Vec3f& v : mesh.vertices) {
    const float xyz[3] = {v.x, v.y, v.z};
    mix(xyz, sizeof xyz);
  }
  mix(&nt, sizeof nt);
  for (const auto& t : mesh.triangles) mix(t.data(), sizeof(uint32_t) * 3);
  return h;
}

ChannelFileWriter::ChannelFileWriter(const std::string& path, const ChannelFileHeader& header)
    : path_(path), views_expected_(header.num_views) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw IoError(path + ": cannot create the channel file: " + std::strerror(errno));
  std::vector<uint8_t> h(kMagic, kMagic + sizeof kMagic);
  PutRaw(h, kChannelFileVersion);
  PutRaw(h, header.num_triangles);
  PutRaw(h, header.num_views);
  PutRaw(h, header.mesh_fingerprint);
  PutRaw(h, static_cast<uint32_t>(header.metadata_json.size()));
  h.insert(h.end(), header.metadata_json.begin(), header.metadata_json.end());
  PutRaw(h, Crc32(h.data(), h.size()));
  Write(h.data(), h.size());
}

ChannelFileWriter::~ChannelFileWriter() {
  if (file_) std::fclose(file_);
}

void ChannelFileWriter::Write(const void* data, size_t n) {
  if (n > 0 && std::fwrite(data, 1, n, file_) != n) {
    throw IoError(path_ + ": writing the channel file failed: " + std::strerror(errno));
  }
  bytes_ += n;
}

void ChannelFileWriter::Append(const ViewHits& hits) {
  if (views_written_ >= views_expected_) throw Error(path_ + ": more rows than views");
  const uint8_t encoding = ChooseRowEncoding(hits);
  std::vector<uint8_t> payload;
  payload.reserve(hits.size() * 4);
  int64_t previous = 0;
  for (uint32_t id : hits.ids) {
    PutVarint(payload, ZigZag(static_cast<int64_t>(id) - previous));
    previous = id;
  }
  for (double a : hits.areas) {
    if (encoding == kRowMultiples) {
      PutVarint(payload, static_cast<uint64_t>(std::round(a / hits.unit)));
    } else if (encoding == kRowFloat32) {
      PutRaw(payload, static_cast<float>(a));
    } else if (encoding == kRowAreaCode) {
      PutRaw(payload, AreaToCode(a));
    } else {
      PutRaw(payload, a);
    }
  }
  buffer_.clear();
  PutVarint(buffer_, hits.size());
  buffer_.push_back(encoding);
  PutRaw(buffer_, hits.total);
  PutRaw(buffer_, encoding == kRowMultiples ? hits.unit : 0.0);
  PutVarint(buffer_, payload.size());
  buffer_.insert(buffer_.end(), payload.begin(), payload.end());
  PutRaw(buffer_, Crc32(buffer_.data(), buffer_.size()));
  Write(buffer_.data(), buffer_.size());
  row_bytes_ += buffer_.size();
  nonzeros_ += hits.size();
  ++views_written_;
}

void ChannelFileWriter::Finish() {
  if (views_written_ != views_expected_) throw Error(path_ + ": fewer rows than views");
  std::vector<uint8_t> f(kEndMagic, kEndMagic + sizeof kEndMagic);
  PutRaw(f, static_cast<uint64_t>(nonzeros_));
  PutRaw(f, Crc32(f.data(), f.size()));
  Write(f.data(), f.size());
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0)
    throw IoError(path_ + ": closing the channel file failed: " + std::strerror(errno));
}

void SparseChannel::AppendRow(const ViewHits& hits) {
  ids.insert(ids.end(), hits.ids.begin(), hits.ids.end());
  areas.insert(areas.end(), hits.areas.begin(), hits.areas.end());
  totals.push_back(hits.total);
  row_begin.push_back(ids.size());
}

void SparseChannel::GetRow(size_t v, ViewHits& out) const {
  out.Clear();
  out.ids.assign(ids.begin() + static_cast<std::ptrdiff_t>(row_begin[v]),
                 ids.begin() + static_cast<std::ptrdiff_t>(row_begin[v + 1]));
  out.areas.assign(areas.begin() + static_cast<std::ptrdiff_t>(row_begin[v]),
                   areas.begin() + static_cast<std::ptrdiff_t>(row_begin[v + 1]));
  out.total = totals[v];
  // Analytic rows hold area codes: flag them so that the accumulator takes the same (table) path
  // as in the channel run and gives the same bits.
  out.area_codes = !out.areas.empty();
  for (double a : out.areas) {
    if (!IsAreaCodeValue(a)) {
      out.area_codes = false;
      break;
    }
  }
}

ChannelFile ReadChannelFile(const std::string& path) { return ReadChannelFileRows(path, {}, {}); }

ChannelFile ReadChannelFileRows(const std::string& path, const std::function<bool(size_t)>& keep,
                                const ChannelRowVisitor& visit) {
  const std::vector<uint8_t> data = ReadAll(path);
  Cursor c(path, data.data(), data.size());
  ChannelFile file;
  file.file_bytes = data.size();
  file.header = ReadHeader(path, c);
  SparseChannel& ch = file.channel;
  ch.num_triangles = file.header.num_triangles;
  // Every row's fixed fields first: the sizes, checked against the file's, before any allocation.
  std::vector<RowHead> heads;
  uint64_t all_nonzeros = 0;
  try {
    for (uint64_t v = 0; v < file.header.num_views; ++v) {
      if (c.left() >= sizeof kEndMagic &&
          std::memcmp(c.at(c.pos()), kEndMagic, sizeof kEndMagic) == 0) {
        ThrowInput(path, "truncated: " + std::to_string(v) + " of " +
                             std::to_string(file.header.num_views) + " view rows");
      }
      heads.push_back(ReadRowHead(path, c, v));
      all_nonzeros += heads.back().count;
    }
  } catch (const InputError&) {
    // A damaged row misleads the reading of those after it: report the first row whose checksum
    // fails, if one does, rather than what its damage made of the next ones.
    for (size_t v = 0; v < heads.size(); ++v) {
      if (Crc32(data.data() + heads[v].start, heads[v].end - heads[v].start) != heads[v].crc)
        ThrowInput(path, "corrupt: checksum mismatch in " + RowPlace(v));
    }
    throw;
  }
  if (!keep && !visit) {
    DecodeRowsInParallel(path, data.data(), heads, ch);
  } else {
    SparseChannel skipped;  // a row that is not kept, read (and verified) alone
    skipped.num_triangles = ch.num_triangles;
    ViewHits row;
    for (uint64_t v = 0; v < heads.size(); ++v) {
      SparseChannel& into = !keep || keep(v) ? ch : skipped;
      if (&into == &skipped) {
        skipped.ids.clear();
        skipped.areas.clear();
        skipped.totals.clear();
        skipped.row_begin.assign(1, 0);
      }
      AppendRow(path, data.data(), heads[v], v, into);
      if (visit) {
        into.GetRow(into.NumViews() - 1, row);
        visit(file.header, v, row);
      }
    }
  }
  c.Need(sizeof kEndMagic + 12, "the footer");
  const size_t footer = c.pos();
  if (std::memcmp(c.at(footer), kEndMagic, sizeof kEndMagic) != 0) {
    ThrowInput(path, "corrupt: no footer after the last view row");
  }
  c.Skip(sizeof kEndMagic, "the footer");
  const uint64_t nonzeros = c.Raw<uint64_t>("the footer");
  const uint32_t crc = c.Raw<uint32_t>("the footer");
  if (Crc32(c.at(footer), sizeof kEndMagic + 8) != crc || nonzeros != all_nonzeros) {
    ThrowInput(path, "corrupt: the footer does not match the rows");
  }
  if (c.left() != 0)
    ThrowInput(path, "corrupt: " + std::to_string(c.left()) + " bytes after the footer");
  if (keep) {
    ch.ids.shrink_to_fit();
    ch.areas.shrink_to_fit();
  }
  return file;
}

void CheckChannelMesh(const std::string& path, const ChannelFileHeader& header, const Mesh& mesh) {
  if (header.num_triangles != mesh.NumTriangles()) {
    ThrowInput(path, "written for a mesh of " + std::to_string(header.num_triangles) +
                         " triangles, but the terrain has " + std::to_string(mesh.NumTriangles()) +
                         " (another mesh or other import options)");
  }
  if (header.mesh_fingerprint != MeshFingerprint(mesh)) {
    ThrowInput(path,
               "written for another mesh: same triangle count, but the vertex positions or "
               "triangles differ (fingerprint mismatch)");
  }
}

}  // namespace terrainfo
