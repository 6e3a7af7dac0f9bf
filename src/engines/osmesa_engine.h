#pragma once
// The OSMesa engine (docs/engines.md): the reference implementation's method — an item buffer
// drawn by OpenGL — done right, on Mesa's llvmpipe, for cross-checks and as the baseline of the
// side-by-side benchmark.
//  - Triangle ids as integers in an R32UI colour target (gl_PrimitiveID of one indexed draw of
//    the whole mesh), never floats: exact beyond 2^24 triangles.
//  - A core-profile 4.5 context. Depth is reversed (glClipControl zero-to-one, depth = near/z,
//    GL_GREATER, 32-bit float): the nearest surface by 1/z as in the rasterizer, no far plane,
//    and equal depths go to the triangle drawn first, i.e. the lower id, as in the rasterizer.
//  - GL samples pixel centres (i + 0.5, j + 0.5); geometry nearer than near_m along the optical
//    axis is clipped; CullMode::kBack culls the triangles whose counter-clockwise side faces away.
//  - glibc's malloc thresholds are raised first (gl/gl_context.h TuneMallocForLlvmpipe) so that
//    llvmpipe's per-frame buffers stay in the heap instead of page-faulting in a fresh mmap.
// Each worker has its own context, created on the thread that renders with it; the mesh is
// uploaded once per context. Every area mode works (channel/rasterizer.h NewItemWorker).
#include <memory>
#include <optional>
#include <string>

#include "src/channel/engine.h"
#include "src/channel/rasterizer.h"
#include "src/core/mesh.h"

namespace terrainfo {

class OsmesaEngine : public VisibilityEngine {
 public:
  // Throws Error naming the reason when no core 4.5 OSMesa context can be made here.
  OsmesaEngine(const Mesh& mesh, const RasterOptions& options);
  std::unique_ptr<EngineWorker> NewWorker() const override;
  const char* Name() const override { return "osmesa"; }

 private:
  const Mesh& mesh_;
  RasterOptions options_;
};

// Why the OSMesa engine cannot run here (no core 4.5 context), or nothing.
std::optional<std::string> OsmesaEngineUnavailable();

}  // namespace terrainfo
