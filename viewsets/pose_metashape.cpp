// Agisoft Metashape cameras XML (docs/viewsets.md, "Metashape"). Each aligned camera has a 4×4
// camera→chunk transform; the chunk's own transform (rotation, translation, scale) takes chunk
// coordinates to world coordinates, which for a georeferenced chunk (a GEOGCS or PROJCS
// <reference>) are WGS84 geocentric (ECEF) metres. The calibration's cx, cy are offsets from the
// image centre, f is in pixels with fx = f + b1, fy = f; P1/P2 are swapped relative to OpenCV.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/core/rotation.h"
#include "viewsets/pose_text.h"
#include "viewsets/poses.h"
#include "viewsets/xml_dom.h"

namespace terrainfo {
namespace {

using poses::Fail;
using xml::Element;

struct Sensor {
  Camera cam;  // intrinsics only
  std::string type = "frame";
  std::vector<std::string> ignored;  // terms that a pinhole with Brown–Conrady cannot hold
};

std::vector<double> Numbers(const Element& e, const std::string& source, size_t count) {
  const auto f = poses::SplitWhitespace(e.text);
  if (f.size() != count) {
    Fail(source, e.line, e.name,
         std::to_string(f.size()) + " numbers; expected " + std::to_string(count));
  }
  std::vector<double> v;
  for (size_t i = 0; i < f.size(); ++i) {
    v.push_back(poses::Number(f[i], source, e.line, e.name + "[" + std::to_string(i) + "]"));
  }
  return v;
}

double ChildNumber(const Element& parent, const char* name, const std::string& source) {
  const Element* c = parent.Child(name);
  return c ? Numbers(*c, source, 1)[0] : 0.0;
}

std::optional<double> AttrNumber(const Element& e, const char* name, const std::string& source) {
  const std::string* a = e.Attribute(name);
  if (!a) return std::nullopt;
  return poses::Number(poses::Trim(*a), source, e.line, e.name + " " + name);
}

int AttrInt(const Element& e, const char* name, const std::string& source) {
  const std::string* a = e.Attribute(name);
  if (!a) Fail(source, e.line, e.name, std::string("missing attribute '") + name + "'");
  return static_cast<int>(
      poses::Integer(poses::Trim(*a), source, e.line, e.name + " " + name, 1, 1 << 20));
}

// The adjusted calibration when there is one, else the first.
const Element* PickCalibration(const Element& sensor) {
  const Element* first = nullptr;
  for (const Element* c : sensor.Children("calibration")) {
    const std::string* cls = c->Attribute("class");
    if (cls && *cls == "adjusted") return c;
    if (!first) first = c;
  }
  return first;
}

Sensor ReadSensor(const Element& s, const std::string& source) {
  Sensor out;
  if (const std::string* t = s.Attribute("type")) out.type = *t;
  const Element* calib = PickCalibration(s);
  const Element* res =
      calib && calib->Child("resolution") ? calib->Child("resolution") : s.Child("resolution");
  if (!res) Fail(source, s.line, "sensor", "no <resolution width= height=>");
  Camera& c = out.cam;
  c.width = AttrInt(*res, "width", source);
  c.height = AttrInt(*res, "height", source);
  double f = 0, b1 = 0, b2 = 0, cx = 0, cy = 0;
  if (calib) {
    f = ChildNumber(*calib, "f", source);
    cx = ChildNumber(*calib, "cx", source);
    cy = ChildNumber(*calib, "cy", source);
    b1 = ChildNumber(*calib, "b1", source);
    b2 = ChildNumber(*calib, "b2", source);
    const double p1 = ChildNumber(*calib, "p1", source), p2 = ChildNumber(*calib, "p2", source);
    // Metashape: x' = x·radial + P1(r² + 2x²) + 2 P2 x y; OpenCV's p1 is Metashape's P2.
    c.distortion = {ChildNumber(*calib, "k1", source), ChildNumber(*calib, "k2", source),
                    ChildNumber(*calib, "k3", source), p2, p1};
    for (const char* k : {"k4", "p3", "p4"}) {
      if (ChildNumber(*calib, k, source) != 0) out.ignored.push_back(k);
    }
  } else {
    // No calibration: the nominal focal length from the sensor properties (mm / mm per pixel).
    std::map<std::string, double> props;
    for (const Element* p : s.Children("property")) {
      const std::string* n = p->Attribute("name");
      if (n) props[*n] = AttrNumber(*p, "value", source).value_or(0);
    }
    if (props["focal_length"] > 0 && props["pixel_width"] > 0) {
      f = props["focal_length"] / props["pixel_width"];
    }
  }
  if (!(f + b1 > 0) || !(f > 0)) {
    Fail(source, calib ? calib->line : s.line, "f",
         "focal length missing or not positive; expected <f> in pixels in the calibration");
  }
  if (b2 != 0) out.ignored.push_back("b2 (skew)");
  c.fx = f + b1;
  c.fy = f;
  c.cx = 0.5 * c.width + cx;
  c.cy = 0.5 * c.height + cy;
  return out;
}

// Chunk → world similarity: X_world = scale·R·X_chunk + T.
struct Similarity {
  Mat3 rotation = kIdentity3;
  Vec3d translation;
  double scale = 1;
};

Similarity ReadChunkTransform(const Element* t, const std::string& source) {
  Similarity s;
  if (!t) return s;
  if (const Element* m = t->Child("matrix")) {
    const auto v = Numbers(*m, source, 16);
    const Mat3 sr{v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]};
    s.scale = std::cbrt(Determinant(sr));
    if (!(s.scale > 0)) Fail(source, m->line, "matrix", "not a similarity (determinant <= 0)");
    for (int i = 0; i < 9; ++i) s.rotation[i] = sr[i] / s.scale;
    s.translation = {v[3], v[7], v[11]};
  } else {
    if (const Element* r = t->Child("rotation")) {
      const auto v = Numbers(*r, source, 9);
      std::copy(v.begin(), v.end(), s.rotation.begin());
    }
    if (const Element* tr = t->Child("translation")) {
      const auto v = Numbers(*tr, source, 3);
      s.translation = {v[0], v[1], v[2]};
    }
    if (const Element* sc = t->Child("scale")) s.scale = Numbers(*sc, source, 1)[0];
  }
  if (!(s.scale > 0)) Fail(source, t->line, "scale", "must be positive");
  if (OrthonormalityError(s.rotation) > 1e-6 || Determinant(s.rotation) < 0) {
    Fail(source, t->line, "rotation", "the chunk rotation is not a rotation matrix");
  }
  return s;
}

const Element* FindChunk(const Element& root, const std::string& source,
                         std::vector<std::string>& notes) {
  std::vector<const Element*> chunks;
  if (root.name == "chunk") chunks.push_back(&root);
  for (const Element* c : root.Children("chunk")) chunks.push_back(c);
  if (const Element* list = root.Child("chunks")) {
    for (const Element* c : list->Children("chunk")) chunks.push_back(c);
  }
  const Element* found = nullptr;
  for (const Element* c : chunks) {
    if (!c->Child("cameras")) continue;
    if (!found) {
      found = c;
    } else {
      notes.push_back(source + ":" + std::to_string(c->line) +
                      ": further chunk ignored (the first chunk with cameras is read)");
    }
  }
  if (!found) {
    Fail(source, root.line, root.name,
         "no <chunk> with <cameras>; expected a Metashape cameras XML (File > Export > Export "
         "Cameras, Agisoft XML)");
  }
  return found;
}

void CollectCameras(const Element& e, std::vector<const Element*>& out) {
  for (const auto& c : e.children) {
    if (c->name == "camera") out.push_back(c.get());
    if (c->name == "group") CollectCameras(*c, out);
  }
}

bool IsGeoreferenced(const Element* reference) {
  if (!reference) return false;
  const std::string& t = reference->text;
  return t.find("GEOGCS") != std::string::npos || t.find("PROJCS") != std::string::npos ||
         t.find("GEOCCS") != std::string::npos || t.find("GEOGCRS") != std::string::npos ||
         t.find("PROJCRS") != std::string::npos;
}

Camera ReadCamera(const Element& e, const Sensor& sensor, const Similarity& chunk,
                  const std::string& source) {
  Camera cam = sensor.cam;
  const std::string* label = e.Attribute("label");
  cam.name = label ? *label : "";
  const auto v = Numbers(*e.Child("transform"), source, 16);
  // Camera → chunk: columns of the 3×3 part are the camera axes in chunk coordinates.
  const Mat3 chunk_from_cam{v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]};
  if (OrthonormalityError(chunk_from_cam) > 1e-6 || Determinant(chunk_from_cam) < 0) {
    Fail(source, e.Child("transform")->line, "transform",
         "the camera rotation is not a rotation matrix");
  }
  const Vec3d center_chunk{v[3], v[7], v[11]};
  cam.center = Apply(chunk.rotation, center_chunk) * chunk.scale + chunk.translation;
  cam.cam_from_world = Transpose(Multiply(chunk.rotation, chunk_from_cam));
  return cam;
}

}  // namespace

PoseSet ParseMetashapePoses(std::string_view text, const std::string& source) {
  PoseSet set;
  set.source = source;
  set.format = "metashape";
  const auto root = xml::Parse(text, source);
  const Element* chunk = FindChunk(*root, source, set.notes);
  std::map<std::string, Sensor> sensors;
  if (const Element* list = chunk->Child("sensors")) {
    for (const Element* s : list->Children("sensor")) {
      const std::string* id = s->Attribute("id");
      if (!id) Fail(source, s->line, "sensor", "missing attribute 'id'");
      sensors[*id] = ReadSensor(*s, source);
    }
  }
  const Similarity transform = ReadChunkTransform(chunk->Child("transform"), source);
  const bool geo = IsGeoreferenced(chunk->Child("reference"));
  if (geo) {
    set.frame.kind = PoseFrameKind::kGeocentric;
  } else if (!chunk->Child("transform")) {
    set.notes.push_back(source +
                        ": the chunk has no transform: cameras are in Metashape's "
                        "internal frame (arbitrary position, orientation and scale)");
  }
  std::vector<const Element*> cameras;
  CollectCameras(*chunk->Child("cameras"), cameras);
  std::map<std::string, int> skipped;
  for (const Element* e : cameras) {
    const std::string* label = e->Attribute("label");
    const std::string name = label ? *label : "(camera at line " + std::to_string(e->line) + ")";
    if (!e->Child("transform")) {
      ++skipped["not aligned (no <transform>)"];
      continue;
    }
    const std::string* sid = e->Attribute("sensor_id");
    if (!sid) Fail(source, e->line, "camera", "missing attribute 'sensor_id'");
    const auto it = sensors.find(*sid);
    if (it == sensors.end()) {
      Fail(source, e->line, "sensor_id", "'" + *sid + "' is not a <sensor id> of the chunk");
    }
    if (it->second.type == "spherical" || it->second.type == "cylindrical" ||
        it->second.type == "rpc") {
      ++skipped["on a " + it->second.type + " sensor (not a perspective camera)"];
      continue;
    }
    if (!label || label->empty()) Fail(source, e->line, "label", "camera without a label");
    set.cameras.push_back(ReadCamera(*e, it->second, transform, source));
  }
  for (const auto& [why, n] : skipped) {
    set.notes.push_back(source + ": " + std::to_string(n) + " camera(s) skipped: " + why);
  }
  for (const auto& [id, s] : sensors) {
    std::string what;
    for (const std::string& k : s.ignored) what += (what.empty() ? "" : ", ") + k;
    if (s.type == "fisheye") what += std::string(what.empty() ? "" : ", ") + "fisheye projection";
    if (!what.empty()) {
      set.notes.push_back(source + ": sensor " + id + ": " + what +
                          " ignored (the channel renders pinhole views; docs/viewsets.md)");
    }
  }
  if (set.cameras.empty()) Fail(source, chunk->line, "cameras", "no aligned camera in the chunk");
  CheckViewNames(set.cameras, source);
  return set;
}

}  // namespace terrainfo
