#!/usr/bin/env bash
# CTest fixture of the tileset tests (docs/tiles.md): tilesets of the sample DEM with its
# orthophoto, of the enhanced sample survey model (channel from the helicopter survey's poses,
# enhance with the orthophoto), and of that enhanced model read back as a textured mesh (an octree).
# Usage: make_sample_tilesets.sh TERRAINFO SAMPLES_DIR WORK_DIR
set -euo pipefail
tf=$1 samples=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
dem=$samples/jacksboro_fault_dem.tif ortho=$samples/jacksboro_orthophoto_utm.tif
"$tf" channel --dem "$dem" --views "$samples/helicopter_survey/poses.csv" --resolution 320 \
  --out "$work/channel" -q
"$tf" enhance --channel "$work/channel" --texture "$ortho" --out "$work/enhance" -q
"$tf" tiles --dem "$dem" --texture "$ortho" --leaf-triangles 16384 --out "$work/dem" -q
"$tf" tiles --enhanced "$work/enhance" --leaf-triangles 16384 --out "$work/survey" -q
"$tf" tiles --mesh "$work/enhance/enhanced.obj" --leaf-triangles 16384 --tile-texture-size 512 \
  --out "$work/mesh" -q
