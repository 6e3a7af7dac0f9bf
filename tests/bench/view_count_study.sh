#!/bin/bash
# How the measures converge with the number of views (docs/convergence.md, "Number of views"):
# the default channel (analytic areas, 640 px) on each terrain with 162, 642 and 2562 views of the
# view sphere (hemisphere:V for DEMs), each compared with 10242 views by Spearman of I1, I2, I3.
#   bash tests/bench/view_count_study.sh [BUILD=build] [OUT=view-count-study]
# Meshes: the bundled Jacksboro DEM, and the scanned cliff of convergence_study.sh when its output
# folder, where it makes cliff.ply, is given as STUDY=folder.
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-view-count-study}
T="$BUILD/bin/terrainfo"
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$OUT"
study() {  # name, input option, input, view-set kind
  for v in 10242 2562 642 162; do
    rm -rf "$OUT/$1-$v"
    /usr/bin/time -f "%e s %M KB" -o "$OUT/$1-$v.time" \
      "$T" channel "$2" "$3" --views "$4:$v" --no-measure-agreement --quiet --out "$OUT/$1-$v"
  done
  echo "run,triangles_compared,spearman_i1,spearman_i2,spearman_i3" > "$OUT/$1.csv"
  "${PYTHON:-/usr/bin/python3}" "$HERE/compare_polygonal.py" "$OUT/$1-10242/polygonal.csv" \
    "$OUT/$1-2562/polygonal.csv" "$OUT/$1-642/polygonal.csv" "$OUT/$1-162/polygonal.csv" \
    >> "$OUT/$1.csv"
  cat "$OUT/$1.csv"
}
ROOT=$(cd "$HERE/../.." && pwd)
study jacksboro --dem "$ROOT/samples/jacksboro_fault_dem.tif" hemisphere
if [ -n "${STUDY:-}" ]; then
  study cliff --mesh "$STUDY/cliff.ply" sphere
fi
