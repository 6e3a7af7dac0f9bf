// Generated view sets (docs/method.md §2): icosphere directions, spec parsing and camera placement.
#include "viewsets/viewsets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "src/core/error.h"
#include "src/core/text.h"

namespace terrainfo {
namespace {

using Face = std::array<int, 3>;

constexpr int kMaxCount = 163842;           // 10·4^7 + 2: level 7, the finest we generate
constexpr double kHemisphereTolRad = 1e-9;  // elevation ≥ −tol counts as "above the horizon"
constexpr double kCapTolDeg = 1e-9;         // cap bounds are inclusive up to this many degrees
constexpr double kPoleHorizontal = 1e-12;   // |(x, y)| below this: a pole, every azimuth applies
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

bool IsIcosphereCount(long long n) {
  for (long long c = 12; c <= kMaxCount; c = 4 * (c - 2) + 2) {
    if (c == n) return true;
  }
  return false;
}

std::string ValidCounts() {
  std::string s;
  for (long long c = 12; c <= kMaxCount; c = 4 * (c - 2) + 2) {
    s += (s.empty() ? "" : ", ") + std::to_string(c);
  }
  return s;
}

// Icosahedron with vertex 0 at +z: an upper ring of five at z = 1/√5 (azimuths 0°, 72°, ... from
// +x), a lower ring rotated by 36°, the south pole last. Faces are counter-clockwise from outside.
void BaseIcosahedron(std::vector<Vec3d>& v, std::vector<Face>& f) {
  const double z = 1.0 / std::sqrt(5.0), r = 2.0 / std::sqrt(5.0);
  const double step = 2.0 * std::numbers::pi / 5.0;
  v.push_back({0, 0, 1});
  for (int k = 0; k < 5; ++k) v.push_back({r * std::cos(k * step), r * std::sin(k * step), z});
  for (int k = 0; k < 5; ++k) {
    const double a = (k + 0.5) * step;
    v.push_back({r * std::cos(a), r * std::sin(a), -z});
  }
  v.push_back({0, 0, -1});
  for (int k = 0; k < 5; ++k) {
    const int u0 = 1 + k, u1 = 1 + (k + 1) % 5, l0 = 6 + k, l1 = 6 + (k + 1) % 5;
    f.push_back({0, u0, u1});
    f.push_back({u0, l0, u1});
    f.push_back({u1, l0, l1});
    f.push_back({11, l1, l0});
  }
}

// One midpoint subdivision; the shared-edge cache makes every new vertex unique, and new vertices
// are appended in the order faces meet their edges (deterministic).
void Subdivide(std::vector<Vec3d>& v, std::vector<Face>& faces) {
  std::unordered_map<long long, int> midpoint;
  auto mid = [&](int a, int b) {
    const long long key = static_cast<long long>(std::min(a, b)) * kMaxCount + std::max(a, b);
    auto [it, fresh] = midpoint.try_emplace(key, static_cast<int>(v.size()));
    if (fresh) v.push_back(((v[a] + v[b]) * 0.5).Normalized());
    return it->second;
  };
  std::vector<Face> out;
  out.reserve(4 * faces.size());
  for (const Face& t : faces) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.push_back({t[0], ab, ca});
    out.push_back({t[1], bc, ab});
    out.push_back({t[2], ca, bc});
    out.push_back({ab, bc, ca});
  }
  faces = std::move(out);
}

// ---- spec parsing --------------------------------------------------------------------------

enum class Kind { kSphere, kHemisphere, kCap };

struct Spec {
  Kind kind = Kind::kSphere;
  std::string kind_name;
  int count = 0;
  double el0_deg = -90, el1_deg = 90, az0_deg = 0, az1_deg = 360;
};

[[noreturn]] void BadSpec(const std::string& spec, const std::string& what) {
  throw FieldError("view_spec", spec, what);
}

std::vector<std::string_view> SplitFields(std::string_view s) {
  std::vector<std::string_view> fields;
  for (size_t start = 0;;) {
    const size_t colon = s.find(':', start);
    fields.push_back(s.substr(start, colon == std::string_view::npos ? colon : colon - start));
    if (colon == std::string_view::npos) return fields;
    start = colon + 1;
  }
}

int ParseCount(const std::string& spec, std::string_view field) {
  const std::string expected = "; expected one of " + ValidCounts();
  if (field.empty()) BadSpec(spec, "missing vertex count N" + expected);
  const auto n = ParseInt(field);
  if (!n) BadSpec(spec, "'" + std::string(field) + "' is not a whole number" + expected);
  if (!IsIcosphereCount(*n)) {
    BadSpec(spec, std::string(field) + " is not an icosphere vertex count" + expected);
  }
  return static_cast<int>(*n);
}

double ParseAngle(const std::string& spec, std::string_view field, const char* name, double lo,
                  double hi) {
  const std::string expected = "; expected " + std::string(name) + " in degrees within [" +
                               FormatDouble(lo) + ", " + FormatDouble(hi) + "]";
  const auto a = ParseDouble(field);
  if (!a || !std::isfinite(*a)) {
    BadSpec(spec, std::string(name) + " '" + std::string(field) + "' is not a number" + expected);
  }
  if (*a < lo || *a > hi) {
    BadSpec(spec, std::string(name) + " " + FormatDouble(*a) + " is out of range" + expected);
  }
  return *a;
}

Kind ParseKind(const std::string& spec, std::string_view name, size_t num_fields) {
  const char* usage = "sphere:N, hemisphere:N or cap:N:EL0:EL1:AZ0:AZ1";
  Kind kind = Kind::kCap;
  size_t want = 6;
  if (name == "sphere" || name == "hemisphere") {
    kind = name == "sphere" ? Kind::kSphere : Kind::kHemisphere;
    want = 2;
  } else if (name != "cap") {
    BadSpec(spec, "unknown view set kind '" + std::string(name) + "'; expected " + usage);
  }
  if (num_fields == 1) BadSpec(spec, "missing vertex count N; expected " + std::string(usage));
  if (num_fields != want) {
    BadSpec(spec, std::string(name) + " takes " + std::to_string(want - 1) +
                      " field(s) after the kind, got " + std::to_string(num_fields - 1) +
                      "; expected " +
                      (want == 2 ? std::string(name) + ":N" : "cap:N:EL0:EL1:AZ0:AZ1 (degrees)"));
  }
  return kind;
}

Spec ParseSpec(const std::string& spec) {
  const auto fields = SplitFields(spec);
  Spec s;
  s.kind = ParseKind(spec, fields[0], fields.size());
  s.kind_name = std::string(fields[0]);
  s.count = ParseCount(spec, fields[1]);
  if (s.kind != Kind::kCap) return s;
  s.el0_deg = ParseAngle(spec, fields[2], "EL0", -90, 90);
  s.el1_deg = ParseAngle(spec, fields[3], "EL1", -90, 90);
  s.az0_deg = ParseAngle(spec, fields[4], "AZ0", 0, 360);
  s.az1_deg = ParseAngle(spec, fields[5], "AZ1", 0, 360);
  if (s.el0_deg > s.el1_deg) {
    BadSpec(spec, "EL0 " + FormatDouble(s.el0_deg) + " is above EL1 " + FormatDouble(s.el1_deg) +
                      "; expected EL0 <= EL1 (azimuths may wrap, elevations may not)");
  }
  return s;
}

// ---- selection -----------------------------------------------------------------------------

// Degrees clockwise from north (+y) towards east (+x), in [0, 360).
double AzimuthDeg(const Vec3d& u) {
  const double a = std::atan2(u.x, u.y) * kDegPerRad;
  return a < 0 ? a + 360.0 : a;
}

// AZ0 > AZ1 is the range through north, i.e. [AZ0, AZ1 + 360]; shifts by ±360 put an azimuth near
// 0 or 360 on either side of the seam.
bool InAzimuthRange(double az, double az0, double az1) {
  const double hi = az1 + (az0 > az1 ? 360.0 : 0.0);
  for (double shift : {-360.0, 0.0, 360.0}) {
    const double a = az + shift;
    if (a >= az0 - kCapTolDeg && a <= hi + kCapTolDeg) return true;
  }
  return false;
}

bool Selected(const Spec& s, const Vec3d& u) {
  const double elevation_rad = std::asin(std::clamp(u.z, -1.0, 1.0));
  if (s.kind == Kind::kSphere) return true;
  if (s.kind == Kind::kHemisphere) return elevation_rad >= -kHemisphereTolRad;
  const double el = elevation_rad * kDegPerRad;
  if (el < s.el0_deg - kCapTolDeg || el > s.el1_deg + kCapTolDeg) return false;
  if (std::hypot(u.x, u.y) < kPoleHorizontal) return true;  // the pole has every azimuth
  return InAzimuthRange(AzimuthDeg(u), s.az0_deg, s.az1_deg);
}

// ---- cameras -------------------------------------------------------------------------------

std::string CameraName(const Spec& s, size_t index) {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%04zu", index);
  return s.kind_name + std::to_string(s.count) + "_" + digits;
}

// World +z as the up hint keeps the horizon level; within 1° of a pole +z is (nearly) the viewing
// axis, so north (+y) is up there instead.
Vec3d UpHint(const Vec3d& u) {
  const double cos_1deg = std::cos(1.0 / kDegPerRad);
  return std::abs(u.z) > cos_1deg ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1};
}

Camera PlaceCamera(const std::string& name, const Vec3d& u, const BoundingSphere& sphere,
                   const ViewSetOptions& o) {
  const Vec3d eye = sphere.center + u * (o.distance_factor * sphere.radius);
  const double fov_deg = 2.0 * std::asin(1.0 / o.distance_factor) * kDegPerRad;
  return LookAtCamera(name, eye, sphere.center, UpHint(u), fov_deg, o.resolution_px,
                      o.resolution_px);
}

}  // namespace

void ViewSetOptions::Check() const {
  if (!std::isfinite(distance_factor) || distance_factor <= 1.0) {
    throw FieldError("distance_factor", FormatDouble(distance_factor),
                     "the camera distance must be finite and above 1; expected a factor of the "
                     "bounding radius such as 3");
  }
  if (resolution_px < 16 || resolution_px > 16384) {
    throw FieldError("resolution_px", std::to_string(resolution_px),
                     "image side out of range; expected 16 to 16384 pixels");
  }
}

std::vector<Vec3d> IcosphereDirections(int count) {
  if (!IsIcosphereCount(count)) {
    ThrowInput("icosphere vertex count " + std::to_string(count),
               "not of the form 10*4^k + 2; expected one of " + ValidCounts());
  }
  std::vector<Vec3d> v;
  std::vector<Face> faces;
  v.reserve(static_cast<size_t>(count));
  BaseIcosahedron(v, faces);
  while (static_cast<int>(v.size()) < count) Subdivide(v, faces);
  return v;
}

ViewSet MakeViewSet(const std::string& spec, const Mesh& mesh, const ViewSetOptions& options) {
  const Spec s = ParseSpec(spec);
  options.Check();
  const std::vector<Vec3d> dirs = IcosphereDirections(s.count);
  std::vector<size_t> chosen;
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (Selected(s, dirs[i])) chosen.push_back(i);
  }
  if (chosen.empty()) {
    BadSpec(spec, "no direction of the " + std::to_string(s.count) +
                      "-vertex icosphere lies in this cap; expected wider ranges or a larger N");
  }
  ViewSet set;
  set.spec = spec;
  set.sphere = SmallestEnclosingSphere(mesh);
  if (!(set.sphere.radius > 0)) {
    ThrowInput("mesh", "all vertices coincide (bounding radius 0); expected a mesh with extent");
  }
  set.cameras.reserve(chosen.size());
  for (size_t i : chosen)
    set.cameras.push_back(PlaceCamera(CameraName(s, i), dirs[i], set.sphere, options));
  return set;
}

}  // namespace terrainfo
