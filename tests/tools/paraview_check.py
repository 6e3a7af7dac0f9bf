# ParaView (pvbatch paraview_check.py CH BV VW OUTDIR): opens the outputs with paraview.simple's
# OpenDataFile, as File > Open does, prints what ParaView sees (cells, point and cell arrays) and
# renders frusta.ply; exit 1 when a field or the frusta are missing.
import os
import sys

from paraview import servermanager
from paraview.simple import CreateView, OpenDataFile, Render, SaveScreenshot, Show
from vtkmodules.vtkIOImage import vtkPNGReader

ch, bv, vw, out = sys.argv[1:5]
fails = 0


def check(cond, what):
    global fails
    print(("ok   " if cond else "FAIL ") + "ParaView " + what)
    fails += 0 if cond else 1


def arrays(reader):
    return ([reader.PointData[k].Name for k in range(len(reader.PointData))],
            [reader.CellData[k].Name for k in range(len(reader.CellData))])


for path, want_cell in ((f"{ch}/polygonal.vtp", {"i1", "i2", "i3"}),
                        (f"{bv}/assignment.vtp", {"best_view", "covered", "quality", "importance"}),
                        (f"{bv}/uncovered.vtp", {"triangle", "quality"})):
    r = OpenDataFile(path)
    r.UpdatePipeline()
    point, cell = arrays(r)
    check(want_cell <= set(cell),
          f"{path.split('/')[-1]}: {r.GetDataInformation().GetNumberOfCells()} cells, "
          f"cell arrays {sorted(cell)}, point arrays {sorted(point)}")

frusta = OpenDataFile(f"{vw}/frusta.ply")
frusta.UpdatePipeline()
data = servermanager.Fetch(frusta)
view = CreateView("RenderView")
view.ViewSize = [400, 400]
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
shown = Show(frusta, view)
shown.DiffuseColor = shown.AmbientColor = [0, 0, 0]
view.ResetCamera()
Render(view)
SaveScreenshot(f"{out}/paraview_frusta.png", view, ImageResolution=[400, 400])
png = vtkPNGReader()
png.SetFileName(f"{out}/paraview_frusta.png")
png.Update()
pixels = png.GetOutput().GetPointData().GetScalars()
dark = sum(1 for i in range(pixels.GetNumberOfTuples())
           if sum(pixels.GetTuple(i)[:3]) < 300)
share = dark / pixels.GetNumberOfTuples()
check(data.GetNumberOfPolys() > 0 and share > 0.01,
      f"frusta.ply: {data.GetNumberOfPolys()} faces, {data.GetNumberOfLines()} lines; drawn on "
      f"{100 * share:.1f} % of {out}/paraview_frusta.png")
sys.stdout.flush()
os._exit(1 if fails else 0)  # before the X connection's teardown, which Xvfb answers GLXBadContext
