// The reference implementation's camera text (docs/method.md §9; docs/viewsets.md, "Anchor"): a
// header line, then per view 16 comma-separated fields: name, the centre C, and one 3-D point on
// each of the image-corner rays, clockwise from the upper left: UL, UR, LR, LL. The file has no
// pixel size; views get `long_side_px` on their long side and the corner rays' aspect ratio.
//
// Recovering the pinhole: the top and bottom image edges are parallel to the camera's x axis, so x
// is along the intersection of the planes (C, UL, UR) and (C, LL, LR); y likewise from the left and
// right planes; z = x × y. This holds for an off-centre principal point too; the corners then fix
// fx, fy, cx, cy so that they project exactly onto the image corners.
#include <cmath>
#include <string>
#include <vector>

#include "src/core/rotation.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

using poses::Fail;

constexpr double kRectangleTol = 1e-4;  // corner mismatch allowed, relative to the image span

Camera CameraFromCorners(const std::string& name, const Vec3d& c, const Vec3d (&p)[4],
                         int long_side_px, const std::string& source, int line) {
  Vec3d d[4];  // UL, UR, LR, LL rays, unit length
  for (int k = 0; k < 4; ++k) {
    d[k] = (p[k] - c).Normalized();
    if (!(d[k].Norm() > 0.5)) Fail(source, line, "corners", "a corner point coincides with C");
  }
  const Vec3d& ul = d[0];
  const Vec3d& ur = d[1];
  const Vec3d& lr = d[2];
  const Vec3d& ll = d[3];
  Vec3d x = ul.Cross(ur).Cross(ll.Cross(lr));
  Vec3d y = ul.Cross(ll).Cross(ur.Cross(lr));
  if (!(x.Norm() > 1e-12) || !(y.Norm() > 1e-12)) {
    Fail(source, line, "corners", "the corner rays are degenerate (coplanar or repeated)");
  }
  if (x.Dot(ur - ul) < 0) x = x * -1.0;
  if (y.Dot(ll - ul) < 0) y = y * -1.0;
  Camera cam;
  cam.name = name;
  cam.center = c;
  cam.cam_from_world = FrameFromZX(x.Cross(y), x);
  if (cam.Forward().Dot(ul) <= 0) {
    Fail(source, line, "corners",
         "the corners are not clockwise from the upper left (UL, UR, LR, LL) in front of C");
  }
  double a[4], b[4];
  for (int k = 0; k < 4; ++k) {
    const Vec3d q = cam.ToCamera(c + d[k]);
    a[k] = q.x / q.z;
    b[k] = q.y / q.z;
  }
  const double left = 0.5 * (a[0] + a[3]), right = 0.5 * (a[1] + a[2]);
  const double top = 0.5 * (b[0] + b[1]), bottom = 0.5 * (b[2] + b[3]);
  const double span_a = right - left, span_b = bottom - top;
  if (!(span_a > 0) || !(span_b > 0)) Fail(source, line, "corners", "the image has no extent");
  const double mismatch =
      std::max({std::abs(a[0] - a[3]) / span_a, std::abs(a[1] - a[2]) / span_a,
                std::abs(b[0] - b[1]) / span_b, std::abs(b[2] - b[3]) / span_b});
  if (mismatch > kRectangleTol) {
    Fail(source, line, "corners",
         "the corner rays are not those of a rectangular pinhole image (mismatch " +
             std::to_string(mismatch) + " of the image span)");
  }
  if (span_a >= span_b) {
    cam.width = long_side_px;
    cam.height = std::max(1, static_cast<int>(std::lround(long_side_px * span_b / span_a)));
  } else {
    cam.height = long_side_px;
    cam.width = std::max(1, static_cast<int>(std::lround(long_side_px * span_a / span_b)));
  }
  cam.fx = cam.width / span_a;
  cam.fy = cam.height / span_b;
  cam.cx = -left * cam.fx;
  cam.cy = -top * cam.fy;
  return cam;
}

}  // namespace

PoseSet ParseAnchorPoses(std::string_view text, const std::string& source, int long_side_px) {
  static const char* kFields[] = {"Cx",  "Cy",  "Cz",  "ULx", "ULy", "ULz", "URx", "URy",
                                  "URz", "LRx", "LRy", "LRz", "LLx", "LLy", "LLz"};
  PoseSet set;
  set.source = source;
  set.format = "anchor";
  bool header = true;
  for (const poses::Line& line : poses::SplitLines(text)) {
    if (poses::Trim(line.text).empty()) continue;
    if (header) {  // the first line is the header, whatever it says
      header = false;
      continue;
    }
    const auto f = poses::SplitDelimited(line.text, ',');
    if (f.size() != 16) {
      Fail(source, line.number, "row",
           std::to_string(f.size()) + " fields; expected 16: name, C, UL, UR, LR, LL");
    }
    if (f[0].empty()) Fail(source, line.number, "name", "empty view name");
    double v[15];
    for (int i = 0; i < 15; ++i) v[i] = poses::Number(f[1 + i], source, line.number, kFields[i]);
    const Vec3d c{v[0], v[1], v[2]};
    const Vec3d corners[4] = {
        {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, {v[9], v[10], v[11]}, {v[12], v[13], v[14]}};
    set.cameras.push_back(
        CameraFromCorners(std::string(f[0]), c, corners, long_side_px, source, line.number));
  }
  if (set.cameras.empty()) Fail(source, 0, "", "no view rows after the header line");
  CheckViewNames(set.cameras, source);
  return set;
}

}  // namespace terrainfo
