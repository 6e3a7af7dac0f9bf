// Benchmark of terrainfo bestviews (docs/bestviews.md):
//  - BM_SelectBestViews: the docs/method.md §7 greedy selecting 50 views from a synthetic channel
//  of
//    1M triangles and 642 views (each view sees a random window of the triangles; analytic
//    area codes), the per-triangle statistics (S_z, m_z, I1–I3) timed separately;
//  - BM_ReadVsRender: a rendered channel (synthetic terrain, hemisphere:42 at 640 px, analytic)
//    written to a channel file, then read back: render seconds vs read seconds.
//   bestviews_bench --benchmark_filter=BM_SelectBestViews
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include "tests/bench/bench_util.h"
#include "src/channel/area_code.h"
#include "src/channel/channel.h"
#include "src/channel/channel_file.h"
#include "src/channel/rasterizer.h"
#include "src/select/best_views.h"
#include "tests/test_util.h"
#include "viewsets/viewsets.h"

namespace terrainfo {
namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

SparseChannel SyntheticChannel(size_t triangles, size_t views, size_t per_view) {
  SparseChannel ch;
  ch.num_triangles = triangles;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> area(0.01, 4.0);
  ViewHits row;
  for (size_t v = 0; v < views; ++v) {
    row.Clear();
    // Ascending ids, as in the rasterizer's analytic rows: a window that does not wrap around.
    size_t z = rng() % (triangles - 3 * per_view);
    for (size_t k = 0; k < per_view; ++k) {
      z += 1 + rng() % 3;
      row.ids.push_back(static_cast<uint32_t>(z));
      row.areas.push_back(QuantizeArea(area(rng)));  // as analytic rows are stored
      row.total += row.areas.back();
    }
    ch.AppendRow(row);
  }
  return ch;
}

void BM_SelectBestViews(benchmark::State& state) {
  const SparseChannel ch =
      SyntheticChannel(static_cast<size_t>(state.range(0)), static_cast<size_t>(state.range(1)),
                       static_cast<size_t>(state.range(2)));
  auto t0 = std::chrono::steady_clock::now();
  const ChannelTriangleStats stats = ComputeTriangleStats(ch);
  const double stats_s = Seconds(t0);
  const std::vector<double> imp = ScaledImportance(stats, ViewScore::kVq1);
  BestViewsOptions o;
  o.max_views = 50;
  o.coverage_target = 1.0;
  size_t selected = 0;
  for (auto _ : state) {
    const BestViewsResult r = SelectBestViews(ch, stats, imp, o);
    selected = r.steps.size();
    benchmark::DoNotOptimize(r.steps.data());
  }
  state.counters["nonzeros"] = static_cast<double>(ch.NumNonzeros());
  state.counters["selected"] = static_cast<double>(selected);
  state.counters["stats_s"] = stats_s;
  state.counters["peak_rss_GB"] = bench::StatusBytes("VmHWM") / 1e9;
}
BENCHMARK(BM_SelectBestViews)
    ->Args({1000000, 642, 100000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_ReadVsRender(benchmark::State& state) {
  const int cells = static_cast<int>(std::lround(std::sqrt(state.range(0) / 2.0)));
  const Mesh mesh = test::SyntheticTerrain(cells, cells, 10.0, 0.3);
  ViewSetOptions vo;
  vo.resolution_px = 640;
  const ViewSet views = MakeViewSet("hemisphere:42", mesh, vo);
  RasterOptions ro;
  ro.area = ParseAreaSpec("analytic");
  const RasterEngine engine(mesh, ro);
  const std::string path =
      (std::filesystem::temp_directory_path() / "terrainfo_bestviews_bench.tfc").string();
  double render_s = 0, read_s = 0, bytes_per_nz = 0;
  for (auto _ : state) {
    ChannelFileHeader h;
    h.num_triangles = mesh.NumTriangles();
    h.num_views = views.cameras.size();
    h.mesh_fingerprint = MeshFingerprint(mesh);
    auto t0 = std::chrono::steady_clock::now();
    {
      ChannelFileWriter w(path, h);
      ForEachViewOrdered(views.cameras, engine, 2,
                         [&](size_t, const ViewHits& hits) { w.Append(hits); });
      w.Finish();
      bytes_per_nz = double(w.row_bytes()) / double(w.nonzeros());
    }
    render_s = Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const ChannelFile f = ReadChannelFile(path);
    read_s = Seconds(t0);
    benchmark::DoNotOptimize(f.channel.ids.data());
  }
  std::filesystem::remove(path);
  state.counters["render_and_write_s"] = render_s;
  state.counters["read_s"] = read_s;
  state.counters["bytes_per_nonzero"] = bytes_per_nz;
}
BENCHMARK(BM_ReadVsRender)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace terrainfo

BENCHMARK_MAIN();
