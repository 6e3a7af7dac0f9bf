#pragma once
// A compact in-memory store of the channel's rows (per view: triangle ids and areas), so that the
// second pass reads rows back instead of re-rendering them.
//
// Encoding, per row: ids as zig-zag varints of the difference to the previous id (rows come in
// pixel-scan order, where consecutive ids are mostly neighbours: one byte each), then the areas:
// varints of area/unit when every area is that whole multiple of the row's unit (pixel counts,
// supersampled counts: one byte each), 16-bit area codes when the engine declares its areas
// code values (analytic areas, channel/area_code.h), floats when every area is exactly a float,
// raw doubles otherwise. Decoding returns exactly the row that was stored, so pass 2 gives the same
// bits as a re-render. Typical cost: 2.5–3.5 bytes per nonzero (docs/performance.md).
//
// The store has a byte budget: an Append that would exceed it frees everything and marks the
// store as overflowed, and the caller falls back to re-rendering.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "channel/engine.h"

namespace terrainfo {

class SparseChannelStore {
 public:
  explicit SparseChannelStore(size_t budget_bytes);
  // Appends the row of the next view (views are appended in order 0, 1, 2, ...). Returns false
  // when the store is (or has just become) overflowed.
  bool Append(const ViewHits& hits);
  // Decodes row `view` into `out`. Thread-safe; requires !overflowed().
  void Decode(size_t view, ViewHits& out) const;

  // Frees everything and marks the store overflowed now, e.g. when the rows so far show that
  // the whole view set will not fit: memory is not held up to the budget only to be dropped.
  void Abandon() { Overflow(); }
  size_t budget() const { return budget_; }
  bool overflowed() const { return overflowed_; }
  size_t views() const { return rows_.size(); }
  size_t bytes() const { return bytes_; }        // encoded bytes in use
  size_t nonzeros() const { return nonzeros_; }

 private:
  struct Row {
    uint32_t chunk;
    size_t offset, bytes, count;
    uint8_t encoding;  // 0 varint multiples of unit, 1 float, 2 double, 3 area code
    double total, unit;
  };
  uint8_t* Reserve(size_t bytes, Row& row);
  void Overflow();

  size_t budget_;
  bool overflowed_ = false;
  size_t bytes_ = 0, nonzeros_ = 0;
  std::vector<std::unique_ptr<uint8_t[]>> chunks_;
  std::vector<size_t> chunk_used_, chunk_size_;
  std::vector<Row> rows_;
};

}  // namespace terrainfo
