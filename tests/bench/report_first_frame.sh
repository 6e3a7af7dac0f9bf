#!/usr/bin/env bash
# Time to the report viewer's first frame (docs/report.md, "Performance"), after a Release build
# and `npm ci` in src/report/web (bash setup.sh test does both):
#   bash tests/bench/report_first_frame.sh [OUT]      (default OUT = report-timing)
# Builds two reports — the sample DEM with its orthophoto (277,264 triangles) and the same resampled
# to 710 × 710 cells (1,008,200 triangles, decimated for the viewer) — each from a hemisphere:162
# channel with 5 best views, and opens each in headless Chromium (tests/report/browser_test.mjs),
# which prints the page's timings. Prints per report: triangles, viewer triangles, size of the
# folder and of data.js, seconds to write the report, and the browser test's timing line.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
OUT=${1:-report-timing}
T=$BUILD/bin/terrainfo
mkdir -p "$OUT"
dem=samples/jacksboro_fault_dem.tif ortho=samples/jacksboro_orthophoto_utm.tif
[ -f "$OUT/dem1m.tif" ] || gdalwarp -q -ts 710 710 -r bilinear "$dem" "$OUT/dem1m.tif"
for case in sample:"$dem" resampled:"$OUT/dem1m.tif"; do
  name=${case%%:*} d=${case#*:}
  w="$OUT/$name"
  rm -rf "$w"
  "$T" channel --dem "$d" --texture "$ortho" --views hemisphere:162 --keep-channel --out "$w/channel" -q
  "$T" bestviews --channel "$w/channel" --n 5 --coverage 1 --out "$w/bestviews" -q
  "$T" enhance --channel "$w/channel" --out "$w/enhance" -q
  start=$(date +%s.%N)
  "$T" report --channel "$w/channel" --enhance "$w/enhance" --bestviews "$w/bestviews" \
    --out "$w/report" -q
  end=$(date +%s.%N)
  python3 - "$w/report" "$start" "$end" <<'PY'
import json, os, sys
d = sys.argv[1]
r = json.load(open(os.path.join(d, "report.json")))
size = sum(os.path.getsize(os.path.join(p, f)) for p, _, fs in os.walk(d) for f in fs)
m = r["mesh"]
print("%s: %d triangles, %d in the viewer; folder %.0f MB, data.js %.0f MB, written in %.1f s" % (
    d, m["triangles"], m["viewer_triangles"], size / 1e6,
    os.path.getsize(os.path.join(d, "data.js")) / 1e6, float(sys.argv[3]) - float(sys.argv[2])))
PY
  node tests/report/browser_test.mjs "$w/report" "$w/screenshot.png" | grep -E "page ready|FAIL"
done
