#!/usr/bin/env bash
# Terrainfo set-up for a fresh Debian 12 machine (run as root; no sudo needed there).
#
#   bash setup.sh demo   install what is missing, build, run the demo on samples/
#   bash setup.sh test   install what is missing, build, run the test suite twice:
#                        a Release build, then an ASan+UBSan build
#   bash setup.sh deps   only install the Debian packages
#   bash setup.sh build  install and build (Release, in build/)
#
#   TERRAINFO_MPI=1 bash setup.sh build|demo|test   also install Open MPI and build with
#                        -DTERRAINFO_MPI=ON: `mpirun -np K terrainfo channel|bestviews`
#                        (docs/mpi.md). Without it Open MPI is neither installed nor used.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  build-essential cmake pkg-config
  libgdal-dev gdal-bin            # rasters, CRS
  libgeographiclib-dev            # geodesy, local frames
  libvtk9-dev                     # mesh I/O (PLY, OBJ, VTP) for VTK/ParaView users
  libopenimageio-dev openimageio-tools  # images (tools: its CMake config references them)
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev  # bounding sphere, mesh repair
  libosmesa6-dev                  # offscreen rendering of images, the OSMesa engine
  libembree-dev                   # the Embree ray-casting engine (docs/engines.md)
  libcli11-dev nlohmann-json3-dev # arguments, JSON
  libexpat1-dev                   # Metashape camera XML
  zlib1g-dev                      # CRC-32 of the channel file
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  assimp-testmodels               # real OBJ/MTL/PLY models the mesh-import tests read (BSD-3)
  help2man file                   # the man page (from --help); cpack -G DEB's dependency scan
  pybind11-dev python3-dev python3-numpy  # the Python module terrainfo (docs/python.md)
  libmeshoptimizer-dev            # simplification of the 3D Tiles levels of detail (docs/tiles.md)
)
# Only for `setup.sh test`: the browser test of the HTML report (docs/report.md) drives Debian's
# Chromium with playwright-core, which npm installs (Node and npm: below).
TEST_PACKAGES=(chromium python3 python3-gdal)  # python3: the documentation tests (tests/docs); python3-gdal: GDAL's COG validator (tests/terrain/gis_outputs_test.cpp)
# The Python module's tests (tests/python): pytest, the sparse channel (SciPy), docs/python.md's plot.
TEST_PACKAGES+=(python3-pytest python3-scipy python3-matplotlib)
# Node and npm only where there are none: a machine may have another Node distribution (NodeSource,
# /usr/local) whose package conflicts with Debian's npm, so the test is `command -v`, not dpkg.
command -v node >/dev/null || TEST_PACKAGES+=(nodejs)
command -v npm >/dev/null || TEST_PACKAGES+=(npm)
JOBS=$(nproc 2>/dev/null || echo 2)
# Only when asked (TERRAINFO_MPI=1): Open MPI for the distributed channel and bestviews.
MPI_PACKAGES=() MPI_CMAKE=()
if [ "${TERRAINFO_MPI:-0}" = 1 ]; then
  MPI_PACKAGES=(libopenmpi-dev openmpi-bin)
  MPI_CMAKE=(-DTERRAINFO_MPI=ON)
fi

install_deps() {  # install_deps [extra packages...]
  local missing=() wanted=("${PACKAGES[@]}" "$@")
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#wanted[@]} Debian packages present"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# For the tests only: playwright-core (the browser test's driver), gltf-validator (the Khronos glTF
# validator enhance_cli_test runs on .glb files) and the pinned three.js and
# Chart.js that the vendored copies in src/report/web/vendor are checked against, from the lockfile.
# Reports never need npm: their libraries are vendored (src/report/web/vendor/README.md).
test_web_deps() {
  # The tileset viewer's pinned three.js and 3d-tiles-renderer, which tests/tiles/check_vendor.sh
  # compares with src/tiles/web/vendor (tilesets never need npm either).
  [ -d src/tiles/web/node_modules/3d-tiles-renderer ] ||
    (cd src/tiles/web && npm ci --no-audit --no-fund)
  [ -f src/report/web/node_modules/three/build/three.min.js ] &&
    [ -d src/report/web/node_modules/playwright-core ] &&
    [ -d src/report/web/node_modules/gltf-validator ] && return
  (cd src/report/web && npm ci --no-audit --no-fund)
}

build() {  # build DIR [cmake options...]
  local dir=$1; shift
  cmake -S . -B "$dir" "$@"
  cmake --build "$dir" -j"$JOBS"
}

run_tests() {  # run_tests DIR
  ctest --test-dir "$1" --output-on-failure -j"$JOBS"
}

case "${1:-build}" in
  deps) install_deps "${MPI_PACKAGES[@]}" ;;
  build) install_deps "${MPI_PACKAGES[@]}"; build build -DCMAKE_BUILD_TYPE=Release "${MPI_CMAKE[@]}" ;;
  demo)
    install_deps "${MPI_PACKAGES[@]}"
    build build -DCMAKE_BUILD_TYPE=Release -DTERRAINFO_BUILD_TESTS=OFF "${MPI_CMAKE[@]}"
    ./build/bin/terrainfo demo --out terrainfo-demo
    ;;
  test)
    install_deps "${TEST_PACKAGES[@]}" "${MPI_PACKAGES[@]}"
    test_web_deps
    # TERRAINFO_REQUIRE_TEST_DEPS: a test whose dependency this script installs fails, never skips,
    # when that dependency is missing. With TERRAINFO_MPI=1 the Release build runs the MPI test
    # (tests/mpi); the sanitizer build below never links MPI (Open MPI's own allocations would trip
    # LeakSanitizer). The Release build's suite includes the install test (tests/install).
    build build -DCMAKE_BUILD_TYPE=Release -DTERRAINFO_REQUIRE_TEST_DEPS=ON "${MPI_CMAKE[@]}"
    run_tests build
    echo "setup: test suite under AddressSanitizer + UndefinedBehaviorSanitizer"
    build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTERRAINFO_SANITIZE=ON \
      -DTERRAINFO_BUILD_BENCH=OFF -DTERRAINFO_REQUIRE_TEST_DEPS=ON
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
      LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 run_tests build-asan
    ;;
  *) echo "usage: bash setup.sh [deps|build|demo|test]" >&2; exit 2 ;;
esac
