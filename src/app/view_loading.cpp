#include "src/app/view_loading.h"

#include <algorithm>
#include <array>
#include <optional>

#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/core/text.h"
#include "terrain/crs_transform.h"
#include "viewsets/poses.h"
#include "viewsets/raycast.h"

namespace terrainfo::app {

namespace {

// "WxH" -> (W, H); "" -> (0, 0).
std::array<int, 2> ParseImageSize(const std::string& text) {
  if (text.empty()) return {0, 0};
  const size_t x = text.find_first_of("xX");
  const auto w = x == std::string::npos ? std::nullopt : ParseInt(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : ParseInt(text.substr(x + 1));
  if (!w || !h || *w < 1 || *h < 1 || *w > (1 << 20) || *h > (1 << 20)) {
    throw FieldError("image_size", text, "expected WIDTHxHEIGHT in pixels, e.g. 6000x4000");
  }
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

}  // namespace

int DefaultedResolution(const std::string& views, int resolution_px) {
  if (resolution_px >= 0) return resolution_px;
  return IsPoseSpec(views) ? kDefaultPhotoSide : kDefaultGeneratedSide;
}

ViewSourceOptions MakeViewSourceOptions(const ViewLoadOptions& a) {
  ViewSourceOptions o;
  const bool photos = IsPoseSpec(a.views);
  o.generated.distance_factor = a.distance_factor;
  if (!photos && a.resolution_px == 0) {
    throw FieldError("resolution_px", "full",
                     "applies to photo sets only; expected a side in pixels for " + a.views);
  }
  o.generated.resolution_px = a.resolution_px < 0 ? kDefaultGeneratedSide : a.resolution_px;
  o.photo_long_side_px = a.resolution_px < 0 ? kDefaultPhotoSide : a.resolution_px;
  if (photos) o.generated.resolution_px = kDefaultGeneratedSide;  // unused; keeps Check quiet
  const auto size = ParseImageSize(a.image_size);
  o.read.image_width_px = size[0];
  o.read.image_height_px = size[1];
  o.crs = [](const std::string& from, const std::string& to) { return MakeCrsTransform(from, to); };
  o.Check();
  return o;
}

void WarnLoaded(const LoadedViews& v) {
  for (const std::string& n : v.notes) Warn(n);
  for (const DroppedView& d : v.dropped) Warn("view '" + d.name + "' dropped: " + d.reason);
}

int LongestSide(const std::vector<Camera>& cameras) {
  int side = 0;
  for (const Camera& c : cameras) side = std::max({side, c.width, c.height});
  return side;
}

ViewSet LoadJobViews(const ViewLoadOptions& a, const Mesh& mesh, const ViewSourceOptions& o) {
  // The ray caster (72 bytes per triangle, plus its tree) screens photo cameras only: a generated
  // set is built around the bounding sphere and needs none.
  if (!IsPoseSpec(a.views)) {
    o.Check();
    return MakeViewSet(a.views, mesh, o.generated);
  }
  const RayCaster caster(mesh);
  const LoadedViews loaded = LoadViews(a.views, mesh, caster, o);
  WarnLoaded(loaded);
  return loaded.set;
}

}  // namespace terrainfo::app
