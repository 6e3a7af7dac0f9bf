// CentreSnapper (rasterizer.h): the rasterizer's coverage rule at single pixel centres, for the
// engines that find the triangle at a centre another way (the Embree engine, docs/engines.md).
#include <cstdint>

#include "src/channel/raster_internal.h"
#include "src/channel/rasterizer.h"

namespace terrainfo {

using raster::kSub;
using raster::Orient;
using raster::OwnsTies;
using raster::SnappedVertex;
using raster::SnapVertex;

CentreSnapper::CentreSnapper(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options), vertices_(mesh.vertices.size(), Vertex{0, 0, 0, 0}) {}

void CentreSnapper::SetView(const Camera& camera) {
  camera_ = camera;
  if (++epoch_ == 0) {  // wrapped after 2^32 views
    for (Vertex& v : vertices_) v.epoch = 0;
    epoch_ = 1;
  }
}

SnappedTest CentreSnapper::Test(uint32_t tri, int i, int j) {
  int64_t x[3], y[3];
  // Orient reorders the vertices with their 1/z; carried in its place, the mesh-order index of
  // each.
  double vertex[3] = {0, 1, 2};
  for (int k = 0; k < 3; ++k) {
    const uint32_t id = mesh_.triangles[tri][k];
    Vertex& v = vertices_[id];
    if (v.epoch != epoch_) {
      const SnappedVertex s = SnapVertex(camera_, mesh_.vertices[id], options_.near_m);
      v = {s.x, s.y, s.flags, epoch_};
    }
    if (v.flags != 0) return {SnappedTest::kUnknown, 0};  // the rasterizer clips this triangle
    x[k] = v.x;
    y[k] = v.y;
  }
  // Degenerate and culled triangles cover nothing; positive area from here on.
  int64_t area;
  if (!Orient(x, y, vertex, options_.cull, area)) return {SnappedTest::kOutside, 7};
  // The edge functions and tie rule of Fill (rasterizer.cpp) at the centre (i·256 + 128, j·256 +
  // 128).
  constexpr int a[3] = {1, 2, 0}, b[3] = {2, 0, 1};
  const int64_t px = int64_t{i} * kSub + kSub / 2, py = int64_t{j} * kSub + kSub / 2;
  uint8_t failed = 0;
  for (int k = 0; k < 3; ++k) {
    const int64_t dx = x[b[k]] - x[a[k]], dy = y[b[k]] - y[a[k]];
    const int64_t e = dx * (py - y[a[k]]) - dy * (px - x[a[k]]);
    if (!(e > 0 || (e == 0 && OwnsTies(dx, dy))))
      failed |= uint8_t(1u << static_cast<int>(vertex[k]));
  }
  return {failed == 0 ? SnappedTest::kInside : SnappedTest::kOutside, failed};
}

}  // namespace terrainfo
