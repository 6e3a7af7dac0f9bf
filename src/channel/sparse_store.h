#pragma once
// A compact in-memory store of the channel's rows (per view: triangle ids and areas), so that the
// second pass reads rows back instead of re-rendering them.
//
// Encoding, per row: ids as zig-zag varints of the difference to the previous id (rows come in
// pixel-scan order, where consecutive ids are mostly neighbours: one byte each) — or, in rows with
// a block index (ascending ids: analytic areas), as runs of consecutive ids, two varints per run
// (a terrain view sees long runs of neighbouring triangles) — then the areas:
// varints of area/unit when every area is that whole multiple of the row's unit (pixel counts,
// supersampled counts: one byte each), 16-bit area codes when the engine declares its areas
// code values (analytic areas, channel/area_code.h), floats when every area is exactly a float,
// raw doubles otherwise. Decoding returns exactly the row that was stored, so pass 2 gives the same
// bits as a re-render. Typical cost: 2.0–3.5 bytes per nonzero (docs/performance.md).
//
// The store has a byte budget: an Append that would exceed it frees everything and marks the
// store as overflowed, and the caller falls back to re-rendering.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "src/channel/engine.h"

namespace terrainfo {

class SparseChannelStore {
 public:
  explicit SparseChannelStore(size_t budget_bytes);
  // Appends the row of the next view (views are appended in order 0, 1, 2, ...). Returns false
  // when the store is (or has just become) overflowed.
  bool Append(const ViewHits& hits);
  // Append, except that a row that would exceed the budget is not added and the store is left
  // as it was (not overflowed): the caller may still read the rows so far, then Abandon().
  bool TryAppend(const ViewHits& hits);
  // Decodes row `view` into `out`. Thread-safe; requires !overflowed().
  void Decode(size_t view, ViewHits& out) const;

  // Block index (before the first Append): the triangle ids [0, num_triangles) fall into blocks of
  // `block_triangles`, and each row records where each block's entries start (16 bytes per block
  // and row, counted in bytes()), so that a block of a row can be decoded alone. Only rows whose
  // ids ascend and whose areas have a fixed width (codes, floats, doubles), and empty rows, can be
  // indexed: the first other row turns indexing off for good (indexed() is then false).
  void IndexBlocks(size_t num_triangles, size_t block_triangles);
  bool indexed() const { return blocks_ > 0; }
  size_t blocks() const { return blocks_; }
  // The entries of row `view` with ids in block `block`, in row order; returns whether the row's
  // areas are area codes (ViewHits::area_codes). Thread-safe; requires indexed() and !overflowed().
  bool DecodeBlock(size_t view, size_t block, std::vector<uint32_t>& ids,
                   std::vector<double>& areas) const;

  // Frees everything and marks the store overflowed now, e.g. when the rows so far show that
  // the whole view set will not fit: memory is not held up to the budget only to be dropped.
  void Abandon() { Overflow(); }
  size_t budget() const { return budget_; }
  bool overflowed() const { return overflowed_; }
  size_t views() const { return rows_.size(); }
  size_t bytes() const { return bytes_; }  // encoded bytes in use
  size_t nonzeros() const { return nonzeros_; }

 private:
  struct Row {
    uint32_t chunk;
    size_t offset, bytes, count;
    uint8_t encoding;  // 0 varint multiples of unit, 1 float, 2 double, 3 area code
    double total, unit;
    size_t areas_offset;  // bytes from the row's start to its first area
    size_t index_first;   // the row's blocks_ + 1 entries in index_ (when indexed)
    bool runs;            // ids as runs of consecutive ids (indexed rows), else zig-zag deltas
  };
  struct BlockStart {
    uint64_t offset;       // bytes from the row's start to the block's first run
    uint32_t entry, next;  // its index in the row, and one past the id before it (0 if none)
  };
  uint8_t* Reserve(size_t bytes, Row& row);
  void Overflow();
  // `checked`: the row's encoding chosen by ChooseRowEncoding (else trusted, see Add).
  bool Add(const ViewHits& hits, bool overflow_on_budget, bool checked);
  // Turns indexing off for good; `committed_entries` of index_ belong to stored rows (in bytes_).
  void DropIndex(size_t committed_entries);

  size_t blocks_ = 0, block_triangles_ = 0;
  std::vector<BlockStart> index_;

  size_t budget_;
  bool overflowed_ = false;
  size_t bytes_ = 0, nonzeros_ = 0;
  std::vector<std::unique_ptr<uint8_t[]>> chunks_;
  std::vector<size_t> chunk_used_, chunk_size_;
  std::vector<Row> rows_;
};

}  // namespace terrainfo
