add_executable(terrainfo main.cpp cmd_channel.cpp cmd_converge.cpp cmd_demo.cpp cmd_views.cpp input.cpp outputs.cpp
  cmd_bestviews.cpp keep_channel.cpp cmd_enhance.cpp
  cmd_report.cpp
  cmd_render.cpp)
target_include_directories(terrainfo PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(terrainfo PRIVATE terrainfo_core terrainfo_terrain terrainfo_viewsets
  terrainfo_channel terrainfo_engines terrainfo_select terrainfo_texture terrainfo_report terrainfo_render CLI11::CLI11 nlohmann_json::nlohmann_json terrainfo_warnings)
target_compile_definitions(terrainfo PRIVATE TERRAINFO_VERSION="${PROJECT_VERSION}"
  TERRAINFO_SAMPLES_DIR="${TERRAINFO_SAMPLES_DIR}")
if(TERRAINFO_MPI)
  target_sources(terrainfo PRIVATE mpi_jobs.cpp)
  target_link_libraries(terrainfo PRIVATE terrainfo_mpi)  # defines TERRAINFO_WITH_MPI (docs/mpi.md)
endif()
