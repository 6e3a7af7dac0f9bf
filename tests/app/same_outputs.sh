#!/usr/bin/env bash
# Byte-for-byte comparison of every output file of the main runs between two builds of terrainfo:
#
#   tests/app/same_outputs.sh run BUILD_DIR OUT_DIR   run the jobs with BUILD_DIR/bin/terrainfo
#   tests/app/same_outputs.sh compare OUT_A OUT_B     compare two such runs
#
# The jobs: `demo`, the sample survey's `channel --keep-channel`, `bestviews`, `enhance` (with the
# draped orthophoto), `report`, `views`, `converge` (two resolutions) and `render`. Each build is
# copied to the same scratch prefix before it runs, so that paths written into the outputs agree.
# summary.json, report.json and the report's data.js are compared with their timings ("seconds*", "ms_per_view") and the
# git revision left out, converge.csv without its ms_per_view column; every other file must be
# identical.
set -euo pipefail

# The jobs run under the fixed path $SCRATCH. Where unshare can give the run its own mount namespace
# (root), a private folder is bound there, so that several comparisons can run at once.
SCRATCH=/tmp/terrainfo-same-outputs

run() {
  local build=$1 out=$2
  mkdir -p "$SCRATCH"
  if [ "${SAME_OUTPUTS_INSIDE:-0}" != 1 ] && unshare --mount true 2>/dev/null; then
    local private
    private=$(mktemp -d "${TMPDIR:-/tmp}/same-outputs.XXXXXX")
    SAME_OUTPUTS_INSIDE=1 unshare --mount bash -c \
      'mount --make-rprivate / && mount --bind "$1" "$2" && "$3" run "$4" "$5"' \
      _ "$private" "$SCRATCH" "$(readlink -f "$0")" "$(readlink -f "$build")" "$private.result"
    rm -rf "$out" && mv "$private.result" "$out" && rm -rf "$private"
    return
  fi
  local scratch=$SCRATCH
  rm -rf "${scratch:?}"/* && mkdir -p "$scratch/prefix" "$scratch/run"
  cp -a "$build/bin" "$build/share" "$scratch/prefix/"
  local t="$scratch/prefix/bin/terrainfo" s="$scratch/prefix/share/terrainfo/samples"
  (
    cd "$scratch/run"
    "$t" demo --out demo -q
    "$t" channel --dem "$s/jacksboro_fault_dem.tif" --views "$s/helicopter_survey/poses.csv" \
      --keep-channel --out survey -q
    "$t" bestviews --channel survey --n 12 --out best -q
    "$t" enhance --channel survey --texture "$s/jacksboro_orthophoto_utm.tif" --out enhanced -q
    "$t" report --channel survey --bestviews best --out report -q
    "$t" views --dem "$s/jacksboro_fault_dem.tif" --views "$s/helicopter_survey/metashape.xml" \
      --out views -q
    "$t" converge --dem "$s/jacksboro_fault_dem.tif" --views hemisphere:162 --resolutions 160,320 \
      --out converge -q
    "$t" render --channel survey --measure i2 --views "$s/helicopter_survey/poses.csv" \
      --view L1_005.JPG --out render -q
  )
  rm -rf "$out" && mv "$scratch/run" "$out" && rm -rf "${scratch:?}"/*
}

strip_json() {  # strip_json FILE: the JSON without timings and git revision, canonical
  python3 - "$1" <<'PY'
import json, sys
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()
                if not k.startswith("seconds") and k not in ("git_revision", "ms_per_view")}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
text = open(sys.argv[1]).read()
if sys.argv[1].endswith(".js"):  # data.js: a comment line, then window.TERRAINFO_DATA = {...};
    text = text[text.index("=") + 1:].strip().rstrip(";")
print(json.dumps(clean(json.loads(text)), sort_keys=True, indent=1))
PY
}

strip_csv() {  # strip_csv FILE: the CSV without its ms_per_view column
  python3 -c 'import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
k = rows[0].index("ms_per_view")
for r in rows: print(",".join(r[:k] + r[k + 1:]))' "$1"
}

compare() {
  local a=$1 b=$2 bad=0 n=0
  while IFS= read -r f; do
    n=$((n + 1))
    if [ ! -f "$b/$f" ]; then echo "only in $a: $f"; bad=1; continue; fi
    case "$f" in
      *summary.json|*report.json|*/data.js)
        if ! diff <(strip_json "$a/$f") <(strip_json "$b/$f") >/dev/null; then
          echo "differs: $f"; diff <(strip_json "$a/$f") <(strip_json "$b/$f") | head -20 || true; bad=1
        fi ;;
      */converge.csv)  # its ms_per_view column is a timing
        if ! diff <(strip_csv "$a/$f") <(strip_csv "$b/$f") >/dev/null; then
          echo "differs: $f"; bad=1
        fi ;;
      *) cmp -s "$a/$f" "$b/$f" || { echo "differs: $f"; bad=1; } ;;
    esac
  done < <(cd "$a" && find . -type f | sort)
  while IFS= read -r f; do
    [ -f "$a/$f" ] || { echo "only in $b: $f"; bad=1; }
  done < <(cd "$b" && find . -type f | sort)
  echo "$n files compared: $([ $bad = 0 ] && echo identical || echo DIFFERENT)"
  return $bad
}

case "${1:-}" in
  run) run "$2" "$3" ;;
  compare) compare "$2" "$3" ;;
  *) sed -n '2,11p' "$0"; exit 2 ;;
esac
