#include "src/core/rotation.h"

#include <algorithm>
#include <cmath>

namespace terrainfo {

Mat3 Multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
  return c;
}

Mat3 Transpose(const Mat3& m) { return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}; }

Vec3d Apply(const Mat3& m, const Vec3d& v) {
  return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
          m[6] * v.x + m[7] * v.y + m[8] * v.z};
}

double Determinant(const Mat3& m) { return Row(m, 0).Cross(Row(m, 1)).Dot(Row(m, 2)); }

double OrthonormalityError(const Mat3& m) {
  const Mat3 p = Multiply(Transpose(m), m);
  double e = 0;
  for (int i = 0; i < 9; ++i) e = std::max(e, std::abs(p[i] - kIdentity3[i]));
  return e;
}

Mat3 QuaternionToMatrix(double w, double x, double y, double z) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Mat3 RotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}

Mat3 RotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}

Mat3 RotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

Mat3 FromRows(const Vec3d& r0, const Vec3d& r1, const Vec3d& r2) {
  return {r0.x, r0.y, r0.z, r1.x, r1.y, r1.z, r2.x, r2.y, r2.z};
}

Vec3d Row(const Mat3& m, int r) { return {m[3 * r], m[3 * r + 1], m[3 * r + 2]}; }
Vec3d Column(const Mat3& m, int c) { return {m[c], m[3 + c], m[6 + c]}; }

Mat3 FrameFromZX(const Vec3d& z, const Vec3d& x) {
  const Vec3d zn = z.Normalized();
  const Vec3d xn = (x - zn * x.Dot(zn)).Normalized();
  return FromRows(xn, zn.Cross(xn), zn);
}

}  // namespace terrainfo
