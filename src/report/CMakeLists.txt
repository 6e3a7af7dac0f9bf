# terrainfo_report: what `terrainfo report` writes besides its HTML (docs/report.md): decimation for
# the viewer and the embedded data files. The web side (viewer, vendored libraries) lives in web/ and
# is staged and installed into share/terrainfo/web (cmake/install.cmake).
add_library(terrainfo_report base_colours.cpp decimate.cpp report_files.cpp)
target_include_directories(terrainfo_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_report PUBLIC terrainfo_core PRIVATE terrainfo_warnings)
