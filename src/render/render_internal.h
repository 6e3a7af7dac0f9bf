#pragma once
// Internals of the renderer, exposed for tests (renderer.h).
#include <array>
#include <vector>

#include "src/core/camera.h"
#include "src/core/geometry.h"

namespace terrainfo {

// Column-major OpenGL clip-from-camera matrix of the camera's intrinsics (renderer.cpp).
std::array<float, 16> ClipFromCamera(const Camera& camera, double near_m, double far_m);
// Triangles (3 corners each) of a unit sphere: an octahedron subdivided `subdivisions` times.
std::vector<Vec3d> UnitSphereTriangles(int subdivisions);

}  // namespace terrainfo
