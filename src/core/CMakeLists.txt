add_library(terrainfo_core
  error.cpp
  install_paths.cpp
  memory_budget.cpp
  camera.cpp
  mesh.cpp
  output_dir.cpp
  progress.cpp
  stop.cpp
  rotation.cpp
  stats.cpp
  text.cpp)
target_include_directories(terrainfo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_core PUBLIC Threads::Threads PRIVATE terrainfo_warnings)
