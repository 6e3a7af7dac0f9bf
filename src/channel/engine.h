#pragma once
// The visibility-channel engine interface (CONVENTIONS.md: backends injected). An engine turns a
// camera into the list of triangles it sees and how much of each: a_z(v) of docs/method.md §3.
// Engines are shared between threads; each thread renders through its own EngineWorker.
#include <cstdint>
#include <memory>
#include <vector>

#include "src/core/camera.h"

namespace terrainfo {

// One view's row of the channel: the triangles with a_z(v) > 0 and their areas, in a deterministic
// order (for the rasterizer: order of first appearance in pixel scan order), plus a_t(v).
struct ViewHits {
  std::vector<uint32_t> ids;
  std::vector<double> areas;  // a_z(v), pixels (integer counts in pixel mode)
  double total = 0;           // a_t(v) = Σ areas
  double unit = 0;            // > 0: every area is an exact whole multiple of it (pixel counts: 1)
  bool area_codes = false;    // true: every area is an area-code value (channel/area_code.h)
  // Empty, or (filled by Rasterizer::MeasureAnalytic) codes[k] = AreaToCode(areas[k]) for every k,
  // so that the sparse store copies them instead of reading the areas again. Whoever changes
  // areas afterwards must clear it (Clear does).
  std::vector<uint16_t> codes;
  // Filled by PolygonalAccumulator::Prepare in the rendering thread, so that the serial AddView
  // does no transcendental work: log2 a and a^α per entry (empty when not prepared).
  std::vector<double> log2_areas, pow_areas;
  // Σ a·log2 a over the row when has_area_log2_sum, summed in row order from the first entry
  // (PolygonalAccumulator::PrepareStats, or the engine as it measures:
  // Rasterizer::MeasureAnalytic). Whoever changes areas afterwards must clear it.
  bool has_area_log2_sum = false;
  double area_log2_sum = 0;
  void Clear() {
    ids.clear();
    areas.clear();
    total = 0;
    unit = 0;
    area_codes = false;
    codes.clear();
    log2_areas.clear();
    pow_areas.clear();
    has_area_log2_sum = false;
    area_log2_sum = 0;
  }
  size_t size() const { return ids.size(); }
};

class EngineWorker {
 public:
  virtual ~EngineWorker() = default;
  // Fills `hits` (cleared first) with the channel row of `camera`. Deterministic: the same camera
  // always gives the same hits, whichever worker or thread renders it.
  virtual void Render(const Camera& camera, ViewHits& hits) = 0;
};

class VisibilityEngine {
 public:
  virtual ~VisibilityEngine() = default;
  virtual std::unique_ptr<EngineWorker> NewWorker() const = 0;
  virtual const char* Name() const = 0;
};

}  // namespace terrainfo
