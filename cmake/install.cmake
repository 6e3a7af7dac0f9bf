# Installed layout, the build tree's copy of it, the man page, bash completion and the .deb
# (docs/install.md). The binary finds its data relative to itself (src/core/install_paths.h):
#
#   PREFIX/bin/terrainfo
#   PREFIX/share/terrainfo/web/       the report's viewer and vendored libraries (src/report/web)
#   PREFIX/share/terrainfo/samples/   the sample DEM, orthophoto and survey (samples/)
#   PREFIX/share/man/man1/terrainfo.1.gz
#   PREFIX/share/bash-completion/completions/terrainfo
#   PREFIX/share/doc/terrainfo/       README, docs
include(GNUInstallDirs)

set(_web ${PROJECT_SOURCE_DIR}/src/report/web)
set(TERRAINFO_WEB_FILES index.html viewer.js report.css
  vendor/three.min.js vendor/LICENSE.three.txt vendor/chart.umd.js vendor/LICENSE.chart.js.md
  vendor/README.md vendor/SHA256SUMS)
set(TERRAINFO_SAMPLE_FILES README.md jacksboro_fault_dem.tif jacksboro_orthophoto_utm.tif)
file(GLOB_RECURSE _survey RELATIVE ${PROJECT_SOURCE_DIR}/samples CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/samples/helicopter_survey/*)
list(APPEND TERRAINFO_SAMPLE_FILES ${_survey})

# The build tree's share/terrainfo, a copy kept up to date at each build, so that build/bin/terrainfo
# runs exactly as an installed one does.
set(TERRAINFO_STAGED_SHARE ${PROJECT_BINARY_DIR}/share/terrainfo)
set(_staged)
foreach(kind web samples)
  if(kind STREQUAL web)
    set(_from ${_web})
    set(_files ${TERRAINFO_WEB_FILES})
  else()
    set(_from ${PROJECT_SOURCE_DIR}/samples)
    set(_files ${TERRAINFO_SAMPLE_FILES})
  endif()
  foreach(f ${_files})
    set(_to ${TERRAINFO_STAGED_SHARE}/${kind}/${f})
    add_custom_command(OUTPUT ${_to} COMMAND ${CMAKE_COMMAND} -E copy ${_from}/${f} ${_to}
      DEPENDS ${_from}/${f} VERBATIM)
    list(APPEND _staged ${_to})
    get_filename_component(_dir ${f} DIRECTORY)
    install(FILES ${_from}/${f} DESTINATION ${CMAKE_INSTALL_DATADIR}/terrainfo/${kind}/${_dir})
  endforeach()
endforeach()
add_custom_target(terrainfo_share ALL DEPENDS ${_staged})

install(TARGETS terrainfo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/src/cli/terrainfo-completion.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME terrainfo)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# The man page, generated from the binary's own --help (and each subcommand's) by help2man.
find_program(TERRAINFO_HELP2MAN help2man)
find_program(TERRAINFO_GZIP gzip)
if(TERRAINFO_HELP2MAN AND TERRAINFO_GZIP)
  set(_man ${PROJECT_BINARY_DIR}/share/man/man1/terrainfo.1.gz)
  add_custom_command(OUTPUT ${_man}
    COMMAND ${CMAKE_COMMAND} -DTF=$<TARGET_FILE:terrainfo> -DHELP2MAN=${TERRAINFO_HELP2MAN}
      -DGZIP=${TERRAINFO_GZIP} -DOUT=${_man} -P ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    DEPENDS terrainfo ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    COMMENT "man page terrainfo.1 (help2man)" VERBATIM)
  add_custom_target(terrainfo_man ALL DEPENDS ${_man})
  install(FILES ${_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man or gzip not found: no man page is built or installed "
                  "(apt-get install help2man, or bash setup.sh build)")
endif()

# cpack -G DEB: a Debian package of the above, installed under /usr, whose Depends are the runtime
# packages of the shared libraries the binary links (dpkg-shlibdeps).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME terrainfo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "Terrainfo")
set(CPACK_PACKAGE_CONTACT "Terrainfo developers <terrainfo@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "information theory of terrain visibility: shape information, enhanced models, best views")
set(CPACK_PACKAGE_DESCRIPTION
  "Terrainfo reads DEMs and textured outcrop meshes and survey camera poses, builds the visibility\n channel between viewpoints and triangles, and writes per-triangle polygonal information (I1, I2,\n I3), enhanced textured models, the N best views and an offline HTML report.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "bash-completion")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "chromium | firefox-esr")
include(CPack)
