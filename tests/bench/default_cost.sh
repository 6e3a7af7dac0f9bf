#!/usr/bin/env bash
# Cost of the default area mode against pixel counting, end to end (docs/convergence.md, "Cost"):
#   bash tests/bench/default_cost.sh [OUT]      (default OUT = default-cost; after a Release build)
# For the Jacksboro DEM and rough synthetic terrains of 1M and 4M triangles, runs
# `terrainfo channel --views hemisphere:642 --resolution 640` once with --area pixels and once with
# the default (analytic), 2 threads (THREADS=N to change), and prints wall time, the passes, writing, nonzeros, the
# store's bytes per nonzero and the peak RSS of each, and the ratio of wall times. About 4 minutes.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
OUT=${1:-default-cost}
T=$BUILD/bin/terrainfo
mkdir -p "$OUT"
[ -f "$OUT/rough1m.tif" ] || "$BUILD/tests/bench/make_synthetic_dem" 708 708 "$OUT/rough1m.tif" rough
[ -f "$OUT/rough4m.tif" ] || "$BUILD/tests/bench/make_synthetic_dem" 1414 1414 "$OUT/rough4m.tif" rough
echo "terrain,area,wall_s,pass1_s,pass2_s,write_s,nonzeros,store_bytes_per_nonzero,peak_rss_mb"
for terrain in jacksboro rough1m rough4m; do
  dem="$OUT/$terrain.tif"
  [ "$terrain" = jacksboro ] && dem=samples/jacksboro_fault_dem.tif
  for area in pixels analytic; do
    rm -rf "$OUT/run"
    /usr/bin/time -f "%e %M" -o "$OUT/time.txt" "$T" channel --dem "$dem" --views hemisphere:642 \
      --resolution 640 --area "$area" --threads "${THREADS:-2}" --quiet --out "$OUT/run" 2>/dev/null
    read -r wall rss_kb < "$OUT/time.txt"
    python3 - "$OUT/run/summary.json" "$terrain" "$area" "$wall" "$rss_kb" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
nz = s["nonzeros"]
print(",".join([sys.argv[2], sys.argv[3], sys.argv[4], "%.2f" % s["seconds_pass1"],
                "%.2f" % s["seconds_pass2"], "%.2f" % s["seconds_write"], str(nz),
                "%.2f" % (s["store_bytes"] / nz if nz else 0), "%.0f" % (int(sys.argv[5]) / 1024)]))
PY
  done
done
rm -rf "$OUT/run" "$OUT/time.txt"
