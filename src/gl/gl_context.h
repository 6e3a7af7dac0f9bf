#pragma once
// OpenGL through OSMesa (Mesa's software renderer, llvmpipe), as the offscreen renderer
// (src/render) and the OSMesa visibility engine (src/engines) both use it: creating a context,
// linking a shader program, and the malloc tuning llvmpipe needs (docs/render.md).
#include <GL/osmesa.h>

#include <string>

namespace terrainfo {

// A core-profile OSMesa context of OpenGL major.minor or later, RGBA, with `depth_bits` of depth
// and no stencil or accumulation buffer; nullptr when Mesa cannot make one.
OSMesaContext CreateCoreContext(int major, int minor, int depth_bits);

// A compatibility-profile RGBA OSMesa context with `depth_bits` of depth (OSMesa's defaults for
// the rest); nullptr when Mesa cannot make one.
OSMesaContext CreateCompatContext(int depth_bits);

// In the current GL context: compiles a vertex and a fragment shader (GLSL) and links them into a
// program; throws Error "<who>: shader compilation failed: <log>" or "... failed to link".
unsigned LinkGlProgram(const char* vertex_source, const char* fragment_source,
                       const std::string& who);

// Sets the glibc malloc thresholds that keep llvmpipe's large per-frame allocations out of mmap
// (docs/render.md). Idempotent; only when TERRAINFO_NO_MALLOPT is unset. Call it before the first
// context of the process renders.
void TuneMallocForLlvmpipe();

}  // namespace terrainfo
