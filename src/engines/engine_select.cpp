#include "engines/engine_select.h"

#include "core/error.h"
#include "engines/embree_engine.h"
#include "engines/osmesa_engine.h"

namespace terrainfo {

EngineKind ParseEngineKind(const std::string& text) {
  if (text == "auto") return EngineKind::kAuto;
  if (text == "raster") return EngineKind::kRaster;
  if (text == "embree") return EngineKind::kEmbree;
  if (text == "osmesa") return EngineKind::kOsmesa;
  throw InputError("--engine: expected auto, raster, embree or osmesa, got '" + text + "'");
}

const char* EngineKindName(EngineKind kind) {
  switch (kind) {
    case EngineKind::kAuto: return "auto";
    case EngineKind::kRaster: return "raster";
    case EngineKind::kEmbree: return "embree";
    case EngineKind::kOsmesa: return "osmesa";
  }
  return "?";
}

EngineChoice ChooseEngine(EngineKind requested, const Mesh& mesh, const AreaSpec& area,
                          const std::vector<Camera>& cameras) {
  (void)cameras;
  if (requested != EngineKind::kAuto) return {requested, "asked for"};
  if (area.mode == AreaMode::kAnalytic) {
    return {EngineKind::kRaster, "analytic areas need the rasterizer's coverage pass whatever the engine"};
  }
  const size_t n = mesh.NumTriangles();
  if (n >= 2000000) return {EngineKind::kEmbree, "pixel counts on >= 2M triangles"};
  return {EngineKind::kRaster, "pixel counts on < 2M triangles"};
}

std::unique_ptr<VisibilityEngine> MakeEngine(EngineKind kind, const Mesh& mesh, const RasterOptions& options) {
  switch (kind) {
    case EngineKind::kEmbree: return std::make_unique<EmbreeEngine>(mesh, options);
    case EngineKind::kOsmesa: return std::make_unique<OsmesaEngine>(mesh, options);
    case EngineKind::kRaster:
    case EngineKind::kAuto: break;
  }
  return std::make_unique<RasterEngine>(mesh, options);
}

}  // namespace terrainfo
