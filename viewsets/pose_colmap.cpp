// COLMAP models (docs/viewsets.md, "COLMAP"), text (cameras.txt, images.txt) or binary
// (cameras.bin, images.bin, COLMAP's default output): the intrinsics of each camera model, and the
// world→camera pose of each image as a unit quaternion (QW QX QY QZ) and a translation t, so
// X_cam = R·X + t and the centre is C = −Rᵀ·t. COLMAP's camera frame and pixel
// convention (x right, y down, z forward; origin at the top-left corner of the top-left pixel)
// are ours.
#include <cmath>
#include <cstdint>
#include <cstring>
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

// One camera of either form; `line` (text) or `where` (binary: "camera N") locates it in errors.
void AddCamera(std::map<long long, Intrinsics>& cameras, long long id, const ModelInfo& model,
               const std::vector<double>& p, long long width, long long height,
               const std::string& source, int line, const std::string& where) {
  const auto field = [&](const std::string& name) {
    return where.empty() ? name : where + ": " + name;
  };
  if (std::string_view(model.name) == "EQUIRECTANGULAR") {
    Fail(source, line, field("MODEL"),
         "EQUIRECTANGULAR is not a perspective camera; expected a "
         "pinhole-type model");
  }
  Intrinsics in = FromModel(model, p);
  in.cam.width = static_cast<int>(width);
  in.cam.height = static_cast<int>(height);
  if (!(in.cam.fx > 0) || !(in.cam.fy > 0)) {
    Fail(source, line, field("PARAMS[0]"), "focal length must be positive");
  }
  if (!cameras.emplace(id, in).second) {
    Fail(source, line, field("CAMERA_ID"), std::to_string(id) + " appears twice");
  }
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
    AddCamera(
        cameras, id, *model, p, poses::Integer(f[2], source, line.number, "WIDTH", 1, 1 << 20),
        poses::Integer(f[3], source, line.number, "HEIGHT", 1, 1 << 20), source, line.number, "");
  }
  return cameras;
}

// The camera of one image: v = QW QX QY QZ TX TY TZ. `line` (text) or `where` (binary: "image N")
// locates it in errors and notes.
Camera MakeImage(const double v[7], long long cam_id, std::string name, const std::string& source,
                 int line, const std::string& where, const std::map<long long, Intrinsics>& cameras,
                 const std::string& cameras_source, std::vector<std::string>& notes) {
  const auto field = [&](const std::string& n) { return where.empty() ? n : where + ": " + n; };
  const double qn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
  if (!(qn > 1e-9))
    Fail(source, line, field("QW"), "the quaternion is zero; expected a unit quaternion");
  if (std::abs(qn - 1) > 1e-3) {
    notes.push_back(source + (line > 0 ? ":" + std::to_string(line) : ": " + where) +
                    ": quaternion of norm " + std::to_string(qn) + " normalised");
  }
  const auto it = cameras.find(cam_id);
  if (it == cameras.end()) {
    Fail(source, line, field("CAMERA_ID"), std::to_string(cam_id) + " is not in " + cameras_source);
  }
  Camera cam = it->second.cam;
  cam.name = std::move(name);
  cam.cam_from_world = QuaternionToMatrix(v[0], v[1], v[2], v[3]);
  const Vec3d t{v[4], v[5], v[6]};
  cam.center = Apply(Transpose(cam.cam_from_world), t) * -1.0;
  return cam;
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
  const long long cam_id = poses::Integer(f[8], source, line.number, "CAMERA_ID", 0, 1LL << 62);
  // NAME is the rest of the line (COLMAP writes it last; keep inner spaces).
  const size_t name_at = static_cast<size_t>(f[9].data() - line.text.data());
  return MakeImage(v, cam_id, std::string(poses::Trim(line.text.substr(name_at))), source,
                   line.number, "", cameras, cameras_source, notes);
}

// Little-endian reader of a binary model file; every read is checked against the bytes left, and
// every count against the smallest size its records can take, before anything is allocated.
class BinReader {
 public:
  BinReader(std::string_view data, const std::string& source) : d_(data), source_(source) {}
  size_t Left() const { return d_.size() - at_; }
  size_t At() const { return at_; }
  template <typename T>
  T Read(const std::string& what) {
    Need(sizeof(T), what);
    unsigned char b[sizeof(T)];
    std::memcpy(b, d_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    uint64_t u = 0;
    for (size_t i = 0; i < sizeof(T); ++i) u |= static_cast<uint64_t>(b[i]) << (8 * i);
    T out;
    if constexpr (sizeof(T) == 8) {
      std::memcpy(&out, &u, 8);
    } else {
      const uint32_t u32 = static_cast<uint32_t>(u);
      std::memcpy(&out, &u32, 4);
    }
    return out;
  }
  std::string Name(const std::string& what) {
    const size_t end = d_.find('\0', at_);
    if (end == std::string_view::npos) {
      Fail(source_, 0, what,
           "no NUL-terminated name before the end of the file at byte " + std::to_string(at_) +
               "; expected a COLMAP images.bin");
    }
    std::string s(d_.substr(at_, end - at_));
    at_ = end + 1;
    return s;
  }
  void Skip(size_t n, const std::string& what) {
    Need(n, what);
    at_ += n;
  }
  // A count of records of at least `min_bytes` each that must fit in what is left.
  uint64_t Count(const std::string& what, size_t min_bytes) {
    const uint64_t n = Read<uint64_t>(what);
    if (n > Left() / min_bytes) {
      Fail(source_, 0, what,
           std::to_string(n) + " records of at least " + std::to_string(min_bytes) +
               " bytes do not fit in the " + std::to_string(Left()) +
               " bytes left; expected a complete COLMAP binary model");
    }
    return n;
  }

 private:
  void Need(size_t n, const std::string& what) {
    if (n > Left()) {
      Fail(source_, 0, what,
           "the file ends at byte " + std::to_string(d_.size()) + " (needed " + std::to_string(n) +
               " more bytes at byte " + std::to_string(at_) +
               "); expected a complete COLMAP binary model");
    }
  }
  std::string_view d_;
  const std::string& source_;
  size_t at_ = 0;
};

std::map<long long, Intrinsics> ParseCamerasBin(std::string_view data, const std::string& source) {
  BinReader r(data, source);
  std::map<long long, Intrinsics> cameras;
  const uint64_t n = r.Count("num_cameras", 4 + 4 + 8 + 8);
  for (uint64_t k = 0; k < n; ++k) {
    const std::string where = "camera " + std::to_string(k + 1);
    const int32_t id = r.Read<int32_t>(where + ": camera_id");
    if (id < 0) Fail(source, 0, where + ": camera_id", std::to_string(id) + " is negative");
    const int32_t model_id = r.Read<int32_t>(where + ": model_id");
    if (model_id < 0 || model_id >= static_cast<int32_t>(std::size(kModels))) {
      Fail(source, 0, where + ": model_id",
           "unknown camera model " + std::to_string(model_id) +
               "; expected a COLMAP model id (0 SIMPLE_PINHOLE to " +
               std::to_string(std::size(kModels) - 1) + ")");
    }
    const ModelInfo& model = kModels[model_id];
    const uint64_t width = r.Read<uint64_t>(where + ": width");
    const uint64_t height = r.Read<uint64_t>(where + ": height");
    for (const auto& [v, name] : {std::pair{width, "width"}, std::pair{height, "height"}}) {
      if (v < 1 || v > (1u << 20)) {
        Fail(source, 0, where + ": " + name,
             std::to_string(v) + " is out of range; expected 1 to " + std::to_string(1 << 20));
      }
    }
    std::vector<double> p;
    for (int i = 0; i < model.num_params; ++i) {
      const std::string field = where + ": params[" + std::to_string(i) + "]";
      p.push_back(r.Read<double>(field));
      if (!std::isfinite(p.back())) Fail(source, 0, field, "not a finite number");
    }
    AddCamera(cameras, id, model, p, static_cast<long long>(width), static_cast<long long>(height),
              source, 0, where);
  }
  if (r.Left() != 0) {
    Fail(source, 0, "",
         std::to_string(r.Left()) + " bytes after the last of " + std::to_string(n) +
             " cameras; expected a COLMAP cameras.bin");
  }
  return cameras;
}

// Shared by both forms: notes on ignored distortion, then the view-name checks.
void FinishColmap(PoseSet& set, const std::map<long long, Intrinsics>& cameras,
                  const std::string& cameras_source, const std::string& images_source,
                  const char* expected) {
  for (const auto& [id, in] : cameras) {
    if (in.ignored.empty()) continue;
    set.notes.push_back(cameras_source + ": camera " + std::to_string(id) + ": " + in.ignored +
                        ": not representable as Brown-Conrady k1, k2, k3, p1, p2, so ignored (the "
                        "channel renders pinhole views; docs/viewsets.md)");
  }
  if (set.cameras.empty())
    Fail(images_source, 0, "", std::string("no images; expected ") + expected);
  CheckViewNames(set.cameras, images_source);
}

}  // namespace

PoseSet ParseColmapBinaryPoses(std::string_view cameras_bin, const std::string& cameras_source,
                               std::string_view images_bin, const std::string& images_source) {
  const auto cameras = ParseCamerasBin(cameras_bin, cameras_source);
  PoseSet set;
  set.source = images_source;
  set.format = "colmap";
  BinReader r(images_bin, images_source);
  // Smallest image record: id, 7 doubles, camera id, an empty name, num_points2D.
  const uint64_t n = r.Count("num_images", 4 + 7 * 8 + 4 + 1 + 8);
  for (uint64_t k = 0; k < n; ++k) {
    const std::string where = "image " + std::to_string(k + 1);
    r.Read<int32_t>(where + ": image_id");  // not needed: views are named after their photos
    static const char* kNames[] = {"qw", "qx", "qy", "qz", "tx", "ty", "tz"};
    double v[7];
    for (int i = 0; i < 7; ++i) {
      v[i] = r.Read<double>(where + ": " + kNames[i]);
      if (!std::isfinite(v[i]))
        Fail(images_source, 0, where + ": " + kNames[i], "not a finite number");
    }
    const int32_t cam_id = r.Read<int32_t>(where + ": camera_id");
    std::string name = r.Name(where + ": name");
    const uint64_t points = r.Count(where + ": num_points2D", 8 + 8 + 8);
    r.Skip(static_cast<size_t>(points) * 24, where + ": points2D");
    set.cameras.push_back(MakeImage(v, cam_id, std::move(name), images_source, 0, where, cameras,
                                    cameras_source, set.notes));
  }
  if (r.Left() != 0) {
    Fail(images_source, 0, "",
         std::to_string(r.Left()) + " bytes after the last of " + std::to_string(n) +
             " images; expected a COLMAP images.bin");
  }
  FinishColmap(set, cameras, cameras_source, images_source, "COLMAP images");
  return set;
}

PoseSet ParseColmapPoses(std::string_view cameras_txt, const std::string& cameras_source,
                         std::string_view images_txt, const std::string& images_source) {
  const auto cameras = ParseCameras(cameras_txt, cameras_source);
  PoseSet set;
  set.source = images_source;
  set.format = "colmap";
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
  FinishColmap(set, cameras, cameras_source, images_source, "COLMAP image lines");
  return set;
}

}  // namespace terrainfo
