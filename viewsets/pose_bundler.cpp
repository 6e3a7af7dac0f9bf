// Bundler v0.3 (docs/viewsets.md, "Bundler"). Each camera: "f k1 k2", three rows of R, then t,
// with X_cam = R·X + t in a camera frame that looks down −z with y up; the image position is
// f·r(p)·p with p = −X_cam/z_cam, origin at the image centre, y up, r(p) = 1 + k1‖p‖² + k2‖p‖⁴.
// Our camera is (x, −y, −z) of Bundler's, which turns all of that into x = K·R·(X − C).
// list.txt gives the image of each camera, in order; f = 0 marks an unregistered camera.
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/core/rotation.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

using poses::Fail;
using poses::Line;

constexpr Mat3 kFlipYZ{1, 0, 0, 0, -1, 0, 0, 0, -1};

// The next non-blank line with exactly `count` numbers, named `what` in errors.
std::vector<double> NumbersLine(const std::vector<Line>& lines, size_t& next,
                                const std::string& source, size_t count, const std::string& what) {
  while (next < lines.size() && poses::Trim(lines[next].text).empty()) ++next;
  if (next >= lines.size()) Fail(source, 0, what, "missing (the file ends early)");
  const Line& line = lines[next++];
  const auto f = poses::SplitWhitespace(line.text);
  if (f.size() != count) {
    Fail(source, line.number, what,
         std::to_string(f.size()) + " numbers; expected " + std::to_string(count));
  }
  std::vector<double> v;
  for (size_t i = 0; i < count; ++i) {
    v.push_back(poses::Number(f[i], source, line.number, what + "[" + std::to_string(i) + "]"));
  }
  return v;
}

struct ListEntry {
  std::string image;
  int line = 0;
};

std::vector<ListEntry> ParseList(std::string_view text) {
  std::vector<ListEntry> out;
  for (const Line& line : poses::SplitLines(text)) {
    const auto f = poses::SplitWhitespace(line.text);
    if (f.empty()) continue;
    out.push_back({std::string(f[0]), line.number});
  }
  return out;
}

// Strips folders: views are named after the photo's file name.
std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

PoseSet ParseBundlerPoses(std::string_view bundle_out, const std::string& source,
                          std::string_view list_txt, const std::string& list_source,
                          const ImageSizeLookup& image_size) {
  PoseSet set;
  set.source = source;
  set.format = "bundler";
  std::vector<Line> lines;
  for (const Line& l : poses::SplitLines(bundle_out)) {
    if (!poses::Trim(l.text).empty() && poses::Trim(l.text).front() == '#') continue;
    lines.push_back(l);
  }
  size_t next = 0;
  while (next < lines.size() && poses::Trim(lines[next].text).empty()) ++next;
  if (next >= lines.size())
    Fail(source, 0, "header", "empty file; expected '<num_cameras> <num_points>'");
  const Line& header = lines[next++];
  const auto hf = poses::SplitWhitespace(header.text);
  if (hf.size() != 2)
    Fail(source, header.number, "header", "expected '<num_cameras> <num_points>'");
  const long long n = poses::Integer(hf[0], source, header.number, "num_cameras", 1, 10'000'000);
  const auto list = ParseList(list_txt);
  if (list.size() != static_cast<size_t>(n)) {
    Fail(list_source, 0, "images",
         std::to_string(list.size()) + " image lines for " + std::to_string(n) + " cameras in " +
             source + "; expected one line per camera, in the same order");
  }
  int unregistered = 0;
  for (long long i = 0; i < n; ++i) {
    const std::string cam_label = "camera " + std::to_string(i);
    const auto fk = NumbersLine(lines, next, source, 3, cam_label + " f k1 k2");
    const auto r0 = NumbersLine(lines, next, source, 3, cam_label + " R row 0");
    const auto r1 = NumbersLine(lines, next, source, 3, cam_label + " R row 1");
    const auto r2 = NumbersLine(lines, next, source, 3, cam_label + " R row 2");
    const auto t = NumbersLine(lines, next, source, 3, cam_label + " t");
    if (fk[0] == 0) {
      ++unregistered;
      continue;
    }
    const int line_of_t = lines[next - 1].number;
    if (!(fk[0] > 0))
      Fail(source, line_of_t - 4, cam_label + " f", "focal length must be positive");
    const Mat3 r{r0[0], r0[1], r0[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2]};
    if (OrthonormalityError(r) > 1e-5 || Determinant(r) < 0) {
      Fail(source, line_of_t - 3, cam_label + " R", "not a rotation matrix");
    }
    const ListEntry& entry = list[static_cast<size_t>(i)];
    const auto size = image_size(entry.image);
    if (!size) {
      Fail(list_source, entry.line, "image",
           "cannot tell the size of '" + entry.image +
               "' (Bundler files do not store it); expected a readable JPEG or PNG at that path "
               "or " +
               OptionName("image_size") + " WxH");
    }
    Camera cam;
    cam.name = BaseName(entry.image);
    cam.width = (*size)[0];
    cam.height = (*size)[1];
    cam.fx = cam.fy = fk[0];
    cam.cx = 0.5 * cam.width;
    cam.cy = 0.5 * cam.height;
    cam.distortion.k1 = fk[1];
    cam.distortion.k2 = fk[2];
    cam.cam_from_world = Multiply(kFlipYZ, r);
    cam.center = Apply(Transpose(r), Vec3d{t[0], t[1], t[2]}) * -1.0;
    set.cameras.push_back(cam);
  }
  if (unregistered > 0) {
    set.notes.push_back(source + ": " + std::to_string(unregistered) +
                        " unregistered camera(s) (f = 0) skipped");
  }
  if (set.cameras.empty()) Fail(source, header.number, "num_cameras", "no registered camera");
  CheckViewNames(set.cameras, source);
  return set;
}

}  // namespace terrainfo
