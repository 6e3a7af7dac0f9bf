#include "viewsets/load_views.h"

#include <algorithm>
#include <cmath>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

constexpr int kMaxSide = 16384;
constexpr int kScreenGrid = 9;   // rays per image side when checking that a camera sees terrain
constexpr int kBisections = 14;  // footprint: steps towards the centre for border rays that miss

bool Finite(const Camera& c) {
  bool ok = std::isfinite(c.center.x) && std::isfinite(c.center.y) && std::isfinite(c.center.z) &&
            std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) &&
            std::isfinite(c.cy);
  for (double r : c.cam_from_world) ok = ok && std::isfinite(r);
  return ok;
}

std::optional<Vec3d> HitPoint(const Camera& cam, const RayCaster& caster, double u, double v) {
  const Vec3d d = cam.RayDirection(u, v);
  const auto hit = caster.Cast(cam.center, d);
  if (!hit) return std::nullopt;
  return cam.center + d * hit->t;
}

}  // namespace

void ViewSourceOptions::Check() const {
  generated.Check();
  if (photo_long_side_px != 0 && (photo_long_side_px < 16 || photo_long_side_px > kMaxSide)) {
    throw FieldError("photo_long_side_px", std::to_string(photo_long_side_px),
                     "image side out of range; expected 16 to 16384 pixels or 'full'");
  }
}

Camera ScaleToLongSide(const Camera& cam, int long_side_px) {
  if (long_side_px <= 0) return cam;
  const double s = static_cast<double>(long_side_px) / std::max(cam.width, cam.height);
  Camera out = cam;
  out.width = std::max(1, static_cast<int>(std::lround(cam.width * s)));
  out.height = std::max(1, static_cast<int>(std::lround(cam.height * s)));
  const double sx = static_cast<double>(out.width) / cam.width;
  const double sy = static_cast<double>(out.height) / cam.height;
  out.fx *= sx;
  out.cx *= sx;
  out.fy *= sy;
  out.cy *= sy;
  return out;
}

std::optional<std::string> ScreenCamera(const Camera& cam, const RayCaster& caster) {
  if (!Finite(cam)) return "invalid camera (a non-finite number)";
  if (!(cam.fx > 0) || !(cam.fy > 0) || cam.width <= 0 || cam.height <= 0) {
    return "invalid camera (focal length or image size not positive)";
  }
  // Straight up from a camera under the surface, the first surface is met from its back side.
  if (const auto up = caster.Cast(cam.center, {0, 0, 1}); up && !up->front) {
    return "inside or below the terrain";
  }
  int hits = 0, front = 0;
  for (int j = 0; j < kScreenGrid; ++j) {
    for (int i = 0; i < kScreenGrid; ++i) {
      const double u = cam.width * i / (kScreenGrid - 1.0),
                   v = cam.height * j / (kScreenGrid - 1.0);
      const auto hit = caster.Cast(cam.center, cam.RayDirection(u, v));
      if (!hit) continue;
      ++hits;
      front += hit->front ? 1 : 0;
    }
  }
  if (hits == 0) return "looks away from the terrain (no ray of its image meets it)";
  if (front == 0) return "inside or below the terrain (sees only the back of the surface)";
  return std::nullopt;
}

std::vector<Vec3d> Footprint(const Camera& cam, const RayCaster& caster, int n) {
  const double w = cam.width, h = cam.height;
  std::vector<std::array<double, 2>> border;
  for (int k = 0; k < n; ++k) border.push_back({w * k / n, 0});
  for (int k = 0; k < n; ++k) border.push_back({w, h * k / n});
  for (int k = 0; k < n; ++k) border.push_back({w - w * k / n, h});
  for (int k = 0; k < n; ++k) border.push_back({0, h - h * k / n});
  // The inner anchor: the principal point, or failing that the lowest image row's middle.
  std::optional<std::array<double, 2>> inner;
  for (const std::array<double, 2> c : {std::array<double, 2>{cam.cx, cam.cy},
                                        {0.5 * w, 0.5 * h},
                                        {0.5 * w, 0.75 * h},
                                        {0.5 * w, h}}) {
    if (HitPoint(cam, caster, c[0], c[1])) {
      inner = c;
      break;
    }
  }
  std::vector<Vec3d> poly;
  for (const auto& b : border) {
    if (auto p = HitPoint(cam, caster, b[0], b[1])) {
      poly.push_back(*p);
      continue;
    }
    if (!inner) continue;
    double lo = 0, hi = 1;  // fraction from inner (hits) towards the border point (misses)
    std::optional<Vec3d> last;
    for (int s = 0; s < kBisections; ++s) {
      const double m = 0.5 * (lo + hi);
      const auto p = HitPoint(cam, caster, (*inner)[0] + m * (b[0] - (*inner)[0]),
                              (*inner)[1] + m * (b[1] - (*inner)[1]));
      if (p) {
        lo = m;
        last = p;
      } else {
        hi = m;
      }
    }
    if (!last) last = HitPoint(cam, caster, (*inner)[0], (*inner)[1]);
    if (last) poly.push_back(*last);
  }
  if (poly.size() < 3) poly.clear();
  return poly;
}

LoadedViews LoadViews(const std::string& spec, const Mesh& mesh, const RayCaster& caster,
                      const ViewSourceOptions& options) {
  options.Check();
  LoadedViews out;
  if (!IsPoseSpec(spec)) {
    out.set = MakeViewSet(spec, mesh, options.generated);
    return out;
  }
  const PoseSet poses = ReadPoses(spec, options.read);
  out.photos = true;
  out.format = poses.format;
  out.pose_frame = poses.frame;
  out.notes = poses.notes;
  GeorefResult geo = PosesToMeshFrame(poses, mesh.frame, options.crs);
  out.notes.insert(out.notes.end(), geo.notes.begin(), geo.notes.end());
  out.set.spec = spec;
  out.set.sphere = SmallestEnclosingSphere(mesh);
  for (const Camera& cam : geo.cameras) {
    if (options.photo_long_side_px == 0 && std::max(cam.width, cam.height) > kMaxSide) {
      throw FieldError("photo_long_side_px", "full",
                       "photo '" + cam.name + "' is " + std::to_string(cam.width) + "x" +
                           std::to_string(cam.height) +
                           "; expected at most 16384 pixels a side (give a number)");
    }
    if (auto why = ScreenCamera(cam, caster)) {
      out.dropped.push_back({cam.name, *why});
      continue;
    }
    out.set.cameras.push_back(ScaleToLongSide(cam, options.photo_long_side_px));
  }
  if (out.set.cameras.empty()) {
    ThrowInput(poses.source, "no camera can see the terrain (" +
                                 std::to_string(out.dropped.size()) + " dropped, first: '" +
                                 out.dropped.front().name + "' " + out.dropped.front().reason +
                                 "); expected poses in the terrain's frame");
  }
  return out;
}

}  // namespace terrainfo
