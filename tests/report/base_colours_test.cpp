// The report's base colours (src/report/base_colours.h): bilinear sampling with edge clamping,
// repeat and alpha, the 7-point triangle mean (exact on a linear ramp), the fallbacks, and the
// vertex split for textured viewing.
#include <gtest/gtest.h>

#include <cmath>

#include "src/report/base_colours.h"

namespace terrainfo {
namespace {

Image8 Rgb(int w, int h, std::vector<uint8_t> px, int channels = 3) {
  return {w, h, channels, std::move(px)};
}

Mesh Triangle(int n = 1) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}};
  if (n == 2) m.triangles.push_back({1, 3, 2});
  return m;
}

TEST(BaseColours, BilinearClampsInsideAndRepeatsOutside) {
  const Image8 im = Rgb(2, 1, {0, 0, 0, 255, 255, 255});
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 0.25, 0.5)[0], 0.0);  // the left texel's centre
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 0.75, 0.5)[0], 1.0);
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 0.5, 0.5)[1], 0.5);  // half way
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 0.0, 0.5)[2], 0.0);  // u = 0 and 1: clamped, not wrapped
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 1.0, 0.5)[2], 1.0);
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 1.25, 0.5)[0], 0.0);  // outside: repeats
  EXPECT_DOUBLE_EQ(SampleBilinear(im, -0.25, 0.5)[0], 1.0);
  EXPECT_DOUBLE_EQ(SampleBilinear(im, 0.25, 0.5)[3], 1.0);  // no alpha channel: opaque
  // Row 0 is the top: v = 1 samples it.
  const Image8 col = Rgb(1, 2, {10, 10, 10, 250, 250, 250});
  EXPECT_NEAR(SampleBilinear(col, 0.5, 0.75)[0], 10 / 255.0, 1e-15);
  EXPECT_NEAR(SampleBilinear(col, 0.5, 0.25)[0], 250 / 255.0, 1e-15);
}

TEST(BaseColours, TransparentTexelsDoNotDarkenTheColour) {
  const Image8 im = Rgb(2, 1, {255, 0, 0, 0, 0, 0, 255, 255}, 4);  // transparent red, opaque blue
  const auto c = SampleBilinear(im, 0.5, 0.5);
  EXPECT_DOUBLE_EQ(c[3], 0.5);
  EXPECT_DOUBLE_EQ(c[0] / c[3], 0.0);
  EXPECT_DOUBLE_EQ(c[2] / c[3], 1.0);
}

TEST(BaseColours, TriangleMeanIsExactOnALinearRamp) {
  std::vector<uint8_t> px(256 * 3);
  for (int x = 0; x < 256; ++x) px[3 * x] = px[3 * x + 1] = px[3 * x + 2] = static_cast<uint8_t>(x);
  const Image8 ramp = Rgb(256, 1, px);
  ColourSources s;
  s.uvs = {{0.2f, 0.5f}, {0.6f, 0.5f}, {0.4f, 0.9f}};
  s.triangle_uvs = {{0, 1, 2}};
  s.triangle_material = {0};
  s.material_images = {&ramp};
  s.material_kd = {{1, 1, 1}};
  s.material_has_kd = {true};
  const auto c = TriangleColours(Triangle(), s);
  // Centroid u = 0.4 (in float): texel coordinate 256 u − ½ = grey value.
  const double u = (double(0.2f) + double(0.6f) + double(0.4f)) / 3;
  EXPECT_NEAR(c[0][0], (256 * u - 0.5) / 255, 1e-12);
}

TEST(BaseColours, FallsBackToVertexColoursThenKdThenNothing) {
  ColourSources s;
  s.vertex_colors = {{0, 30, 255}, {30, 60, 0}, {60, 0, 0}, {0, 0, 0}};
  auto c = TriangleColours(Triangle(), s);
  EXPECT_DOUBLE_EQ(c[0][0], 90 / (3 * 255.0));
  EXPECT_DOUBLE_EQ(c[1][0], 90 / (3 * 255.0));
  EXPECT_DOUBLE_EQ(c[2][0], 255 / (3 * 255.0));
  ColourSources k;
  k.triangle_material = {0, ColourSources::kNone};
  k.material_images = {nullptr};
  k.material_kd = {{0.2, 0.4, 0.6}};
  k.material_has_kd = {true};
  c = TriangleColours(Triangle(2), k);
  EXPECT_DOUBLE_EQ(c[1][0], 0.4);
  EXPECT_TRUE(std::isnan(c[0][1]));  // no material, no colours: none
}

TEST(BaseColours, SplitKeepsSharedUvsAndSplitsAtSeams) {
  const Image8 im = Rgb(1, 1, {1, 2, 3});
  ColourSources s;
  s.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5f, 0.5f}};
  s.triangle_material = {0, 0};
  s.material_images = {&im};
  s.triangle_uvs = {{0, 1, 2}, {1, 3, 2}};  // the shared edge has the same UVs: no split
  TexturedViewerMesh t = SplitForTextures(Triangle(2), s);
  EXPECT_EQ(t.source_vertex.size(), 4u);
  ASSERT_EQ(t.groups.size(), 1u);
  EXPECT_EQ(t.groups[0].count, 2u);
  s.triangle_uvs = {{0, 1, 2}, {4, 3, 2}};  // vertex 1 has two UVs: it is split
  t = SplitForTextures(Triangle(2), s);
  EXPECT_EQ(t.source_vertex.size(), 5u);
  s.triangle_material = {ColourSources::kNone, 0};  // an untextured triangle: its own group, last
  t = SplitForTextures(Triangle(2), s);
  ASSERT_EQ(t.groups.size(), 2u);
  EXPECT_EQ(t.groups[0].texture, 0);
  EXPECT_EQ(t.groups[1].texture, -1);
  EXPECT_EQ(t.source_triangle, (std::vector<uint32_t>{1, 0}));
  EXPECT_EQ(t.source_vertex.size(), 6u);  // vertices 1 and 2 serve both groups
}

}  // namespace
}  // namespace terrainfo
