// Tests for viewsets/viewsets.h: icosphere directions, spec parsing, bounding sphere, camera
// geometry.
#include "viewsets/viewsets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "src/core/error.h"

namespace terrainfo {
namespace {

constexpr double kPi = std::numbers::pi;

// The eight corners of a cube of half-side h around c (vertices only; no triangles needed).
Mesh CubeCorners(const Vec3d& c, double h) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    const Vec3d p = c + Vec3d{i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h};
    m.vertices.push_back(
        {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  }
  return m;
}

const Mesh& UnitCube() {
  static const Mesh mesh = CubeCorners({10.5, -3.25, 2.0}, 2.0);
  return mesh;
}

// The icosphere vertex index encoded in a camera name "<kind><N>_<index>".
size_t IndexOf(const Camera& cam) { return std::stoul(cam.name.substr(cam.name.rfind('_') + 1)); }

std::set<size_t> Indices(const ViewSet& set) {
  std::set<size_t> out;
  for (const Camera& cam : set.cameras) out.insert(IndexOf(cam));
  return out;
}

Vec3d Row(const Camera& cam, int r) {
  const auto& m = cam.cam_from_world;
  return {m[3 * r], m[3 * r + 1], m[3 * r + 2]};
}

// The InputError message of MakeViewSet(spec), or "" when it does not throw one.
std::string SpecError(const std::string& spec) {
  try {
    MakeViewSet(spec, UnitCube());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- icosphere directions ------------------------------------------------------------------

class IcosphereCount : public ::testing::TestWithParam<int> {};

TEST_P(IcosphereCount, UniqueUnitDirections) {
  const int n = GetParam();
  const auto dirs = IcosphereDirections(n);
  ASSERT_EQ(dirs.size(), static_cast<size_t>(n));
  for (const Vec3d& u : dirs) EXPECT_NEAR(u.Norm(), 1.0, 1e-12);
  double min_dist = 1e9;
  for (size_t i = 0; i < dirs.size(); ++i) {
    for (size_t j = i + 1; j < dirs.size(); ++j)
      min_dist = std::min(min_dist, (dirs[i] - dirs[j]).Norm());
  }
  // Neighbouring vertices of a level-k icosphere are about 1.1/2^k apart; well above zero.
  EXPECT_GT(min_dist, 0.5 / std::sqrt(static_cast<double>(n)));
}

TEST_P(IcosphereCount, HemisphereIsUpperHalfWithZenith) {
  const int n = GetParam();
  const ViewSet set = MakeViewSet("hemisphere:" + std::to_string(n), UnitCube());
  const auto dirs = IcosphereDirections(n);
  bool has_zenith = false;
  for (size_t i : Indices(set)) {
    EXPECT_GE(dirs[i].z, -1e-9);
    has_zenith = has_zenith || dirs[i].z == 1.0;
  }
  EXPECT_TRUE(has_zenith);
  size_t above = 0;
  for (const Vec3d& u : dirs) above += u.z >= -1e-9;
  EXPECT_EQ(set.cameras.size(), above);  // every direction above the horizon is kept
}

INSTANTIATE_TEST_SUITE_P(ValidCounts, IcosphereCount, ::testing::Values(12, 42, 162, 642, 2562));

TEST(Icosphere, BaseVerticesFirstWithZenith) {
  const auto base = IcosphereDirections(12), fine = IcosphereDirections(162);
  EXPECT_EQ(base[0].z, 1.0);
  EXPECT_EQ(base[11].z, -1.0);
  for (int i = 1; i <= 10; ++i) EXPECT_NEAR(std::abs(base[i].z), 1.0 / std::sqrt(5.0), 1e-15);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(base[i].x, fine[i].x);
    EXPECT_EQ(base[i].y, fine[i].y);
    EXPECT_EQ(base[i].z, fine[i].z);
  }
}

TEST(Icosphere, Deterministic) {
  const auto a = IcosphereDirections(642), b = IcosphereDirections(642);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ((a[i] - b[i]).Norm(), 0.0);
}

// N − ring halves into the two hemispheres; the ring (10·2^(k−1) directions at z = 0) is kept.
TEST(Icosphere, HemisphereCountsIncludeEquatorRing) {
  const std::vector<std::pair<int, size_t>> expected = {
      {12, 6}, {42, 26}, {162, 91}, {642, 341}, {2562, 1321}};
  for (const auto& [n, count] : expected) {
    EXPECT_EQ(MakeViewSet("hemisphere:" + std::to_string(n), UnitCube()).cameras.size(), count)
        << n;
  }
}

TEST(Icosphere, InvalidCountListsValidOnes) {
  try {
    IcosphereDirections(100);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("12, 42, 162, 642, 2562, 10242, 40962, 163842"),
              std::string::npos);
  }
  EXPECT_THROW(IcosphereDirections(0), InputError);
  EXPECT_THROW(IcosphereDirections(655362), InputError);  // level 8: beyond the supported range
}

// ---- specs and selection -------------------------------------------------------------------

// Base icosahedron, compass azimuths (clockwise from +y): vertex 1+k of the upper ring (elevation
// +26.57°) at 90 − 72k, vertex 6+k of the lower ring (−26.57°) at 54 − 72k, modulo 360.
TEST(Cap, SelectsByElevationAndAzimuth) {
  auto sel = [](const std::string& spec) { return Indices(MakeViewSet(spec, UnitCube())); };
  EXPECT_EQ(sel("cap:12:20:30:0:360"), (std::set<size_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(sel("cap:12:20:30:0:30"), (std::set<size_t>{2}));       // azimuth 18
  EXPECT_EQ(sel("cap:12:20:30:300:30"), (std::set<size_t>{2, 3}));  // wraps: 306 and 18
  EXPECT_EQ(sel("cap:12:20:30:90:90"), (std::set<size_t>{1}));      // exactly east, inclusive
  EXPECT_EQ(sel("cap:12:-30:-20:340:350"), (std::set<size_t>{7}));  // azimuth 342
  EXPECT_EQ(sel("cap:12:80:90:100:110"), (std::set<size_t>{0}));    // the pole has every azimuth
  EXPECT_EQ(sel("cap:12:-90:90:0:360"), sel("sphere:12"));
  EXPECT_EQ(sel("cap:642:0:90:0:360"), sel("hemisphere:642"));
}

TEST(Cap, NamesUseIcosphereIndex) {
  const ViewSet set = MakeViewSet("cap:12:-30:-20:340:350", UnitCube());
  ASSERT_EQ(set.cameras.size(), 1u);
  EXPECT_EQ(set.cameras[0].name, "cap12_0007");
  EXPECT_EQ(set.spec, "cap:12:-30:-20:340:350");
}

TEST(Names, ZeroPaddedIcosphereIndexInOrder) {
  const ViewSet hemi = MakeViewSet("hemisphere:642", UnitCube());
  const auto dirs = IcosphereDirections(642);
  EXPECT_EQ(hemi.cameras[0].name, "hemisphere642_0000");
  size_t previous = 0;
  for (size_t k = 0; k < hemi.cameras.size(); ++k) {
    const Camera& cam = hemi.cameras[k];
    const size_t i = IndexOf(cam);
    if (k > 0) {
      EXPECT_GT(i, previous);
    }
    previous = i;
    char expected[32];
    std::snprintf(expected, sizeof expected, "hemisphere642_%04zu", i);
    EXPECT_EQ(cam.name, expected);
    const Vec3d u = (cam.center - hemi.sphere.center) * (1.0 / (3.0 * hemi.sphere.radius));
    EXPECT_NEAR((u - dirs[i]).Norm(), 0.0, 1e-12);  // the name's index is the camera's direction
  }
  const ViewSet big = MakeViewSet("sphere:10242", UnitCube());
  EXPECT_EQ(big.cameras.back().name, "sphere10242_10241");  // more than four digits when needed
}

TEST(Spec, BadSpecsThrowOneLineNamingTheSpec) {
  for (const std::string spec :
       {"sphere:100", "sphere:", "sphere", "hemisphere:abc", "cube:12", "", "cap:642:0:90",
        "cap:642:0:90:0:360:7", "cap:642:50:10:0:360", "sphere:42:1", "cap:642:-91:0:0:360",
        "cap:642:0:90:0:361", "cap:642:x:90:0:360", "cap:642:nan:90:0:360", "cap:12:30:80:0:360",
        "hemisphere:-42", "sphere: 42"}) {
    const std::string msg = SpecError(spec);
    EXPECT_EQ(msg.rfind(spec.empty() ? "view_spec: " : "view_spec " + spec + ": ", 0), 0u)
        << spec << " -> " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find("; expected "), std::string::npos) << msg;
  }
}

// The library names the field of a bad spec, never a command-line flag; the value is the spec.
TEST(Spec, BadSpecsAreFieldErrorsOfTheViewSpec) {
  for (const std::string spec : {"sphere:100", "cube:12", "cap:642:50:10:0:360"}) {
    try {
      MakeViewSet(spec, UnitCube());
      ADD_FAILURE() << spec << " did not throw";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), "view_spec");
      EXPECT_EQ(e.value(), spec);
      EXPECT_EQ(std::string(e.what()), "view_spec " + spec + ": " + e.expected());
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
  }
}

TEST(Spec, MessagesSayWhatIsWrong) {
  EXPECT_EQ(SpecError("sphere:100"),
            "view_spec sphere:100: 100 is not an icosphere vertex count; expected one of 12, 42, "
            "162, 642, 2562, 10242, 40962, 163842");
  EXPECT_NE(SpecError("sphere:").find("missing vertex count"), std::string::npos);
  EXPECT_NE(SpecError("hemisphere:abc").find("'abc' is not a whole number"), std::string::npos);
  EXPECT_NE(SpecError("cube:12").find("unknown view set kind 'cube'"), std::string::npos);
  EXPECT_NE(SpecError("cap:642:0:90").find("got 3"), std::string::npos);
  EXPECT_NE(SpecError("cap:642:50:10:0:360").find("EL0 50 is above EL1 10"), std::string::npos);
  EXPECT_NE(SpecError("cap:12:30:80:0:360").find("no direction"), std::string::npos);
}

TEST(Spec, ParsesSignsAndFractions) {
  EXPECT_EQ(MakeViewSet("sphere:+42", UnitCube()).cameras.size(), 42u);
  EXPECT_FALSE(MakeViewSet("cap:162:-10.5:+45.25:350.5:10", UnitCube()).cameras.empty());
}

TEST(Options, CheckNamesTheOption) {
  auto message = [](double d, int px) {
    try {
      ViewSetOptions{d, px}.Check();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(3.0, 640), "");
  for (double d : {1.0, 0.5, -3.0, std::nan(""), HUGE_VAL}) {
    EXPECT_EQ(message(d, 640).rfind("distance_factor ", 0), 0u) << d;
  }
  for (int px : {15, 0, 16385}) {
    EXPECT_EQ(message(3.0, px).rfind("resolution_px " + std::to_string(px) + ": ", 0), 0u) << px;
  }
  EXPECT_EQ(message(1.0001, 16), "");
  EXPECT_EQ(message(3.0, 16384), "");
  EXPECT_THROW(MakeViewSet("sphere:12", UnitCube(), {1.0, 640}), InputError);
}

// ---- bounding sphere -----------------------------------------------------------------------

TEST(BoundingSphere, CubeCorners) {
  const BoundingSphere s = SmallestEnclosingSphere(CubeCorners({10.5, -3.25, 2.0}, 2.0));
  EXPECT_NEAR((s.center - Vec3d{10.5, -3.25, 2.0}).Norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.radius, std::sqrt(3.0) * 2.0, 1e-9);
}

TEST(BoundingSphere, TwoPointsAndOnePoint) {
  Mesh m;
  m.vertices = {{-1, 0, 0}, {3, 0, 0}, {1, 0.5f, 0}};
  const BoundingSphere s = SmallestEnclosingSphere(m);
  EXPECT_NEAR((s.center - Vec3d{1, 0, 0}).Norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.radius, 2.0, 1e-12);
  m.vertices = {{5, 6, 7}};
  EXPECT_EQ(SmallestEnclosingSphere(m).radius, 0.0);
  EXPECT_THROW(MakeViewSet("sphere:12", m), InputError);  // nothing to frame
  EXPECT_THROW(SmallestEnclosingSphere(Mesh{}), InputError);
}

// A ball-shaped cloud large enough that the first subset (a stride plus the axis extremes) misses
// two diagonal outliers, which are extreme on no axis and must end up on the boundary.
TEST(BoundingSphere, RandomCloudIsEnclosedAndTight) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> uni(-50.f, 50.f);
  Mesh m;
  while (m.vertices.size() < 200000) {
    const Vec3f p{uni(rng), uni(rng), uni(rng)};
    if (p.ToDouble().Norm() <= 50.0) m.vertices.push_back({p.x, p.y, p.z + 7.f});
  }
  m.vertices[12345] = {40.f, 40.f, 47.f};
  m.vertices[54321] = {-41.f, -39.f, -33.f};
  const BoundingSphere s = SmallestEnclosingSphere(m);
  int on_boundary = 0;
  for (const Vec3f& v : m.vertices) {
    const double d = (v.ToDouble() - s.center).Norm();
    EXPECT_LE(d, s.radius + 1e-6);
    on_boundary += d > s.radius - 1e-6;
  }
  EXPECT_GE(on_boundary, 2);
  for (int i : {12345, 54321}) {
    EXPECT_NEAR((m.vertices[i].ToDouble() - s.center).Norm(), s.radius, 1e-6);
  }
}

// ---- camera geometry -----------------------------------------------------------------------

// A point of the bounding sphere's silhouette seen along u: at angle acos(1/d) from u about c.
Vec3d SilhouettePoint(const BoundingSphere& s, const Vec3d& u, double d) {
  const Vec3d helper = std::abs(u.z) < 0.9 ? Vec3d{0, 0, 1} : Vec3d{1, 0, 0};
  const Vec3d w = u.Cross(helper).Normalized();
  const double cos_t = 1.0 / d, sin_t = std::sqrt(1.0 - cos_t * cos_t);
  return s.center + (u * cos_t + w * sin_t) * s.radius;
}

TEST(Cameras, CentreAtImageCentreAndSphereFillsFrame) {
  const ViewSet set = MakeViewSet("sphere:162", UnitCube(), {3.0, 512});
  const auto dirs = IcosphereDirections(162);
  ASSERT_EQ(set.cameras.size(), 162u);
  for (const Camera& cam : set.cameras) {
    EXPECT_EQ(cam.width, 512);
    EXPECT_EQ(cam.height, 512);
    EXPECT_NEAR((cam.center - set.sphere.center).Norm(), 3.0 * set.sphere.radius, 1e-9);
    const auto centre = cam.Project(set.sphere.center);
    ASSERT_TRUE(centre);
    EXPECT_NEAR((*centre)[0], 256.0, 1e-9);
    EXPECT_NEAR((*centre)[1], 256.0, 1e-9);
    const auto edge = cam.Project(SilhouettePoint(set.sphere, dirs[IndexOf(cam)], 3.0));
    ASSERT_TRUE(edge);
    EXPECT_NEAR(std::hypot((*edge)[0] - 256.0, (*edge)[1] - 256.0), 256.0, 1e-6 * 512);
  }
}

TEST(Cameras, FieldOfViewIsTwoAsinOneOverD) {
  const Camera cam = MakeViewSet("sphere:12", UnitCube(), {3.0, 640}).cameras[1];
  const double fov_deg = 2.0 * std::atan(0.5 * cam.height / cam.fy) * 180.0 / kPi;
  EXPECT_NEAR(fov_deg, 2.0 * std::asin(1.0 / 3.0) * 180.0 / kPi, 1e-9);
  EXPECT_NEAR(fov_deg, 38.94, 0.01);
  EXPECT_EQ(cam.fx, cam.fy);
}

TEST(Cameras, UpIsWorldZOrNorthAtThePoles) {
  const ViewSet set = MakeViewSet("sphere:642", UnitCube());
  const auto dirs = IcosphereDirections(642);
  const double cos_1deg = std::cos(kPi / 180.0);
  for (const Camera& cam : set.cameras) {
    const Vec3d u = dirs[IndexOf(cam)];
    if (std::abs(u.z) > cos_1deg) {
      EXPECT_NEAR(Row(cam, 0).y, 0.0, 1e-12) << cam.name;  // image x ⟂ north
      EXPECT_LT(Row(cam, 1).y, 0.0) << cam.name;           // image up (−y) points north
      continue;
    }
    EXPECT_NEAR(Row(cam, 0).z, 0.0, 1e-12) << cam.name;  // image x axis is horizontal
    const auto c = cam.Project(set.sphere.center);
    const auto above = cam.Project(set.sphere.center + Vec3d{0, 0, 1e-3});
    ASSERT_TRUE(c && above);
    EXPECT_LT((*above)[1], (*c)[1]) << cam.name;  // +z appears higher in the image
  }
  EXPECT_EQ(Row(set.cameras[0], 1).y, -1.0);  // the zenith view has north up
}

TEST(Cameras, NeighbouringViewsNeverRoll) {
  const ViewSet set = MakeViewSet("sphere:642", UnitCube());
  const auto dirs = IcosphereDirections(642);
  for (const Camera& a : set.cameras) {
    for (const Camera& b : set.cameras) {
      const Vec3d ua = dirs[IndexOf(a)], ub = dirs[IndexOf(b)];
      if (std::abs(ua.z) > 0.9 || std::abs(ub.z) > 0.9 || ua.Dot(ub) < std::cos(0.2)) continue;
      EXPECT_GT(Row(a, 0).Dot(Row(b, 0)), 0.8) << a.name << " " << b.name;
    }
  }
}

}  // namespace
}  // namespace terrainfo
