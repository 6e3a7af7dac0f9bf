#pragma once
// Camera poses into the mesh frame (docs/method.md §1, §9): from the pose file's frame (local, a
// CRS, or WGS84 geocentric) to the terrain's world frame minus its origin shift.
//
// Positions are mapped point by point. Rotations follow the map's local linearisation: each camera
// axis a becomes J·a (J the map's Jacobian at the centre, central differences over ±1 m), then the
// frame is re-orthonormalised (optical axis kept). So a yaw given relative to true north in a
// geographic CSV ends up relative to the terrain's grid north (meridian convergence included).
#include <functional>
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/mesh.h"
#include "viewsets/poses.h"

namespace terrainfo {

// Maps a point between two coordinate systems (absolute coordinates, double).
using PointMap = std::function<Vec3d(const Vec3d&)>;
// Builds the map from CRS `from` ("EPSG:n" or WKT) to CRS `to` (WKT, or "EPSG:4979" for WGS84
// longitude, latitude (degrees, in that order) and ellipsoidal height). Throws InputError when a
// CRS is unknown. The CLI passes terrain/crs_transform.h's GDAL implementation.
using CrsMapFactory = std::function<PointMap(const std::string& from, const std::string& to)>;

struct GeorefResult {
  std::vector<Camera> cameras;     // mesh frame (relative to frame.origin)
  std::vector<std::string> notes;  // assumptions made (e.g. "poses taken as terrain coordinates")
};

// Throws InputError when the poses are georeferenced and the terrain is not (or the other way
// round in a way that cannot be reconciled), or when a needed CRS map is missing.
GeorefResult PosesToMeshFrame(const PoseSet& poses, const Frame& frame, const CrsMapFactory& crs);

// A camera moved through a point map (centre mapped, axes through the map's Jacobian).
Camera MapCamera(const Camera& cam, const PointMap& map);

// World coordinates of mesh-frame points for GIS output: origin added back; for a local ENU frame,
// WGS84 (longitude, latitude, ellipsoidal height) in degrees instead.
Vec3d MeshToGis(const Frame& frame, const Vec3d& mesh_point);
// Mesh-frame point of ENU-frame geodetic coordinates (lat, lon, h) (local ENU frames only).
Vec3d GeodeticToMesh(const Frame& frame, double lat_deg, double lon_deg, double h_m);

}  // namespace terrainfo
