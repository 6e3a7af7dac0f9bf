#pragma once
// The Embree engine (docs/engines.md): item buffers by ray casting, one primary ray per pixel
// centre, traced in 4×4-pixel packets through an Embree 3 BVH built once per mesh and shared by
// all workers. Costs O(pixels · log |Z|) per view instead of the rasterizer's O(|Z| + pixels),
// so it wins on large meshes in the pixel-count modes.
//
// Contract: the rasterizer's (channel/rasterizer.h) up to floating point — the ray through pixel
// centre (i + 0.5, j + 0.5) of Camera's pinhole model; hits nearer than RasterOptions::near_m
// along the optical axis are ignored; CullMode::kBack ignores triangles whose counter-clockwise
// side faces away from the ray (they neither count nor occlude). Each hit is then snapped to the
// rasterizer's coverage rule (CentreSnapper: vertices on its 1/256-pixel grid, its edge functions
// and tie rule), moving a centre near an edge to the neighbour the rasterizer gives it.
// Equal-depth ties follow Embree's intersection test. Every area mode works (channel/rasterizer.h
// NewItemWorker); analytic adds the rasterizer's coverage pass.
#include <cstddef>
#include <memory>

#include "src/channel/engine.h"
#include "src/channel/rasterizer.h"
#include "src/core/mesh.h"

namespace terrainfo {

class EmbreeEngine : public VisibilityEngine {
 public:
  // Builds the BVH (Embree's own threads). Throws Error when Embree fails (message included).
  EmbreeEngine(const Mesh& mesh, const RasterOptions& options);
  ~EmbreeEngine() override;
  EmbreeEngine(const EmbreeEngine&) = delete;
  EmbreeEngine& operator=(const EmbreeEngine&) = delete;
  std::unique_ptr<EngineWorker> NewWorker() const override;
  const char* Name() const override { return "embree"; }

  struct State;  // Embree handles (embree_engine.cpp)

 private:
  const Mesh& mesh_;
  RasterOptions options_;
  std::unique_ptr<State> state_;
};

}  // namespace terrainfo
