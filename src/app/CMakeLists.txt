# The application layer (docs/architecture.md): one job per subcommand, options struct in, result
# out, callable without the command line (tests/app call it in-process).
add_library(terrainfo_app
  job.cpp
  input.cpp
  outputs.cpp
  view_loading.cpp
  keep_channel.cpp
  channel_job.cpp
  demo.cpp
  channel_folder.cpp
  enhance.cpp
  enhance_source.cpp
  enhance_write.cpp
  report.cpp
  report_inputs.cpp
  report_viewer.cpp
  converge.cpp
  converge_outputs.cpp
  converge_sample.cpp
  render.cpp
  render_scene.cpp
  views.cpp
  bestviews.cpp
  tiles.cpp)
target_include_directories(terrainfo_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(terrainfo_app PUBLIC TERRAINFO_VERSION="${PROJECT_VERSION}")
target_link_libraries(terrainfo_app
  PUBLIC terrainfo_core terrainfo_terrain terrainfo_viewsets terrainfo_channel terrainfo_engines
    terrainfo_select terrainfo_texture terrainfo_report terrainfo_render terrainfo_tiles
    nlohmann_json::nlohmann_json
  PRIVATE terrainfo_warnings)
# Local or distributed, chosen once (app/channel_job.h ThisProcessChannelRunner): the MPI build
# compiles the MPI distribution, every other build the one that computes in this process.
if(TERRAINFO_MPI)
  target_sources(terrainfo_app PRIVATE distribution_mpi.cpp bestviews_mpi.cpp)
  target_link_libraries(terrainfo_app PUBLIC terrainfo_mpi)
else()
  target_sources(terrainfo_app PRIVATE distribution_none.cpp bestviews_none.cpp)
endif()
