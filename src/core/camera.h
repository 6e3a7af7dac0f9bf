#pragma once
// The canonical pinhole camera (docs/method.md §9). A world point X maps to pixel coordinates
// through x = K·R·(X − C): camera x right, y down, z forward; pixel origin at the top-left corner
// of the top-left pixel, so pixel (i, j) has its centre at (i + 0.5, j + 0.5).
#include <array>
#include <optional>
#include <string>

#include "src/core/geometry.h"

namespace terrainfo {

// Brown–Conrady coefficients on normalised coordinates (x, y) = (X/Z, Y/Z), in OpenCV's order
// and signs: x' = x·(1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2x²),
//            y' = y·(1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2y²) + 2 p2 x y.
// Ignored when rendering (the channel is a pinhole; docs/viewsets.md).
struct Distortion {
  double k1 = 0, k2 = 0, k3 = 0, p1 = 0, p2 = 0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && k3 == 0 && p1 == 0 && p2 == 0; }
};

// Distorted normalised coordinates of (x, y) (formula above).
std::array<double, 2> Distort(const Distortion& d, double x, double y);

struct Camera {
  std::string name;
  Vec3d center;  // C, metres, in the mesh frame (relative to Frame::origin)
  std::array<double, 9> cam_from_world{1, 0, 0, 0, 1, 0, 0, 0, 1};  // R, row-major, world→camera
  double fx = 0, fy = 0;                                            // focal lengths, pixels
  double cx = 0, cy = 0;      // principal point, pixels from the top-left image corner
  int width = 0, height = 0;  // image size, pixels
  Distortion distortion;

  // Camera-frame coordinates of a world point.
  Vec3d ToCamera(const Vec3d& world) const;
  // Pixel coordinates of a world point, or nullopt when it is not in front of the camera.
  std::optional<std::array<double, 2>> Project(const Vec3d& world) const;
  // As Project, with the lens distortion applied (for reprojection checks; not used to render).
  std::optional<std::array<double, 2>> ProjectDistorted(const Vec3d& world) const;
  // Unit world-space direction of the ray through pixel coordinates (u, v).
  Vec3d RayDirection(double u, double v) const;
  // Optical axis (camera +z) in world coordinates.
  Vec3d Forward() const;
};

// A perspective camera at `eye` looking at `target`. The image's up direction is `up_hint`
// projected onto the image plane; the vertical field of view is fov_deg (square pixels,
// principal point at the image centre).
Camera LookAtCamera(const std::string& name, const Vec3d& eye, const Vec3d& target,
                    const Vec3d& up_hint, double fov_deg, int width_px, int height_px);

// The camera of the pixel rectangle [x0, x1) × [y0, y1) of c's image, `scale` times finer: the
// same projection with its image origin moved to the rectangle's corner (focal lengths and
// principal point scaled), an image of (x1 − x0)·scale × (y1 − y0)·scale pixels. Rendering the
// tiles of a partition of the image gives the image's pixels, tile by tile.
Camera CropCamera(const Camera& c, int x0, int y0, int x1, int y1, int scale = 1);

}  // namespace terrainfo
