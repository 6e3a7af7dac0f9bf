#pragma once
// Generated viewpoint sets (docs/method.md §2): sphere:N, hemisphere:N and cap:N:EL0:EL1:AZ0:AZ1.
//
// Directions are the vertices of a subdivided icosahedron, N = 10·4^k + 2 (12, 42, 162, 642, 2562,
// 10242, 40962, 163842). The base icosahedron has a vertex at +z (the zenith view) and its
// middle band of triangles straddles z = 0, so from N = 42 on an exact equator ring of
// 10·2^(k−1) directions exists. Hemisphere counts (z ≥ −1e-12, i.e. (N − ring)/2 + ring):
// 12 → 6, 42 → 26, 162 → 91, 642 → 341, 2562 → 1321, 10242 → 5201, 40962 → 20641, 163842 → 82241.
// Centre c and radius R are the mesh vertices' smallest enclosing sphere (CGAL).
// Camera i sits at c + d·R·u_i looking at c, with a square image and fov = 2·asin(1/d), so the
// bounding sphere just fills the frame. Up = world +z projected onto the image plane (world +y for
// views within 1° of the poles). hemisphere keeps directions with elevation ≥ 0 (tolerance 1e-9
// rad); cap keeps those with elevation in [EL0, EL1] and azimuth (degrees clockwise from north,
// +y, towards east, +x) in [AZ0, AZ1], wrapping through north when AZ0 > AZ1; cap bounds are
// inclusive (1e-9° tolerance) and a pole direction matches every azimuth range.
#include <string>
#include <vector>

#include "src/core/camera.h"
#include "src/core/geometry.h"
#include "src/core/mesh.h"

namespace terrainfo {

struct BoundingSphere {
  Vec3d center;       // mesh frame, metres
  double radius = 0;  // metres
};

struct ViewSetOptions {
  double distance_factor = 3.0;  // d: camera distance in bounding radii (finite, > 1)
  int resolution_px = 640;       // square image side, pixels, in [16, 16384]
  void Check() const;            // throws FieldError naming the wrong field
};

struct ViewSet {
  std::string spec;             // the spec as given, e.g. "hemisphere:642"
  BoundingSphere sphere;        // the sphere the cameras frame
  std::vector<Camera> cameras;  // in icosphere vertex order; names "<kind><N>_<index>", e.g.
                                // "hemisphere642_0017" where index is the icosphere vertex index
};

// Unit directions of the subdivided icosahedron with `count` vertices; throws InputError when
// count is not 10·4^k + 2 up to 163842 (message lists the valid counts). Order is deterministic:
// the 12 icosahedron vertices first (index 0 = +z, 11 = −z), then midpoints in creation order.
std::vector<Vec3d> IcosphereDirections(int count);

// Smallest enclosing sphere of the mesh vertices (CGAL Min_sphere_of_spheres_d), exact up to a
// relative 1e-12 of the radius; throws InputError for a mesh without vertices.
BoundingSphere SmallestEnclosingSphere(const Mesh& mesh);

// Parses and builds a generated view set. A bad spec (unknown kind, missing or invalid N, wrong
// field count, angle out of range, EL0 > EL1, a cap selecting no direction) throws FieldError
// for the field "view_spec" with the spec as its value and one line "what is wrong; expected ..."
// as its expected(), e.g. what() "view_spec sphere:100: 100 is not an icosphere vertex count;
// expected one of 12, 42, 162, ...". Bad options throw through
// options.Check(); a mesh whose vertices all coincide throws InputError.
ViewSet MakeViewSet(const std::string& spec, const Mesh& mesh, const ViewSetOptions& options = {});

}  // namespace terrainfo
