#pragma once
// The visibility engine by name (auto, raster, embree or osmesa), the choice `auto` makes, and the
// engine of a kind (docs/engines.md).
#include <memory>
#include <string>
#include <vector>

#include "src/channel/engine.h"
#include "src/channel/rasterizer.h"
#include "src/core/camera.h"
#include "src/core/mesh.h"

namespace terrainfo {

enum class EngineKind { kAuto, kRaster, kEmbree, kOsmesa };

// "auto", "raster", "embree" or "osmesa"; anything else throws FieldError for the field "engine".
EngineKind ParseEngineKind(const std::string& text);
const char* EngineKindName(EngineKind kind);

// The rule of `auto` for the pixel-count modes (pixels, supersample:K); analytic always takes the
// rasterizer. Embree from this many triangles, unless the views frame at most kFramedShare of the
// mesh each (then the rasterizer, which skips what is outside a view). Measured on this project's
// 2-core machine (docs/engines.md).
constexpr size_t kEmbreeFromTriangles = 40000000;
constexpr double kFramedShare = 0.25;

// Mean share of the mesh (sampled triangle centroids) inside each view's image (sampled views).
double MeanFraming(const Mesh& mesh, const std::vector<Camera>& cameras);

// What `auto` chooses for this mesh, area mode and view set, and why (one line for summary.json
// and stderr). Explicit kinds are returned as they are.
struct EngineChoice {
  EngineKind kind = EngineKind::kRaster;
  std::string reason;
};
EngineChoice ChooseEngine(EngineKind requested, const Mesh& mesh, const AreaSpec& area,
                          const std::vector<Camera>& cameras);

// The engines' libraries as built: e.g. "Embree 3.13.5, OSMesa 11.2" (terrainfo --version).
std::string EngineLibraries();

// The engine of `kind` (not kAuto) for `mesh`, which it borrows.
std::unique_ptr<VisibilityEngine> MakeEngine(EngineKind kind, const Mesh& mesh,
                                             const RasterOptions& options);

}  // namespace terrainfo
