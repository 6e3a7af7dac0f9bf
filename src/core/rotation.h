#pragma once
// 3×3 rotation matrices (row-major, as Camera::cam_from_world) and the parameterisations the pose
// formats use: unit quaternions (Hamilton, w first, as COLMAP writes them) and rotations about the
// coordinate axes. All angles in radians unless a name says _deg.
#include <array>

#include "src/core/geometry.h"

namespace terrainfo {

using Mat3 = std::array<double, 9>;  // row-major

constexpr Mat3 kIdentity3{1, 0, 0, 0, 1, 0, 0, 0, 1};

Mat3 Multiply(const Mat3& a, const Mat3& b);
Mat3 Transpose(const Mat3& m);
Vec3d Apply(const Mat3& m, const Vec3d& v);
double Determinant(const Mat3& m);
// Largest |(MᵀM − I)_ij|: 0 for an exact rotation (orthonormality check of file input).
double OrthonormalityError(const Mat3& m);

// Rotation of a unit quaternion (w, x, y, z); the quaternion is normalised first (its norm must be
// positive). Active rotation: v' = q v q*.
Mat3 QuaternionToMatrix(double w, double x, double y, double z);

// Active rotations about the x, y, z axes by angle a (right-hand rule).
Mat3 RotX(double a);
Mat3 RotY(double a);
Mat3 RotZ(double a);

// The matrix whose rows are r0, r1, r2.
Mat3 FromRows(const Vec3d& r0, const Vec3d& r1, const Vec3d& r2);
Vec3d Row(const Mat3& m, int r);
Vec3d Column(const Mat3& m, int c);

// The rotation nearest to a nearly orthonormal frame given by its z and x axes: z is kept in
// direction, x is made orthogonal to it (Gram–Schmidt), y = z × x. Rows of the result are x, y, z.
Mat3 FrameFromZX(const Vec3d& z, const Vec3d& x);

}  // namespace terrainfo
