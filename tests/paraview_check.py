"""@file tests/paraview_check.py
@brief Opens a run's .pvd in ParaView (pvbatch), checks that the particle arrays exist with finite
values on the last frame, and renders it coloured by plastic strain.

usage: xvfb-run -a pvbatch tests/paraview_check.py RUN.pvd OUT.png
"""
import math
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
                             GetDisplayProperties, GetScalarBar, OpenDataFile, Render, ResetCamera, SaveScreenshot, Show,
                             UpdatePipeline)
from paraview import servermanager

REQUIRED = ["density_kg_per_m3", "pressure_Pa", "velocity_m_per_s", "deviatoric_stress_Pa", "von_mises_Pa",
            "plastic_strain", "internal_energy_J_per_kg", "smoothing_length_m", "material"]

pvd, png = sys.argv[1], sys.argv[2]
reader = OpenDataFile(pvd)
times = reader.TimestepValues
if not times:
    sys.exit("no time steps in " + pvd)
last = times[-1]
UpdatePipeline(time=last, proxy=reader)
data = servermanager.Fetch(reader)
points = data.GetPointData()
n = data.GetNumberOfPoints()
if n == 0:
    sys.exit("no particles in the last frame")
for name in REQUIRED:
    array = points.GetArray(name)
    if array is None:
        sys.exit("missing array " + name)
    for i in range(array.GetNumberOfTuples()):
        for c in range(array.GetNumberOfComponents()):
            if not math.isfinite(array.GetComponent(i, c)):
                sys.exit("non-finite %s at particle %d" % (name, i))
eps = points.GetArray("plastic_strain").GetRange()
print("frames %d, last t = %.3e s, %d particles, plastic strain %.3f..%.3f" % (len(times), last, n, eps[0], eps[1]))

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = last
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 900]
try:
    view.UseColorPaletteForBackground = 0  # ParaView >= 5.10: otherwise the palette wins
except AttributeError:
    pass
view.Background = [1, 1, 1]
try:
    view.OrientationAxesVisibility = 0
except AttributeError:
    pass
display = Show(reader, view)
display.SetRepresentationType("Points")
display.PointSize = 6
display.RenderPointsAsSpheres = 1
ColorBy(display, ("POINTS", "plastic_strain"))
lut = GetColorTransferFunction("plastic_strain")
lut.ApplyPreset("Viridis (matplotlib)", True)
lut.RescaleTransferFunction(0.0, max(eps[1], 1e-6))
display.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "plastic strain"
bar.ComponentTitle = ""
bar.TitleColor = [0, 0, 0]
bar.LabelColor = [0, 0, 0]
view.CameraPosition = [0, 0.011, 0.08]
view.CameraFocalPoint = [0, 0.011, 0]
view.CameraViewUp = [0, 1, 0]
ResetCamera(view)
Render(view)
SaveScreenshot(png, view, ImageResolution=[900, 900])
print("wrote " + png)
