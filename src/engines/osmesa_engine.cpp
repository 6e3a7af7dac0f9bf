#include "src/engines/osmesa_engine.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>
#include <string>
#include <vector>

#include "src/core/error.h"
#include "src/gl/gl_context.h"

namespace terrainfo {

namespace {

const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 p_world;
uniform mat4 clip_from_world;
void main() { gl_Position = clip_from_world * vec4(p_world, 1.0); }
)";

const char* kFragmentShader = R"(#version 450 core
layout(location = 0) out uint item;
void main() { item = uint(gl_PrimitiveID); }
)";

// A core 4.5 context. Views draw into a framebuffer of their own (an R32UI colour and a depth
// render buffer), so the context's own 1×1 buffer needs no depth.
OSMesaContext CoreContext() { return CreateCoreContext(4, 5, 0); }

// clip = P · [R | −R·c] · p_world, column-major, with P mapping pixel coordinates (u, v) of
// Camera::Project to window coordinates (no flip: glReadPixels' first row is the image's top) and
// z_clip = near, w_clip = z_camera: depth near/z ∈ (0, 1], clipped where z < near.
std::array<float, 16> ClipFromWorld(const Camera& c, double near_m) {
  const auto& r = c.cam_from_world;
  const double t[3] = {-(r[0] * c.center.x + r[1] * c.center.y + r[2] * c.center.z),
                       -(r[3] * c.center.x + r[4] * c.center.y + r[5] * c.center.z),
                       -(r[6] * c.center.x + r[7] * c.center.y + r[8] * c.center.z)};
  double view[4][4] = {
      {r[0], r[1], r[2], t[0]}, {r[3], r[4], r[5], t[1]}, {r[6], r[7], r[8], t[2]}, {0, 0, 0, 1}};
  const double proj[4][4] = {{2 * c.fx / c.width, 0, 2 * c.cx / c.width - 1, 0},
                             {0, 2 * c.fy / c.height, 2 * c.cy / c.height - 1, 0},
                             {0, 0, 0, near_m},
                             {0, 0, 1, 0}};
  std::array<float, 16> m{};
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += proj[row][k] * view[k][col];
      m[static_cast<size_t>(col * 4 + row)] = static_cast<float>(s);
    }
  }
  return m;
}

class OsmesaSource : public ItemSource {
 public:
  OsmesaSource(const Mesh& mesh, const RasterOptions& options) : mesh_(mesh), options_(options) {}
  ~OsmesaSource() override {
    if (ctx_ == nullptr) return;
    OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, 1, 1);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(2, rb_);
    glDeleteBuffers(2, buffers_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
    OSMesaDestroyContext(ctx_);
  }

  void RenderItems(const Camera& cam, ItemBuffer& buf) override {
    if (ctx_ == nullptr) Init();
    if (!OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw Error("osmesa engine: OSMesaMakeCurrent failed");
    }
    if (cam.width != width_ || cam.height != height_) Resize(cam.width, cam.height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, cam.width, cam.height);
    const GLuint empty[4] = {ItemBuffer::kEmpty, 0, 0, 0};
    const GLfloat far_depth = 0.0f;
    glClearBufferuiv(GL_COLOR, 0, empty);
    glClearBufferfv(GL_DEPTH, 0, &far_depth);
    const auto m = ClipFromWorld(cam, options_.near_m);
    glUniformMatrix4fv(clip_from_world_, 1, GL_FALSE, m.data());
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * mesh_.triangles.size()), GL_UNSIGNED_INT,
                   nullptr);
    buf.width = cam.width;
    buf.height = cam.height;
    buf.items.resize(static_cast<size_t>(cam.width) * cam.height);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, cam.width, cam.height, GL_RED_INTEGER, GL_UNSIGNED_INT, buf.items.data());
    if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
      throw Error("osmesa engine: OpenGL error " + std::to_string(err) + " drawing a " +
                  std::to_string(cam.width) + "x" + std::to_string(cam.height) + " view");
    }
  }

 private:
  void Init() {
    TuneMallocForLlvmpipe();
    ctx_ = CoreContext();
    if (ctx_ == nullptr) throw Error("osmesa engine: OSMesa could not create a core 4.5 context");
    if (!OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw Error("osmesa engine: OSMesaMakeCurrent failed");
    }
    program_ = LinkGlProgram(kVertexShader, kFragmentShader, "osmesa engine");
    glUseProgram(program_);
    clip_from_world_ = glGetUniformLocation(program_, "clip_from_world");
    glGenVertexArrays(1, &vao_);
    glBindVertexArray(vao_);
    glGenBuffers(2, buffers_);
    glBindBuffer(GL_ARRAY_BUFFER, buffers_[0]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh_.vertices.size() * sizeof(Vec3f)),
                 mesh_.vertices.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[1]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh_.triangles.size() * 3 * sizeof(uint32_t)),
                 mesh_.triangles.data(), GL_STATIC_DRAW);
    // GL 4.5, not among libOSMesa's exported symbols: looked up.
    using ClipControl = void (*)(GLenum, GLenum);
    const auto clip_control = reinterpret_cast<ClipControl>(OSMesaGetProcAddress("glClipControl"));
    if (clip_control == nullptr) throw Error("osmesa engine: glClipControl is not available");
    clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    if (options_.cull == CullMode::kBack) {
      // Window y is the image's v (down), which mirrors the triangles: the mesh's counter-clockwise
      // front faces arrive clockwise.
      glEnable(GL_CULL_FACE);
      glFrontFace(GL_CW);
      glCullFace(GL_BACK);
    } else {
      glDisable(GL_CULL_FACE);
    }
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(2, rb_);
    if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
      throw Error("osmesa engine: OpenGL error " + std::to_string(err) + " uploading the mesh");
    }
  }

  void Resize(int w, int h) {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (w > max_size || h > max_size) {
      throw InputError("osmesa engine: a " + std::to_string(w) + "x" + std::to_string(h) +
                       " view exceeds the largest render buffer, " + std::to_string(max_size) +
                       " a side");
    }
    glBindRenderbuffer(GL_RENDERBUFFER, rb_[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, rb_[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("osmesa engine: the R32UI + depth framebuffer is incomplete");
    }
    width_ = w, height_ = h;
  }

  const Mesh& mesh_;
  RasterOptions options_;
  OSMesaContext ctx_ = nullptr;
  std::array<uint8_t, 4> dummy_{};  // the context's own 1×1 buffer; views draw into fbo_
  GLuint program_ = 0, vao_ = 0, buffers_[2] = {0, 0}, fbo_ = 0, rb_[2] = {0, 0};
  GLint clip_from_world_ = -1;
  int width_ = 0, height_ = 0;
};

}  // namespace

std::optional<std::string> OsmesaEngineUnavailable() {
  OSMesaContext ctx = CoreContext();
  if (ctx == nullptr) return std::string("OSMesa could not create a core 4.5 context");
  OSMesaDestroyContext(ctx);
  return std::nullopt;
}

OsmesaEngine::OsmesaEngine(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options) {
  options_.Check();
  if (const auto why = OsmesaEngineUnavailable()) throw Error("osmesa engine: " + *why);
}

std::unique_ptr<EngineWorker> OsmesaEngine::NewWorker() const {
  return NewItemWorker(mesh_, options_, std::make_unique<OsmesaSource>(mesh_, options_));
}

}  // namespace terrainfo
