#pragma once
// The visibility channel between a view set and a mesh, and all its measures (docs/method.md §3–5).
//
// Pass 1 renders every view and adds its row to the per-triangle accumulators, in view order
// (rows are rendered in parallel, consumed in order), so the result is bitwise identical for any
// thread count. Rows go into a compact in-memory SparseChannelStore while it fits its byte budget
// (2–3 bytes per nonzero). While the store holds every row with a block index (analytic
// areas), the accumulators' sums are added after rendering, from the store, by blocks of
// triangles that stay in cache; otherwise (pixel counts, or a store over its budget) as each row
// comes. Pass 2 evaluates the viewpoint measures from the same rows: from the store (by blocks of
// triangles when it is indexed) or, without one, by re-rendering every view that saw anything.
// Every way gives the same bits.
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "src/channel/engine.h"
#include "src/channel/measures.h"
#include "src/channel/ordered_views.h"  // ForEachViewOrdered
#include "src/channel/sparse_store.h"
#include "src/core/camera.h"

namespace terrainfo {

struct ChannelOptions {
  int threads = 0;                              // worker threads; 0 = all hardware threads
  double alpha = 0.6;                           // Tsallis entropic index (> 0, ≠ 1)
  bool quiet = false;                           // no progress on stderr
  size_t store_budget_bytes = size_t{1} << 30;  // sparse-store budget for pass 2; 0 = re-render
  // Triangles per block when the sums are added from the store (see ComputeChannel); 0 = chosen
  // for the cache (16384, or |Z|/1024 when larger). Any value gives the same bits.
  size_t sums_block_triangles = 0;
  // Optional hooks. on_row(v, hits) sees every pass-1 row, in view order, one call at a time (e.g.
  // to write the channel to a file). adjust_polygonal runs between the passes and may replace the
  // per-triangle information that the viewpoint measures use (--polygonal-from); it must keep p and
  // seen, which are the channel's own.
  std::function<void(size_t, const ViewHits&)> on_row;
  std::function<void(PolygonalMeasures&)> adjust_polygonal;
  // For tests: fault_hook(rank, v) runs in pass 1 on the process that rendered view v (rank 0 in
  // one process, its MPI rank across ranks), before the row is used; it may throw, to make that
  // process fail in the middle of pass 1.
  std::function<void(int rank, size_t view)> fault_hook;
  // keep_rows(polygonal) runs after pass 1 and names views whose rows are kept, exactly as
  // rendered, in ChannelResult::kept_rows (in the sparse store's encoding: 2–4 bytes an
  // entry): decoded from the store after pass 1, or taken as pass 2 renders them again where the
  // store overflowed. The in-run agreement measurement then need not render them again.
  std::function<std::vector<size_t>(const PolygonalMeasures&)> keep_rows;
  void Check() const;  // throws FieldError naming the field: "threads" or "alpha"
};

struct ChannelResult {
  PolygonalMeasures polygonal;
  ViewpointMeasures viewpoints;
  double seconds_pass1 = 0, seconds_pass2 = 0;
  double pixels_per_visible_triangle = 0;  // A / nonzeros: mean a_z(v) over (v, z) with a_z(v) > 0
  bool second_pass_from_store = false;     // pass 2 read the sparse store (else re-rendered)
  bool sums_from_store = false;            // pass 1's sums were added from the store by blocks
  size_t store_bytes = 0;                  // encoded size of the store (0 when re-rendered)
  int threads = 1;                         // threads actually used
  // ChannelOptions::keep_rows: row i of kept_rows is view kept_views[i] (views in no set order).
  std::vector<size_t> kept_views;
  std::shared_ptr<const SparseChannelStore> kept_rows;
  // Decodes the kept row of `view` into `row`; false when it was not kept. Thread-safe.
  bool KeptRow(size_t view, ViewHits& row) const;
};

ChannelResult ComputeChannel(const std::vector<Camera>& cameras, size_t num_triangles,
                             const VisibilityEngine& engine, const ChannelOptions& options);

}  // namespace terrainfo
