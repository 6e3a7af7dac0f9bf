// Benchmark: the visibility channel (both passes) on synthetic terrains of 100K, 1M and 4M
// triangles, sphere:162 at 640×640 (half the views look from below and see only back faces, as
// in a sphere set around a terrain). Reports ms per view and the channel's peak memory beyond the
// mesh; store:1 keeps the rows for pass 2 in the sparse store, store:0 re-renders them. Run one
// case per process for a clean peak:
//   channel_bench --benchmark_filter='triangles:1000000/threads:2/store:1/area:0/'
#include <benchmark/benchmark.h>

#include <cmath>

#include "tests/bench/bench_util.h"
#include "src/channel/channel.h"
#include "src/channel/rasterizer.h"
#include "tests/test_util.h"
#include "viewsets/viewsets.h"

namespace terrainfo {
namespace {

void BM_Channel(benchmark::State& state) {
  const int64_t triangles = state.range(0);
  const int cells = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const Mesh mesh = test::SyntheticTerrain(cells, cells, 10.0, 0.3);
  ViewSetOptions vo;
  vo.resolution_px = 640;
  const ViewSet views = MakeViewSet("sphere:162", mesh, vo);
  RasterOptions ro;
  ro.area = ParseAreaSpec(state.range(3) == 0 ? "pixels" : "analytic");
  const RasterEngine engine(mesh, ro);
  ChannelOptions co;
  co.threads = static_cast<int>(state.range(1));
  co.quiet = true;
  if (state.range(2) == 0) co.store_budget_bytes = 0;  // pass 2 re-renders: strictly O(|Z|)
  const double rss_before = bench::StatusBytes("VmRSS");
  bench::ResetPeakRss();
  double pass1 = 0, pass2 = 0, ppt = 0, store_bytes = 0, nonzeros = 0, from_store = 0;
  for (auto _ : state) {
    ChannelResult r = ComputeChannel(views.cameras, mesh.NumTriangles(), engine, co);
    pass1 += r.seconds_pass1;
    pass2 += r.seconds_pass2;
    ppt = r.pixels_per_visible_triangle;
    store_bytes = static_cast<double>(r.store_bytes);
    nonzeros = static_cast<double>(r.polygonal.nonzeros);
    from_store = r.second_pass_from_store ? 1 : 0;
    benchmark::DoNotOptimize(r.polygonal.mutual_information_bits);
  }
  const double n = static_cast<double>(state.iterations()) * views.cameras.size();
  state.counters["triangles"] = static_cast<double>(mesh.NumTriangles());
  state.counters["ms_per_view"] = 1e3 * (pass1 + pass2) / n;
  state.counters["pass1_ms_per_view"] = 1e3 * pass1 / n;
  state.counters["pass2_ms_per_view"] = 1e3 * pass2 / n;
  state.counters["px_per_visible_tri"] = ppt;
  state.counters["pass2_from_store"] = from_store;
  state.counters["store_bytes_per_nonzero"] = nonzeros > 0 ? store_bytes / nonzeros : 0;
  state.counters["peak_MB_beyond_mesh"] = (bench::StatusBytes("VmHWM") - rss_before) / 1e6;
  state.counters["bytes_per_tri"] =
      (bench::StatusBytes("VmHWM") - rss_before) / static_cast<double>(mesh.NumTriangles());
}

// area:0 pixel counting (the thesis's method), area:1 analytic (the default): the cost ratio of
// issue 3, measured with the same terrain, views and threads.
BENCHMARK(BM_Channel)
    ->ArgsProduct({{100'000, 1'000'000, 4'000'000}, {1, 2}, {1, 0}, {0}})
    ->ArgsProduct({{100'000, 1'000'000, 4'000'000}, {2}, {1}, {1}})
    ->ArgNames({"triangles", "threads", "store", "area"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace terrainfo

BENCHMARK_MAIN();
