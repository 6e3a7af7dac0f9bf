find_package(GTest REQUIRED)

configure_file(test_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/test_config.h @ONLY)

# TERRAINFO_REQUIRE_TEST_DEPS (bash setup.sh test): a missing dependency the set-up installs fails
# the test that needs it (TERRAINFO_SKIP_MISSING_DEP in test_util.h, exit 1 in the scripts) instead
# of a skip; in a plain build those tests skip, and say why.
if(TERRAINFO_REQUIRE_TEST_DEPS)
  set(TERRAINFO_TEST_ENV "TERRAINFO_REQUIRE_TEST_DEPS=1")
else()
  set(TERRAINFO_TEST_ENV "TERRAINFO_REQUIRE_TEST_DEPS=0")
endif()

# terrainfo_test(NAME source... LIBS lib...): one GoogleTest executable registered with CTest.
function(terrainfo_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main terrainfo_warnings)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "TERRAINFO_CLI=$<TARGET_FILE:terrainfo>;${TERRAINFO_TEST_ENV}")
endfunction()

add_library(terrainfo_testutil STATIC test_util.cpp)
target_include_directories(terrainfo_testutil PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(terrainfo_testutil PUBLIC terrainfo_core GTest::gtest PRIVATE GDAL::GDAL terrainfo_warnings)

terrainfo_test(core_test core/mesh_test.cpp core/camera_test.cpp core/text_test.cpp core/output_dir_test.cpp core/output_commit_test.cpp core/tasks_test.cpp
  core/stats_test.cpp
  LIBS terrainfo_core terrainfo_testutil)
terrainfo_test(terrain_test terrain/dem_test.cpp terrain/export_test.cpp terrain/export_vtp_test.cpp
  terrain/mesh_import_test.cpp terrain/gis_outputs_test.cpp
  LIBS terrainfo_terrain terrainfo_testutil GDAL::GDAL VTK::IOXML VTK::IOPLY VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc)
find_package(VTK REQUIRED COMPONENTS IOPLY)  # viewsets/footprints_test.cpp reads frusta.ply
terrainfo_test(viewsets_test viewsets/viewsets_test.cpp viewsets/poses_test.cpp
  viewsets/load_views_test.cpp viewsets/footprints_test.cpp viewsets/pose_formats_test.cpp
  LIBS terrainfo_viewsets terrainfo_testutil GDAL::GDAL VTK::IOPLY VTK::CommonCore VTK::CommonDataModel)
target_compile_definitions(viewsets_test PRIVATE TERRAINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # tests/data
target_include_directories(viewsets_test PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(viewsets_test PRIVATE ${GeographicLib_LIBRARIES})  # pose_formats_test
terrainfo_test(texture_test texture/shading_test.cpp texture/svg_plot_test.cpp texture/image_limits_test.cpp
  LIBS terrainfo_texture terrainfo_testutil PkgConfig::OIIO)
terrainfo_test(channel_test channel/rasterizer_test.cpp channel/measures_test.cpp channel/channel_test.cpp
  channel/sparse_store_test.cpp channel/area_modes_test.cpp channel/area_code_test.cpp
  channel/agreement_test.cpp
  LIBS terrainfo_channel terrainfo_viewsets terrainfo_terrain terrainfo_testutil)
terrainfo_test(channel_runner_test channel/ordered_views_test.cpp
  LIBS terrainfo_channel terrainfo_testutil)
terrainfo_test(engines_test engines/engines_test.cpp
  LIBS terrainfo_engines terrainfo_channel terrainfo_viewsets terrainfo_testutil nlohmann_json::nlohmann_json)
add_dependencies(engines_test terrainfo)
terrainfo_test(cli_test cli/cli_test.cpp cli/cli_errors_test.cpp cli/converge_test.cpp cli/views_cli_test.cpp cli/mesh_cli_test.cpp cli/bestviews_cli_test.cpp
  cli/colmap_real_test.cpp cli/output_safety_test.cpp cli/hostile_input_test.cpp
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

# terrainfo report (docs/report.md): decimation and embedded data, the command end to end, the
# vendored libraries, and the report of the sample in headless Chromium.
terrainfo_test(report_test report/decimate_test.cpp report/report_files_test.cpp report/base_colours_test.cpp
  LIBS terrainfo_report terrainfo_testutil)
terrainfo_test(report_cli_test report/report_cli_test.cpp
  LIBS terrainfo_report terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json)
add_dependencies(report_cli_test terrainfo)
add_test(NAME report_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/check_vendor.sh
  ${PROJECT_SOURCE_DIR}/src/report/web)
set_tests_properties(report_vendor PROPERTIES ENVIRONMENT "${TERRAINFO_TEST_ENV}" SKIP_RETURN_CODE 77)
# The browser test needs Node, Chromium and playwright-core (npm ci in src/report/web); setup.sh test
# installs them. It is always registered: without Node it reports why (skip, or a failure under
# TERRAINFO_REQUIRE_TEST_DEPS). The sanitizer build leaves it to the Release build (the page, not our
# C++, is under test) and says so.
find_program(TERRAINFO_NODE node)
if(TERRAINFO_REQUIRE_TEST_DEPS)
  set(_missing_rc 1)
else()
  set(_missing_rc 77)
endif()
if(TERRAINFO_SANITIZE)
  add_test(NAME report_browser COMMAND sh -c
    "echo 'report_browser skipped: the sanitizer build leaves the browser test to the Release build'; exit 77")
elseif(NOT TERRAINFO_NODE)
  add_test(NAME report_browser COMMAND sh -c
    "echo 'report_browser: node not found (apt-get install nodejs npm, or bash setup.sh test)'; exit ${_missing_rc}")
else()
  add_test(NAME report_sample_setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/make_sample_report.sh
    $<TARGET_FILE:terrainfo> ${TERRAINFO_SAMPLES_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_sample)
  set_tests_properties(report_sample_setup PROPERTIES FIXTURES_SETUP report_sample)
  add_test(NAME report_browser COMMAND ${TERRAINFO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report/browser_test.mjs
    ${CMAKE_CURRENT_BINARY_DIR}/report_sample/report ${CMAKE_CURRENT_BINARY_DIR}/report_browser_screenshot.png)
  set_tests_properties(report_browser PROPERTIES FIXTURES_REQUIRED report_sample TIMEOUT 300)
endif()
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${TERRAINFO_TEST_ENV}")
# The Khronos glTF validator (devDependency gltf-validator, npm ci in src/report/web) run by
# enhance_cli_test through tests/cli/validate_glb.js; a missing node or package fails that test
# under TERRAINFO_REQUIRE_TEST_DEPS, else skips it.
set_property(TEST enhance_cli_test APPEND PROPERTY ENVIRONMENT
  "TERRAINFO_GLTF_VALIDATOR=${PROJECT_SOURCE_DIR}/src/report/web"
  "TERRAINFO_NODE=${TERRAINFO_NODE}")

# terrainfo tiles (docs/tiles.md): the builder and its reader, the command end to end (with the
# Khronos validator on its tiles), the viewer's vendored libraries, and the sample tilesets (DEM
# with orthophoto, enhanced survey model, that model as a textured mesh) checked by the reader, the
# validator and in headless Chromium.
terrainfo_test(tiles_test tiles/tileset_test.cpp
  LIBS terrainfo_tiles terrainfo_terrain terrainfo_texture terrainfo_testutil nlohmann_json::nlohmann_json)
terrainfo_test(tiles_cli_test tiles/tiles_cli_test.cpp
  LIBS terrainfo_tiles terrainfo_testutil nlohmann_json::nlohmann_json)
add_dependencies(tiles_cli_test terrainfo)
target_compile_definitions(tiles_cli_test PRIVATE TERRAINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_property(TEST tiles_cli_test APPEND PROPERTY ENVIRONMENT
  "TERRAINFO_GLTF_VALIDATOR=${PROJECT_SOURCE_DIR}/src/report/web" "TERRAINFO_NODE=${TERRAINFO_NODE}")
add_test(NAME tiles_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tiles/check_vendor.sh
  ${PROJECT_SOURCE_DIR}/src/tiles/web)
set_tests_properties(tiles_vendor PROPERTIES ENVIRONMENT "${TERRAINFO_TEST_ENV}" SKIP_RETURN_CODE 77)
if(TERRAINFO_SANITIZE)
  add_test(NAME tiles_browser COMMAND sh -c
    "echo 'tiles_browser skipped: the sanitizer build leaves the sample tilesets to the Release build'; exit 77")
elseif(NOT TERRAINFO_NODE)
  add_test(NAME tiles_browser COMMAND sh -c
    "echo 'tiles_browser: node not found (apt-get install nodejs npm, or bash setup.sh test)'; exit ${_missing_rc}")
else()
  set(_tiles_work ${CMAKE_CURRENT_BINARY_DIR}/tiles_sample)
  add_test(NAME tiles_sample_setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tiles/make_sample_tilesets.sh
    $<TARGET_FILE:terrainfo> ${TERRAINFO_SAMPLES_DIR} ${_tiles_work})
  set_tests_properties(tiles_sample_setup PROPERTIES FIXTURES_SETUP tiles_sample TIMEOUT 900)
  add_test(NAME tiles_sample_gltf COMMAND sh -c
    "[ -d '${PROJECT_SOURCE_DIR}/src/report/web/node_modules/gltf-validator' ] || { echo 'tiles_sample_gltf: gltf-validator missing (npm ci in src/report/web)'; exit ${_missing_rc}; }; '${TERRAINFO_NODE}' '${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_glb.js' ${_tiles_work}/dem/tiles/*.glb ${_tiles_work}/survey/tiles/*.glb ${_tiles_work}/mesh/tiles/*.glb")
  set_tests_properties(tiles_sample_gltf PROPERTIES FIXTURES_REQUIRED tiles_sample SKIP_RETURN_CODE 77
    ENVIRONMENT "TERRAINFO_GLTF_VALIDATOR=${PROJECT_SOURCE_DIR}/src/report/web")
  add_test(NAME tiles_browser COMMAND ${TERRAINFO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tiles/browser_test.mjs
    ${_tiles_work}/dem ${_tiles_work}/survey ${_tiles_work}/mesh)
  set_tests_properties(tiles_browser PROPERTIES FIXTURES_REQUIRED tiles_sample TIMEOUT 600)
endif()
set_tests_properties(tiles_browser PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${TERRAINFO_TEST_ENV}")

# The install (docs/install.md): cmake --install into a prefix, the prefix moved, demo and report
# run from there (the report then has its viewer, checked in the browser), and cpack -G DEB with its
# contents and dependencies checked. The sanitizer build leaves it to the Release build.
if(TERRAINFO_SANITIZE)
  add_test(NAME install_relocated COMMAND sh -c
    "echo 'install_relocated skipped: the sanitizer build leaves the install test to the Release build'; exit 77")
else()
  add_test(NAME install_relocated COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_test)
  set_tests_properties(install_relocated PROPERTIES TIMEOUT 900)
endif()
set_tests_properties(install_relocated PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${TERRAINFO_TEST_ENV}")

terrainfo_test(render_test render/render_test.cpp
  LIBS terrainfo_render terrainfo_channel terrainfo_testutil)
terrainfo_test(render_cli_test cli/render_cli_test.cpp
  LIBS terrainfo_core terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json PkgConfig::OIIO)
add_dependencies(render_cli_test terrainfo)

# The application jobs called in-process (src/app): options in, result and output folder out.
terrainfo_test(app_test app/channel_app_test.cpp app/converge_app_test.cpp app/render_app_test.cpp
  app/enhance_app_test.cpp app/report_app_test.cpp app/views_app_test.cpp app/bestviews_app_test.cpp
  app/csv_outputs_test.cpp app/channel_capture_test.cpp
  LIBS terrainfo_testutil GDAL::GDAL nlohmann_json::nlohmann_json)
target_link_libraries(app_test PRIVATE terrainfo_app)

# channel and bestviews across MPI ranks (docs/mpi.md): mpirun -np 1, 2, 3 against the single-process
# run on the sample DEM. A build without MPI reports the test as skipped (exit 77).
if(TERRAINFO_MPI)
  add_test(NAME mpi_equal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_equal_test.sh
    $<TARGET_FILE:terrainfo> ${MPIEXEC_EXECUTABLE} ${TERRAINFO_SAMPLES_DIR}/jacksboro_fault_dem.tif
    ${CMAKE_CURRENT_BINARY_DIR}/mpi_equal)
  set_tests_properties(mpi_equal PROPERTIES TIMEOUT 900)
  # The distributed channel in process (tests/mpi/mpi_channel_check.cpp): equality for 1, 2, 3
  # ranks, and failures injected through ChannelOptions::fault_hook.
  add_executable(mpi_channel_check mpi/mpi_channel_check.cpp)
  target_link_libraries(mpi_channel_check PRIVATE terrainfo_app terrainfo_mpi terrainfo_testutil terrainfo_warnings)
  add_test(NAME mpi_channel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_channel_test.sh
    $<TARGET_FILE:mpi_channel_check> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_channel PROPERTIES TIMEOUT 900)
else()
  add_test(NAME mpi_equal COMMAND sh -c
    "echo 'mpi_equal skipped: this build has no MPI (configure with -DTERRAINFO_MPI=ON, docs/mpi.md)'; exit 77")
  set_tests_properties(mpi_equal PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME mpi_channel COMMAND sh -c
    "echo 'mpi_channel skipped: this build has no MPI (configure with -DTERRAINFO_MPI=ON, docs/mpi.md)'; exit 77")
  set_tests_properties(mpi_channel PROPERTIES SKIP_RETURN_CODE 77)
endif()

if(TERRAINFO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The documentation against the program (tests/docs/). docs_cli: every option table of docs/cli.md
# against `terrainfo CMD --help` (options, defaults, value shapes) and its synopsis against the
# subcommands. docs_examples: every `terrainfo ...` example in a code block of README.md and
# docs/*.md runs as written, in a scratch folder per page with the placeholder inputs (dem.tif,
# poses.csv, ...) made from samples/, and writes the outputs the docs/cli.md tables list; the
# examples it cannot run (installs, mpirun, benchmarks) are listed, with reasons, in its SKIP list.
# A few minutes of the sample DEM, so the sanitizer build leaves it to the Release build.
find_program(TERRAINFO_PYTHON3 python3)
if(TERRAINFO_PYTHON3)
  add_test(NAME docs_cli COMMAND ${TERRAINFO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_cli_docs.py
    $<TARGET_FILE:terrainfo> ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_cli PROPERTIES TIMEOUT 120)
  if(TERRAINFO_SANITIZE)
    add_test(NAME docs_examples COMMAND sh -c
      "echo 'docs_examples skipped: the sanitizer build leaves the documentation examples to the Release build'; exit 77")
  else()
    add_test(NAME docs_examples COMMAND ${TERRAINFO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_examples.py
      $<TARGET_FILE:terrainfo> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_examples)
    set_tests_properties(docs_examples PROPERTIES TIMEOUT 1800)
  endif()
  set_tests_properties(docs_examples PROPERTIES SKIP_RETURN_CODE 77)
else()
  foreach(t docs_cli docs_examples)
    add_test(NAME ${t} COMMAND sh -c "echo '${t}: python3 not found (apt-get install python3)'; exit 1")
  endforeach()
endif()

# The Python module (docs/python.md, tests/python): pytest with Debian's interpreter against the
# build tree's package. The sanitizer build runs it too, with the ASan runtime preloaded into the
# interpreter (which is not built with it) and leak detection off for the interpreter's own
# allocations. pytest or SciPy missing: a failure under TERRAINFO_REQUIRE_TEST_DEPS, else a skip
# saying why (tests/python/run_pytest.py).
if(TERRAINFO_PYTHON_MODULE)
  set(_python_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
    "TERRAINFO_CLI=$<TARGET_FILE:terrainfo>" "TERRAINFO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "TERRAINFO_BUILD_DIR=${PROJECT_BINARY_DIR}" "TERRAINFO_CMAKE_COMMAND=${CMAKE_COMMAND}"
    "${TERRAINFO_TEST_ENV}")
  if(TERRAINFO_SANITIZE)
    # libstdc++ too: the interpreter does not link it, and ASan's __cxa_throw interceptor needs it
    # loaded when the runtime starts (else its CHECK fails on the first C++ exception).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
      OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
      OUTPUT_VARIABLE _libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _python_env "LD_PRELOAD=${_libasan} ${_libstdcxx}" "ASAN_OPTIONS=detect_leaks=0"
      "TERRAINFO_SANITIZED=1")
  endif()
  add_test(NAME python_test COMMAND ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_test PROPERTIES ENVIRONMENT "${_python_env}" SKIP_RETURN_CODE 77
    TIMEOUT 1200)
elseif(TERRAINFO_PYTHON)
  # Asked for (the default) but not buildable: the test says so, and fails where the set-up
  # installs its packages (TERRAINFO_REQUIRE_TEST_DEPS).
  add_test(NAME python_test COMMAND sh -c
    "echo 'python_test: the Python module was not built (needs python3-dev, python3-numpy, pybind11-dev: bash setup.sh test)'; exit ${_missing_rc}")
  set_tests_properties(python_test PROPERTIES SKIP_RETURN_CODE 77)
endif()
