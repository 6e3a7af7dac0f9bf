# terrainfo_report: what `terrainfo report` writes besides its HTML (docs/report.md): decimation for
# the viewer and the embedded data files. The web side (viewer, npm libraries) lives in web/.
add_library(terrainfo_report base_colours.cpp decimate.cpp report_files.cpp)
target_include_directories(terrainfo_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(terrainfo_report PUBLIC terrainfo_core PRIVATE terrainfo_warnings)
set(TERRAINFO_REPORT_WEB_DIR "${CMAKE_CURRENT_SOURCE_DIR}/web" CACHE PATH
  "Folder holding the report's web files and node_modules (npm ci)")
target_compile_definitions(terrainfo_report PRIVATE TERRAINFO_REPORT_WEB_DIR="${TERRAINFO_REPORT_WEB_DIR}")

# npm ci from the lockfile when the libraries are missing (offline-capable with npm's cache);
# without npm the report is still written, without its viewer (a warning says so).
find_program(TERRAINFO_NPM npm)
if(TERRAINFO_NPM AND NOT EXISTS "${TERRAINFO_REPORT_WEB_DIR}/node_modules/three/build/three.min.js")
  add_custom_command(OUTPUT "${TERRAINFO_REPORT_WEB_DIR}/node_modules/three/build/three.min.js"
    # Not fatal (offline machine without npm's cache): the report then warns and has no viewer.
    COMMAND sh -c "'${TERRAINFO_NPM}' ci --no-audit --no-fund || echo 'warning: npm ci failed in src/report/web; reports will have no viewer'"
    WORKING_DIRECTORY "${TERRAINFO_REPORT_WEB_DIR}"
    DEPENDS "${TERRAINFO_REPORT_WEB_DIR}/package-lock.json"
    COMMENT "npm ci in src/report/web (three.js, Chart.js, playwright-core)")
  add_custom_target(terrainfo_report_web ALL
    DEPENDS "${TERRAINFO_REPORT_WEB_DIR}/node_modules/three/build/three.min.js")
endif()
