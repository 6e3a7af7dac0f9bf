# Offscreen renders (OSMesa only: never libGL or VTK's rendering modules in this process; docs/render.md).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(terrainfo_render renderer.cpp scene_style.cpp)
target_include_directories(terrainfo_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_render
  PUBLIC terrainfo_core
  PRIVATE terrainfo_texture terrainfo_gl
  PRIVATE PkgConfig::OSMESA PkgConfig::OIIO terrainfo_warnings)
