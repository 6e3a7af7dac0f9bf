#include "viewsets/orientation.h"

#include <GeographicLib/Geocentric.hpp>

#include <cmath>
#include <numbers>

namespace terrainfo {
namespace {
constexpr double kRad = std::numbers::pi / 180.0;
// Our camera (x right, y down, z forward) from the photogrammetric image frame (x right, y up,
// z back): flip y and z.
constexpr Mat3 kCamFromImage{1, 0, 0, 0, -1, 0, 0, 0, -1};
// Our camera from the body frame (x forward, y right, z down): cam x = body y, y = z, z = x.
constexpr Mat3 kCamFromBody{0, 1, 0, 0, 0, 1, 1, 0, 0};
// North-east-down from east-north-up.
constexpr Mat3 kNedFromEnu{0, 1, 0, 1, 0, 0, 0, 0, -1};
}  // namespace

Mat3 CamFromWorldOpk(double omega_deg, double phi_deg, double kappa_deg) {
  const Mat3 world_from_image =
      Multiply(Multiply(RotX(omega_deg * kRad), RotY(phi_deg * kRad)), RotZ(kappa_deg * kRad));
  return Multiply(kCamFromImage, Transpose(world_from_image));
}

Mat3 CamFromWorldYprNed(double yaw_deg, double pitch_deg, double roll_deg) {
  const Mat3 ned_from_body =
      Multiply(Multiply(RotZ(yaw_deg * kRad), RotY(pitch_deg * kRad)), RotX(roll_deg * kRad));
  return Multiply(Multiply(kCamFromBody, Transpose(ned_from_body)), kNedFromEnu);
}

Vec3d GeodeticToEcef(double lat_deg, double lon_deg, double h_m) {
  Vec3d e;
  GeographicLib::Geocentric::WGS84().Forward(lat_deg, lon_deg, h_m, e.x, e.y, e.z);
  return e;
}

Vec3d EcefToGeodetic(const Vec3d& ecef) {
  Vec3d g;
  GeographicLib::Geocentric::WGS84().Reverse(ecef.x, ecef.y, ecef.z, g.x, g.y, g.z);
  return g;
}

Mat3 EnuFromEcef(double lat_deg, double lon_deg) {
  const double sp = std::sin(lat_deg * kRad), cp = std::cos(lat_deg * kRad);
  const double sl = std::sin(lon_deg * kRad), cl = std::cos(lon_deg * kRad);
  return {-sl, cl, 0, -sp * cl, -sp * sl, cp, cp * cl, cp * sl, sp};
}

}  // namespace terrainfo
