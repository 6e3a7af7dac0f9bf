#!/usr/bin/env bash
# Opens Terrainfo's outputs, headless, in the tools users open them with (Debian 12's QGIS 3.22,
# CloudCompare 2.11, MeshLab 2020.09, ParaView 5.11, Blender 3.4, GDAL's COG validator) and checks
# what each tool sees. Not part of `bash setup.sh test`: these are ~2 GB of GUI applications, and
# Debian's paraview package removes libvtk9-dev (its python3-paraview conflicts with python3-vtk9),
# so it cannot be installed beside a build. Install them with
#   apt-get install qgis python3-qgis cloudcompare meshlab blender xvfb paraview
# and, to build again afterwards, `apt-get install libvtk9-dev python3-vtk9` (which removes
# python3-paraview) plus `apt-get download python3-paraview && dpkg -x python3-paraview_*.deb DIR`:
# PARAVIEW_PYTHON=DIR/usr/lib/python3/dist-packages then gives pvbatch its modules back.
#
#   tests/tools/open_in_users_tools.sh [TERRAINFO] [WORKDIR]
# Prints one line per check (ok / FAIL), exits 1 when any fails, 2 when a tool is missing.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tf=${1:-$root/build/bin/terrainfo}
work=${2:-$(mktemp -d /tmp/terrainfo-tools.XXXXXX)}
pvpath=${PARAVIEW_PYTHON:-/usr/lib/python3/dist-packages}
py=/usr/bin/python3
missing=()
for t in xvfb-run CloudCompare meshlabserver pvbatch blender gdalwarp; do
  command -v "$t" >/dev/null || missing+=("$t")
done
$py -c "import qgis.core" 2>/dev/null || missing+=(python3-qgis)
[ -d "$pvpath/paraview" ] || missing+=("paraview python modules in $pvpath (PARAVIEW_PYTHON)")
if [ ${#missing[@]} -gt 0 ]; then
  echo "open_in_users_tools: missing: ${missing[*]}" >&2
  exit 2
fi
mkdir -p "$work"
cd "$work" || exit 2
rm -rf ch bv en en_y vw vw_lcc
S=$root/samples
dem=$S/jacksboro_fault_dem.tif
# A DEM whose projected CRS has no EPSG code (WKT only): the footprints must keep it.
gdalwarp -q -overwrite -tr 90 90 -t_srs "+proj=lcc +lat_0=36 +lon_0=-84.1 +lat_1=35.5 \
+lat_2=37.5 +x_0=150000 +y_0=20000 +ellps=GRS80 +units=m +no_defs" "$dem" dem_lcc.tif || exit 1
set -e
"$tf" channel -q --dem "$dem" --texture "$S/jacksboro_orthophoto_utm.tif" --views hemisphere:162 \
  --keep-channel --out ch
"$tf" bestviews -q --channel ch --out bv
"$tf" enhance -q --channel ch --out en
"$tf" enhance -q --channel ch --obj-up y --out en_y
"$tf" views -q --views "$S/helicopter_survey/poses.csv" --dem "$dem" --out vw
"$tf" views -q --views "$S/helicopter_survey/poses.csv" --dem dem_lcc.tif --out vw_lcc
set +e
fails=0
report() {  # report OK|FAIL TEXT
  echo "$1 $2"
  [ "${1// /}" = ok ] || fails=$((fails + 1))
}

# GDAL's COG validator (python3-gdal's sample script) on every raster.
cog=$($py -c "import osgeo_utils.samples.validate_cloud_optimized_geotiff as m; print(m.__file__)")
for f in ch/i1.tif ch/i2.tif ch/i3.tif bv/coverage.tif en/orthophoto_enhanced.tif; do
  ovr=$(gdalinfo "$f" | grep -c "Overviews:")
  if $py "$cog" -q "$f" && gdalinfo "$f" | grep -q "LAYOUT=COG" && [ "$ovr" -gt 0 ]; then
    report "ok  " "GDAL $f: LAYOUT=COG, valid Cloud-Optimized GeoTIFF, overviews on $ovr band(s)"
  else
    report FAIL "GDAL $f: not a valid COG with overviews"
  fi
done

# CloudCompare's command line: the PLY's vertex scalar fields, as its ASCII export lists them.
for f in ch/polygonal.ply:i1,i2,i3 bv/assignment.ply:quality,importance; do
  ply=${f%%:*} want=${f#*:}
  rm -rf cc && mkdir cc && cp "$ply" cc/
  (cd cc && xvfb-run -a CloudCompare -SILENT -O "$(basename "$ply")" -EXTRACT_VERTICES \
    -C_EXPORT_FMT ASC -ADD_HEADER -SAVE_CLOUDS >log 2>&1)
  header=$(head -1 cc/*.asc 2>/dev/null)
  ok=1
  for w in ${want//,/ }; do grep -qw "$w" <<<"$header" || ok=0; done
  if [ $ok = 1 ]; then report "ok  " "CloudCompare $ply: scalar fields in its export header '$header'"
  else report FAIL "CloudCompare $ply: expected scalar fields $want, header '$header'"; fi
done

# MeshLab's meshlabserver: enhanced.ply's vertex colours (none: white) and quality (the grey).
xvfb-run -a meshlabserver -i en/enhanced.ply -o meshlab_enhanced.ply -m vc vq wt >meshlab.log 2>&1
$py - meshlab_enhanced.ply <<'PY'
import sys
import numpy as np
b = open(sys.argv[1], "rb").read()
head = b[:b.index(b"end_header\n")].decode()
n = int(head.split("element vertex ")[1].split()[0])
props = [l.split()[-1] for l in head.splitlines() if l.startswith("property") and "list" not in l]
types = {"x": "<f4", "y": "<f4", "z": "<f4", "red": "u1", "green": "u1", "blue": "u1",
         "alpha": "u1", "quality": "<f4"}
v = np.frombuffer(b, np.dtype([(p, types[p]) for p in props[:8]]), n, len(head) + 11)
white = all((v[c] == 255).all() for c in ("red", "green", "blue"))
q = v["quality"]
good = white and 0 <= q.min() and q.max() <= 1 and q.max() > q.min()
print(("ok   " if good else "FAIL ") + f"MeshLab en/enhanced.ply: {n} vertices, vertex colour "
      f"{'white (no second enhancement over the texture)' if white else 'not white'}, "
      f"quality (grey factor) {q.min():.3f}..{q.max():.3f}, texture coordinates per wedge")
sys.exit(0 if good else 1)
PY
[ $? = 0 ] || fails=$((fails + 1))

# ParaView's pvbatch: the .vtp fields and the frusta drawn as faces.
PYTHONPATH=$pvpath xvfb-run -a pvbatch "$here/paraview_check.py" ch bv vw . 2>paraview.log
[ $? = 0 ] || fails=$((fails + 1))

# QGIS's Python API: styles, PNG placement, footprints' WKT-only CRS, numeric CSV columns.
QT_QPA_PLATFORM=offscreen $py "$here/qgis_check.py" "$PWD/ch" "$PWD/vw_lcc" "$PWD/dem_lcc.tif" \
  2>qgis.log
[ $? = 0 ] || fails=$((fails + 1))

# Blender: the GLB and the y-up OBJ imported with the default axes and rendered from above.
for m in en/enhanced.glb en_y/enhanced.obj; do
  out=blender_$(basename "$(dirname "$m")")_$(basename "$m" | tr . _).png
  bounds=$(blender -b --factory-startup -P "$here/blender_render.py" -- "$m" "$PWD/$out" 2>&1 |
    grep "^bounds")
  $py - "$out" "$m" "$bounds" <<'PY'
import sys
import numpy as np
from osgeo import gdal
out, model, bounds = sys.argv[1:4]
lo_hi = [float(x) for x in bounds.split()[1:]]
dx, dy, dz = (lo_hi[i + 3] - lo_hi[i] for i in range(3))
flat = dz < 0.2 * min(dx, dy)
a = gdal.Open(out).ReadAsArray().astype(float) / 255
opaque = a[3] > 0.5
value = a[:3].max(axis=0)
# A black strip (texels without a colour drawn black) is a band of image columns or rows whose
# terrain pixels are all black; the enhanced texture's own dark valleys are not.
medians = [np.median(value[:, j][opaque[:, j]]) for j in range(value.shape[1]) if opaque[:, j].sum() > 20]
medians += [np.median(value[i][opaque[i]]) for i in range(value.shape[0]) if opaque[i].sum() > 20]
black = sum(m < 0.01 for m in medians) / len(medians)
good = flat and opaque.mean() > 0.5 and black == 0
print(("ok   " if good else "FAIL ") + f"Blender {model}: {'lies flat' if flat else 'not flat'} "
      f"(extent {dx:.0f} x {dy:.0f} x {dz:.0f} m), covers {100 * opaque.mean():.0f} % of {out}; "
      f"darkest column or row median {min(medians):.3f}, black ones {100 * black:.1f} %")
sys.exit(0 if good else 1)
PY
  [ $? = 0 ] || fails=$((fails + 1))
done
echo "open_in_users_tools: $fails failed check(s); outputs and images in $work"
[ $fails = 0 ]
