#include "src/channel/channel.h"
#include "src/core/tasks.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "src/core/parallel_for.h"
#include "src/channel/sparse_store.h"
#include "src/core/error.h"
#include "src/core/text.h"
#include "src/core/progress.h"

namespace terrainfo {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// After this many views the store's size so far forecasts the whole view set's.
constexpr size_t kStoreForecastViews = 16;

// From this many triangles a row in flight may hold ~10^7 entries of 28 bytes (id, area, log2 a,
// a^α): pass 1 then holds one row per thread plus the one due next, not two per thread plus it,
// which at 20M triangles keeps about 0.5 GB fewer rows alive (docs/engines.md, the 20M run).
constexpr size_t kFewRowsFromTriangles = 8000000;

// Deferred sums (ComputeChannel): blocks of at least this many triangles — 768 KB of sums in pass
// 1, 640 KB of coefficients in pass 2, within a core's L2 — and at most this many blocks (the
// store's index takes 16 bytes per block and row).
constexpr size_t kSumsBlockTriangles = 16384;
constexpr size_t kMaxSumsBlocks = 1024;

}  // namespace

void ChannelOptions::Check() const {
  if (threads < 0 || threads > 1024) {
    throw FieldError("threads", std::to_string(threads), "expected 0 (all) to 1024");
  }
  if (!std::isfinite(alpha) || alpha <= 0 || alpha == 1) {
    throw FieldError("alpha", FormatDouble(alpha),
                     "expected a Tsallis entropic index > 0 and different from 1");
  }
}

ChannelResult ComputeChannel(const std::vector<Camera>& cameras, size_t num_triangles,
                             const VisibilityEngine& engine, const ChannelOptions& options) {
  options.Check();
  ChannelResult result;
  result.threads = ResolveThreads(options.threads);

  auto t0 = std::chrono::steady_clock::now();
  PolygonalAccumulator accumulator(num_triangles, options.alpha);
  SparseChannelStore store(options.store_budget_bytes);
  // Sums deferred to the store (docs/channel.md, "When the sums are added"): while every row
  // goes into the store with a block index, pass 1 records only each view's statistics, and the
  // triangles' sums are added afterwards block by block of triangles, in parallel, each block's
  // sums in cache while every view's entries for it are added in view order — AddView's sums,
  // bit for bit. A row the store cannot index (pixel counts) or hold ends the deferral: the rows
  // so far are added from the store, and AddView takes every later row as it comes.
  std::atomic<bool> deferred{!store.overflowed() && num_triangles > 0};
  if (deferred) {
    store.IndexBlocks(
        num_triangles,
        options.sums_block_triangles > 0
            ? options.sums_block_triangles
            : std::max(kSumsBlockTriangles, (num_triangles + kMaxSumsBlocks - 1) / kMaxSumsBlocks));
  }
  // The sums of views [0, views) from the store: by blocks in parallel while it is indexed, else
  // row by row (in both cases each triangle's views in view order).
  const auto add_sums_by_blocks = [&](size_t views, Progress* progress) {
    ParallelFor(
        store.blocks(), result.threads, [] { return ViewHits{}; },
        [&](size_t b, ViewHits& row) {
          for (size_t v = 0; v < views; ++v) {
            const bool codes = store.DecodeBlock(v, b, row.ids, row.areas);
            accumulator.AddSums(v, row.ids.data(), row.areas.data(), row.size(), codes);
          }
          if (progress) progress->Add();
        });
  };
  const auto add_stored_sums = [&](size_t views) {
    if (store.indexed()) {
      add_sums_by_blocks(views, nullptr);
    } else {
      ViewHits row;
      for (size_t u = 0; u < views; ++u) {
        store.Decode(u, row);
        accumulator.AddSums(u, row.ids.data(), row.areas.data(), row.size(), row.area_codes);
      }
    }
    deferred = false;
  };
  const auto forecast_overflow = [&](size_t v) {
    return v + 1 >= kStoreForecastViews && static_cast<double>(store.bytes()) /
                                                   static_cast<double>(v + 1) *
                                                   static_cast<double>(cameras.size()) >
                                               1.25 * static_cast<double>(store.budget());
  };
  {
    Progress progress("channel pass 1/2", cameras.size(), options.quiet);
    ForEachViewOrdered(
        cameras, engine, result.threads,
        [&](size_t v, const ViewHits& hits) {
          if (options.fault_hook) options.fault_hook(0, v);
          if (deferred) {
            accumulator.AddViewStats(hits);
            if (!store.TryAppend(hits)) {  // over the budget: the rows so far, this one, no store
              add_stored_sums(v);
              accumulator.AddSums(v, hits.ids.data(), hits.areas.data(), hits.size(),
                                  hits.area_codes);
              store.Abandon();
            } else if (!store.indexed()) {
              add_stored_sums(v + 1);
            } else if (forecast_overflow(v)) {
              add_stored_sums(v + 1);
              store.Abandon();  // on course to overflow: re-render in pass 2, and free it now
            }
          } else {
            accumulator.AddView(hits);
            if (store.Append(hits) && forecast_overflow(v)) store.Abandon();
          }
          if (options.on_row) options.on_row(v, hits);
          progress.Add();
        },
        [&](ViewHits& hits) {
          if (deferred) {
            accumulator.PrepareStats(hits);
          } else {
            accumulator.Prepare(hits);
          }
        },
        num_triangles >= kFewRowsFromTriangles ? static_cast<size_t>(result.threads) + 1 : 0);
  }
  result.sums_from_store = deferred;
  if (deferred) {
    Progress progress("channel sums", store.blocks(), options.quiet, "blocks");
    add_sums_by_blocks(cameras.size(), &progress);
  }
  result.polygonal = accumulator.Finish();
  // The rows to keep (ChannelOptions::keep_rows), in a store of their own: from the sparse store
  // now, or as pass 2 renders them again where it overflowed (keep_view marks them).
  std::shared_ptr<SparseChannelStore> kept;
  std::vector<uint8_t> keep_view;
  std::mutex kept_mutex;
  if (options.keep_rows) {
    kept = std::make_shared<SparseChannelStore>(std::numeric_limits<size_t>::max());
    keep_view.assign(cameras.size(), 0);
    for (const size_t v : options.keep_rows(result.polygonal)) {
      if (v >= cameras.size() || keep_view[v]) continue;
      keep_view[v] = 1;
      if (store.overflowed()) continue;
      ViewHits row;
      store.Decode(v, row);
      kept->Append(row);
      result.kept_views.push_back(v);
    }
    result.kept_rows = kept;
  }
  if (options.adjust_polygonal) options.adjust_polygonal(result.polygonal);
  result.seconds_pass1 = SecondsSince(t0);
  const PolygonalMeasures& m = result.polygonal;
  result.pixels_per_visible_triangle =
      m.nonzeros > 0 ? m.total_area / static_cast<double>(m.nonzeros) : 0.0;

  t0 = std::chrono::steady_clock::now();
  ViewpointEvaluator evaluator(m);
  std::vector<ViewpointEvaluator::Row> rows(cameras.size());
  std::vector<size_t> used;
  for (size_t v = 0; v < cameras.size(); ++v) {
    if (m.views[v].total > 0) used.push_back(v);
  }
  result.second_pass_from_store = !store.overflowed();
  result.store_bytes = store.bytes();
  if (result.second_pass_from_store && store.indexed()) {
    // By blocks of triangles, each block's coefficients in cache while every view adds its
    // entries of the block; each view's entries in its row's order: Evaluate's bits.
    Progress progress("channel pass 2/2", store.blocks(), options.quiet, "blocks");
    std::vector<ViewpointEvaluator::Partial> partial(cameras.size());
    for (size_t b = 0; b < store.blocks(); ++b) {
      ParallelFor(
          used.size(), result.threads, [] { return ViewHits{}; },
          [&](size_t k, ViewHits& row) {
            store.DecodeBlock(used[k], b, row.ids, row.areas);
            evaluator.Add(partial[used[k]], row.ids.data(), row.areas.data(), row.size());
          });
      progress.Add();
    }
    for (const size_t v : used) rows[v] = evaluator.Finish(partial[v], m.views[v].total);
  } else {
    Progress progress("channel pass 2/2", used.size(), options.quiet);
    const auto evaluate = [&](size_t v, const ViewHits& hits) {
      // Pass 2 must see exactly pass 1's row: engines are deterministic.
      if (hits.total != m.views[v].total) {
        throw Error(std::string("engine ") + engine.Name() + " rendered view " + cameras[v].name +
                    " differently in pass 2");
      }
      rows[v] = evaluator.Evaluate(hits);
      progress.Add();
    };
    if (result.second_pass_from_store) {
      ParallelFor(
          used.size(), result.threads, [] { return ViewHits{}; },
          [&](size_t k, ViewHits& hits) {
            store.Decode(used[k], hits);
            evaluate(used[k], hits);
          });
    } else {
      struct Renderer {
        std::unique_ptr<EngineWorker> worker;
        ViewHits hits;
      };
      ParallelFor(
          used.size(), result.threads,
          [&] {
            return Renderer{engine.NewWorker(), {}};
          },
          [&](size_t k, Renderer& r) {
            r.worker->Render(cameras[used[k]], r.hits);
            evaluate(used[k], r.hits);
            if (!keep_view.empty() && keep_view[used[k]]) {
              const std::lock_guard<std::mutex> lock(kept_mutex);
              kept->Append(r.hits);
              result.kept_views.push_back(used[k]);
            }
          });
    }
  }
  result.viewpoints = evaluator.Assemble(rows);
  result.seconds_pass2 = SecondsSince(t0);
  return result;
}

bool ChannelResult::KeptRow(size_t view, ViewHits& row) const {
  if (!kept_rows) return false;
  for (size_t i = 0; i < kept_views.size(); ++i) {
    if (kept_views[i] == view) {
      kept_rows->Decode(i, row);
      return true;
    }
  }
  return false;
}

}  // namespace terrainfo
