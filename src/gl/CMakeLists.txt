# OpenGL through OSMesa, shared by the offscreen renderer (src/render) and the OSMesa engine
# (src/engines): contexts, shader programs, llvmpipe's malloc tuning. OSMesa only, never libGL
# (docs/render.md).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(terrainfo_gl gl_context.cpp)
target_include_directories(terrainfo_gl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_gl
  PUBLIC PkgConfig::OSMESA
  PRIVATE terrainfo_core terrainfo_warnings)
