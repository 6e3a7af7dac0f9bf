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
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  assimp-testmodels               # real OBJ/MTL/PLY models the mesh-import tests read (BSD-3)
)
# Only for `setup.sh test`: the browser test of the HTML report (docs/report.md) drives Chromium.
TEST_PACKAGES=(chromium)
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

# The report's JavaScript libraries (three.js, Chart.js, playwright-core), pinned by the lockfile.
web_deps() {
  if ! command -v npm >/dev/null; then
    echo "setup: npm not found: reports will have no viewer (docs/report.md)"; return
  fi
  [ -f src/report/web/node_modules/three/build/three.min.js ] &&
    [ -d src/report/web/node_modules/playwright-core ] && return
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
  build) install_deps "${MPI_PACKAGES[@]}"; web_deps; build build -DCMAKE_BUILD_TYPE=Release "${MPI_CMAKE[@]}" ;;
  demo)
    install_deps "${MPI_PACKAGES[@]}"
    web_deps
    build build -DCMAKE_BUILD_TYPE=Release -DTERRAINFO_BUILD_TESTS=OFF "${MPI_CMAKE[@]}"
    ./build/src/cli/terrainfo demo --out terrainfo-demo
    ;;
  test)
    install_deps "${TEST_PACKAGES[@]}" "${MPI_PACKAGES[@]}"
    web_deps
    # With TERRAINFO_MPI=1 the Release build runs the MPI test (tests/mpi); the sanitizer build
    # below never links MPI (Open MPI's own allocations would trip LeakSanitizer).
    build build -DCMAKE_BUILD_TYPE=Release "${MPI_CMAKE[@]}"
    run_tests build
    echo "setup: test suite under AddressSanitizer + UndefinedBehaviorSanitizer"
    build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTERRAINFO_SANITIZE=ON \
      -DTERRAINFO_BUILD_BENCH=OFF
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
      LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 run_tests build-asan
    ;;
  *) echo "usage: bash setup.sh [deps|build|demo|test]" >&2; exit 2 ;;
esac
