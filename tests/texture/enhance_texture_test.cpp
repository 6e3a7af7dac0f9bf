// Blending modes, atlas baking (exactness on a quad with known UVs, seam padding, the grey mode's
// luminance identity) and obscurances (hand-computable cases) — texture/blend.h, atlas_bake.h,
// obscurance.h.
#include <gtest/gtest.h>

#include <cmath>

#include "src/core/error.h"
#include "texture/atlas_bake.h"
#include "texture/blend.h"
#include "texture/obscurance.h"
#include "viewsets/raycast.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

Image8 Uniform(int w, int h, uint8_t v, int channels = 3) {
  Image8 im{w, h, channels, {}};
  im.pixels.assign(im.NumPixels() * static_cast<size_t>(channels), v);
  return im;
}

// Two triangles covering the unit square [u0, u1] x [0, 1] of UV space, g(u, v) = a + b·u + c·v.
std::vector<AtlasTriangle> Quad(double u0, double u1, double a, double b, double c) {
  auto g = [&](float u, float v) { return static_cast<float>(a + b * u + c * v); };
  const std::array<float, 2> p00{float(u0), 0}, p10{float(u1), 0}, p11{float(u1), 1},
      p01{float(u0), 1};
  AtlasTriangle t1{{p00, p10, p11}, {g(p00[0], p00[1]), g(p10[0], p10[1]), g(p11[0], p11[1])}};
  AtlasTriangle t2{{p00, p11, p01}, {g(p00[0], p00[1]), g(p11[0], p11[1]), g(p01[0], p01[1])}};
  return {t1, t2};
}

TEST(Blend, ThermalSegments) {
  EXPECT_EQ(Thermal(0.0), (Rgb{0, 0, 1}));
  EXPECT_EQ(Thermal(0.25), (Rgb{0, 1, 1}));
  EXPECT_EQ(Thermal(0.5), (Rgb{0, 1, 0}));
  EXPECT_EQ(Thermal(0.75), (Rgb{1, 1, 0}));
  EXPECT_EQ(Thermal(1.0), (Rgb{1, 0, 0}));
  const Rgb mid = Thermal(0.125);
  EXPECT_DOUBLE_EQ(mid[1], 0.5);
}

TEST(Blend, ModesFollowTheirFormulas) {
  BlendOptions o;
  o.mean_grey = 0.5;
  const Rgb t{0.2, 0.4, 0.8};
  Rgb r = BlendColor(t, 0.25, o);  // grey, w = 1: T·g/L
  EXPECT_NEAR(r[0], 0.1, 1e-12);
  EXPECT_NEAR(r[2], 0.4, 1e-12);
  o.weight = 0.5;
  r = BlendColor(t, 1.0, o);  // T·(1 + 0.5·(2 − 1))
  EXPECT_NEAR(r[1], 0.6, 1e-12);
  o.mode = BlendMode::kThermal;
  r = BlendColor(t, 0.0, o);  // half-way to blue
  EXPECT_NEAR(r[0], 0.1, 1e-12);
  EXPECT_NEAR(r[2], 0.9, 1e-12);
  o.mode = BlendMode::kMultiply;
  o.opacity = 1.0;
  r = BlendColor(t, 0.5, o);
  EXPECT_NEAR(r[2], 0.4, 1e-12);
  o.mode = BlendMode::kOverlay;
  r = BlendColor(t, 0.5, o);  // overlay with 0.5 is the identity
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], t[k], 1e-12);
  o.mode = BlendMode::kSoftLight;
  r = BlendColor(t, 0.5, o);  // so is soft light
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], t[k], 1e-12);
  r = BlendColor(t, 0.0, o);  // b − b(1 − b)
  EXPECT_NEAR(r[0], 0.2 - 0.2 * 0.8, 1e-12);
  o.mode = BlendMode::kLuminosity;
  r = BlendColor(t, 0.3, o);
  EXPECT_NEAR(Luminance(r), 0.3, 1e-12);
  o.opacity = 0.0;
  r = BlendColor(t, 0.3, o);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], t[k], 1e-12);
}

TEST(Blend, OptionsAreChecked) {
  BlendOptions o;
  o.weight = 1.5;
  try {
    o.Check();
    FAIL();
  } catch (const FieldError& e) {  // the field, never a command-line flag
    EXPECT_EQ(e.field(), "weight");
    EXPECT_EQ(std::string(e.what()), "weight 1.5: expected a blend weight from 0 to 1");
  }
  o.weight = 1;
  o.opacity = -0.1;
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_FALSE(ParseBlendMode("screen"));
  EXPECT_EQ(*ParseBlendMode("softlight"), BlendMode::kSoftLight);
}

TEST(Blend, EqualizeSpreadsTheHistogram) {
  Image8 im = Uniform(4, 2, 50, 1);
  for (int x = 0; x < 4; ++x) *im.At(x, 1) = 200;
  const Image8 eq = EqualizeImage(im, 1.0);
  EXPECT_EQ(*eq.At(0, 0), 0);
  EXPECT_EQ(*eq.At(0, 1), 255);
  const Image8 half = EqualizeImage(im, 0.5);
  EXPECT_EQ(*half.At(0, 0), 25);
}

// Exactness: every texel centre gets g interpolated at its own (u, v), blended with T.
TEST(AtlasBake, QuadWithKnownUvsIsExact) {
  const int w = 8, h = 4;
  const Image8 tex = Uniform(w, h, 128);
  BakeOptions o;
  o.blend.mean_grey = 0.5;
  o.threads = 3;
  const double a = 0.2, b = 0.5, c = 0.25;
  const BakeResult r = BakeAtlas(tex, Quad(0, 1, a, b, c), o);
  EXPECT_EQ(r.covered_texels, static_cast<uint64_t>(w * h));
  EXPECT_EQ(r.padded_texels, 0u);
  const SrgbCodec codec;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double u = (i + 0.5) / w, v = 1.0 - (j + 0.5) / h;
      const double g = a + b * u + c * v;
      const uint8_t want = codec.Encode(codec.Decode(128) * g / 0.5);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(r.image.At(i, j)[k], want, 1) << i << "," << j;
      }
    }
  }
  // The grey field itself, before 8-bit encoding, is exact to float precision.
  std::vector<uint8_t> covered;
  const std::vector<float> field = BakeGreyField(w, h, Quad(0, 1, a, b, c), 1, covered, 0.f);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double u = (i + 0.5) / w, v = 1.0 - (j + 0.5) / h;
      EXPECT_NEAR(field[static_cast<size_t>(j * w + i)], a + b * u + c * v, 1e-6);
    }
  }
}

// Seams: texels outside every triangle take the grey of the nearest covered texel, so a bilinear
// or mipmapped fetch across the island's border never mixes in unenhanced or black texels.
TEST(AtlasBake, TexelsOutsideTrianglesArePaddedFromTheIsland) {
  const int w = 16, h = 8;
  std::vector<uint8_t> covered;
  const std::vector<float> field =
      BakeGreyField(w, h, Quad(0, 0.5, 0.1, 1.0, 0.0), 2, covered, -1.f);
  const float edge = static_cast<float>(0.1 + 1.0 * (7.5 / 16));  // column 7, the island's last
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const size_t at = static_cast<size_t>(j * w + i);
      EXPECT_EQ(covered[at], i < 8 ? 1 : 0);
      if (i >= 8) {
        EXPECT_NEAR(field[at], edge, 1e-6);
      }
    }
  }
  // Deterministic for any thread count.
  std::vector<uint8_t> c1;
  EXPECT_EQ(field, BakeGreyField(w, h, Quad(0, 0.5, 0.1, 1.0, 0.0), 1, c1, -1.f));
}

// The grey mode keeps the area-weighted mean luminance: on a flat surface with a uniform texture,
// mean(T·(1 + w(g/L − 1))) over the atlas equals T when L is the mean of g (docs/method.md §6).
TEST(AtlasBake, GreyModePreservesMeanLuminance) {
  const int w = 256, h = 256, n = 16;
  std::vector<AtlasTriangle> tris;
  double sum = 0, area = 0;
  auto g = [](double u, double v) {
    return 0.15 + 0.8 * std::pow(std::sin(3.1 * u) * std::cos(2.3 * v), 2);
  };
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u0 = float(x) / n, u1 = float(x + 1) / n, v0 = float(y) / n,
                  v1 = float(y + 1) / n;
      const std::array<float, 2> a{u0, v0}, b{u1, v0}, c{u1, v1}, d{u0, v1};
      for (const auto& tri : {std::array{a, b, c}, std::array{a, c, d}}) {
        AtlasTriangle t;
        double mean = 0;
        for (int k = 0; k < 3; ++k) {
          t.uv[k] = tri[k];
          t.g[k] = static_cast<float>(g(tri[k][0], tri[k][1]));
          mean += t.g[k] / 3.0;
        }
        sum += mean * 0.5 / (n * n);  // each triangle has area 1/(2n²)
        area += 0.5 / (n * n);
        tris.push_back(t);
      }
    }
  }
  const uint8_t t8 = 90;
  BakeOptions o;
  o.blend.mean_grey = sum / area;
  for (double weight : {1.0, 0.6}) {
    o.blend.weight = weight;
    const BakeResult r = BakeAtlas(Uniform(w, h, t8), tris, o);
    const SrgbCodec codec;
    double lum = 0;
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const uint8_t* p = r.image.At(i, j);
        lum += Luminance({codec.Decode(p[0]), codec.Decode(p[1]), codec.Decode(p[2])});
      }
    }
    lum /= w * h;
    EXPECT_NEAR(lum / codec.Decode(t8), 1.0, 0.01) << "weight " << weight;
  }
}

TEST(AtlasBake, EqualizeIsNotBaked) {
  BakeOptions o;
  o.blend.mode = BlendMode::kEqualize;
  EXPECT_THROW(BakeAtlas(Uniform(4, 4, 1), {}, o), InputError);
  try {
    o.Check();
    ADD_FAILURE() << "equalize did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "mode");
    EXPECT_EQ(e.value(), "equalize");
  }
  o.blend.mode = BlendMode::kGrey;
  o.threads = -1;
  try {
    o.Check();
    ADD_FAILURE() << "threads -1 did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(std::string(e.what()), "threads -1: expected 0 (all) to 1024");
  }
}

// ---- Obscurances ---------------------------------------------------------------------------

Mesh Square(double half, double z, bool facing_up) {
  Mesh m;
  m.vertices = {{float(-half), float(-half), float(z)},
                {float(half), float(-half), float(z)},
                {float(half), float(half), float(z)},
                {float(-half), float(half), float(z)}};
  if (facing_up) {
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
  } else {
    m.triangles = {{0, 2, 1}, {0, 3, 2}};
  }
  return m;
}

RayDistance Caster(const RayCaster& c) {
  return [&c](const Vec3d& o, const Vec3d& d, double t_max) -> std::optional<double> {
    const auto hit = c.Cast(o, d, 0.0);
    if (hit && hit->t <= t_max) return hit->t;
    return std::nullopt;
  };
}

TEST(Obscurance, FlatPlaneIsOpen) {
  const Mesh m = test::SyntheticTerrain(6, 5, 1.0, 0.0);
  const RayCaster c(m);
  ObscuranceOptions o;
  o.rays = 32;
  const ObscuranceResult r = ComputeObscurance(m, o, Caster(c));
  for (double w : r.obscurance) EXPECT_DOUBLE_EQ(w, 1.0);
  EXPECT_EQ(r.rays_cast, m.NumTriangles() * 32u);
}

// A small floor under a wide ceiling at height h: with cosine-weighted directions (μ = cos θ),
// W = 2∫₀¹ ρ(h/μ) μ dμ = (4/3)√a − a²/3 with a = h/d_max (rays longer than d_max count 1 whether
// they hit or not, so the ceiling need only reach √(d_max² − h²) sideways).
TEST(Obscurance, FloorUnderACeilingMatchesTheIntegral) {
  const double h = 1.0, d_max = 4.0, a = h / d_max;
  Mesh m = Square(0.01, 0.0, true);
  const Mesh ceiling = Square(10.0, h, false);
  for (const auto& v : ceiling.vertices) m.vertices.push_back(v);
  for (const auto& t : ceiling.triangles) m.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  const RayCaster c(m);
  ObscuranceOptions o;
  o.rays = 20000;
  o.max_distance_m = d_max;
  o.threads = 2;
  const ObscuranceResult r = ComputeObscurance(m, o, Caster(c));
  const double expected = 4.0 / 3.0 * std::sqrt(a) - a * a / 3.0;  // 0.6458
  EXPECT_NEAR(r.obscurance[0], expected, 0.01);
  EXPECT_NEAR(r.obscurance[1], expected, 0.01);
  // The same numbers for any thread count.
  o.threads = 1;
  EXPECT_EQ(ComputeObscurance(m, o, Caster(c)).obscurance, r.obscurance);
}

TEST(Obscurance, OptionsAreChecked) {
  ObscuranceOptions o;
  o.rays = 0;
  EXPECT_THROW(o.Check(), InputError);
  o.rays = 4;
  o.max_distance_fraction = -1;
  EXPECT_THROW(o.Check(), InputError);
}

// The library names the ObscuranceOptions field, never a command-line flag.
TEST(Obscurance, BadOptionsAreFieldErrorsNamingTheField) {
  ObscuranceOptions o;
  o.rays = 0;
  try {
    o.Check();
    ADD_FAILURE() << "0 rays did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(std::string(e.what()), "rays 0: expected 1 to 65536 rays per triangle");
  }
  o.rays = 4;
  o.max_distance_fraction = -1;
  try {
    o.Check();
    ADD_FAILURE() << "distance -1 did not throw";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "max_distance_fraction");
    EXPECT_EQ(e.value(), "-1");
  }
}

}  // namespace
}  // namespace terrainfo
