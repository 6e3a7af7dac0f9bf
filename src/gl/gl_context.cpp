// OpenGL through OSMesa, shared by the renderer and the OSMesa engine (gl_context.h).
#define GL_GLEXT_PROTOTYPES 1
#include "src/gl/gl_context.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <malloc.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "src/core/error.h"

namespace terrainfo {

namespace {

GLuint CompileShader(GLenum kind, const char* src, const std::string& who) {
  const GLuint sh = glCreateShader(kind);
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(sh, sizeof log, nullptr, log);
    glDeleteShader(sh);
    throw Error(who + ": shader compilation failed: " + log);
  }
  return sh;
}

}  // namespace

OSMesaContext CreateCoreContext(int major, int minor, int depth_bits) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         depth_bits,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         major,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         minor,
                         0};
  return OSMesaCreateContextAttribs(attribs, nullptr);
}

OSMesaContext CreateCompatContext(int depth_bits) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         depth_bits,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  return OSMesaCreateContextAttribs(attribs, nullptr);
}

unsigned LinkGlProgram(const char* vertex_source, const char* fragment_source,
                       const std::string& who) {
  const GLuint p = glCreateProgram();
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex_source, who);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment_source, who);
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw Error(who + ": shader program failed to link");
  return p;
}

void TuneMallocForLlvmpipe() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("TERRAINFO_NO_MALLOPT") != nullptr) return;
    // llvmpipe allocates and frees its per-frame and texture buffers (tens of MiB) repeatedly:
    // above glibc's default thresholds each one is a fresh mmap that page-faults on first touch
    // and is unmapped again. Keep them in the heap (32 MiB is glibc's largest mmap threshold)
    // and do not trim the heap after each frame.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  });
}

}  // namespace terrainfo
