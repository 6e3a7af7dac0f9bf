#pragma once
// Terrainfo's CPU rasterizer: an item buffer (integer triangle id per pixel) with a depth test.
//
// Contract (docs/channel.md):
// - Pixel (i, j) shows the nearest surface along the ray through its centre (i + 0.5, j + 0.5).
// - Vertices are snapped to 1/256 pixel and coverage is decided with exact integer edge functions
//   and a tie rule, so two triangles sharing an edge never both cover, nor both miss, a pixel
//   centre on that edge (watertight). Triangles whose projection leaves a ±2^21-pixel guard band
//   (only those touching the near plane region) use the same rule in double precision.
// - Depth: 1/z_camera interpolated in screen space; on exactly equal depth the lower id wins, so
//   the result never depends on drawing order or threads.
// - Near plane: geometry closer than near_m along the optical axis is clipped away (polygon
//   clipping, not triangle rejection).
// - Clusters: consecutive triangles in groups of 128, each with a bounding sphere and a normal
//   cone; a view skips (without projecting their vertices) the groups wholly outside its pyramid
//   or behind the near plane and, with kBack, those facing away as a whole with a 1 % margin. The
//   result is the same as drawing every triangle (tested: byte-identical channel outputs).
// - Culling: kBack skips triangles whose front (counter-clockwise) side faces away from the camera:
//   they neither count nor occlude. kNone draws both sides.
#include <cstdint>
#include <string>
#include <vector>

#include "src/channel/engine.h"
#include "src/core/camera.h"
#include "src/core/mesh.h"

namespace terrainfo {

enum class CullMode { kBack, kNone };

// "back" or "none"; anything else throws FieldError for the field "cull" (RasterOptions::cull).
CullMode ParseCullMode(const std::string& text);
const char* CullModeName(CullMode mode);

// How a_z(v) is measured (docs/method.md §3; docs/channel.md "Area modes").
//  pixels         the number of pixel centres showing z (the thesis's count)
//  supersample:K  pixel centres at K× the resolution, rendered in K×K tiles of the view's own
//                 size (memory does not grow with K), divided by K²
//  analytic       z's exact projected area in pixels, clipped to the image, times its visible
//                 fraction estimated from the depth buffer
enum class AreaMode { kPixels, kSupersample, kAnalytic };

struct AreaSpec {
  AreaMode mode = AreaMode::kPixels;
  int factor = 1;            // K for supersample:K (2 to 16), else 1
  std::string Name() const;  // "pixels", "supersample:4", "analytic"
};

// "pixels", "analytic" or "supersample:K"; anything else throws FieldError for the field "area"
// (RasterOptions::area).
AreaSpec ParseAreaSpec(const std::string& text);

// True when this CPU can run the vector kernel of RasterOptions::vector_samples (AVX-512F/VL).
bool VectorSamplesAvailable();
// True when this build holds the AVX-512 kernels at all (x86-64 builds); they run where the CPU has
// them.
bool VectorKernelsCompiled();

struct RasterOptions {
  CullMode cull = CullMode::kBack;  // face handling (docs/method.md §3)
  double near_m = 1e-3;             // near-plane distance along the optical axis, metres (> 0)
  AreaSpec area;                    // how a_z(v) is measured
  // Analytic mode: measure triangles, and test the samples of sub-pixel ones, eight at a time
  // (AVX-512) where the CPU can; the results are the same bit for bit (false: one at a time, for
  // tests).
  bool vector_samples = true;
  void Check() const;  // throws FieldError naming the wrong field ("near_m")
};

struct ItemBuffer {
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;
  int width = 0, height = 0;
  std::vector<uint32_t> items;   // row-major triangle ids, kEmpty for background
  std::vector<float> inv_depth;  // 1 / z_camera of the visible surface; 0 for background
  // Analytic mode only: the visible surface's screen-space gradient of 1/z per pixel, and per
  // triangle the number of pixel centres inside it whatever their depth.
  bool analytic = false;
  struct Surface {
    float inv_z, grad_x, grad_y;  // 1/z at the pixel centre and d(1/z)/d(pixel x, y)
  };
  std::vector<Surface> surface;  // meaningful only where items[p] != kEmpty
  // Per triangle; Render adds to it and Rasterizer::MeasureAnalytic reads and re-zeroes it, so a
  // buffer rendered in analytic mode must be measured before it is rendered again.
  std::vector<uint32_t> coverage;
  // The triangles whose coverage became positive in this view, ascending (drawing order), listed
  // as drawing first adds to their coverage: MeasureAnalytic reads and re-zeroes coverage and
  // the pixel counts only for these, not for every triangle. Whoever gives a triangle a pixel
  // count or coverage otherwise (an item source) must list it too and keep the list ascending.
  std::vector<uint32_t> covering;
  // Set only during Rasterizer::Cover: items are given; drawing counts coverage and fills
  // own_items (the rasterizer's own winners), inv_depth and surface.
  bool cover_only = false;
  std::vector<uint32_t> own_items;
  // MeasureAnalytic's per-triangle output before compaction into the row.
  std::vector<uint32_t> scratch_ids;
  std::vector<double> scratch_areas;
  std::vector<uint16_t> scratch_codes;
};

class Rasterizer {
 public:
  Rasterizer(const Mesh& mesh, const RasterOptions& options);
  // Renders the whole mesh as seen by `camera` into `buffer` (resized to the camera's image).
  void Render(const Camera& camera, ItemBuffer& buffer);
  // For items another engine rendered into `buffer` (same camera): renders as Render does in
  // analytic mode — coverage, inv_depth, surface — but into buffer.own_items, leaving the items
  // as they are.
  void Cover(const Camera& camera, ItemBuffer& buffer);
  // Analytic areas (docs/method.md §3) of the view just rendered into `buffer`: per triangle, its
  // exact projected area in pixels clipped to the image, times its visible fraction — pixels won
  // over pixel centres covered when it covers at least kCoveredMin centres, otherwise the share of
  // three screen-space sample points that pass a depth test against the visible surface's plane.
  // `won` holds each triangle's pixel count, zero for every triangle not in buffer.covering; it
  // and buffer.coverage are reset to zero here, ready for the next view (and buffer.covering
  // emptied). Triangles that cross the near
  // plane or leave the guard band keep their pixel count.
  void MeasureAnalytic(ItemBuffer& buffer, std::vector<uint32_t>& won, ViewHits& hits) const;
  static constexpr uint32_t kCoveredMin = 1;

 private:
  struct Projected {  // a vertex in fixed-point screen space (1/256 pixel units)
    int32_t x, y;
    float inv_z;
    uint32_t flags;  // kBehind: in front of the near plane is false; kOutside: beyond guard band
  };
  // Consecutive triangles in groups of kClusterSize, each with a bounding sphere and a normal
  // cone, so that a view skips groups outside its pyramid or (with kBack) facing away as a whole.
  static constexpr uint32_t kClusterSize = 128;
  struct Cluster {
    Vec3d center, axis;
    double radius = 0;
    double cos_cone = -2;  // cos of the cone's half-angle; <= -1: no cone
  };
  void BuildClusters();
  uint32_t ClusterEnd(uint32_t cluster) const;  // one past the cluster's last triangle
  bool ClusterHidden(const Cluster& cluster, const Camera& camera) const;
  void ProjectVertex(const Camera& camera, uint32_t vertex);
  void Draw(const Camera& camera, ItemBuffer& buffer);  // every triangle, as buffer's flags say
  void DrawClipped(const Camera& camera, uint32_t tri, ItemBuffer& buffer) const;

  const Mesh& mesh_;
  RasterOptions options_;
  std::vector<Projected> projected_;  // this view's, for the vertices of visible clusters
  std::vector<uint32_t> stamp_;
  uint32_t epoch_ = 0;
  std::vector<Cluster> clusters_;
  bool vector_samples_ = false;  // options_.vector_samples, and the CPU has the instructions
  std::vector<uint32_t> visible_clusters_;  // of the last Draw, for MeasureAnalytic
};

}  // namespace terrainfo

#include "src/channel/engine.h"

namespace terrainfo {

// The built-in engine: pixel counting on the rasterizer's item buffer (a_z(v) = number of pixels
// showing z, docs/method.md §3). Each worker keeps its own buffers and an O(|Z|) counter array.
class RasterEngine : public VisibilityEngine {
 public:
  RasterEngine(const Mesh& mesh, const RasterOptions& options);
  std::unique_ptr<EngineWorker> NewWorker() const override;
  const char* Name() const override { return "raster"; }

 private:
  const Mesh& mesh_;
  RasterOptions options_;
};

// Where a non-raster engine's item buffers come from (the Embree and OSMesa engines).
class ItemSource {
 public:
  virtual ~ItemSource() = default;
  // Sets buffer.width, height and items (ItemBuffer::kEmpty where no triangle) for `camera`: the
  // triangle seen through each pixel centre (i + 0.5, j + 0.5), nearest along the ray, beyond the
  // near plane, with the culling of the RasterOptions the source was made for. Other fields of
  // the buffer are the worker's.
  virtual void RenderItems(const Camera& camera, ItemBuffer& buffer) = 0;
};

// A worker measuring the area modes on item buffers: those of `source`, or the rasterizer's own
// when `source` is null (RasterEngine). pixels counts items; supersample:K counts the items of
// K×K tile cameras; analytic measures on the items with the rasterizer's coverage and surfaces
// (Rasterizer::Cover) — so analytic costs a rasterization pass whichever engine gives the items.
std::unique_ptr<EngineWorker> NewItemWorker(const Mesh& mesh, const RasterOptions& options,
                                            std::unique_ptr<ItemSource> source);

// The rasterizer's coverage rule at single pixel centres, for engines that find the triangle at a
// centre another way (the Embree engine snaps its hits to it, docs/engines.md). One per worker:
// it keeps the view's snapped vertices (16 bytes per mesh vertex), each projected on first use.
struct SnappedTest {
  enum Result { kInside, kOutside, kUnknown } result;
  // For kOutside, bit k is set when the centre lies outside the edge opposite the triangle's
  // vertex k (mesh order); all three for a degenerate or culled triangle.
  uint8_t failed_edges;
};
class CentreSnapper {
 public:
  CentreSnapper(const Mesh& mesh, const RasterOptions& options);
  void SetView(const Camera& camera);  // the camera of the following Test calls
  // Whether triangle `tri`, its vertices snapped to 1/256 pixel as Render snaps them, contains
  // the centre (i + 0.5, j + 0.5) by Render's edge functions and tie rule, with options.cull;
  // kUnknown where Render would clip the triangle (a vertex before the near plane or beyond the
  // guard band).
  SnappedTest Test(uint32_t tri, int i, int j);

 private:
  struct Vertex {
    int32_t x, y;  // 1/256 pixel units
    uint32_t flags;
    uint32_t epoch;  // the view it was projected for
  };
  const Mesh& mesh_;
  RasterOptions options_;
  Camera camera_;
  std::vector<Vertex> vertices_;
  uint32_t epoch_ = 0;
};

// Counts the pixels of each triangle in an item buffer into `hits` (ids in order of first
// appearance in row-major scan). `counts` is scratch of size |Z|, all zero on entry and on exit.
void CountItems(const ItemBuffer& buffer, std::vector<uint32_t>& counts, ViewHits& hits);

// The camera of tile (tx, ty) of a view rendered at factor× its resolution in factor×factor tiles
// of the view's own size: the same centre and orientation, scaled focal lengths and a principal
// point shifted to the tile.
Camera TileCamera(const Camera& view, int factor, int tx, int ty);

}  // namespace terrainfo
