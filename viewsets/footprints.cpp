#include "viewsets/footprints.h"

#include <algorithm>
#include <array>

#include "src/core/text.h"
#include "viewsets/georef.h"
#include "viewsets/load_views.h"

namespace terrainfo {

using json = nlohmann::json;

namespace {
constexpr int kFootprintSamples = 16;  // samples an image edge
}  // namespace

json GeoJsonCrs(const Frame& f) {
  if (f.local_enu || f.crs_name.rfind("EPSG:", 0) != 0) return nullptr;
  return {{"type", "name"},
          {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + f.crs_name.substr(5)}}}};
}

json FeatureCollection(const std::string& name, const Frame& frame) {
  json fc = {{"type", "FeatureCollection"}, {"name", name}, {"features", json::array()}};
  if (const json crs = GeoJsonCrs(frame); !crs.is_null()) fc["crs"] = crs;
  return fc;
}

json FootprintGeometry(const Camera& c, const RayCaster& caster, const Frame& frame) {
  std::vector<Vec3d> ring;
  for (const Vec3d& p : Footprint(c, caster, kFootprintSamples))
    ring.push_back(MeshToGis(frame, p));
  if (ring.size() < 3) return nullptr;
  double area2 = 0;  // shoelace: positive = counter-clockwise, as RFC 7946 wants exteriors
  for (size_t k = 0; k < ring.size(); ++k) {
    const Vec3d &a = ring[k], &b = ring[(k + 1) % ring.size()];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 < 0) std::reverse(ring.begin(), ring.end());
  ring.push_back(ring.front());
  json coords = json::array();
  for (const Vec3d& p : ring) coords.push_back(json::array({p.x, p.y}));
  return {{"type", "Polygon"}, {"coordinates", json::array({coords})}};
}

json FootprintFeature(const Camera& c, const RayCaster& caster, const Frame& frame) {
  json feature = {{"type", "Feature"},
                  {"properties", {{"name", c.name}}},
                  {"geometry", FootprintGeometry(c, caster, frame)}};
  if (feature["geometry"].is_null())
    feature["properties"]["note"] = "no image ray meets the terrain";
  return feature;
}

double FrustumDepth(const Camera& c, const RayCaster* caster, double fallback) {
  if (caster) {
    if (const auto hit = caster->Cast(c.center, c.RayDirection(c.cx, c.cy))) return hit->t;
  }
  return fallback;
}

std::string FrustaPly(const std::vector<Camera>& cams, const std::vector<double>& depth,
                      const Vec3d& origin, const std::string& frame_text) {
  std::string s =
      "ply\nformat ascii 1.0\ncomment terrainfo views: camera frusta (centre and "
      "the four image corners at the depth where the optical axis meets the terrain)\n";
  s += "comment frame " + frame_text + "\n";
  s += "element vertex " + std::to_string(5 * cams.size()) +
       "\nproperty double x\nproperty double y\nproperty double z\n";
  s += "element edge " + std::to_string(8 * cams.size()) +
       "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const auto point = [&](const Vec3d& p) {
    const Vec3d w = p + origin;
    s += FormatDouble(w.x) + " " + FormatDouble(w.y) + " " + FormatDouble(w.z) + "\n";
  };
  for (size_t i = 0; i < cams.size(); ++i) {
    const Camera& c = cams[i];
    point(c.center);
    const double w = c.width, h = c.height;
    for (const auto& uv : {std::array<double, 2>{0, 0}, {w, 0}, {w, h}, {0, h}}) {
      const Vec3d d = c.RayDirection(uv[0], uv[1]);
      const double along = d.Dot(c.Forward());  // corner at the same depth as the axis point
      point(c.center + d * (depth[i] / along));
    }
  }
  for (size_t i = 0; i < cams.size(); ++i) {
    const size_t b = 5 * i;
    const size_t e[8][2] = {{b, b + 1},     {b, b + 2},     {b, b + 3},     {b, b + 4},
                            {b + 1, b + 2}, {b + 2, b + 3}, {b + 3, b + 4}, {b + 4, b + 1}};
    for (const auto& edge : e) s += std::to_string(edge[0]) + " " + std::to_string(edge[1]) + "\n";
  }
  return s;
}

}  // namespace terrainfo
