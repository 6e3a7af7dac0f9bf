// The tileset's placement on the WGS84 ellipsoid (tiles/placement.h).
#include "src/tiles/placement.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <memory>

#include "src/core/error.h"
#include "terrain/crs_transform.h"

namespace terrainfo::tiles {

namespace {

// The column-major ENU -> ECEF matrix of GeographicLib's rotation (row-major, ENU -> ECEF) and
// the origin's ECEF position.
std::array<double, 16> EnuToEcefMatrix(double lat, double lon, double h) {
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  double x, y, z;
  std::vector<double> m(9);
  earth.Forward(lat, lon, h, x, y, z, m);
  // m (row-major) maps local (e, n, u) to geocentric: X = m0 e + m1 n + m2 u, ...
  return {m[0], m[3], m[6], 0, m[1], m[4], m[7], 0, m[2], m[5], m[8], 0, x, y, z, 1};
}

}  // namespace

Placement MakePlacement(const Frame& frame) {
  Placement p;
  if (frame.local_enu) {
    p.georeferenced = true;
    p.lat0_deg = frame.enu_lat0_deg;
    p.lon0_deg = frame.enu_lon0_deg;
    p.h0_m = frame.enu_h0_m;
    const Vec3d o = frame.origin;
    p.to_enu = [o](const Vec3d& v) { return v + o; };
  } else if (frame.crs_wkt.empty() && frame.crs_name.empty()) {
    p.georeferenced = false;
    p.to_enu = [](const Vec3d& v) { return v; };
    p.description = "local frame: the model has no CRS; metres of the model, z up";
    return p;
  } else {
    p.georeferenced = true;
    // The WKT, or the name alone (a mesh file that records "crs EPSG:32614").
    const std::string crs = frame.crs_wkt.empty() ? frame.crs_name : frame.crs_wkt;
    const auto to_geo = MakeCrsTransform(crs, "EPSG:4979");  // lon, lat, h
    const Vec3d g0 = to_geo(frame.origin);
    p.lon0_deg = g0.x;
    p.lat0_deg = g0.y;
    p.h0_m = frame.origin.z;  // the CRS's heights, taken as ellipsoidal
    auto enu = std::make_shared<GeographicLib::LocalCartesian>(p.lat0_deg, p.lon0_deg, p.h0_m,
                                                               GeographicLib::Geocentric::WGS84());
    const Vec3d o = frame.origin;
    p.to_enu = [to_geo, enu, o](const Vec3d& v) {
      const Vec3d c = v + o;
      Vec3d g = to_geo(c);
      Vec3d r;
      enu->Forward(g.y, g.x, c.z, r.x, r.y, r.z);
      return r;
    };
  }
  p.enu_to_ecef = EnuToEcefMatrix(p.lat0_deg, p.lon0_deg, p.h0_m);
  p.description = "east-north-up metres at latitude " + std::to_string(p.lat0_deg) +
                  ", longitude " + std::to_string(p.lon0_deg) + ", height " +
                  std::to_string(p.h0_m) +
                  " m (WGS84 ellipsoid; the root transform places it in ECEF, EPSG:4978)";
  return p;
}

Vec3d EnuToEcef(const Placement& p, const Vec3d& e) {
  const auto& m = p.enu_to_ecef;
  return {m[0] * e.x + m[4] * e.y + m[8] * e.z + m[12],
          m[1] * e.x + m[5] * e.y + m[9] * e.z + m[13],
          m[2] * e.x + m[6] * e.y + m[10] * e.z + m[14]};
}

Vec3d EcefToCrs(const Frame& frame, const Vec3d& ecef) {
  double lat, lon, h;
  GeographicLib::Geocentric::WGS84().Reverse(ecef.x, ecef.y, ecef.z, lat, lon, h);
  if (frame.local_enu) {
    GeographicLib::LocalCartesian enu(frame.enu_lat0_deg, frame.enu_lon0_deg, frame.enu_h0_m);
    Vec3d r;
    enu.Forward(lat, lon, h, r.x, r.y, r.z);
    return r;
  }
  const std::string crs = frame.crs_wkt.empty() ? frame.crs_name : frame.crs_wkt;
  if (crs.empty()) ThrowInput("frame", "has no CRS: a local frame is not on the Earth");
  const Vec3d c = MakeCrsTransform("EPSG:4979", crs)({lon, lat, h});
  return {c.x, c.y, h};
}

}  // namespace terrainfo::tiles
