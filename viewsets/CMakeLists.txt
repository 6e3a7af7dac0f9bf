add_library(terrainfo_viewsets
  viewsets.cpp
  bounding_sphere.cpp)
target_include_directories(terrainfo_viewsets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_viewsets
  PUBLIC terrainfo_core
  PRIVATE CGAL::CGAL terrainfo_warnings)
