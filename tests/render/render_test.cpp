// The OSMesa renderer against hand-computed scenes and the channel's rasterizer: coverage of the
// same camera, exact flat colours, texture orientation and sampling, a large texture, the
// downsampling path and markers. Skipped (not failed) where OSMesa cannot create a context.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "src/channel/rasterizer.h"
#include "src/core/error.h"
#include "src/render/render_internal.h"
#include "src/render/renderer.h"
#include "tests/test_util.h"

namespace terrainfo {
namespace {

#define SKIP_WITHOUT_OSMESA()                                     \
  if (const auto why = OffscreenUnavailable()) {                  \
    TERRAINFO_SKIP_MISSING_DEP("no offscreen GL here: " << *why); \
  }                                                               \
  static_assert(true)

// Camera at (0.5, 0.5, h) looking down: x_c = X, y_c = −Y, z_c = −Z (image top = +Y).
Camera DownCamera(double h, double fx, int w, int hpx, double cx, double cy) {
  Camera c;
  c.name = "down";
  c.center = {0.5, 0.5, h};
  c.cam_from_world = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  c.fx = c.fy = fx;
  c.cx = cx, c.cy = cy;
  c.width = w, c.height = hpx;
  return c;
}

Mesh Quad() {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(Render, ClipMatrixReproducesCameraProjection) {
  const Camera c = DownCamera(3, 400, 320, 200, 150.3, 90.7);
  const auto m = ClipFromCamera(c, 0.5, 10);
  const Vec3d world{0.2, 0.9, 0.4};
  const Vec3d p = c.ToCamera(world);
  const double x = m[0] * p.x + m[8] * p.z, y = m[5] * p.y + m[9] * p.z, w = p.z;
  const auto uv = c.Project(world);
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(((x / w) + 1) / 2 * c.width, (*uv)[0], 1e-4);
  EXPECT_NEAR(((y / w) + 1) / 2 * c.height, (*uv)[1], 1e-4);
  const double zn = (m[10] * 0.5 + m[14]) / 0.5, zf = (m[10] * 10 + m[14]) / 10;
  EXPECT_NEAR(zn, -1, 1e-5);
  EXPECT_NEAR(zf, 1, 1e-5);
}

TEST(Render, FlatTriangleMatchesRasterizerCoverageAndColour) {
  SKIP_WITHOUT_OSMESA();
  Mesh m;
  m.vertices = {{0.05f, 0.1f, 0}, {0.93f, 0.27f, 0}, {0.31f, 0.88f, 0}};
  m.triangles = {{0, 1, 2}};
  const Camera cam = DownCamera(2.2, 300, 160, 120, 71.3, 64.9);  // off-centre principal point
  RenderScene s;
  s.mesh = &m;
  s.vertex_colors = {{200, 50, 25}, {200, 50, 25}, {200, 50, 25}};
  RenderOptions o;
  o.background = {0, 0, 0, 255};
  const RenderResult r = RenderView(s, cam, o);
  ASSERT_EQ(r.image.width, 160);
  ASSERT_EQ(r.image.height, 120);
  Rasterizer ras(m, RasterOptions{CullMode::kNone, 1e-3, {}});
  ItemBuffer buf;
  ras.Render(cam, buf);
  size_t agree = 0, inside = 0, exact = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const uint8_t* px = r.image.At(x, y);
      const bool drawn = px[0] != 0;
      const bool covered = buf.items[static_cast<size_t>(y) * static_cast<size_t>(cam.width) +
                                     static_cast<size_t>(x)] != ItemBuffer::kEmpty;
      agree += drawn == covered;
      if (drawn && covered) {
        ++inside;
        exact += px[0] == 200 && px[1] == 50 && px[2] == 25 && px[3] == 255;
      }
    }
  }
  const double share = static_cast<double>(agree) / static_cast<double>(r.image.NumPixels());
  RecordProperty("pixel_agreement", std::to_string(share));
  std::printf("pixel agreement with the rasterizer: %.4f (%zu pixels inside)\n", share, inside);
  EXPECT_GE(share, 0.99);
  EXPECT_GT(inside, 1000u);
  EXPECT_EQ(exact, inside);
}

TEST(Render, GreyPerTriangleIsExactAndNaNIsUnseen) {
  SKIP_WITHOUT_OSMESA();
  const Mesh m = Quad();
  RenderScene s;
  s.mesh = &m;
  s.triangle_grey = {0.5, std::nan("")};
  RenderOptions o;
  // The quad spans pixels 32..96: u = 64·(X − ½) + 64, v = 64·(½ − Y) + 64.
  const RenderResult r = RenderView(s, DownCamera(4, 256, 128, 128, 64, 64), o);
  const uint8_t* a = r.image.At(80, 80);  // X ≈ 0.75, Y ≈ 0.25: triangle 0 (Y < X)
  const uint8_t* b = r.image.At(45, 45);  // X ≈ 0.2, Y ≈ 0.8: triangle 1
  EXPECT_EQ(a[0], 128);
  EXPECT_EQ(a[1], 128);
  EXPECT_EQ(b[0], o.unseen_color[0]);
  EXPECT_EQ(b[2], o.unseen_color[2]);
  EXPECT_EQ(r.image.At(2, 2)[0], 255);  // background outside the quad (white)
}

Image8 Checker(int side, int cells) {
  Image8 img{side, side, 3,
             std::vector<uint8_t>(static_cast<size_t>(side) * static_cast<size_t>(side) * 3)};
  const int cell = side / cells;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      uint8_t* p = img.At(x, y);
      const bool white = ((x / cell) + (y / cell)) % 2 == 0;
      p[0] = p[1] = p[2] = white ? 255 : 0;
      if (x / cell == 0 && y / cell == 0) p[0] = 255, p[1] = 0, p[2] = 0;  // top-left cell red
    }
  }
  return img;
}

RenderScene TexturedQuad(const Mesh& m, const Image8* tex) {
  RenderScene s;
  s.mesh = &m;
  s.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  s.triangle_uvs = {{0, 1, 2}, {0, 2, 3}};
  s.triangle_material = {0, 0};
  s.material_colors = {{255, 255, 255}};
  s.material_textures = {tex};
  return s;
}

TEST(Render, CheckerTextureIsSampledUprightAtOneTexelPerPixel) {
  SKIP_WITHOUT_OSMESA();
  const Mesh m = Quad();
  const Image8 tex = Checker(256, 8);
  // The quad fills the 256×256 image exactly: u = 512·(X − ½)/2 + 128.
  const RenderResult r = RenderView(TexturedQuad(m, &tex), DownCamera(2, 512, 256, 256, 128, 128));
  int wrong = 0;
  for (int cy = 0; cy < 8; ++cy) {
    for (int cx = 0; cx < 8; ++cx) {
      const uint8_t* p = r.image.At(cx * 32 + 16, cy * 32 + 16);
      const uint8_t* t = tex.At(cx * 32 + 16, cy * 32 + 16);
      wrong += std::abs(p[0] - t[0]) > 2 || std::abs(p[1] - t[1]) > 2 || std::abs(p[2] - t[2]) > 2;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(r.image.At(5, 5)[0], 255);  // the red cell at the image's top-left
  EXPECT_EQ(r.image.At(5, 5)[1], 0);
  EXPECT_TRUE(r.notes.empty());
}

TEST(Render, LargeTextureRendersWithoutError) {
  SKIP_WITHOUT_OSMESA();
  const Mesh m = Quad();
  Image8 tex{8192, 8192, 3, std::vector<uint8_t>(size_t{8192} * 8192 * 3)};
  for (size_t k = 0; k < tex.pixels.size(); k += 3)
    tex.pixels[k] = 10, tex.pixels[k + 1] = 120, tex.pixels[k + 2] = 240;
  const RenderResult r = RenderView(TexturedQuad(m, &tex), DownCamera(2, 512, 256, 256, 128, 128));
  EXPECT_GE(r.max_texture_size, 8192) << r.gl_renderer;
  const uint8_t* p = r.image.At(128, 128);
  EXPECT_EQ(p[0], 10);
  EXPECT_EQ(p[1], 120);
  EXPECT_EQ(p[2], 240);
}

TEST(Render, TextureAboveTheLimitIsDownsampledWithANote) {
  SKIP_WITHOUT_OSMESA();
  const Mesh m = Quad();
  const Image8 tex = Checker(2048, 8);
  RenderOptions o;
  o.max_texture_side = 512;
  const RenderResult r =
      RenderView(TexturedQuad(m, &tex), DownCamera(2, 512, 256, 256, 128, 128), o);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("512x512"), std::string::npos) << r.notes[0];
  EXPECT_EQ(r.image.At(5, 5)[0], 255);
  EXPECT_LE(r.image.At(5, 5)[1], 2);
  EXPECT_LE(r.image.At(48, 16)[1], 2);    // cell (1, 0) is black
  EXPECT_GE(r.image.At(80, 16)[1], 253);  // cell (2, 0) is white
}

TEST(Render, MarkersAreDrawnInTheirColour) {
  SKIP_WITHOUT_OSMESA();
  const Mesh m = Quad();
  RenderScene s;
  s.mesh = &m;
  s.markers = {{{0.5, 0.5, 0.5}, 0.05, {0, 200, 0}}};
  const RenderResult r = RenderView(s, DownCamera(2, 256, 128, 128, 64, 64));
  const uint8_t* p = r.image.At(64, 64);
  EXPECT_EQ(p[0], 0);
  EXPECT_EQ(p[1], 200);
  EXPECT_EQ(r.image.At(64, 100)[0], 200);  // the quad around it, default grey
}

TEST(Render, BadInputsAreInputErrors) {
  const Mesh m = Quad();
  RenderScene s;
  s.mesh = &m;
  s.triangle_grey = {0.5};  // two triangles
  EXPECT_THROW(RenderView(s, DownCamera(2, 256, 64, 64, 32, 32)), InputError);
  s.triangle_grey.clear();
  EXPECT_THROW(RenderView(s, DownCamera(2, 256, 0, 64, 32, 32)), InputError);
  RenderOptions o;
  o.near_m = 2, o.far_m = 1;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace terrainfo
