#!/usr/bin/env bash
# The convergence study of docs/convergence.md, in one command (after a Release build in build/):
#   bash tests/bench/convergence_study.sh [OUT]      (default OUT = convergence-study)
# Runs `terrainfo converge` on the bundled Jacksboro DEM and on rough synthetic terrains of 146K,
# 1M and 4M triangles, hemisphere:642, resolutions 160–2560, pixels and analytic, against pixel
# counting at 2×2560 (supersample:2 at 2560 px). About 15 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
OUT=${1:-convergence-study}
T=$BUILD/src/cli/terrainfo
mkdir -p "$OUT"
study() {  # study NAME DEM
  "$T" converge --dem "$2" --views hemisphere:642 --resolutions 160,320,640,1280,2560 \
    --area pixels,analytic --reference supersample:2 --out "$OUT/$1"
}
"$BUILD/tests/bench/make_synthetic_dem" 271 271 "$OUT/rough146k.tif" rough
"$BUILD/tests/bench/make_synthetic_dem" 708 708 "$OUT/rough1m.tif" rough
"$BUILD/tests/bench/make_synthetic_dem" 1414 1414 "$OUT/rough4m.tif" rough
study jacksboro samples/jacksboro_fault_dem.tif
study rough146k "$OUT/rough146k.tif"
study rough1m "$OUT/rough1m.tif"
study rough4m "$OUT/rough4m.tif"
for name in jacksboro rough146k rough1m rough4m; do
  echo "== $name"
  cat "$OUT/$name/converge.csv"
done
