// COLMAP text model (docs/viewsets.md, "COLMAP"): cameras.txt holds the intrinsics of each camera
// model, images.txt the world→camera pose of each image as a unit quaternion (QW QX QY QZ) and a
// translation t, so X_cam = R·X + t and the centre is C = −Rᵀ·t. COLMAP's camera frame and pixel
// convention (x right, y down, z forward; origin at the top-left corner of the top-left pixel)
// are ours.
#include <cmath>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "src/core/rotation.h"
#include "src/core/text.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

using poses::Fail;

struct ModelInfo {
  const char* name;
  int num_params;
  const char* params;  // for messages
};

// Every model COLMAP writes (src/colmap/sensor/models.h), with its parameter order.
constexpr ModelInfo kModels[] = {
    {"SIMPLE_PINHOLE", 3, "f, cx, cy"},
    {"PINHOLE", 4, "fx, fy, cx, cy"},
    {"SIMPLE_RADIAL", 4, "f, cx, cy, k"},
    {"RADIAL", 5, "f, cx, cy, k1, k2"},
    {"OPENCV", 8, "fx, fy, cx, cy, k1, k2, p1, p2"},
    {"OPENCV_FISHEYE", 8, "fx, fy, cx, cy, k1, k2, k3, k4"},
    {"FULL_OPENCV", 12, "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6"},
    {"FOV", 5, "fx, fy, cx, cy, omega"},
    {"SIMPLE_RADIAL_FISHEYE", 4, "f, cx, cy, k"},
    {"RADIAL_FISHEYE", 5, "f, cx, cy, k1, k2"},
    {"THIN_PRISM_FISHEYE", 12, "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1"},
    {"RAD_TAN_THIN_PRISM_FISHEYE", 16,
     "fx, fy, cx, cy, k0, k1, k2, k3, k4, k5, p0, p1, s0, s1, s2, s3"},
    {"SIMPLE_DIVISION", 4, "f, cx, cy, k"},
    {"DIVISION", 5, "fx, fy, cx, cy, k"},
    {"SIMPLE_FISHEYE", 3, "f, cx, cy"},
    {"FISHEYE", 4, "fx, fy, cx, cy"},
    {"EUCM", 6, "fx, fy, cx, cy, alpha, beta"},
    {"EQUIRECTANGULAR", 2, "w, h"},
};

// COLMAP's numeric model ids (the order of its model list), accepted in place of the name.
const ModelInfo* FindModel(std::string_view token) {
  for (const ModelInfo& m : kModels) {
    if (token == m.name) return &m;
  }
  // The ids are the positions in kModels (0 SIMPLE_PINHOLE ... 17 EQUIRECTANGULAR).
  const auto id = ParseInt(token);
  if (!id || *id < 0 || *id >= static_cast<long long>(std::size(kModels))) return nullptr;
  return &kModels[*id];
}

struct Intrinsics {
  Camera cam;           // fx, fy, cx, cy, width, height, distortion
  std::string ignored;  // distortion terms that the Brown–Conrady fields cannot hold ("" = none)
};

// Pinhole part and Brown–Conrady distortion of one model's parameters.
Intrinsics FromModel(const ModelInfo& m, const std::vector<double>& p) {
  Intrinsics in;
  Camera& c = in.cam;
  const std::string name = m.name;
  const bool single_f =
      name.rfind("SIMPLE_", 0) == 0 || name == "RADIAL" || name == "RADIAL_FISHEYE";
  const size_t k0 = single_f ? 3 : 4;  // first distortion parameter
  c.fx = p[0];
  c.fy = single_f ? p[0] : p[1];
  c.cx = p[k0 - 2];
  c.cy = p[k0 - 1];
  if (name == "SIMPLE_RADIAL") c.distortion.k1 = p[3];
  if (name == "RADIAL") c.distortion = {p[3], p[4], 0, 0, 0};
  if (name == "OPENCV" || name == "FULL_OPENCV") c.distortion = {p[4], p[5], 0, p[6], p[7]};
  if (name == "FULL_OPENCV") {
    c.distortion.k3 = p[8];
    if (p[9] != 0 || p[10] != 0 || p[11] != 0) in.ignored = "rational terms k4, k5, k6";
  }
  const bool fisheye = name.find("FISHEYE") != std::string::npos || name == "EUCM" || name == "FOV";
  if (fisheye) {
    in.ignored = std::string(m.name) + " projection (" + m.params +
                 ") rendered as a pinhole with the same fx, fy, cx, cy";
    return in;
  }
  const bool brown = name == "SIMPLE_PINHOLE" || name == "PINHOLE" || name == "SIMPLE_RADIAL" ||
                     name == "RADIAL" || name == "OPENCV" || name == "FULL_OPENCV";
  if (!brown) {
    bool any = false;
    for (size_t i = k0; i < p.size(); ++i) any = any || p[i] != 0;
    if (any) in.ignored = std::string(m.name) + " distortion (" + m.params + ")";
  }
  return in;
}

std::map<long long, Intrinsics> ParseCameras(std::string_view text, const std::string& source) {
  std::map<long long, Intrinsics> cameras;
  for (const poses::Line& line : poses::SplitLines(text)) {
    const std::string_view t = poses::Trim(line.text);
    if (t.empty() || t.front() == '#') continue;
    const auto f = poses::SplitWhitespace(t);
    if (f.size() < 4) {
      Fail(source, line.number, "camera",
           std::to_string(f.size()) + " fields; expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]");
    }
    const long long id = poses::Integer(f[0], source, line.number, "CAMERA_ID", 0, 1LL << 62);
    const ModelInfo* model = FindModel(f[1]);
    if (!model) {
      Fail(source, line.number, "MODEL",
           "unknown camera model '" + std::string(f[1].substr(0, 40)) +
               "'; expected a COLMAP model such as SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, "
               "OPENCV, OPENCV_FISHEYE, FULL_OPENCV, FOV, THIN_PRISM_FISHEYE");
    }
    if (f.size() != 4 + static_cast<size_t>(model->num_params)) {
      Fail(source, line.number, "PARAMS",
           std::string(model->name) + " takes " + std::to_string(model->num_params) +
               " parameters (" + model->params + "), got " + std::to_string(f.size() - 4));
    }
    std::vector<double> p;
    for (size_t i = 4; i < f.size(); ++i) {
      p.push_back(
          poses::Number(f[i], source, line.number, "PARAMS[" + std::to_string(i - 4) + "]"));
    }
    if (std::string_view(model->name) == "EQUIRECTANGULAR") {
      Fail(source, line.number, "MODEL",
           "EQUIRECTANGULAR is not a perspective camera; expected a "
           "pinhole-type model");
    }
    Intrinsics in = FromModel(*model, p);
    in.cam.width = static_cast<int>(poses::Integer(f[2], source, line.number, "WIDTH", 1, 1 << 20));
    in.cam.height =
        static_cast<int>(poses::Integer(f[3], source, line.number, "HEIGHT", 1, 1 << 20));
    if (!(in.cam.fx > 0) || !(in.cam.fy > 0)) {
      Fail(source, line.number, "PARAMS[0]", "focal length must be positive");
    }
    if (!cameras.emplace(id, in).second) {
      Fail(source, line.number, "CAMERA_ID", std::to_string(id) + " appears twice");
    }
  }
  return cameras;
}

// One pose line: IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME.
Camera ParseImage(const poses::Line& line, const std::string& source,
                  const std::map<long long, Intrinsics>& cameras, const std::string& cameras_source,
                  std::vector<std::string>& notes) {
  const auto f = poses::SplitWhitespace(line.text);
  if (f.size() < 10) {
    Fail(source, line.number, "image",
         std::to_string(f.size()) +
             " fields; expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME (then a line of "
             "POINTS2D)");
  }
  static const char* kNames[] = {"QW", "QX", "QY", "QZ", "TX", "TY", "TZ"};
  double v[7];
  for (int i = 0; i < 7; ++i) v[i] = poses::Number(f[1 + i], source, line.number, kNames[i]);
  const double qn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
  if (!(qn > 1e-9))
    Fail(source, line.number, "QW", "the quaternion is zero; expected a unit quaternion");
  if (std::abs(qn - 1) > 1e-3) {
    notes.push_back(source + ":" + std::to_string(line.number) + ": quaternion of norm " +
                    std::to_string(qn) + " normalised");
  }
  const long long cam_id = poses::Integer(f[8], source, line.number, "CAMERA_ID", 0, 1LL << 62);
  const auto it = cameras.find(cam_id);
  if (it == cameras.end()) {
    Fail(source, line.number, "CAMERA_ID", std::to_string(cam_id) + " is not in " + cameras_source);
  }
  Camera cam = it->second.cam;
  // NAME is the rest of the line (COLMAP writes it last; keep inner spaces).
  const size_t name_at = static_cast<size_t>(f[9].data() - line.text.data());
  cam.name = std::string(poses::Trim(line.text.substr(name_at)));
  cam.cam_from_world = QuaternionToMatrix(v[0], v[1], v[2], v[3]);
  const Vec3d t{v[4], v[5], v[6]};
  cam.center = Apply(Transpose(cam.cam_from_world), t) * -1.0;
  return cam;
}

}  // namespace

PoseSet ParseColmapPoses(std::string_view cameras_txt, const std::string& cameras_source,
                         std::string_view images_txt, const std::string& images_source) {
  const auto cameras = ParseCameras(cameras_txt, cameras_source);
  PoseSet set;
  set.source = images_source;
  set.format = "colmap";
  std::map<long long, std::string> ignored_by_camera;
  for (const auto& [id, in] : cameras) {
    if (!in.ignored.empty()) ignored_by_camera[id] = in.ignored;
  }
  // Images take two lines each (the pose, then POINTS2D, which may be empty); comments are skipped
  // but blank lines are not, since an image without points has a blank second line.
  bool pose_line = true;
  for (const poses::Line& line : poses::SplitLines(images_txt)) {
    if (!line.text.empty() && line.text.front() == '#') continue;
    if (pose_line) {
      if (poses::Trim(line.text).empty()) continue;  // tolerate blank lines between images
      set.cameras.push_back(ParseImage(line, images_source, cameras, cameras_source, set.notes));
    }
    pose_line = !pose_line;
  }
  for (const auto& [id, what] : ignored_by_camera) {
    set.notes.push_back(cameras_source + ": camera " + std::to_string(id) + ": " + what +
                        ": not representable as Brown-Conrady k1, k2, k3, p1, p2, so ignored (the "
                        "channel renders pinhole views; docs/viewsets.md)");
  }
  if (set.cameras.empty()) Fail(images_source, 0, "", "no images; expected COLMAP image lines");
  CheckViewNames(set.cameras, images_source);
  return set;
}

}  // namespace terrainfo
