# QGIS (python3 qgis_check.py CHANNEL_DIR VIEWS_DIR DEM): loads the outputs with the QGIS 3 API as the
# Add Layer dialogs do (default styles, the OGR and delimited-text providers) and checks what QGIS
# sees: the .qml styles, the PNG on the DEM grid, the footprints in the DEM's CRS, numeric CSV columns.
import sys, os
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
from qgis.core import (QgsApplication, QgsVectorLayer, QgsRasterLayer, QgsCoordinateReferenceSystem)
app = QgsApplication([], False); app.initQgis()
from osgeo import gdal, osr
ch, vw, dem = sys.argv[1:4]
fails = 0
def ok(cond, what):
    global fails
    print(("ok   " if cond else "FAIL ") + what); fails += 0 if cond else 1
for m in ("i1", "i2", "i3"):
    r = QgsRasterLayer(f"{ch}/{m}.tif", m)
    r.loadDefaultStyle()
    ok(r.isValid() and r.renderer().type() == "singlebandpseudocolor",
       f"QGIS {m}.tif: valid, style {m}.qml applied ({r.renderer().type()})")
png = QgsRasterLayer(f"{ch}/i2_grey.png", "grey"); tif = QgsRasterLayer(f"{ch}/i2.tif", "i2")
ok(png.isValid() and png.crs() == tif.crs() and png.extent() == tif.extent(),
   f"QGIS i2_grey.png: placed on the DEM grid, CRS {png.crs().authid() or 'WKT'}, extent {png.extent().toString(2)}")
want = QgsCoordinateReferenceSystem.fromWkt(gdal.Open(dem).GetProjection())
for f in ("footprints.geojson", "footprints.gpkg"):
    v = QgsVectorLayer(f"{vw}/{f}", f, "ogr")
    ok(v.isValid() and v.featureCount() > 0 and v.crs() == want,
       f"QGIS {f}: {v.featureCount()} features, CRS equal to the DEM's WKT-only CRS ({v.crs().description() or v.crs().toProj()[:60]})")
uri = f"file://{ch}/polygonal.csv?delimiter=,&detectTypes=yes"
c = QgsVectorLayer(uri, "csv", "delimitedtext")
types = {fl.name(): fl.typeName() for fl in c.fields()}
ok(c.isValid() and all(types.get(k, "").lower() in ("double", "real") for k in ("i1", "i2", "i3")),
   f"QGIS polygonal.csv: {c.featureCount()} rows, i1/i2/i3 typed {types.get('i1')}/{types.get('i2')}/{types.get('i3')}")
sys.stdout.flush()
os._exit(1 if fails else 0)  # QGIS 3.22's exitQgis() crashes in this offscreen, providerless use
