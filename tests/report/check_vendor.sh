#!/usr/bin/env bash
# The report's vendored libraries (src/report/web/vendor/README.md): their digests match SHA256SUMS,
# the versions in the files are those pinned in package.json, and, where `npm ci` has installed the
# pinned packages (bash setup.sh test does), each file equals the one in node_modules.
# Usage: check_vendor.sh WEB_DIR. Exit 0 pass, 1 fail, 77 when node_modules is absent and the
# set-up is not responsible for it (TERRAINFO_REQUIRE_TEST_DEPS=0): the digests are checked anyway.
set -uo pipefail
web=$1
fail=0
cd "$web/vendor" || exit 1
sha256sum --quiet -c SHA256SUMS || { echo "FAIL vendor/SHA256SUMS does not match the files"; fail=1; }
pinned() { sed -n "s/.*\"$1\": *\"\([0-9.]*\)\".*/\1/p" ../package.json | head -n1; }
three=$(pinned three) chart=$(pinned chart.js)
rev=$(echo "$three" | cut -d. -f2)  # three 0.159.0 is revision "159" (three.REVISION)
head -c 2000 three.min.js | grep -q "=\"$rev\"" ||
  { echo "FAIL three.min.js is not three $three (package.json)"; fail=1; }
head -c 200 chart.umd.js | grep -q "Chart.js v$chart" || { echo "FAIL chart.umd.js is not Chart.js $chart"; fail=1; }
nm=../node_modules
if [ -d "$nm/three" ] && [ -d "$nm/chart.js" ]; then
  for pair in "three/build/three.min.js three.min.js" "three/LICENSE LICENSE.three.txt" \
              "chart.js/dist/chart.umd.js chart.umd.js" "chart.js/LICENSE.md LICENSE.chart.js.md"; do
    set -- $pair
    cmp -s "$nm/$1" "$2" || { echo "FAIL vendor/$2 differs from node_modules/$1 (the pinned npm package)"; fail=1; }
  done
  [ $fail = 0 ] && echo "ok   vendor/ equals the pinned npm packages (three $three, Chart.js $chart)"
elif [ "${TERRAINFO_REQUIRE_TEST_DEPS:-0}" = 1 ]; then
  echo "FAIL $web/node_modules missing: bash setup.sh test runs npm ci there"; exit 1
else
  [ $fail = 0 ] && echo "SKIP comparison with npm: no node_modules in $web (digests and versions checked)"
  [ $fail = 0 ] && exit 77
fi
exit $fail
