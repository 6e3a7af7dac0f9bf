#pragma once
// Camera orientations of the pose formats, as cam_from_world (camera x right, y down, z forward)
// in a local east-north-up world frame (x east, y north, z up). Angles in degrees.
#include "src/core/rotation.h"

namespace terrainfo {

// Photogrammetric omega/phi/kappa (Kraus; Pix4D and Metashape exports): the image frame
// (x right, y up, z towards the viewer, looking down −z) is rotated into the world frame by
// world_from_image = Rx(ω)·Ry(φ)·Rz(κ). ω = φ = κ = 0 looks straight down, image top to north.
Mat3 CamFromWorldOpk(double omega_deg, double phi_deg, double kappa_deg);

// Yaw/pitch/roll of the camera body in north-east-down (aircraft and gimbal convention, as DJI
// writes them): world(NED)_from_body = Rz(yaw)·Ry(pitch)·Rx(roll), body x forward (the optical
// axis), y right, z down. Yaw clockwise from north, pitch positive nose up (−90 = nadir), roll
// positive right side down. 0/0/0 looks north along the horizon, image top up.
Mat3 CamFromWorldYprNed(double yaw_deg, double pitch_deg, double roll_deg);

// WGS84 geodesy (GeographicLib): geodetic (degrees, ellipsoidal height in metres) and ECEF.
Vec3d GeodeticToEcef(double lat_deg, double lon_deg, double h_m);
Vec3d EcefToGeodetic(const Vec3d& ecef);  // (lat_deg, lon_deg, h_m)
// Rows: east, north, up unit vectors in ECEF at (lat, lon): enu = EnuFromEcef·(ecef − origin).
Mat3 EnuFromEcef(double lat_deg, double lon_deg);

}  // namespace terrainfo
