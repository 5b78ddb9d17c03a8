"""@file tests/paraview_ellipses.py
@brief Renders the last frame of an ASPH run with each particle's smoothing ellipse (ParaView's
Tensor Glyph filter on the H tensor), coloured by plastic strain; checks the tensor arrays exist.

usage: xvfb-run -a pvbatch tests/paraview_ellipses.py RUN.pvd OUT.png [ZOOM]
"""
import math
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
                             GetScalarBar, OpenDataFile, Render, SaveScreenshot, Show, TensorGlyph,
                             UpdatePipeline)
from paraview import servermanager

pvd, png = sys.argv[1], sys.argv[2]
reader = OpenDataFile(pvd)
last = reader.TimestepValues[-1]
UpdatePipeline(time=last, proxy=reader)
data = servermanager.Fetch(reader)
pd = data.GetPointData()
for name in ("H_tensor_m", "H_eigenvalues_m"):
    a = pd.GetArray(name)
    if a is None:
        sys.exit("missing array " + name)
    for i in range(a.GetNumberOfTuples()):
        if not all(math.isfinite(a.GetComponent(i, c)) for c in range(a.GetNumberOfComponents())):
            sys.exit("non-finite %s at particle %d" % (name, i))
eig = pd.GetArray("H_eigenvalues_m")
ratio = max(eig.GetComponent(i, 1) / eig.GetComponent(i, 0) for i in range(eig.GetNumberOfTuples()))
print("particles %d, largest anisotropy of H %.2f" % (data.GetNumberOfPoints(), ratio))

GetAnimationScene().UpdateAnimationUsingDataTimeSteps()
GetAnimationScene().AnimationTime = last
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1000, 800]
try:
    view.UseColorPaletteForBackground = 0
    view.OrientationAxesVisibility = 0
except AttributeError:
    pass
view.Background = [1, 1, 1]

glyphs = TensorGlyph(Input=reader, GlyphType="Sphere")
glyphs.Tensors = ["POINTS", "H_tensor_m"]
glyphs.Scalars = ["POINTS", "plastic_strain"]
glyphs.ScaleFactor = 1.0  # a unit-diameter sphere scaled by H: semi-axes are H's eigenvalues / 2
glyphs.ExtractEigenvalues = 1
glyphs.ColorGlyphs = 1
display = Show(glyphs, view)
Render(view)
ColorBy(display, ("POINTS", "plastic_strain"))
lut = GetColorTransferFunction("plastic_strain")
lut.ApplyPreset("Viridis (matplotlib)", True)
display.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "plastic strain"
bar.ComponentTitle = ""
bar.TitleColor = [0, 0, 0]
bar.LabelColor = [0, 0, 0]
bar.WindowLocation = "Upper Right Corner"
# the impact end, where the ellipses flatten
view.CameraPosition = [0, 0.004, 0.03]
view.CameraFocalPoint = [0, 0.004, 0]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.0050
Render(view)
SaveScreenshot(png, view, ImageResolution=[1000, 800])
print("wrote " + png)
