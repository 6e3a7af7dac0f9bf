#pragma once
// Generated viewpoint sets (SPEC.md §2): sphere:N, hemisphere:N and cap:N:EL0:EL1:AZ0:AZ1.
//
// Directions are the vertices of a subdivided icosahedron, N = 10·4^k + 2 (12, 42, 162, 642, 2562,
// 10242, 40962). Centre c and radius R are the mesh vertices' smallest enclosing sphere (CGAL).
// Camera i sits at c + d·R·u_i looking at c, with a square image and fov = 2·asin(1/d), so the
// bounding sphere just fills the frame. Up = world +z projected onto the image plane (world +y for
// views within 1° of the poles). hemisphere keeps directions with elevation ≥ 0; cap keeps those
// with elevation in [EL0, EL1] and azimuth (degrees clockwise from north, +y, towards east, +x) in
// [AZ0, AZ1], wrapping through north when AZ0 > AZ1.
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/mesh.h"

namespace terrainfo {

struct BoundingSphere {
  Vec3d center;       // mesh frame, metres
  double radius = 0;  // metres
};

struct ViewSetOptions {
  double distance_factor = 3.0;  // d: camera distance in bounding radii (> 1)
  int resolution_px = 640;       // square image side, pixels
  void Check() const;            // throws InputError naming the wrong option
};

struct ViewSet {
  std::string spec;             // the spec as given, e.g. "hemisphere:642"
  BoundingSphere sphere;        // the sphere the cameras frame
  std::vector<Camera> cameras;  // in icosphere vertex order; names "<kind><N>_<index>", e.g. "hemisphere642_0017"
                                // where index is the icosphere vertex index
};

// Unit directions of the subdivided icosahedron with `count` vertices; throws InputError when
// count is not 10·4^k + 2 (message lists the valid counts). Order is deterministic.
std::vector<Vec3d> IcosphereDirections(int count);

// Smallest enclosing sphere of the mesh vertices (CGAL Min_sphere_of_spheres_d).
BoundingSphere SmallestEnclosingSphere(const Mesh& mesh);

// Parses and builds a generated view set. A bad spec throws InputError naming the spec and what
// was expected, e.g. "--views sphere:100: 100 is not an icosphere vertex count (12, 42, 162, ...)".
ViewSet MakeViewSet(const std::string& spec, const Mesh& mesh, const ViewSetOptions& options = {});

}  // namespace terrainfo
