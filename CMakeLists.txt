cmake_minimum_required(VERSION 3.22)
project(terrainfo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TERRAINFO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TERRAINFO_WERROR "Treat warnings as errors" ON)
option(TERRAINFO_BUILD_TESTS "Build the unit tests" ON)
option(TERRAINFO_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(TERRAINFO_CLANG_TIDY "Run clang-tidy while compiling" OFF)
option(TERRAINFO_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(TERRAINFO_MPI "Run channel and bestviews across MPI ranks (Open MPI; docs/mpi.md)" OFF)
# `bash setup.sh test` sets it: a test whose dependency setup.sh installs (Chromium, Node,
# playwright-core, OSMesa, the assimp models) fails instead of skipping when that dependency is missing.
option(TERRAINFO_REQUIRE_TEST_DEPS "Fail, not skip, the tests whose dependencies are missing" OFF)
# The Python module `terrainfo` (python/, docs/python.md): built when pybind11 and Python's headers
# and NumPy are found (Debian: pybind11-dev python3-dev python3-numpy); OFF skips it.
option(TERRAINFO_PYTHON "Build the Python module terrainfo (pybind11; docs/python.md)" ON)

# Warnings apply to our own targets only (through this interface target), never to system headers.
add_library(terrainfo_warnings INTERFACE)
target_compile_options(terrainfo_warnings INTERFACE -Wall -Wextra -Wpedantic
  -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual -Wnull-dereference
  # GCC 12 reports false positives of these inside libstdc++ string code at -O2 (GCC bug 105329).
  # GCC-only spellings; clang (the fuzz build, tests/fuzz) does not know them.
  $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local -Wno-restrict -Wno-stringop-overflow>
  $<$<CXX_COMPILER_ID:Clang>:-Wno-unknown-warning-option> -Wno-array-bounds)
if(TERRAINFO_WERROR)
  target_compile_options(terrainfo_warnings INTERFACE -Werror)
endif()

if(TERRAINFO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TERRAINFO_CLANG_TIDY)
  set(CMAKE_CXX_CLANG_TIDY clang-tidy)
endif()

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of the channel file
find_package(GDAL CONFIG QUIET)
if(NOT GDAL_FOUND)
  find_package(GDAL REQUIRED)
endif()
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
# Debian's OpenImageIOConfig.cmake points at OpenCV headers it does not depend on; pkg-config is exact.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(CGAL REQUIRED)
# VTK's I/O modules only, never its rendering modules (they would pull in libGL next to OSMesa).
find_package(VTK REQUIRED COMPONENTS IOXML CommonCore CommonDataModel CommonMisc)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
if(TERRAINFO_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

if(TERRAINFO_PYTHON)
  include(python/find_python.cmake)  # sets TERRAINFO_PYTHON_MODULE; static libraries then use -fPIC
endif()

set(TERRAINFO_SAMPLES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/samples")

# Module layering (see docs/architecture.md): core <- terrain, viewsets, channel, texture <- cli.
add_subdirectory(src/core)
add_subdirectory(terrain)
add_subdirectory(viewsets)
add_subdirectory(src/channel)
add_subdirectory(src/select)
add_subdirectory(texture)
add_subdirectory(src/gl)  # OpenGL through OSMesa, shared by render and engines (docs/render.md)
add_subdirectory(src/render)  # offscreen renders with OSMesa (docs/render.md)
add_subdirectory(src/engines)  # Embree and OSMesa visibility engines, --engine (docs/engines.md)
add_subdirectory(src/report)  # the HTML report's decimation and data files (docs/report.md)
add_subdirectory(src/tiles)  # OGC 3D Tiles with levels of detail, their viewer (docs/tiles.md)
if(TERRAINFO_MPI)
  add_subdirectory(src/mpi)  # channel and bestviews across MPI ranks (docs/mpi.md)
endif()
add_subdirectory(src/app)  # one job per subcommand, below the command line
add_subdirectory(src/cli)
# `make install` and cpack do not rebuild the tree first (a test runs cpack while others run the
# binary); the build comes before, as docs/install.md says.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(cmake/install.cmake)  # install rules, the build tree's share/, man page, cpack -G DEB
add_subdirectory(samples)  # the synthetic survey generator
if(TERRAINFO_PYTHON_MODULE)
  add_subdirectory(python)  # the Python module (docs/python.md)
endif()

if(TERRAINFO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TERRAINFO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
