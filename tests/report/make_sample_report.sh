#!/usr/bin/env bash
# CTest fixture of the browser test: channel, bestviews and enhance (with the sample orthophoto) on the
# bundled sample DEM, then terrainfo report (its viewer then shows the orthophoto and obscurances).
# Usage: make_sample_report.sh TERRAINFO SAMPLES_DIR WORK_DIR
set -euo pipefail
tf=$1 samples=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$tf" channel --dem "$samples/jacksboro_fault_dem.tif" --views hemisphere:162 --resolution 320 \
  --keep-channel --out "$work/channel" -q
"$tf" bestviews --channel "$work/channel" --n 5 --coverage 1 --out "$work/bestviews" -q
"$tf" enhance --channel "$work/channel" --texture "$samples/jacksboro_orthophoto_utm.tif" \
  --out "$work/enhance" -q
"$tf" report --channel "$work/channel" --enhance "$work/enhance" --bestviews "$work/bestviews" \
  --out "$work/report" -q
