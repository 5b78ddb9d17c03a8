"""@file tests/paraview_penetration.py
@brief Renders the last frame of a plate-penetration run coloured by material (the debris cloud),
and checks that the particle arrays are there and finite.

usage: xvfb-run -a pvbatch tests/paraview_penetration.py RUN.pvd OUT.png [CENTRE_Y_M HALF_HEIGHT_M]
"""
import math
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
                             OpenDataFile, Render, SaveScreenshot, Show, UpdatePipeline)
from paraview import servermanager

pvd, png = sys.argv[1], sys.argv[2]
centre_y = float(sys.argv[3]) if len(sys.argv) > 3 else -0.045
half = float(sys.argv[4]) if len(sys.argv) > 4 else 0.06
reader = OpenDataFile(pvd)
last = reader.TimestepValues[-1]
UpdatePipeline(time=last, proxy=reader)
data = servermanager.Fetch(reader)
for name in ("material", "density_kg_per_m3", "pressure_Pa", "velocity_m_per_s", "plastic_strain"):
    a = data.GetPointData().GetArray(name)
    if a is None:
        sys.exit("missing array " + name)
    for i in range(a.GetNumberOfTuples()):
        if not all(math.isfinite(a.GetComponent(i, c)) for c in range(a.GetNumberOfComponents())):
            sys.exit("non-finite %s at particle %d" % (name, i))
print("t = %.3e s, %d particles" % (last, data.GetNumberOfPoints()))

GetAnimationScene().UpdateAnimationUsingDataTimeSteps()
GetAnimationScene().AnimationTime = last
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1000, 1000]
try:
    view.UseColorPaletteForBackground = 0
    view.OrientationAxesVisibility = 0
except AttributeError:
    pass
view.Background = [1, 1, 1]
display = Show(reader, view)
display.SetRepresentationType("Points")
display.PointSize = 2
ColorBy(display, ("POINTS", "material"))
lut = GetColorTransferFunction("material")
lut.ApplyPreset("Rainbow Uniform", True)
lut.RescaleTransferFunction(0.0, 1.0)
display.SetScalarBarVisibility(view, False)
Render(view)
view.CameraPosition = [0, centre_y, 0.3]
view.CameraFocalPoint = [0, centre_y, 0]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = half
Render(view)
SaveScreenshot(png, view, ImageResolution=[1000, 1000])
print("wrote " + png)
