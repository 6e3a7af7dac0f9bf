add_library(terrainfo_texture
  shading.cpp
  svg_plot.cpp)
target_include_directories(terrainfo_texture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_texture
  PUBLIC terrainfo_core
  PRIVATE PkgConfig::OIIO terrainfo_warnings)
