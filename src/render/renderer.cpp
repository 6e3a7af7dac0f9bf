// OSMesa offscreen renderer (renderer.h, docs/render.md). Core profile 3.3 when Mesa offers it,
// else a compatibility context; GLSL 330 either way.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/gl/gl_context.h"
#include "src/render/render_internal.h"
#include "src/render/renderer.h"
#include "texture/image_io.h"

namespace terrainfo {

namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;
constexpr int kMaxImageSide = 16384;  // OSMesa's largest buffer side (OSMESA_MAX_WIDTH/HEIGHT)

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 p_world;
layout(location = 1) in vec2 uv;
layout(location = 2) in vec4 color;
uniform mat4 cam_from_world;
uniform mat4 clip_from_cam;
out vec3 v_p;
out vec2 v_uv;
out vec4 v_color;
void main() {
  vec4 p = cam_from_world * vec4(p_world, 1.0);
  v_p = p.xyz;
  v_uv = uv;
  v_color = color;
  gl_Position = clip_from_cam * p;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_p;
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D tex;
uniform int use_texture;
uniform int headlight;
out vec4 frag;
void main() {
  vec4 c = use_texture != 0 ? texture(tex, v_uv) : v_color;
  if (headlight != 0) {
    vec3 n = normalize(cross(dFdx(v_p), dFdy(v_p)));
    c.rgb *= 0.25 + 0.75 * abs(dot(n, normalize(v_p)));
  }
  frag = vec4(c.rgb, 1.0);
}
)";

struct Corner {
  float p[3];
  float uv[2];
  uint8_t c[4];
};

struct Group {
  GLint first = 0;
  GLsizei count = 0;
  int material = -1;  // textured material, -1: colours only
};

std::array<uint8_t, 4> Rgba(const std::array<uint8_t, 3>& c) { return {c[0], c[1], c[2], 255}; }

uint8_t GreyByte(double g) {
  return static_cast<uint8_t>(std::lround(std::clamp(g, 0.0, 1.0) * 255.0));
}

void CheckScene(const RenderScene& s) {
  if (s.mesh == nullptr) throw InputError("render: no mesh given");
  const size_t nt = s.mesh->NumTriangles(), nv = s.mesh->NumVertices();
  auto check = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("render: " + what + " does not match the mesh");
  };
  check(s.triangle_grey.empty() || s.triangle_grey.size() == nt, "triangle_grey");
  check(s.vertex_grey.empty() || s.vertex_grey.size() == nv, "vertex_grey");
  check(s.triangle_colors.empty() || s.triangle_colors.size() == nt, "triangle_colors");
  check(s.vertex_colors.empty() || s.vertex_colors.size() == nv, "vertex_colors");
  check(s.triangle_uvs.empty() || s.triangle_uvs.size() == nt, "triangle_uvs");
  check(s.triangle_material.empty() || s.triangle_material.size() == nt, "triangle_material");
  check(s.material_textures.empty() || s.material_textures.size() == s.material_colors.size(),
        "material_textures");
}

// The textured material of triangle z, or -1.
int TexturedMaterial(const RenderScene& s, size_t z) {
  if (!s.triangle_grey.empty() || !s.vertex_grey.empty() || !s.triangle_colors.empty()) return -1;
  if (s.triangle_material.empty() || s.triangle_uvs.empty()) return -1;
  const uint32_t m = s.triangle_material[z];
  if (m == kNone || m >= s.material_textures.size() || s.material_textures[m] == nullptr) return -1;
  for (const uint32_t k : s.triangle_uvs[z]) {
    if (k == kNone || k >= s.uvs.size()) return -1;
  }
  return static_cast<int>(m);
}

std::array<uint8_t, 4> CornerColor(const RenderScene& s, const RenderOptions& o, size_t z,
                                   uint32_t v) {
  if (!s.triangle_grey.empty() || !s.vertex_grey.empty()) {
    const double g = s.triangle_grey.empty() ? s.vertex_grey[v] : s.triangle_grey[z];
    if (!std::isfinite(g)) return Rgba(o.unseen_color);
    const uint8_t b = GreyByte(g);
    return {b, b, b, 255};
  }
  if (!s.triangle_colors.empty()) return Rgba(s.triangle_colors[z]);
  if (!s.vertex_colors.empty()) return Rgba(s.vertex_colors[v]);
  if (!s.triangle_material.empty()) {
    const uint32_t m = s.triangle_material[z];
    if (m != kNone && m < s.material_colors.size()) return Rgba(s.material_colors[m]);
  }
  return Rgba(o.default_color);
}

void AppendMarkers(const RenderScene& s, std::vector<Corner>& corners) {
  const std::vector<Vec3d> unit = UnitSphereTriangles(2);
  for (const RenderMarker& m : s.markers) {
    for (const Vec3d& u : unit) {
      const Vec3d p = m.center + u * m.radius_m;
      corners.push_back(
          {{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)},
           {0, 0},
           {m.color[0], m.color[1], m.color[2], 255}});
    }
  }
}

// Corners grouped by textured material (one draw each), then the colour-only triangles and markers.
std::vector<Corner> BuildCorners(const RenderScene& s, const RenderOptions& o,
                                 std::vector<Group>& groups) {
  const Mesh& mesh = *s.mesh;
  const size_t nt = mesh.NumTriangles();
  std::vector<int> mat(nt);
  std::map<int, size_t> counts;
  for (size_t z = 0; z < nt; ++z) ++counts[mat[z] = TexturedMaterial(s, z)];
  std::map<int, size_t> offset;
  size_t at = 0;
  for (const auto& [m, n] : counts) {
    if (m < 0) continue;
    offset[m] = at;
    groups.push_back({static_cast<GLint>(3 * at), static_cast<GLsizei>(3 * n), m});
    at += n;
  }
  offset[-1] = at;
  std::vector<Corner> corners(3 * nt);
  for (size_t z = 0; z < nt; ++z) {
    Corner* c = &corners[3 * offset[mat[z]]++];
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[z][k];
      const Vec3f& p = mesh.vertices[v];
      c[k] = {{p.x, p.y, p.z}, {0, 0}, {}};
      if (mat[z] >= 0) {
        const auto& uv = s.uvs[s.triangle_uvs[z][k]];
        c[k].uv[0] = uv[0], c[k].uv[1] = 1.0f - uv[1];  // image row 0 (top) is t = 0
        c[k].c[0] = c[k].c[1] = c[k].c[2] = c[k].c[3] = 255;
      } else {
        const auto col = CornerColor(s, o, z, v);
        std::copy(col.begin(), col.end(), c[k].c);
      }
    }
  }
  const size_t plain = 3 * (nt - at);
  AppendMarkers(s, corners);
  const size_t rest = plain + (corners.size() - 3 * nt);
  if (rest > 0) groups.push_back({static_cast<GLint>(3 * at), static_cast<GLsizei>(rest), -1});
  return corners;
}

// RGB or RGBA 8-bit pixels, downsampled (OpenImageIO, box-filtered resize) when a side exceeds
// max_side. Grey images are expanded to RGB (8-bit, no float copy).
Image8 UploadableImage(const Image8& in, int max_side, const std::string& what,
                       std::vector<std::string>& notes) {
  Image8 img;
  const Image8* src = &in;
  if (in.channels < 3) {
    img = {in.width, in.height, 3, std::vector<uint8_t>(in.NumPixels() * 3)};
    for (size_t k = 0; k < in.NumPixels(); ++k) {
      std::fill_n(img.pixels.data() + 3 * k, 3, in.pixels[k * static_cast<size_t>(in.channels)]);
    }
    src = &img;
  }
  if (std::max(src->width, src->height) <= max_side) return src == &in ? in : img;
  Image8 out = DownsampleToFit(*src, max_side);
  const int w = out.width, h = out.height;
  notes.push_back(what + " is " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                  ", above the renderer's texture limit of " + std::to_string(max_side) +
                  ": rendered from a " + std::to_string(w) + "x" + std::to_string(h) + " copy");
  return out;
}

GLuint UploadTexture(const Image8& image) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const GLenum format = image.channels == 4 ? GL_RGBA : GL_RGB;
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, format, GL_UNSIGNED_BYTE,
               image.pixels.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return t;
}

// Core profile 3.3 when Mesa offers it, else a compatibility context; 24 bits of depth.
OSMesaContext CreateContext() {
  OSMesaContext ctx = CreateCoreContext(3, 3, 24);
  if (ctx != nullptr) return ctx;
  return CreateCompatContext(24);
}

// Column-major 4x4 matrices for glUniformMatrix4fv.
std::array<float, 16> CamFromWorld(const Camera& cam) {
  const auto& r = cam.cam_from_world;
  const Vec3d t{-(r[0] * cam.center.x + r[1] * cam.center.y + r[2] * cam.center.z),
                -(r[3] * cam.center.x + r[4] * cam.center.y + r[5] * cam.center.z),
                -(r[6] * cam.center.x + r[7] * cam.center.y + r[8] * cam.center.z)};
  std::array<float, 16> m{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      m[static_cast<size_t>(col * 4 + row)] =
          static_cast<float>(r[static_cast<size_t>(row * 3 + col)]);
  }
  m[12] = static_cast<float>(t.x), m[13] = static_cast<float>(t.y), m[14] = static_cast<float>(t.z),
  m[15] = 1;
  return m;
}

}  // namespace

// Clip coordinates from camera coordinates: x_ndc = 2u/W − 1 and y_ndc = 2v/H − 1 with (u, v) the
// pixel coordinates of Camera::Project. Window row j then covers v ∈ [j, j+1) and glReadPixels'
// first row is the image's top row: no flip, and pixel centres fall at (i + ½, j + ½).
std::array<float, 16> ClipFromCamera(const Camera& c, double near_m, double far_m) {
  std::array<float, 16> m{};
  m[0] = static_cast<float>(2 * c.fx / c.width);
  m[8] = static_cast<float>(2 * c.cx / c.width - 1);
  m[5] = static_cast<float>(2 * c.fy / c.height);
  m[9] = static_cast<float>(2 * c.cy / c.height - 1);
  m[10] = static_cast<float>((far_m + near_m) / (far_m - near_m));
  m[14] = static_cast<float>(-2 * far_m * near_m / (far_m - near_m));
  m[11] = 1;
  return m;
}

std::vector<Vec3d> UnitSphereTriangles(int subdivisions) {
  std::vector<Vec3d> tris = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // Octahedron: 8 faces from the first by sign flips.
  std::vector<Vec3d> oct;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      for (int sz = -1; sz <= 1; sz += 2) {
        oct.insert(oct.end(),
                   {Vec3d{1.0 * sx, 0, 0}, Vec3d{0, 1.0 * sy, 0}, Vec3d{0, 0, 1.0 * sz}});
      }
    }
  }
  tris = oct;
  for (int s = 0; s < subdivisions; ++s) {
    std::vector<Vec3d> next;
    for (size_t k = 0; k < tris.size(); k += 3) {
      const Vec3d a = tris[k], b = tris[k + 1], c = tris[k + 2];
      auto mid = [](const Vec3d& p, const Vec3d& q) {
        const Vec3d m = (p + q) * 0.5;
        return m * (1.0 / std::sqrt(m.Dot(m)));
      };
      const Vec3d ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    tris = std::move(next);
  }
  return tris;
}

void RenderOptions::Check() const {
  if (near_m < 0 || far_m < 0 || (near_m > 0 && far_m > 0 && far_m <= near_m)) {
    throw InputError("render: near_m/far_m: expected 0 < near < far (or 0 for automatic)");
  }
  if (max_texture_side < 0) throw InputError("render: max_texture_side: expected >= 0");
}

std::optional<std::string> OffscreenUnavailable() {
  OSMesaContext ctx = CreateContext();
  if (ctx == nullptr)
    return std::string("OSMesa could not create a GL context (core 3.3 or compatibility)");
  std::vector<uint8_t> buf(4 * 4 * 4);
  const bool ok = OSMesaMakeCurrent(ctx, buf.data(), GL_UNSIGNED_BYTE, 4, 4) != 0;
  OSMesaDestroyContext(ctx);
  if (!ok) return std::string("OSMesaMakeCurrent failed");
  return std::nullopt;
}

// Depth range [near, far] of the scene in the camera frame.
std::array<double, 2> DepthRange(const RenderScene& s, const Camera& cam) {
  double zmin = INFINITY, zmax = -INFINITY;
  for (const Vec3f& v : s.mesh->vertices) {
    const double z = cam.ToCamera(v.ToDouble()).z;
    zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  }
  for (const RenderMarker& m : s.markers) {
    const double z = cam.ToCamera(m.center).z;
    zmin = std::min(zmin, z - m.radius_m), zmax = std::max(zmax, z + m.radius_m);
  }
  if (!(zmax > 0)) return {1e-3, 1.0};
  const double far_m = zmax * 1.01;
  const double near_m = zmin > 0 ? std::max(zmin * 0.99, far_m * 1e-6) : far_m * 1e-5;
  return {near_m, far_m};
}

RenderResult RenderView(const RenderScene& scene, const Camera& cam, const RenderOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  o.Check();
  CheckScene(scene);
  if (cam.width <= 0 || cam.height <= 0 || cam.width > kMaxImageSide ||
      cam.height > kMaxImageSide || !(cam.fx > 0) || !(cam.fy > 0)) {
    throw InputError("render: camera '" + cam.name + "': expected an image of 1.." +
                     std::to_string(kMaxImageSide) + " pixels a side and positive focal lengths");
  }
  TuneMallocForLlvmpipe();
  OSMesaContext ctx = CreateContext();
  if (ctx == nullptr)
    throw Error("render: OSMesa could not create a GL context (core 3.3 or compatibility)");
  std::unique_ptr<std::remove_pointer_t<OSMesaContext>, void (*)(OSMesaContext)> guard(
      ctx, OSMesaDestroyContext);
  std::vector<uint8_t> frame(4 * static_cast<size_t>(cam.width) * static_cast<size_t>(cam.height));
  if (!OSMesaMakeCurrent(ctx, frame.data(), GL_UNSIGNED_BYTE, cam.width, cam.height)) {
    throw Error("render: OSMesaMakeCurrent failed for " + std::to_string(cam.width) + "x" +
                std::to_string(cam.height));
  }
  RenderResult res;
  res.gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  res.gl_version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &res.max_texture_size);
  const int max_side = o.max_texture_side > 0 ? std::min(o.max_texture_side, res.max_texture_size)
                                              : res.max_texture_size;

  std::vector<Group> groups;
  const std::vector<Corner> corners = BuildCorners(scene, o, groups);
  GLuint vao = 0, vbo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(corners.size() * sizeof(Corner)),
               corners.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Corner),
                        reinterpret_cast<void*>(offsetof(Corner, p)));
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(Corner),
                        reinterpret_cast<void*>(offsetof(Corner, uv)));
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Corner),
                        reinterpret_cast<void*>(offsetof(Corner, c)));
  for (GLuint a = 0; a < 3; ++a) glEnableVertexAttribArray(a);

  const GLuint prog = LinkGlProgram(kVertexShader, kFragmentShader, "render");
  glUseProgram(prog);
  auto [near_m, far_m] = DepthRange(scene, cam);
  if (o.near_m > 0) near_m = o.near_m;
  if (o.far_m > 0) far_m = o.far_m;
  const auto view = CamFromWorld(cam);
  const auto proj = ClipFromCamera(cam, near_m, far_m);
  glUniformMatrix4fv(glGetUniformLocation(prog, "cam_from_world"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(prog, "clip_from_cam"), 1, GL_FALSE, proj.data());
  glUniform1i(glGetUniformLocation(prog, "headlight"), o.headlight ? 1 : 0);
  glUniform1i(glGetUniformLocation(prog, "tex"), 0);

  glViewport(0, 0, cam.width, cam.height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glClearColor(o.background[0] / 255.0f, o.background[1] / 255.0f, o.background[2] / 255.0f,
               o.background[3] / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const GLint use_tex = glGetUniformLocation(prog, "use_texture");
  for (const Group& g : groups) {
    GLuint tex = 0;
    if (g.material >= 0) {
      const Image8& img = *scene.material_textures[static_cast<size_t>(g.material)];
      tex = UploadTexture(UploadableImage(
          img, max_side, "texture of material " + std::to_string(g.material), res.notes));
    }
    glUniform1i(use_tex, tex != 0 ? 1 : 0);
    glDrawArrays(GL_TRIANGLES, g.first, g.count);
    if (tex != 0) {
      glFinish();
      glDeleteTextures(1, &tex);
    }
  }
  glFinish();
  res.image = {cam.width, cam.height, 4, std::vector<uint8_t>(frame.size())};
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, cam.width, cam.height, GL_RGBA, GL_UNSIGNED_BYTE, res.image.pixels.data());
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    throw Error("render: OpenGL error " + std::to_string(err));
  }
  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteProgram(prog);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace terrainfo
