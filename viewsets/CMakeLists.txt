find_package(EXPAT REQUIRED)

add_library(terrainfo_viewsets
  viewsets.cpp
  bounding_sphere.cpp
  orientation.cpp
  pose_text.cpp
  pose_csv.cpp
  pose_colmap.cpp
  pose_opensfm.cpp
  pose_metashape.cpp
  pose_bundler.cpp
  pose_anchor.cpp
  pose_io.cpp
  xml_dom.cpp
  georef.cpp
  raycast.cpp
  load_views.cpp
  footprints.cpp)
target_include_directories(terrainfo_viewsets PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(terrainfo_viewsets PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(terrainfo_viewsets
  PUBLIC terrainfo_core nlohmann_json::nlohmann_json  # footprints.h
  PRIVATE CGAL::CGAL EXPAT::EXPAT GDAL::GDAL ${GeographicLib_LIBRARIES} terrainfo_warnings)  # GDAL: footprints.cpp (OGR)
# GCC 12 at -O2 flags CGAL's Min_sphere_of_spheres_d support set as maybe-uninitialized (a false
# positive inside CGAL's inlined code); silence it for this one translation unit only.
set_source_files_properties(bounding_sphere.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
