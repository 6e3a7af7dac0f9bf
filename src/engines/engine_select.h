#pragma once
// --engine auto|raster|embree|osmesa (docs/engines.md).
#include <memory>
#include <string>
#include <vector>

#include "channel/engine.h"
#include "channel/rasterizer.h"
#include "core/camera.h"
#include "core/mesh.h"

namespace terrainfo {

enum class EngineKind { kAuto, kRaster, kEmbree, kOsmesa };

// "auto", "raster", "embree" or "osmesa"; anything else throws InputError naming `--engine`.
EngineKind ParseEngineKind(const std::string& text);
const char* EngineKindName(EngineKind kind);

// What `auto` chooses for this mesh, area mode and view set, and why (one line for summary.json
// and stderr). Explicit kinds are returned as they are.
struct EngineChoice {
  EngineKind kind = EngineKind::kRaster;
  std::string reason;
};
EngineChoice ChooseEngine(EngineKind requested, const Mesh& mesh, const AreaSpec& area,
                          const std::vector<Camera>& cameras);

// The engine of `kind` (not kAuto) for `mesh`, which it borrows.
std::unique_ptr<VisibilityEngine> MakeEngine(EngineKind kind, const Mesh& mesh, const RasterOptions& options);

}  // namespace terrainfo
