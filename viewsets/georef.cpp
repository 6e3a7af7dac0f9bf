#include "viewsets/georef.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <cctype>
#include <optional>

#include "src/core/error.h"
#include "src/core/rotation.h"
#include "viewsets/orientation.h"

namespace terrainfo {
namespace {

constexpr double kStepM = 1.0;  // central-difference step of the Jacobian, metres

GeographicLib::LocalCartesian Enu(const Frame& f) {
  return GeographicLib::LocalCartesian(f.enu_lat0_deg, f.enu_lon0_deg, f.enu_h0_m,
                                       GeographicLib::Geocentric::WGS84());
}

Vec3d Translate(const Vec3d& p, const Frame& f) { return p - f.origin; }

// "epsg:32617" and "EPSG:32617" name the same CRS.
bool SameCrsName(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || a.empty()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) !=
        std::toupper(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

// The map from the pose frame to the mesh frame; `linear` is set when the map is exactly
// mesh = linear·p + b (a rotation), so rotations need no numerical Jacobian.
PointMap BuildMap(const PoseSet& poses, const Frame& frame, const CrsMapFactory& crs,
                  std::vector<std::string>& notes, std::optional<Mat3>& linear) {
  linear.reset();
  const PoseFrame& pf = poses.frame;
  const bool mesh_georef = frame.local_enu || !frame.crs_wkt.empty();
  if (pf.kind == PoseFrameKind::kLocal) {
    linear = kIdentity3;
    if (mesh_georef) {
      notes.push_back(poses.source +
                      ": the poses name no CRS; taken to be in the terrain's world "
                      "coordinates (" +
                      frame.Describe() + ")");
    }
    return [frame](const Vec3d& p) { return Translate(p, frame); };
  }
  if (!mesh_georef) {
    ThrowInput(poses.source, "the poses are georeferenced (" + pf.Describe() +
                                 ") but the terrain has no CRS; expected a georeferenced terrain");
  }
  if (pf.kind == PoseFrameKind::kProjected && !frame.local_enu &&
      SameCrsName(pf.crs, frame.crs_name)) {
    linear = kIdentity3;
    return [frame](const Vec3d& p) { return Translate(p, frame); };
  }
  if (pf.kind == PoseFrameKind::kGeocentric && frame.local_enu) {
    // ECEF to the tangent plane's ENU is rigid: enu = E0·(X − X0).
    const Mat3 e0 = EnuFromEcef(frame.enu_lat0_deg, frame.enu_lon0_deg);
    const Vec3d x0 = GeodeticToEcef(frame.enu_lat0_deg, frame.enu_lon0_deg, frame.enu_h0_m);
    linear = e0;
    return [e0, x0, frame](const Vec3d& p) { return Translate(Apply(e0, p - x0), frame); };
  }
  if (!crs) ThrowInput(poses.source, "poses in " + pf.Describe() + " need a CRS transformation");
  if (pf.kind == PoseFrameKind::kGeocentric) {
    const PointMap to_mesh = crs("EPSG:4979", frame.crs_wkt);
    return [to_mesh, frame](const Vec3d& p) {
      const Vec3d g = EcefToGeodetic(p);
      return Translate(to_mesh({g.y, g.x, g.z}), frame);
    };
  }
  if (frame.local_enu) {
    const PointMap to_geo = crs(pf.crs, "EPSG:4979");
    const auto enu = Enu(frame);
    return [to_geo, enu](const Vec3d& p) {
      const Vec3d g = to_geo(p);  // lon, lat, h
      Vec3d out;
      enu.Forward(g.y, g.x, g.z, out.x, out.y, out.z);
      return out;
    };
  }
  const PointMap to_mesh = crs(pf.crs, frame.crs_wkt);
  return [to_mesh, frame](const Vec3d& p) { return Translate(to_mesh(p), frame); };
}

}  // namespace

Camera MapCamera(const Camera& cam, const PointMap& map) {
  Camera out = cam;
  out.center = map(cam.center);
  const auto image_of = [&](const Vec3d& axis) {
    return (map(cam.center + axis * kStepM) - map(cam.center - axis * kStepM)) * (0.5 / kStepM);
  };
  const Vec3d x = image_of(Row(cam.cam_from_world, 0));
  const Vec3d z = image_of(Row(cam.cam_from_world, 2));
  out.cam_from_world = FrameFromZX(z, x);
  return out;
}

GeorefResult PosesToMeshFrame(const PoseSet& poses, const Frame& frame, const CrsMapFactory& crs) {
  GeorefResult r;
  std::optional<Mat3> linear;
  const PointMap map = BuildMap(poses, frame, crs, r.notes, linear);
  r.cameras.reserve(poses.cameras.size());
  for (const Camera& cam : poses.cameras) {
    if (linear) {
      Camera c = cam;
      c.center = map(cam.center);
      c.cam_from_world = Multiply(cam.cam_from_world, Transpose(*linear));
      r.cameras.push_back(c);
    } else {
      r.cameras.push_back(MapCamera(cam, map));
    }
  }
  return r;
}

Vec3d MeshToGis(const Frame& frame, const Vec3d& p) {
  if (!frame.local_enu) return p + frame.origin;
  Vec3d g;
  Enu(frame).Reverse(p.x + frame.origin.x, p.y + frame.origin.y, p.z + frame.origin.z, g.y, g.x,
                     g.z);
  return g;  // lon, lat, h
}

Vec3d GeodeticToMesh(const Frame& frame, double lat_deg, double lon_deg, double h_m) {
  Vec3d out;
  Enu(frame).Forward(lat_deg, lon_deg, h_m, out.x, out.y, out.z);
  return out - frame.origin;
}

}  // namespace terrainfo
