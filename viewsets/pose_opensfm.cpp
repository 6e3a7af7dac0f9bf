// OpenSfM / OpenDroneMap reconstruction.json (docs/viewsets.md, "OpenSfM"): a JSON list of
// reconstructions, each with `cameras` (intrinsics normalised by the image's long side) and
// `shots` (angle-axis rotation and translation, world→camera: x_cam = R·x + t). OpenSfM's camera
// frame is ours (x right, y down, z forward). With a `reference_lla` (in the reconstruction or in
// reference_lla.json beside it) the world frame is the topocentric east-north-up frame at that
// point, and the cameras are returned in WGS84 geocentric coordinates.
#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/core/rotation.h"
#include "viewsets/orientation.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"

namespace terrainfo {
namespace {

using json = nlohmann::ordered_json;  // keeps the shots in file order
using poses::Fail;

// A number member of `obj` (required unless `fallback` is given).
double Num(const json& obj, const char* key, const std::string& source, const std::string& where,
           std::optional<double> fallback = std::nullopt) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) {
    if (fallback) return *fallback;
    Fail(source, 0, where + "." + key, "missing; expected a number");
  }
  if (!it->is_number()) Fail(source, 0, where + "." + key, "not a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) Fail(source, 0, where + "." + key, "not a finite number");
  return v;
}

Vec3d Vec(const json& obj, const char* key, const std::string& source, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_array() || it->size() != 3) {
    Fail(source, 0, where + "." + key, "missing or not a list of 3 numbers");
  }
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (!(*it)[i].is_number() || !std::isfinite((*it)[i].get<double>())) {
      Fail(source, 0, where + "." + key, "not a list of 3 finite numbers");
    }
    v[i] = (*it)[i].get<double>();
  }
  return {v[0], v[1], v[2]};
}

// Rodrigues: the rotation by |r| about r/|r| (right-hand rule).
Mat3 AngleAxisToMatrix(const Vec3d& r) {
  const double theta = r.Norm();
  if (theta < 1e-300) return kIdentity3;
  const Vec3d k = r * (1.0 / theta);
  const double c = std::cos(theta), s = std::sin(theta), v = 1 - c;
  return {c + k.x * k.x * v,       k.x * k.y * v - k.z * s, k.x * k.z * v + k.y * s,
          k.y * k.x * v + k.z * s, c + k.y * k.y * v,       k.y * k.z * v - k.x * s,
          k.z * k.x * v - k.y * s, k.z * k.y * v + k.x * s, c + k.z * k.z * v};
}

struct Intrinsics {
  Camera cam;
  std::string ignored;  // "" or what the pinhole and Brown–Conrady fields cannot hold
};

// OpenSfM normalises image coordinates by s = max(width, height) about the image centre, so
// u = w/2 + s·(f·x + c_x) in our pixel convention (pixel centres at i + 0.5).
Intrinsics ReadCamera(const json& c, const std::string& source, const std::string& where) {
  if (!c.is_object()) Fail(source, 0, where, "not an object; expected a camera");
  const auto type_it = c.find("projection_type");
  const std::string type =
      type_it != c.end() && type_it->is_string() ? type_it->get<std::string>() : "perspective";
  Intrinsics in;
  Camera& cam = in.cam;
  const double w = Num(c, "width", source, where), h = Num(c, "height", source, where);
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > (1 << 20) ||
      h > (1 << 20)) {
    Fail(source, 0, where + ".width", "image size out of range; expected 1 to 1048576 pixels");
  }
  cam.width = static_cast<int>(w);
  cam.height = static_cast<int>(h);
  const double s = std::max(w, h);
  double fx = 0, fy = 0, px = 0, py = 0;
  if (type == "perspective" || type == "fisheye" || type == "spherical" ||
      type == "equirectangular") {
    if (type == "spherical" || type == "equirectangular") {
      Fail(source, 0, where + ".projection_type",
           "'" + type +
               "' is not a perspective camera; expected perspective, brown, fisheye, "
               "fisheye_opencv, radial or simple_radial");
    }
    fx = fy = Num(c, "focal", source, where);
    cam.distortion.k1 = Num(c, "k1", source, where, 0.0);
    cam.distortion.k2 = Num(c, "k2", source, where, 0.0);
  } else if (type == "brown" || type == "radial" || type == "simple_radial" ||
             type == "fisheye_opencv" || type == "fisheye62" || type == "fisheye624" ||
             type == "dual") {
    const bool single = c.contains("focal") && !c.contains("focal_x");
    fx = single ? Num(c, "focal", source, where) : Num(c, "focal_x", source, where);
    fy = single ? fx : Num(c, "focal_y", source, where);
    px = Num(c, "c_x", source, where, 0.0);
    py = Num(c, "c_y", source, where, 0.0);
    cam.distortion.k1 = Num(c, "k1", source, where, 0.0);
    if (type != "simple_radial") cam.distortion.k2 = Num(c, "k2", source, where, 0.0);
    if (type == "brown") {
      cam.distortion.k3 = Num(c, "k3", source, where, 0.0);
      cam.distortion.p1 = Num(c, "p1", source, where, 0.0);
      cam.distortion.p2 = Num(c, "p2", source, where, 0.0);
    }
  } else {
    Fail(source, 0, where + ".projection_type",
         "unknown projection '" + type.substr(0, 40) +
             "'; expected perspective, brown, fisheye, fisheye_opencv, radial or simple_radial");
  }
  if (type.find("fisheye") != std::string::npos || type == "dual") {
    in.ignored = type +
                 " projection rendered as a pinhole with the same focal length and principal "
                 "point (its distortion ignored)";
    cam.distortion = {};
  }
  if (!(fx > 0) || !(fy > 0)) Fail(source, 0, where + ".focal", "focal length must be positive");
  cam.fx = fx * s;
  cam.fy = fy * s;
  cam.cx = 0.5 * w + px * s;
  cam.cy = 0.5 * h + py * s;
  return in;
}

// reference_lla {latitude, longitude, altitude}, or nullopt when absent.
std::optional<Vec3d> ReadReference(const json& obj, const std::string& source,
                                   const std::string& where) {
  if (!obj.is_object())
    Fail(source, 0, where, "not an object; expected latitude, longitude, altitude");
  const Vec3d lla{Num(obj, "latitude", source, where), Num(obj, "longitude", source, where),
                  Num(obj, "altitude", source, where, 0.0)};
  if (std::abs(lla.x) > 90)
    Fail(source, 0, where + ".latitude", "out of range; expected -90 to 90");
  if (std::abs(lla.y) > 360)
    Fail(source, 0, where + ".longitude", "out of range; expected degrees");
  return lla;
}

json ParseJson(std::string_view text, const std::string& source) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    Fail(source, 0, "", std::string("not valid JSON (") + e.what() + ")");
  }
}

}  // namespace

PoseSet ParseOpenSfmPoses(std::string_view reconstruction_json, const std::string& source,
                          std::string_view reference_lla_json,
                          const std::string& reference_source) {
  const json doc = ParseJson(reconstruction_json, source);
  if (!doc.is_array() || doc.empty() || !doc[0].is_object()) {
    Fail(source, 0, "", "not a list of reconstructions; expected OpenSfM's reconstruction.json");
  }
  PoseSet set;
  set.source = source;
  set.format = "opensfm";
  const json& rec = doc[0];
  if (doc.size() > 1) {
    set.notes.push_back(source + ": " + std::to_string(doc.size() - 1) +
                        " further reconstruction(s) ignored (only the first, OpenSfM's largest, "
                        "is read)");
  }
  std::optional<Vec3d> reference;
  if (rec.contains("reference_lla") && !rec["reference_lla"].is_null()) {
    reference = ReadReference(rec["reference_lla"], source, "reference_lla");
  } else if (!reference_lla_json.empty()) {
    reference = ReadReference(ParseJson(reference_lla_json, reference_source), reference_source,
                              "reference_lla");
  }
  const auto cams_it = rec.find("cameras");
  if (cams_it == rec.end() || !cams_it->is_object()) {
    Fail(source, 0, "cameras", "missing; expected an object of cameras by id");
  }
  std::map<std::string, Intrinsics> cameras;
  for (const auto& [id, c] : cams_it->items()) {
    cameras[id] = ReadCamera(c, source, "cameras['" + id + "']");
  }
  const auto shots_it = rec.find("shots");
  if (shots_it == rec.end() || !shots_it->is_object()) {
    Fail(source, 0, "shots", "missing; expected an object of shots by image name");
  }
  Mat3 enu_from_ecef = kIdentity3;
  Vec3d origin_ecef;
  if (reference) {
    enu_from_ecef = EnuFromEcef(reference->x, reference->y);
    origin_ecef = GeodeticToEcef(reference->x, reference->y, reference->z);
    set.frame.kind = PoseFrameKind::kGeocentric;
  }
  std::map<std::string, bool> used;
  for (const auto& [name, shot] : shots_it->items()) {
    const std::string where = "shots['" + name + "']";
    if (!shot.is_object()) Fail(source, 0, where, "not an object; expected a shot");
    const auto cam_it = shot.find("camera");
    if (cam_it == shot.end() || !cam_it->is_string()) {
      Fail(source, 0, where + ".camera", "missing; expected a camera id");
    }
    const auto in = cameras.find(cam_it->get<std::string>());
    if (in == cameras.end()) {
      Fail(source, 0, where + ".camera",
           "'" + cam_it->get<std::string>() + "' is not in the reconstruction's cameras");
    }
    used[in->first] = true;
    Camera cam = in->second.cam;
    cam.name = name;
    const Mat3 r = AngleAxisToMatrix(Vec(shot, "rotation", source, where));
    const Vec3d t = Vec(shot, "translation", source, where);
    const Vec3d center = Apply(Transpose(r), t) * -1.0;  // in the reconstruction's frame
    if (reference) {
      // ENU → ECEF: X = X0 + E0ᵀ·enu; R_cam_from_ecef = R_cam_from_enu·E0.
      cam.center = origin_ecef + Apply(Transpose(enu_from_ecef), center);
      cam.cam_from_world = Multiply(r, enu_from_ecef);
    } else {
      cam.center = center;
      cam.cam_from_world = r;
    }
    set.cameras.push_back(cam);
  }
  for (const auto& [id, in] : cameras) {
    if (!in.ignored.empty() && used.count(id)) {
      set.notes.push_back(source + ": camera '" + id + "': " + in.ignored +
                          " (the channel renders pinhole views; docs/viewsets.md)");
    }
  }
  if (set.cameras.empty()) Fail(source, 0, "shots", "no shots; expected at least one camera pose");
  CheckViewNames(set.cameras, source);
  return set;
}

}  // namespace terrainfo
