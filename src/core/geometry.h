#pragma once
// Small value types for positions. Double for world positions and accumulations; float for mesh
// vertices stored relative to the frame origin (CONVENTIONS.md "Code").
#include <cmath>

namespace terrainfo {

struct Vec3d {
  double x = 0, y = 0, z = 0;
  Vec3d operator+(const Vec3d& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3d operator-(const Vec3d& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
  double Dot(const Vec3d& o) const { return x * o.x + y * o.y + z * o.z; }
  Vec3d Cross(const Vec3d& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
  double Norm() const { return std::sqrt(Dot(*this)); }
  Vec3d Normalized() const {
    const double n = Norm();
    return n > 0 ? (*this) * (1.0 / n) : *this;
  }
};

struct Vec3f {
  float x = 0, y = 0, z = 0;
  Vec3d ToDouble() const { return {x, y, z}; }
};

}  // namespace terrainfo
