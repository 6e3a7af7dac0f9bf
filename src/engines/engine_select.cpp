#include "src/engines/engine_select.h"

#include <GL/osmesa.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>

#include "src/core/error.h"
#include "src/engines/embree_engine.h"
#include "src/engines/osmesa_engine.h"

namespace terrainfo {

EngineKind ParseEngineKind(const std::string& text) {
  if (text == "auto") return EngineKind::kAuto;
  if (text == "raster") return EngineKind::kRaster;
  if (text == "embree") return EngineKind::kEmbree;
  if (text == "osmesa") return EngineKind::kOsmesa;
  throw FieldError("engine", "", "expected auto, raster, embree or osmesa, got '" + text + "'");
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

double MeanFraming(const Mesh& mesh, const std::vector<Camera>& cameras) {
  if (cameras.empty() || mesh.triangles.empty()) return 1.0;
  const size_t nt = mesh.NumTriangles();
  const size_t tri_step = std::max<size_t>(1, nt / 4096);
  const size_t view_step = std::max<size_t>(1, cameras.size() / 64);
  double sum = 0;
  size_t views = 0;
  for (size_t v = 0; v < cameras.size(); v += view_step, ++views) {
    const Camera& cam = cameras[v];
    size_t inside = 0, tested = 0;
    for (size_t z = 0; z < nt; z += tri_step, ++tested) {
      const auto& t = mesh.triangles[z];
      const Vec3d c = (mesh.vertices[t[0]].ToDouble() + mesh.vertices[t[1]].ToDouble() +
                       mesh.vertices[t[2]].ToDouble()) *
                      (1.0 / 3.0);
      const auto uv = cam.Project(c);
      inside +=
          uv && (*uv)[0] >= 0 && (*uv)[0] < cam.width && (*uv)[1] >= 0 && (*uv)[1] < cam.height;
    }
    sum += static_cast<double>(inside) / static_cast<double>(tested);
  }
  return sum / static_cast<double>(views);
}

EngineChoice ChooseEngine(EngineKind requested, const Mesh& mesh, const AreaSpec& area,
                          const std::vector<Camera>& cameras) {
  if (requested != EngineKind::kAuto) return {requested, "asked for"};
  if (area.mode == AreaMode::kAnalytic) {
    return {EngineKind::kRaster, "analytic areas need the rasterizer's pass whatever the engine"};
  }
  // The rasterizer's cost per view grows with the part of the mesh inside the view (it skips
  // clusters outside the view pyramid or facing away); Embree's with the pixels, and only
  // logarithmically with |Z|, after a BVH build (docs/engines.md, measured crossovers).
  const size_t n = mesh.NumTriangles();
  const std::string millions = std::to_string(kEmbreeFromTriangles / 1000000) + "M";
  if (n < kEmbreeFromTriangles)
    return {EngineKind::kRaster, "pixel counts on < " + millions + " triangles"};
  const double framing = MeanFraming(mesh, cameras);
  const std::string share = std::to_string(std::lround(100 * framing)) + " %";
  if (framing <= kFramedShare) {
    return {EngineKind::kRaster, "pixel counts on >= " + millions +
                                     " triangles, but the views frame " + share +
                                     " of the mesh each: the rasterizer skips the rest"};
  }
  return {EngineKind::kEmbree, "pixel counts on >= " + millions + " triangles, views framing " +
                                   share + " of the mesh each"};
}

std::string EngineLibraries() {
  return std::string("Embree ") + RTC_VERSION_STRING + ", OSMesa " +
         std::to_string(OSMESA_MAJOR_VERSION) + "." + std::to_string(OSMESA_MINOR_VERSION);
}

std::unique_ptr<VisibilityEngine> MakeEngine(EngineKind kind, const Mesh& mesh,
                                             const RasterOptions& options) {
  switch (kind) {
    case EngineKind::kEmbree: return std::make_unique<EmbreeEngine>(mesh, options);
    case EngineKind::kOsmesa: return std::make_unique<OsmesaEngine>(mesh, options);
    case EngineKind::kRaster:
    case EngineKind::kAuto: break;
  }
  return std::make_unique<RasterEngine>(mesh, options);
}

}  // namespace terrainfo
