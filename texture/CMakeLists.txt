add_library(terrainfo_texture
  shading.cpp
  svg_plot.cpp
  png_plot.cpp
  blend.cpp
  atlas_bake.cpp
  image_io.cpp
  obscurance.cpp
  hillshade.cpp
  grey_field.cpp
  bake_plan.cpp
  field_agreement.cpp)
target_include_directories(terrainfo_texture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_texture
  PUBLIC terrainfo_core Threads::Threads
  PRIVATE PkgConfig::OIIO terrainfo_warnings)
