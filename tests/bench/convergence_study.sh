#!/usr/bin/env bash
# The convergence study of docs/convergence.md, in one command (after a Release build in build/):
#   bash tests/bench/convergence_study.sh [OUT]      (default OUT = convergence-study)
# Runs `terrainfo converge` on the bundled Jacksboro DEM and on rough synthetic terrains of 146K,
# 1M and 4M triangles, hemisphere:642, resolutions 160–2560, pixels and analytic. The reference is
# pixel counting at 4×2560 = 10240 px (supersample:4 at 2560 px); for 4M triangles that is still
# only ~2 pixels per visible triangle, so there the reference is analytic at 2560 px
# (self-convergence). About 20 minutes on 2 cores (18 min 55 s measured). STUDY_10M=1 adds a
# 10M-triangle terrain (analytic reference, 18 more minutes).
# Then the meshes like users' (issue 25; STUDY_MESHES=0 skips them): a gentle-relief 2 m DEM of
# 1.28M triangles and three non-DEM meshes made by make_study_mesh (a scanned cliff with
# overhangs, an irregular remesh, a closed boulder), each with its triangle-shape statistics
# (shape_stats.jsonl), resolutions 640-2560 against analytic at 5120 px (2x the finest, and the
# 2560 row checks it), plus 640 against 1280 (what the in-run measurement estimates) and a
# default `terrainfo channel` run for its measured_agreement. About 25 minutes on 2 cores.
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
if [ "${STUDY_MESHES:-1}" = 1 ]; then  # issue 25
  M=$BUILD/tests/bench/make_study_mesh
  "$BUILD/tests/bench/make_synthetic_dem" 800 800 "$OUT/gentle1m.tif" gentle
  {
    "$M" stats-dem samples/jacksboro_fault_dem.tif
    "$M" stats-dem "$OUT/gentle1m.tif"
    "$M" cliff 300000 "$OUT/cliff.ply"
    "$M" remesh 300000 "$OUT/remesh.ply"
    "$M" closed 200000 "$OUT/closed.ply"
  } > "$OUT/shape_stats.jsonl"
  for spec in "gentle1m --dem $OUT/gentle1m.tif hemisphere:162" \
    "cliff --mesh $OUT/cliff.ply sphere:162" "remesh --mesh $OUT/remesh.ply hemisphere:162" \
    "closed --mesh $OUT/closed.ply sphere:162"; do
    set -- $spec
    "$T" converge "$2" "$3" --views "$4" --resolutions 640,1280,2560,5120 --area analytic \
      --reference analytic --out "$OUT/$1"
    "$T" converge "$2" "$3" --views "$4" --resolutions 640,1280 --area analytic \
      --reference analytic --out "$OUT/$1-640-vs-1280"
    "$T" channel "$2" "$3" --views "$4" --out "$OUT/$1-channel"
    names="$names $1 $1-640-vs-1280"
  done
  cat "$OUT/shape_stats.jsonl"
fi
for name in $names; do
  echo "== $name"
  cat "$OUT/$name/converge.csv"
done
