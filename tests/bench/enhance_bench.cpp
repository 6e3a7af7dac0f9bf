// Google Benchmark of atlas baking (docs/enhance.md): an enhanced 8192 x 8192 texture for a
// 1M-triangle model (the target: at most 20 s on 2 cores), and its PNG encoding.
// Run: enhance_bench --benchmark_filter=Bake (threads as the argument).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "tests/test_util.h"
#include "texture/atlas_bake.h"
#include "texture/image_io.h"

namespace terrainfo {
namespace {

// 708 x 708 cells = 1 002 528 triangles, UVs planar over the atlas, a smooth grey per corner.
std::vector<AtlasTriangle> MillionTriangles() {
  const int n = 708;
  std::vector<AtlasTriangle> tris;
  tris.reserve(static_cast<size_t>(n) * n * 2);
  auto g = [](float u, float v) {
    return static_cast<float>(0.2 + 0.7 * std::pow(std::sin(9 * u) * std::cos(7 * v), 2));
  };
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u0 = float(x) / n, u1 = float(x + 1) / n, v0 = float(y) / n,
                  v1 = float(y + 1) / n;
      const std::array<float, 2> a{u0, v0}, b{u1, v0}, c{u1, v1}, d{u0, v1};
      tris.push_back({{a, b, c}, {g(u0, v0), g(u1, v0), g(u1, v1)}});
      tris.push_back({{a, c, d}, {g(u0, v0), g(u1, v1), g(u0, v1)}});
    }
  }
  return tris;
}

Image8 Texture(int side) {
  Image8 im{side, side, 3, {}};
  im.pixels.resize(im.NumPixels() * 3);
  for (size_t k = 0; k < im.pixels.size(); ++k)
    im.pixels[k] = static_cast<uint8_t>((k * 2654435761u) >> 24);
  return im;
}

void BM_Bake8kMillionTriangles(benchmark::State& state) {
  static const std::vector<AtlasTriangle> tris = MillionTriangles();
  static const Image8 tex = Texture(8192);
  BakeOptions o;
  o.blend.mean_grey = 0.45;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    BakeResult r = BakeAtlas(tex, tris, o);
    benchmark::DoNotOptimize(r.image.pixels.data());
  }
  state.counters["triangles"] = static_cast<double>(tris.size());
  state.counters["texels"] = 8192.0 * 8192.0;
}
BENCHMARK(BM_Bake8kMillionTriangles)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_WritePng8k(benchmark::State& state) {
  static const Image8 tex = Texture(8192);
  test::TempDir tmp;
  for (auto _ : state) WritePng(tmp.File("t.png"), tex);
}
BENCHMARK(BM_WritePng8k)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace terrainfo

BENCHMARK_MAIN();
