#!/usr/bin/env bash
# The installed package (docs/install.md), as a user gets it: cmake --install into a prefix, the
# prefix moved to another folder, then demo and report run from there with no TERRAINFO_* variable
# set; the reports must have their viewer (report.json: libraries copied) and pass the browser test.
# Then cpack -G DEB: the package's contents and dependencies.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
rm -rf "$work" && mkdir -p "$work"
unset TERRAINFO_SHARE TERRAINFO_REPORT_WEB TERRAINFO_SAMPLES

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
mv "$work/prefix" "$work/moved"
P=$work/moved
for f in bin/terrainfo share/terrainfo/web/index.html share/terrainfo/web/viewer.js share/terrainfo/web/report.css \
         share/terrainfo/web/vendor/three.min.js share/terrainfo/web/vendor/chart.umd.js \
         share/terrainfo/web/vendor/LICENSE.three.txt share/terrainfo/web/vendor/LICENSE.chart.js.md \
         share/terrainfo/samples/jacksboro_fault_dem.tif share/terrainfo/samples/jacksboro_orthophoto_utm.tif \
         share/terrainfo/samples/helicopter_survey/poses.csv share/man/man1/terrainfo.1.gz \
         share/bash-completion/completions/terrainfo share/doc/terrainfo/README.md; do
  [ -f "$P/$f" ] || bad "installed $f missing"
done
[ $fail = 0 ] && ok "prefix holds the binary, web assets, samples, man page, completion, docs"

# Nothing the installed binary needs points into the source or build tree.
for d in "$src/src/report/web" "$src/samples" "$build/share" "$build/bin"; do
  if grep -aqF "$d" "$P/bin/terrainfo"; then bad "the binary holds the path $d"; fi
done
if readelf -d "$P/bin/terrainfo" | grep -E 'R(UN)?PATH' | grep -qF "$build"; then bad "the binary's RUNPATH names the build tree"; fi
[ $fail = 0 ] && ok "no source or build path in the installed binary"

v=$("$P/bin/terrainfo" --version)
echo "$v" | sed 's/^/     /'
echo "$v" | head -n1 | grep -qE '^terrainfo [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{7,}' || bad "--version: no version and git revision"
for w in Embree OSMesa MPI AVX-512; do echo "$v" | grep -q "$w" || bad "--version does not mention $w"; done

gzip -dc "$P/share/man/man1/terrainfo.1.gz" >"$work/terrainfo.1"
grep -q '^\.TH TERRAINFO "1"' "$work/terrainfo.1" && grep -q '^\.SS channel' "$work/terrainfo.1" &&
  grep -q '^\.SS report' "$work/terrainfo.1" && grep -q -- '--resolution' "$work/terrainfo.1" &&
  ok "man page: terrainfo(1) with each subcommand's options" || bad "man page incomplete"

# Completion: subcommands and a subcommand's options, as bash asks for them.
comp() { bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _terrainfo; echo "${COMPREPLY[*]}"' \
           _ "$P/share/bash-completion/completions/terrainfo" "$@"; }
c1=$(PATH="$P/bin:$PATH" comp terrainfo ch) c2=$(PATH="$P/bin:$PATH" comp terrainfo report --bes)
[ "$c1" = channel ] && [ "$c2" = --bestviews ] && ok "bash completion: 'ch' -> $c1, 'report --bes' -> $c2" ||
  bad "bash completion: 'ch' -> '$c1', 'report --bes' -> '$c2'"

# demo and report from the moved prefix (the demo ends with its own report).
(cd "$work" && "$P/bin/terrainfo" demo --views hemisphere:162 --resolution 320 --out "$work/demo" -q) >"$work/demo.log"
libs() { sed -n 's/.*"libraries": *\([a-z]*\).*/\1/p' "$1/report.json"; }
[ "$(libs "$work/demo/report")" = true ] && [ -f "$work/demo/report/lib/three.min.js" ] &&
  ok "demo from the moved prefix: its report has three.js and Chart.js" || bad "demo's report lacks its libraries"
bash "$src/tests/report/make_sample_report.sh" "$P/bin/terrainfo" "$P/share/terrainfo/samples" "$work/sample"
[ "$(libs "$work/sample/report")" = true ] && ok "report from the moved prefix: libraries copied" ||
  bad "report lacks its libraries"
if command -v node >/dev/null; then
  node "$src/tests/report/browser_test.mjs" "$work/sample/report" "$work/browser.png" || bad "browser test of the installed report"
elif [ "${TERRAINFO_REQUIRE_TEST_DEPS:-0}" = 1 ]; then
  bad "node not found: the browser test of the installed report cannot run (bash setup.sh test installs nodejs)"
else
  echo "SKIP browser test of the installed report: node not found"
fi

# The Debian package.
(cd "$build" && cpack -G DEB -B "$work/deb" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; bad "cpack -G DEB failed"; }
deb=$(ls "$work"/deb/terrainfo_*.deb 2>/dev/null | head -n1)
if [ -n "$deb" ]; then
  dpkg-deb -c "$deb" >"$work/deb-contents.txt"
  for f in ./usr/bin/terrainfo ./usr/share/terrainfo/web/index.html ./usr/share/terrainfo/web/vendor/three.min.js \
           ./usr/share/terrainfo/web/vendor/chart.umd.js ./usr/share/terrainfo/samples/jacksboro_fault_dem.tif \
           ./usr/share/man/man1/terrainfo.1.gz ./usr/share/bash-completion/completions/terrainfo; do
    grep -q " $f\$" "$work/deb-contents.txt" || bad "$(basename "$deb") lacks $f"
  done
  dep=$(dpkg-deb -f "$deb" Depends)
  echo "     Depends: $dep"
  for lib in libgdal libvtk libembree libosmesa libopenimageio libgeographiclib; do
    echo "$dep" | grep -q "$lib" || bad "Depends lacks $lib"
  done
  echo "$dep" | grep -q -- '-dev' && bad "Depends names a -dev package"
  mkdir -p "$work/deb-root" && dpkg-deb -x "$deb" "$work/deb-root"
  "$work/deb-root/usr/bin/terrainfo" --version >/dev/null || bad "the packaged binary does not run"
  [ $fail = 0 ] && ok "$(basename "$deb"): $(wc -l <"$work/deb-contents.txt") entries, binary, assets, samples, man page, completion"
else
  bad "no .deb written"
fi
exit $fail
