#include "src/channel/sparse_store.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "src/channel/area_code.h"
#include "src/channel/row_encoding.h"
#include "src/core/error.h"

namespace terrainfo {

namespace {

constexpr size_t kChunkBytes = size_t{16} << 20;

inline uint8_t* PutVarint(uint8_t* p, uint64_t v) {
  while (v >= 0x80) {
    *p++ = static_cast<uint8_t>(v | 0x80);
    v >>= 7;
  }
  *p++ = static_cast<uint8_t>(v);
  return p;
}

inline const uint8_t* GetVarint(const uint8_t* p, uint64_t& v) {
  v = 0;
  for (int shift = 0;; shift += 7) {
    const uint8_t b = *p++;
    v |= static_cast<uint64_t>(b & 0x7F) << shift;
    if (!(b & 0x80)) return p;
  }
}

// Expands runs (see Add) into the n ids that follow `p`, the first run starting at or after
// `next`; returns the byte after them.
const uint8_t* GetRuns(const uint8_t* p, uint32_t next, uint32_t* ids, size_t n) {
  for (size_t k = 0; k < n;) {
    uint64_t gap, more;
    p = GetVarint(p, gap);
    p = GetVarint(p, more);
    const uint32_t first = next + static_cast<uint32_t>(gap);
    for (uint32_t q = 0; q <= more; ++q) ids[k++] = first + q;
    next = first + static_cast<uint32_t>(more) + 1;
  }
  return p;
}

// Areas first .. first + n of a row whose areas have a fixed width (encoding 1 float, 3 area
// code, else double), the row's areas starting at `areas`.
void GetFixedAreas(const uint8_t* areas, uint8_t encoding, size_t first, size_t n, double* out) {
  if (encoding == 3) {
    for (size_t k = 0; k < n; ++k) {
      uint16_t code;
      std::memcpy(&code, areas + (first + k) * sizeof code, sizeof code);
      out[k] = CodeToArea(code);
    }
  } else if (encoding == 1) {
    for (size_t k = 0; k < n; ++k) {
      float f;
      std::memcpy(&f, areas + (first + k) * sizeof f, sizeof f);
      out[k] = f;
    }
  } else if (n > 0) {
    std::memcpy(out, areas + first * sizeof(double), n * sizeof(double));
  }
}

}  // namespace

SparseChannelStore::SparseChannelStore(size_t budget_bytes) : budget_(budget_bytes) {
  if (budget_ == 0) overflowed_ = true;
}

void SparseChannelStore::Overflow() {
  overflowed_ = true;
  chunks_.clear();
  chunk_used_.clear();
  chunk_size_.clear();
  rows_.clear();
  rows_.shrink_to_fit();
  bytes_ = 0;
}

uint8_t* SparseChannelStore::Reserve(size_t bytes, Row& row) {
  if (chunks_.empty() || chunk_used_.back() + bytes > chunk_size_.back()) {
    const size_t size = std::max(kChunkBytes, bytes);
    // Default-initialised (not zeroed): untouched pages of a chunk cost no memory.
    chunks_.push_back(std::unique_ptr<uint8_t[]>(new uint8_t[size]));
    chunk_used_.push_back(0);
    chunk_size_.push_back(size);
  }
  row.chunk = static_cast<uint32_t>(chunks_.size() - 1);
  row.offset = chunk_used_.back();
  return chunks_.back().get() + row.offset;
}

bool SparseChannelStore::Append(const ViewHits& hits) { return Add(hits, true, false); }

bool SparseChannelStore::TryAppend(const ViewHits& hits) { return Add(hits, false, false); }

void SparseChannelStore::IndexBlocks(size_t num_triangles, size_t block_triangles) {
  if (!rows_.empty() || block_triangles == 0)
    throw Error("sparse store: IndexBlocks before the first row");
  block_triangles_ = block_triangles;
  blocks_ = std::max<size_t>(1, (num_triangles + block_triangles - 1) / block_triangles);
}

void SparseChannelStore::DropIndex(size_t committed_entries) {
  index_.clear();
  index_.shrink_to_fit();
  bytes_ -= committed_entries * sizeof(BlockStart);
  blocks_ = 0;
}

bool SparseChannelStore::Add(const ViewHits& hits, bool overflow_on_budget, bool checked) {
  if (overflowed_) return false;
  Row row{};
  row.count = hits.size();
  row.total = hits.total;
  row.unit = hits.unit;
  // A row that says it holds area codes (analytic areas) is taken at its word here: its codes are
  // copied when it carries them (ViewHits::codes, the rasterizer's), else its values are checked
  // while they are encoded, in one pass, and if one is not an area-code value the row is encoded
  // again as ChooseRowEncoding decides (`checked`). So the encoding is ChooseRowEncoding's: for
  // such a row it picks area codes exactly when every value is one.
  const bool trusted = !checked && hits.area_codes && hits.unit != 1.0;
  row.encoding = trusted ? kRowAreaCode : ChooseRowEncoding(hits);
  // At most 5 bytes per id varint (6 per run of one id), then 5 (varint), 4 (float), 8 (double)
  // or 2 (code) per area.
  static constexpr size_t kAreaBytes[4] = {5, 4, 8, 2};
  const size_t worst = hits.size() * (6 + kAreaBytes[row.encoding]);
  uint8_t* start = Reserve(worst, row);
  uint8_t* p = start;
  bool indexing = blocks_ > 0 && (row.encoding != 0 || row.count == 0);
  const size_t index_size = index_.size();
  if (indexing) {
    // Ascending ids as runs of consecutive ids — varints (first − next, length − 1), where next
    // is one past the previous run's last id — split at block starts, so that each block's
    // entries begin with a run that the index points to.
    row.index_first = index_size;
    row.runs = true;
    const uint32_t* ids = hits.ids.data();
    const size_t n = hits.ids.size();
    size_t next_block = 0;
    uint64_t next_start = 0;  // the first id of block next_block (no division per id)
    const uint64_t end = uint64_t{blocks_} * block_triangles_;
    uint32_t next = 0;
    for (size_t k = 0; k < n;) {
      const uint32_t id = ids[k];
      if (id < next || id >= end) {
        indexing = false;  // ids not ascending (or out of range): this row cannot be indexed
        break;
      }
      for (; id >= next_start; ++next_block, next_start += block_triangles_) {
        index_.push_back({static_cast<uint64_t>(p - start), static_cast<uint32_t>(k), next});
      }
      size_t length = 1;
      while (k + length < n && ids[k + length] == id + length && id + length < next_start) ++length;
      p = PutVarint(p, id - next);
      p = PutVarint(p, length - 1);
      next = static_cast<uint32_t>(id + length);
      k += length;
    }
    if (indexing) {
      for (; next_block <= blocks_; ++next_block) {
        index_.push_back(
            {static_cast<uint64_t>(p - start), static_cast<uint32_t>(row.count), next});
      }
    } else {  // start the row again, unindexed, and index no more rows
      DropIndex(index_size);
      p = start;
      row.runs = false;
    }
  } else if (blocks_ > 0) {
    DropIndex(index_size);
  }
  if (!indexing) {
    int64_t previous = 0;
    for (uint32_t id : hits.ids) {
      p = PutVarint(p, ZigZag(static_cast<int64_t>(id) - previous));
      previous = id;
    }
  }
  row.areas_offset = static_cast<size_t>(p - start);
  if (row.encoding == 0 && row.unit == 1.0) {
    for (double a : hits.areas) p = PutVarint(p, static_cast<uint64_t>(a));
  } else if (row.encoding == 0) {
    for (double a : hits.areas) p = PutVarint(p, static_cast<uint64_t>(std::round(a / row.unit)));
  } else if (row.encoding == 3 && !hits.codes.empty() && hits.codes.size() == hits.areas.size()) {
    std::memcpy(p, hits.codes.data(), hits.codes.size() * sizeof(uint16_t));  // (see ViewHits)
    p += hits.codes.size() * sizeof(uint16_t);
  } else if (row.encoding == 3) {
    bool codes = true;
    for (double a : hits.areas) {
      codes &= IsAreaCodeValue(a);  // no branch per entry
      const uint16_t code = AreaToCode(a);
      std::memcpy(p, &code, sizeof code);
      p += sizeof code;
    }
    if (!codes) {  // (only a trusted row can get here with a value that is not a code)
      if (indexing) index_.resize(index_size);
      return Add(hits, overflow_on_budget, true);
    }
  } else if (row.encoding == 1) {
    for (double a : hits.areas) {
      const float f = static_cast<float>(a);
      std::memcpy(p, &f, sizeof f);
      p += sizeof f;
    }
  } else if (!hits.areas.empty()) {
    std::memcpy(p, hits.areas.data(), hits.areas.size() * sizeof(double));
    p += hits.areas.size() * sizeof(double);
  }
  row.bytes = static_cast<size_t>(p - start);
  const size_t index_bytes = indexing ? (index_.size() - index_size) * sizeof(BlockStart) : 0;
  if (bytes_ + row.bytes + index_bytes > budget_) {
    if (indexing) index_.resize(index_size);
    if (overflow_on_budget) Overflow();
    return false;
  }
  chunk_used_.back() += row.bytes;
  bytes_ += row.bytes + index_bytes;
  nonzeros_ += row.count;
  rows_.push_back(row);
  return true;
}

bool SparseChannelStore::DecodeBlock(size_t view, size_t block, std::vector<uint32_t>& ids,
                                     std::vector<double>& areas) const {
  const Row& row = rows_.at(view);
  if (blocks_ == 0 || block >= blocks_) throw Error("sparse store: no block index");
  const BlockStart& b0 = index_[row.index_first + block];
  const BlockStart& b1 = index_[row.index_first + block + 1];
  const size_t n = b1.entry - b0.entry;
  ids.resize(n);
  areas.resize(n);
  const uint8_t* base = chunks_[row.chunk].get() + row.offset;
  GetRuns(base + b0.offset, b0.next, ids.data(), n);
  // (An empty row may have any encoding: nothing is read.)
  GetFixedAreas(base + row.areas_offset, row.encoding, b0.entry, n, areas.data());
  return row.encoding == 3;
}

void SparseChannelStore::Decode(size_t view, ViewHits& out) const {
  const Row& row = rows_.at(view);
  out.ids.resize(row.count);
  out.areas.resize(row.count);
  out.total = row.total;
  out.unit = row.unit;
  out.area_codes = row.encoding == 3;
  const uint8_t* p = chunks_[row.chunk].get() + row.offset;
  if (row.runs) {
    p = GetRuns(p, 0, out.ids.data(), row.count);
  } else {
    int64_t previous = 0;
    for (size_t k = 0; k < row.count; ++k) {
      uint64_t v;
      p = GetVarint(p, v);
      previous += UnZigZag(v);
      out.ids[k] = static_cast<uint32_t>(previous);
    }
  }
  if (row.encoding == 0) {
    for (size_t k = 0; k < row.count; ++k) {
      uint64_t v;
      p = GetVarint(p, v);
      out.areas[k] = static_cast<double>(v) * row.unit;
    }
  } else {
    GetFixedAreas(p, row.encoding, 0, row.count, out.areas.data());
  }
}

}  // namespace terrainfo
