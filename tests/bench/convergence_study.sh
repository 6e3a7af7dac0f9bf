#!/usr/bin/env bash
# The convergence study of docs/convergence.md, in one command (after a Release build in build/):
#   bash tests/bench/convergence_study.sh [OUT]      (default OUT = convergence-study)
# Runs `terrainfo converge` on the bundled Jacksboro DEM and on rough synthetic terrains of 146K,
# 1M and 4M triangles, hemisphere:642, resolutions 160–2560, pixels and analytic. The reference is
# pixel counting at 4×2560 = 10240 px (supersample:4 at 2560 px); for 4M triangles that is still
# only ~2 pixels per visible triangle, so there the reference is analytic at 2560 px
# (self-convergence). About 20 minutes on 2 cores (18 min 55 s measured). STUDY_10M=1 adds a
# 10M-triangle terrain (analytic reference, 18 more minutes).
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
OUT=${1:-convergence-study}
T=$BUILD/bin/terrainfo
mkdir -p "$OUT"
study() {  # study NAME DEM REFERENCE
  "$T" converge --dem "$2" --views hemisphere:642 --resolutions 160,320,640,1280,2560 \
    --area pixels,analytic --reference "$3" --out "$OUT/$1"
}
"$BUILD/tests/bench/make_synthetic_dem" 271 271 "$OUT/rough146k.tif" rough
"$BUILD/tests/bench/make_synthetic_dem" 708 708 "$OUT/rough1m.tif" rough
"$BUILD/tests/bench/make_synthetic_dem" 1414 1414 "$OUT/rough4m.tif" rough
study jacksboro samples/jacksboro_fault_dem.tif supersample:4
study rough146k "$OUT/rough146k.tif" supersample:4
study rough1m "$OUT/rough1m.tif" supersample:4
study rough4m "$OUT/rough4m.tif" analytic
names="jacksboro rough146k rough1m rough4m"
if [ "${STUDY_10M:-0}" = 1 ]; then  # issue 7: 10M triangles, about 18 more minutes
  "$BUILD/tests/bench/make_synthetic_dem" 2237 2237 "$OUT/rough10m.tif" rough
  "$T" converge --dem "$OUT/rough10m.tif" --views hemisphere:642 --resolutions 320,640,1280,2560 \
    --area pixels,analytic --reference analytic --out "$OUT/rough10m"
  names="$names rough10m"
fi
for name in $names; do
  echo "== $name"
  cat "$OUT/$name/converge.csv"
done
