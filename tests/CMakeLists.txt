find_package(GTest REQUIRED)

configure_file(test_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/test_config.h @ONLY)

# terrainfo_test(NAME source... LIBS lib...): one GoogleTest executable registered with CTest.
function(terrainfo_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main terrainfo_warnings)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "TERRAINFO_CLI=$<TARGET_FILE:terrainfo>")
endfunction()

add_library(terrainfo_testutil STATIC test_util.cpp)
target_include_directories(terrainfo_testutil PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terrainfo_testutil PUBLIC terrainfo_core GTest::gtest PRIVATE GDAL::GDAL terrainfo_warnings)

terrainfo_test(core_test core/mesh_test.cpp core/camera_test.cpp core/text_test.cpp core/output_dir_test.cpp core/tasks_test.cpp
  core/stats_test.cpp
  LIBS terrainfo_core terrainfo_testutil)
terrainfo_test(terrain_test terrain/dem_test.cpp terrain/export_test.cpp terrain/export_vtp_test.cpp
  terrain/mesh_import_test.cpp
  LIBS terrainfo_terrain terrainfo_testutil GDAL::GDAL VTK::IOXML VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc)
terrainfo_test(viewsets_test viewsets/viewsets_test.cpp viewsets/poses_test.cpp
  viewsets/load_views_test.cpp
  LIBS terrainfo_viewsets terrainfo_testutil)
terrainfo_test(texture_test texture/shading_test.cpp texture/svg_plot_test.cpp
  LIBS terrainfo_texture terrainfo_testutil PkgConfig::OIIO)
terrainfo_test(channel_test channel/rasterizer_test.cpp channel/measures_test.cpp channel/channel_test.cpp
  channel/sparse_store_test.cpp channel/area_modes_test.cpp channel/area_code_test.cpp
  LIBS terrainfo_channel terrainfo_viewsets terrainfo_terrain terrainfo_testutil)
terrainfo_test(engines_test engines/engines_test.cpp
  LIBS terrainfo_engines terrainfo_channel terrainfo_viewsets terrainfo_testutil nlohmann_json::nlohmann_json)
add_dependencies(engines_test terrainfo)
terrainfo_test(cli_test cli/cli_test.cpp cli/cli_errors_test.cpp cli/converge_test.cpp cli/views_cli_test.cpp cli/mesh_cli_test.cpp cli/bestviews_cli_test.cpp
  cli/colmap_real_test.cpp
  LIBS terrainfo_core terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json PkgConfig::OIIO)
add_dependencies(cli_test terrainfo)
target_compile_definitions(cli_test PRIVATE TERRAINFO_CMAKE_COMMAND="${CMAKE_COMMAND}")  # cmake -E tar
terrainfo_test(select_test select/best_views_test.cpp select/merged_views_test.cpp
  select/channel_file_test.cpp
  LIBS terrainfo_select terrainfo_channel terrainfo_testutil)
terrainfo_test(enhance_test texture/enhance_texture_test.cpp terrain/export_textured_test.cpp
  terrain/orthophoto_test.cpp
  LIBS terrainfo_texture terrainfo_terrain terrainfo_viewsets terrainfo_testutil GDAL::GDAL PkgConfig::OIIO
  nlohmann_json::nlohmann_json)
terrainfo_test(enhance_cli_test cli/enhance_cli_test.cpp
  LIBS terrainfo_core terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json PkgConfig::OIIO)
add_dependencies(enhance_cli_test terrainfo)
target_compile_definitions(enhance_cli_test PRIVATE TERRAINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# terrainfo report (docs/report.md): decimation and embedded data, the command end to end, and the
# report of the sample in headless Chromium (skipped, exit 77, without Chromium or playwright-core).
terrainfo_test(report_test report/decimate_test.cpp report/report_files_test.cpp report/base_colours_test.cpp
  LIBS terrainfo_report terrainfo_testutil)
terrainfo_test(report_cli_test report/report_cli_test.cpp
  LIBS terrainfo_report terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json)
add_dependencies(report_cli_test terrainfo)
find_program(TERRAINFO_NODE node)
if(TERRAINFO_NODE AND NOT TERRAINFO_SANITIZE)  # the page, not our C++, is under test here
  add_test(NAME report_sample_setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/make_sample_report.sh
    $<TARGET_FILE:terrainfo> ${TERRAINFO_SAMPLES_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_sample)
  set_tests_properties(report_sample_setup PROPERTIES FIXTURES_SETUP report_sample)
  add_test(NAME report_browser COMMAND ${TERRAINFO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.mjs
    ${CMAKE_CURRENT_BINARY_DIR}/report_sample/report ${CMAKE_CURRENT_BINARY_DIR}/report_browser_screenshot.png)
  set_tests_properties(report_browser PROPERTIES FIXTURES_REQUIRED report_sample SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

terrainfo_test(render_test render/render_test.cpp
  LIBS terrainfo_render terrainfo_channel terrainfo_testutil)
terrainfo_test(render_cli_test cli/render_cli_test.cpp
  LIBS terrainfo_core terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json PkgConfig::OIIO)
add_dependencies(render_cli_test terrainfo)

# channel and bestviews across MPI ranks (docs/mpi.md): mpirun -np 1, 2, 3 against the single-process
# run on the sample DEM. A build without MPI reports the test as skipped (exit 77).
if(TERRAINFO_MPI)
  add_test(NAME mpi_equal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_equal_test.sh
    $<TARGET_FILE:terrainfo> ${MPIEXEC_EXECUTABLE} ${TERRAINFO_SAMPLES_DIR}/jacksboro_fault_dem.tif
    ${CMAKE_CURRENT_BINARY_DIR}/mpi_equal)
  set_tests_properties(mpi_equal PROPERTIES TIMEOUT 900)
else()
  add_test(NAME mpi_equal COMMAND sh -c
    "echo 'mpi_equal skipped: this build has no MPI (configure with -DTERRAINFO_MPI=ON, docs/mpi.md)'; exit 77")
  set_tests_properties(mpi_equal PROPERTIES SKIP_RETURN_CODE 77)
endif()

if(TERRAINFO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
