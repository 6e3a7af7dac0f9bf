# terrainfo_tiles: OGC 3D Tiles 1.1 tilesets with levels of detail (docs/tiles.md): the hierarchy,
# meshoptimizer simplification, the glTF tile writer, the placement on the WGS84 ellipsoid and the
# structure checker. The viewer page and its vendored libraries live in web/ and are staged into
# share/terrainfo/tiles-web (beside the report's web/), from where `terrainfo tiles` copies them.
include(GNUInstallDirs)
find_library(TERRAINFO_MESHOPTIMIZER meshoptimizer REQUIRED)  # Debian libmeshoptimizer-dev
add_library(terrainfo_tiles tileset.cpp tileset_check.cpp placement.cpp)
target_include_directories(terrainfo_tiles PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(terrainfo_tiles PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(terrainfo_tiles PUBLIC terrainfo_core
  PRIVATE terrainfo_terrain terrainfo_texture ${TERRAINFO_MESHOPTIMIZER} ${GeographicLib_LIBRARIES}
    nlohmann_json::nlohmann_json terrainfo_warnings)

# The viewer's files, staged into the build tree's share/terrainfo/tiles-web and installed there.
file(GLOB_RECURSE TERRAINFO_TILES_WEB_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/web
  CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/vendor/*)
set(_staged)
foreach(f ${TERRAINFO_TILES_WEB_FILES})
  set(_to ${PROJECT_BINARY_DIR}/share/terrainfo/tiles-web/${f})
  add_custom_command(OUTPUT ${_to} COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/${f} ${_to}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/${f} VERBATIM)
  list(APPEND _staged ${_to})
  get_filename_component(_dir ${f} DIRECTORY)
  install(FILES web/${f} DESTINATION ${CMAKE_INSTALL_DATADIR}/terrainfo/tiles-web/${_dir})
endforeach()
add_custom_target(terrainfo_tiles_web DEPENDS ${_staged})
add_dependencies(terrainfo_tiles terrainfo_tiles_web)
