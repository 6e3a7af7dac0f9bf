add_library(terrainfo_terrain
  dem.cpp
  export.cpp
  export_vtp.cpp)
target_include_directories(terrainfo_terrain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_terrain
  PUBLIC terrainfo_core
  PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES} VTK::IOXML VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc
  terrainfo_warnings)
target_include_directories(terrainfo_terrain PRIVATE ${GeographicLib_INCLUDE_DIRS})
