"""@file tests/paraview_ellipses.py
@brief Renders the last frame of an ASPH run with each particle's smoothing ellipse (ParaView's
Tensor Glyph filter on the H tensor), coloured by plastic strain; checks the tensor arrays exist.

usage: xvfb-run -a pvbatch tests/paraview_ellipses.py RUN.pvd OUT.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pv_common import check_finite, colour_by_plastic_strain, open_last_frame, white_view  # noqa: E402
from paraview.simple import Render, SaveScreenshot, Show, TensorGlyph  # noqa: E402

pvd, png = sys.argv[1], sys.argv[2]
reader, data, last = open_last_frame(pvd)
check_finite(data, ["H_tensor_m", "H_eigenvalues_m"])
eig = data.GetPointData().GetArray("H_eigenvalues_m")
ratio = max(eig.GetComponent(i, 1) / eig.GetComponent(i, 0) for i in range(eig.GetNumberOfTuples()))
print("particles %d, largest anisotropy of H %.2f" % (data.GetNumberOfPoints(), ratio))

view = white_view(1000, 800)
glyphs = TensorGlyph(Input=reader, GlyphType="Sphere")
glyphs.Tensors = ["POINTS", "H_tensor_m"]
glyphs.Scalars = ["POINTS", "plastic_strain"]
glyphs.ScaleFactor = 1.0  # a unit-diameter sphere scaled by H: semi-axes are H's eigenvalues / 2
glyphs.ExtractEigenvalues = 1
glyphs.ColorGlyphs = 1
display = Show(glyphs, view)
Render(view)
colour_by_plastic_strain([display], view, location="Upper Right Corner")
# the impact end, where the ellipses flatten
view.CameraPosition = [0, 0.004, 0.03]
view.CameraFocalPoint = [0, 0.004, 0]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.0050
Render(view)
SaveScreenshot(png, view, ImageResolution=[1000, 800])
print("wrote " + png)
