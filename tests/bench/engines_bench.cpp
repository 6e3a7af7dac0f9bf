// Benchmark: the three visibility engines side by side (issue 7, docs/engines.md). For synthetic
// rough terrains of 100K to 20M triangles, the first pass of the channel (rendering and measuring
// every view, rows consumed in view order) on sphere:42 at 640×640 — 21 views from above, 21 from
// below that see only back faces, as in a sphere set around a terrain — in ms per view, for
// engine:0 raster, 1 embree, 2 osmesa, area:0 pixels, 1 analytic, at 1 and 2 threads. Each case
// also reports the engine's set-up time (Embree's BVH build) and the peak memory beyond the mesh;
// the OSMesa speed-up is the ratio of the ms_per_view counters of one run. Run one size at a time:
//   engines_bench --benchmark_filter='triangles:1000000/'
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "tests/bench/bench_util.h"
#include "src/channel/channel.h"
#include "src/channel/rasterizer.h"
#include "src/engines/engine_select.h"
#include "tests/test_util.h"
#include "viewsets/viewsets.h"

namespace terrainfo {
namespace {

// One mesh at a time (20M triangles take 0.7 GB), kept between the cases of one size.
const Mesh& TerrainOf(int64_t triangles) {
  static int64_t size = -1;
  static std::unique_ptr<Mesh> mesh;
  if (size != triangles) {
    mesh.reset();
    const int cells = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
    mesh = std::make_unique<Mesh>(test::SyntheticTerrain(cells, cells, 10.0, 0.3));
    size = triangles;
  }
  return *mesh;
}

void BM_Engine(benchmark::State& state) {
  const Mesh& mesh = TerrainOf(state.range(0));
  const auto kind = static_cast<EngineKind>(state.range(1) + 1);  // raster, embree, osmesa
  ViewSetOptions vo;
  vo.resolution_px = 640;
  const ViewSet views = MakeViewSet("sphere:42", mesh, vo);
  RasterOptions ro;
  ro.area = ParseAreaSpec(state.range(2) == 0 ? "pixels" : "analytic");
  const double rss_before = bench::StatusBytes("VmRSS");
  bench::ResetPeakRss();
  const auto t0 = std::chrono::steady_clock::now();
  const auto engine = MakeEngine(kind, mesh, ro);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double seconds = 0, total = 0;
  for (auto _ : state) {
    const auto t1 = std::chrono::steady_clock::now();
    total = 0;
    ForEachViewOrdered(views.cameras, *engine, static_cast<int>(state.range(3)),
                       [&](size_t, const ViewHits& hits) { total += hits.total; });
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    benchmark::DoNotOptimize(total);
  }
  const double n = static_cast<double>(state.iterations()) * views.cameras.size();
  state.SetLabel(engine->Name());
  state.counters["triangles"] = static_cast<double>(mesh.NumTriangles());
  state.counters["ms_per_view"] = 1e3 * seconds / n;
  state.counters["setup_s"] = setup;
  state.counters["visible_px"] = total;
  state.counters["peak_MB_beyond_mesh"] = (bench::StatusBytes("VmHWM") - rss_before) / 1e6;
}

BENCHMARK(BM_Engine)
    ->ArgsProduct({{100'000, 1'000'000, 4'000'000, 10'000'000, 20'000'000}, {0, 1, 2}, {0, 1}, {2}})
    ->ArgsProduct({{1'000'000, 20'000'000}, {0, 1, 2}, {0}, {1}})
    ->ArgsProduct({{40'000'000}, {0, 1}, {0}, {2}})  // where Embree takes over (docs/engines.md)
    ->ArgNames({"triangles", "engine", "area", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace terrainfo

BENCHMARK_MAIN();
