"""@file tests/pv_common.py
@brief What the pvbatch scripts share: open a series at its last frame, check arrays are finite,
a white render view, particles as spheres, a readable colour bar, the plastic-strain colouring, a
fitted picture.
"""
import math
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
                             GetScalarBar, OpenDataFile, Render, ResetCamera, SaveScreenshot, Show,
                             UpdatePipeline)


def open_last_frame(pvd):
    """The reader of a .pvd series, its fetched last frame, and that frame's time."""
    reader = OpenDataFile(pvd)
    times = list(reader.TimestepValues)
    if not times:
        sys.exit("no time steps in " + pvd)
    last = times[-1]
    UpdatePipeline(time=last, proxy=reader)
    GetAnimationScene().UpdateAnimationUsingDataTimeSteps()
    GetAnimationScene().AnimationTime = last
    return reader, servermanager.Fetch(reader), last


def check_finite(data, names):
    """Exit with a message naming the array and point unless every named array is present and finite."""
    points = data.GetPointData()
    for name in names:
        array = points.GetArray(name)
        if array is None:
            sys.exit("missing array " + name)
        for i in range(array.GetNumberOfTuples()):
            for c in range(array.GetNumberOfComponents()):
                if not math.isfinite(array.GetComponent(i, c)):
                    sys.exit("non-finite %s at point %d" % (name, i))


def white_view(width, height):
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [width, height]
    try:
        view.UseColorPaletteForBackground = 0  # ParaView >= 5.10: otherwise the palette wins
        view.OrientationAxesVisibility = 0
    except AttributeError:
        pass
    view.Background = [1, 1, 1]
    return view


def show_points(source, view, size):
    """Show a particle set as spheres of `size` pixels."""
    display = Show(source, view)
    display.SetRepresentationType("Points")
    display.PointSize = size
    display.RenderPointsAsSpheres = 1
    return display


def dark_colour_bar(lut, view, title, location=None):
    bar = GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    if location:
        bar.WindowLocation = location
    return bar


def colour_by_plastic_strain(displays, view, top=None, location=None, fixed=False):
    """Colour the displays by plastic strain on one Viridis scale (from 0 to `top`, if given; `fixed`:
    kept there however the data change), the first display's colour bar shown."""
    for display in displays:
        ColorBy(display, ("POINTS", "plastic_strain"))
    lut = GetColorTransferFunction("plastic_strain")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    if fixed:
        lut.AutomaticRescaleRangeMode = "Never"
    if top is not None:
        lut.RescaleTransferFunction(0.0, max(top, 1e-6))
    displays[0].SetScalarBarVisibility(view, True)
    dark_colour_bar(lut, view, "plastic strain", location)
    return lut


def save_fitted(view, png, focal, position, parallel=False):
    """Look from `position` at `focal` (y up; a parallel projection if asked), fit the camera to
    what is shown, and write the picture at the view's size."""
    view.CameraParallelProjection = 1 if parallel else 0
    view.CameraPosition = position
    view.CameraFocalPoint = focal
    view.CameraViewUp = [0, 1, 0]
    ResetCamera(view)
    Render(view)
    SaveScreenshot(png, view, ImageResolution=list(view.ViewSize))
    print("wrote " + png)
