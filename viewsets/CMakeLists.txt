add_library(terrainfo_viewsets
  viewsets.cpp
  bounding_sphere.cpp)
target_include_directories(terrainfo_viewsets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_viewsets
  PUBLIC terrainfo_core
  PRIVATE CGAL::CGAL terrainfo_warnings)
# GCC 12 at -O2 flags CGAL's Min_sphere_of_spheres_d support set as maybe-uninitialized (a false
# positive inside CGAL's inlined code); silence it for this one translation unit only.
set_source_files_properties(bounding_sphere.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
