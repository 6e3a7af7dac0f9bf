# The visibility engines besides the built-in rasterizer (docs/engines.md): Embree 3 ray casting
# and the OSMesa item buffer, and the choice among all three (engine_select.h).
find_package(embree 3 REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(terrainfo_engines embree_engine.cpp osmesa_engine.cpp engine_select.cpp)
target_include_directories(terrainfo_engines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_engines
  PUBLIC terrainfo_channel terrainfo_core
  PRIVATE terrainfo_gl embree PkgConfig::OSMESA terrainfo_warnings)
