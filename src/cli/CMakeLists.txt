add_executable(terrainfo main.cpp field_flags.cpp results.cpp input_options.cpp cmd_channel.cpp cmd_converge.cpp cmd_demo.cpp cmd_views.cpp
  view_options.cpp cmd_bestviews.cpp cmd_enhance.cpp
  cmd_report.cpp
  cmd_render.cpp
  cmd_tiles.cpp)
target_include_directories(terrainfo PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(terrainfo PRIVATE terrainfo_app terrainfo_core terrainfo_terrain terrainfo_viewsets
  terrainfo_channel terrainfo_engines terrainfo_select terrainfo_texture terrainfo_report terrainfo_render CLI11::CLI11 nlohmann_json::nlohmann_json terrainfo_warnings)
target_compile_definitions(terrainfo PRIVATE TERRAINFO_VERSION="${PROJECT_VERSION}")
# The build tree has the installed layout (docs/install.md): build/bin/terrainfo beside
# build/share/terrainfo, which the binary finds relative to itself.
set_target_properties(terrainfo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# terrainfo --version names the git revision: terrainfo_build_info.h, rewritten when HEAD changes.
add_custom_target(terrainfo_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/terrainfo_build_info.h
    -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/terrainfo_build_info.h
  COMMENT "git revision for terrainfo --version")
add_dependencies(terrainfo terrainfo_build_info terrainfo_share)
if(TERRAINFO_MPI)
  target_link_libraries(terrainfo PRIVATE terrainfo_mpi)  # defines TERRAINFO_WITH_MPI (docs/mpi.md)
endif()
