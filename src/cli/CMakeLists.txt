add_executable(terrainfo main.cpp)
target_link_libraries(terrainfo PRIVATE terrainfo_core terrainfo_terrain terrainfo_viewsets
  terrainfo_channel terrainfo_texture CLI11::CLI11 nlohmann_json::nlohmann_json terrainfo_warnings)
target_compile_definitions(terrainfo PRIVATE TERRAINFO_VERSION="${PROJECT_VERSION}"
  TERRAINFO_SAMPLES_DIR="${TERRAINFO_SAMPLES_DIR}")
