#!/usr/bin/env bash
# The default mode's speed against pixel counting on 51K to 20M triangles (docs/performance.md,
# "The default mode at 51K to 20M triangles"):
#   bash tests/bench/default_speed.sh [OUT]     (default OUT = default-speed; after a Release build)
# Rough synthetic DEMs of 51K, 1M, 10M and 20M triangles (SIZES="51k 1m" for fewer), each run as
# `terrainfo channel --views sphere:642 --resolution 640 --threads 2` with --area pixels and with
# the default (analytic areas, measured agreement on), one after the other; prints wall time,
# pass 1, pass 2 (and whether it came from the store or re-rendered), writing, the measured
# agreement's seconds, nonzeros and peak RSS, and the start-up time of the program alone
# (`terrainfo --version`). About 15 minutes for all four sizes on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}
OUT=${1:-default-speed}
T=$BUILD/bin/terrainfo
PY=${PYTHON:-/usr/bin/python3}
mkdir -p "$OUT"
declare -A side=([51k]=161 [1m]=708 [10m]=2237 [20m]=3163)
/usr/bin/time -f "%e" -o "$OUT/time.txt" "$T" --version > /dev/null
echo "start-up (terrainfo --version): $(cat "$OUT/time.txt") s"
echo "terrain,triangles,area,wall_s,pass1_s,pass2_s,pass2_from,write_s,agreement_s,nonzeros,peak_rss_mb"
for size in ${SIZES:-51k 1m 10m 20m}; do
  dem="$OUT/rough$size.tif"
  [ -f "$dem" ] || "$BUILD/tests/bench/make_synthetic_dem" "${side[$size]}" "${side[$size]}" \
    "$dem" rough > /dev/null
  for area in pixels analytic; do
    rm -rf "$OUT/run"
    /usr/bin/time -f "%e %M" -o "$OUT/time.txt" "$T" channel --dem "$dem" --views sphere:642 \
      --resolution 640 --area "$area" --threads 2 --quiet --out "$OUT/run" 2>/dev/null
    read -r wall rss_kb < "$OUT/time.txt"
    "$PY" - "$OUT/run/summary.json" "rough$size" "$area" "$wall" "$rss_kb" <<'PYEND'
import json, sys
s = json.load(open(sys.argv[1]))
m = s.get("measured_agreement", {})
print(",".join([sys.argv[2], str(s["triangles"]), sys.argv[3], sys.argv[4],
                "%.1f" % s["seconds_pass1"], "%.1f" % s["seconds_pass2"], s["second_pass"],
                "%.1f" % s["seconds_write"], "%.2f" % m.get("seconds", 0), str(s["nonzeros"]),
                "%.0f" % (int(sys.argv[5]) / 1024)]))
PYEND
  done
done
rm -rf "$OUT/run" "$OUT/time.txt"
