#pragma once
// Where a tileset lies on the Earth (docs/tiles.md, "Placement"): the mesh frame (core/mesh.h
// Frame: CRS coordinates = origin + vertex) to east-north-up metres at the frame origin, and that
// ENU frame to Earth-centred, Earth-fixed WGS84 (EPSG:4978) for the root tile's transform. Heights
// are taken as ellipsoidal (no geoid model is applied).
#include <array>
#include <functional>
#include <string>

#include "src/core/geometry.h"
#include "src/core/mesh.h"

namespace terrainfo::tiles {

struct Placement {
  bool georeferenced = false;  // false: the frame has no CRS; the tileset is in a local frame
  double lat0_deg = 0, lon0_deg = 0, h0_m = 0;  // the ENU origin (georeferenced only)
  // The root transform: ENU metres -> ECEF metres, column-major 4x4 (identity when local).
  std::array<double, 16> enu_to_ecef{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  // Mesh vertex (frame coordinates) -> ENU metres (the identity when local).
  std::function<Vec3d(const Vec3d&)> to_enu;
  std::string description;  // one line for asset.extras.frame
};

// InputError when the CRS is unknown to PROJ or cannot reach WGS84.
Placement MakePlacement(const Frame& frame);

// ENU metres (of `p`) -> ECEF, and ECEF -> CRS coordinates of `frame` (for checks and tests).
Vec3d EnuToEcef(const Placement& p, const Vec3d& enu);
Vec3d EcefToCrs(const Frame& frame, const Vec3d& ecef);

}  // namespace terrainfo::tiles
