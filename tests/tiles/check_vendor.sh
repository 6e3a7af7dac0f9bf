#!/usr/bin/env bash
# The tileset viewer's vendored libraries (src/tiles/web/vendor/README.md): their digests match
# SHA256SUMS, every file is listed, the versions are those pinned in package.json and in the
# lockfile, and, where `npm ci` has installed the pinned packages (bash setup.sh test does), each
# file equals the one in node_modules. Usage: check_vendor.sh WEB_DIR. Exit 0 pass, 1 fail, 77 when
# node_modules is absent and the set-up is not responsible for it (TERRAINFO_REQUIRE_TEST_DEPS=0).
set -uo pipefail
web=$1
fail=0
cd "$web/vendor" || exit 1
sha256sum --quiet -c SHA256SUMS || { echo "FAIL vendor/SHA256SUMS does not match the files"; fail=1; }
listed=$(awk '{print $2}' SHA256SUMS | sort)
present=$(find . -type f ! -name SHA256SUMS ! -name README.md | sort)
[ "$listed" = "$present" ] || { echo "FAIL vendor/ holds files SHA256SUMS does not list (or the reverse)"; fail=1; }
pinned() { sed -n "s/.*\"$1\": *\"\([0-9.]*\)\".*/\1/p" ../package.json | head -n1; }
locked() { grep -A1 "\"node_modules/$1\"" ../package-lock.json | sed -n 's/.*"version": *"\([0-9.]*\)".*/\1/p'; }
three=$(pinned three) tiles=$(pinned 3d-tiles-renderer)
[ "$three" = "$(locked three)" ] || { echo "FAIL package-lock.json's three is not $three"; fail=1; }
[ "$tiles" = "$(locked 3d-tiles-renderer)" ] || { echo "FAIL package-lock.json's 3d-tiles-renderer is not $tiles"; fail=1; }
rev=$(echo "$three" | cut -d. -f2)  # three 0.159.0 is revision "159" (three.REVISION)
grep -q "const REVISION = '$rev'" three/build/three.module.js ||
  { echo "FAIL three.module.js is not three $three (package.json)"; fail=1; }
grep -q "$tiles" README.md || { echo "FAIL vendor/README.md does not name 3d-tiles-renderer $tiles"; fail=1; }
nm=../node_modules
if [ -d "$nm/three" ] && [ -d "$nm/3d-tiles-renderer" ]; then
  v=$(sed -n 's/.*"version": *"\([0-9.]*\)".*/\1/p' "$nm/3d-tiles-renderer/package.json" | head -n1)
  [ "$v" = "$tiles" ] || { echo "FAIL node_modules has 3d-tiles-renderer $v, not $tiles: run npm ci"; fail=1; }
  for f in $present; do
    cmp -s "$nm/$f" "$f" || { echo "FAIL vendor/$f differs from node_modules/$f (the pinned npm package)"; fail=1; }
  done
  [ $fail = 0 ] && echo "ok   vendor/ equals the pinned npm packages (three $three, 3d-tiles-renderer $tiles)"
elif [ "${TERRAINFO_REQUIRE_TEST_DEPS:-0}" = 1 ]; then
  echo "FAIL $web/node_modules missing: bash setup.sh test runs npm ci there"; exit 1
else
  [ $fail = 0 ] && echo "SKIP comparison with npm: no node_modules in $web (digests and versions checked)"
  [ $fail = 0 ] && exit 77
fi
[ $fail = 0 ] && echo "ok   digests, file list and pinned versions"
exit $fail
