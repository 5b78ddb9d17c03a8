"""@file tests/paraview_penetration.py
@brief Renders the last frame of a plate-penetration run coloured by material (the debris cloud),
and checks that the particle arrays are there and finite.

usage: xvfb-run -a pvbatch tests/paraview_penetration.py RUN.pvd OUT.png [CENTRE_Y_M HALF_HEIGHT_M]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pv_common import check_finite, open_last_frame, white_view  # noqa: E402
from paraview.simple import ColorBy, GetColorTransferFunction, Render, SaveScreenshot, Show  # noqa: E402

pvd, png = sys.argv[1], sys.argv[2]
centre_y = float(sys.argv[3]) if len(sys.argv) > 3 else -0.045
half = float(sys.argv[4]) if len(sys.argv) > 4 else 0.06
reader, data, last = open_last_frame(pvd)
check_finite(data, ["material", "density_kg_per_m3", "pressure_Pa", "velocity_m_per_s", "plastic_strain"])
print("t = %.3e s, %d particles" % (last, data.GetNumberOfPoints()))

view = white_view(1000, 1000)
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
