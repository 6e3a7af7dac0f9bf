// ComputeChannelDistributed: pass 1 by one of the strategies (accumulate_*.cpp), who rendered
// which view, the polygonal measures, and pass 2 on every rank's own views.
#include "src/mpi/channel_mpi.h"
#include "src/core/tasks.h"

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "src/core/parallel_for.h"
#include "src/channel/sparse_store.h"
#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/mpi/mpi_common.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

ChannelResult ComputeChannelDistributed(const std::vector<Camera>& cameras, size_t num_triangles,
                                        const VisibilityEngine& engine,
                                        const ChannelOptions& options, Accumulation accumulation,
                                        DistributedChannelInfo* info,
                                        std::unique_ptr<RowGather>* gather) {
  options.Check();
  const int rank = Rank(), size = Size();
  const bool root = rank == 0;
  const size_t nv = cameras.size();
  ChannelResult result;
  result.threads = ResolveThreads(options.threads);
  if (result.threads > 1 && !ThreadsSerialized()) {
    if (root) Warn("the MPI library does not allow threads to call it: one thread per rank");
    result.threads = 1;
  }

  auto t0 = std::chrono::steady_clock::now();
  PolygonalAccumulator accumulator(num_triangles, options.alpha);
  auto store = std::make_unique<SparseChannelStore>(options.store_budget_bytes);
  std::vector<size_t> mine;  // the views this rank rendered, in claim (= ascending) order
  const size_t reduce_bytes = accumulator.NumRawSums() * sizeof(double);
  PassOne pass{cameras,
               engine,
               result.threads,
               num_triangles,
               options.alpha,
               options.quiet || !root,  // progress from rank 0 only
               options.fault_hook,
               accumulator,
               *store,
               mine};
  if (accumulation == Accumulation::kOwners) {
    AccumulateOwners(pass);
  } else if (accumulation == Accumulation::kRows) {
    AccumulateRows(pass);
  } else {
    AccumulateSums(pass);
  }
  const double seconds_reduce = pass.seconds_reduce;
  // Who rendered which view (pass 2 and the row gather need it).
  std::vector<int> counts;
  const std::vector<double> owned =
      GatherDoubles(std::vector<double>(mine.begin(), mine.end()), size, true, &counts);
  std::vector<int> owner(nv, -1);
  {
    size_t at = 0;
    for (int r = 0; r < size; ++r) {
      for (int k = 0; k < counts[r]; ++k, ++at) {
        const auto v = static_cast<size_t>(owned[at]);
        if (v >= nv || owner[v] >= 0)
          throw Error("MPI: view " + std::to_string(v) + " claimed twice");
        owner[v] = r;
      }
    }
    for (size_t v = 0; v < nv; ++v) {
      if (owner[v] < 0) throw Error("MPI: view " + std::to_string(v) + " was never rendered");
    }
  }
  result.polygonal = accumulator.Finish();
  if (options.adjust_polygonal) options.adjust_polygonal(result.polygonal);
  result.seconds_pass1 = SecondsSince(t0);
  const PolygonalMeasures& m = result.polygonal;
  result.pixels_per_visible_triangle =
      m.nonzeros > 0 ? m.total_area / static_cast<double>(m.nonzeros) : 0.0;

  // Pass 2 on every rank: its own views, from its store while that held them.
  t0 = std::chrono::steady_clock::now();
  const ViewpointEvaluator evaluator(m);
  std::vector<size_t> used;  // local indices (store rows) of this rank's views that saw anything
  for (size_t k = 0; k < mine.size(); ++k) {
    if (m.views[mine[k]].total > 0) used.push_back(k);
  }
  size_t used_total = 0;
  for (size_t v = 0; v < nv; ++v) used_total += m.views[v].total > 0 ? 1 : 0;
  std::vector<ViewpointEvaluator::Row> local_rows(used.size());
  const bool from_store = !store->overflowed();
  {
    SharedCounters counters(rank);
    Progress progress("channel pass 2/2", used_total, options.quiet || !root);
    size_t shown = 0;
    std::mutex shown_mutex;
    const auto evaluate = [&](size_t j, const ViewHits& hits) {
      const size_t v = mine[used[j]];
      if (hits.total != m.views[v].total) {
        throw Error(std::string("engine ") + engine.Name() + " rendered view " + cameras[v].name +
                    " differently in pass 2");
      }
      local_rows[j] = evaluator.Evaluate(hits);
      const size_t done = static_cast<size_t>(counters.FetchAdd(2, 1)) + 1;
      if (root) {
        std::lock_guard<std::mutex> lock(shown_mutex);
        if (done > shown) {
          progress.Add(done - shown);
          shown = done;
        }
      }
    };
    if (from_store) {
      ParallelFor(
          used.size(), result.threads, [] { return ViewHits{}; },
          [&](size_t j, ViewHits& hits) {
            store->Decode(used[j], hits);
            evaluate(j, hits);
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
          [&](size_t j, Renderer& r) {
            r.worker->Render(cameras[mine[used[j]]], r.hits);
            evaluate(j, r.hits);
          });
    }
    MPI_Barrier(MPI_COMM_WORLD);
    if (root && shown < used_total) progress.Add(used_total - shown);
  }
  std::vector<double> rows_packed;
  for (size_t j = 0; j < used.size(); ++j) {
    const ViewpointEvaluator::Row& r = local_rows[j];
    rows_packed.insert(rows_packed.end(),
                       {static_cast<double>(mine[used[j]]), r.vmi, r.i3, r.vq1, r.vq2, r.vq3});
  }
  const std::vector<double> rows_all = GatherDoubles(rows_packed, size, false);
  int stored = from_store ? 1 : 0, all_stored = 0;
  MPI_Allreduce(&stored, &all_stored, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  unsigned long long bytes = from_store ? store->bytes() : 0, bytes_total = 0;
  MPI_Reduce(&bytes, &bytes_total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  result.second_pass_from_store = all_stored != 0;
  result.store_bytes = result.second_pass_from_store ? static_cast<size_t>(bytes_total) : 0;
  if (root) {
    std::vector<ViewpointEvaluator::Row> rows(nv);
    for (size_t at = 0; at + 6 <= rows_all.size(); at += 6) {
      rows[static_cast<size_t>(rows_all[at])] = {
          rows_all[at + 1], rows_all[at + 2], rows_all[at + 3], rows_all[at + 4], rows_all[at + 5]};
    }
    result.viewpoints = evaluator.Assemble(rows);
  }
  result.seconds_pass2 = SecondsSince(t0);

  if (info) {
    info->ranks = size;
    info->views_per_rank.assign(static_cast<size_t>(size), 0);
    for (int r = 0; r < size; ++r) info->views_per_rank[r] = static_cast<size_t>(counts[r]);
    info->seconds_reduce = seconds_reduce;
    info->reduce_bytes = reduce_bytes;
  }
  if (gather) {
    *gather = MakeRowGather(cameras, engine, std::move(store), std::move(mine), std::move(owner));
  }
  return result;
}

}  // namespace terrainfo::mpi
