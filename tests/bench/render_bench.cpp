// Google Benchmark of terrainfo render: a 1024x1024 render of a 1M-triangle textured model with a
// 4096x4096 texture (issue 4 target: <= 3 s; docs/render.md). Includes context creation, upload,
// mipmaps, draw and read-back.
#include <benchmark/benchmark.h>

#include "src/render/renderer.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

void BM_Render1MTextured(benchmark::State& state) {
  if (OffscreenUnavailable()) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  const int side = 708;  // 707^2 * 2 ≈ 1.0M triangles
  const Mesh mesh = test::SyntheticTerrain(side - 1, side - 1, 1.0, 20.0);
  RenderScene s;
  s.mesh = &mesh;
  for (const Vec3f& v : mesh.vertices) s.uvs.push_back({v.x / float(side), v.y / float(side)});
  for (const auto& t : mesh.triangles) s.triangle_uvs.push_back(t);
  s.triangle_material.assign(mesh.NumTriangles(), 0);
  Image8 tex{4096, 4096, 3, std::vector<uint8_t>(size_t{4096} * 4096 * 3)};
  for (size_t k = 0; k < tex.pixels.size(); ++k)
    tex.pixels[k] = static_cast<uint8_t>((k * 2654435761u) >> 24);
  s.material_colors = {{255, 255, 255}};
  s.material_textures = {&tex};
  const Vec3d c{side * 0.5, side * 0.5, 0};
  const Camera cam = LookAtCamera("bench", c + Vec3d{side * 0.6, -side * 0.7, side * 0.6}, c,
                                  {0, 0, 1}, 45, 1024, 1024);
  for (auto _ : state) {
    const RenderResult r = RenderView(s, cam);
    benchmark::DoNotOptimize(r.image.pixels.data());
  }
  state.counters["triangles"] = static_cast<double>(mesh.NumTriangles());
}
BENCHMARK(BM_Render1MTextured)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace terrainfo

BENCHMARK_MAIN();
