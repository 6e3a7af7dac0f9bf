add_library(terrainfo_terrain
  dem.cpp
  export.cpp
  cog.cpp
  gis_sidecars.cpp
  export_ply.cpp
  export_vtp.cpp
  crs_transform.cpp
  mesh_import.cpp
  mesh_import_obj.cpp
  mesh_import_ply.cpp
  mesh_import_vtp.cpp
  mesh_orient.cpp
  export_obj.cpp
  export_gltf.cpp
  orthophoto.cpp)
target_include_directories(terrainfo_terrain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_terrain
  PUBLIC terrainfo_core
  PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES} VTK::IOXML VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc
  CGAL::CGAL nlohmann_json::nlohmann_json terrainfo_warnings)
target_include_directories(terrainfo_terrain PRIVATE ${GeographicLib_INCLUDE_DIRS})
# GCC 12 at -O2 reports a null dereference inside the std::vector<bool> that CGAL's
# orient_polygon_soup fills (a false positive in inlined library code); silence it for this one
# translation unit only.
set_source_files_properties(mesh_orient.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
