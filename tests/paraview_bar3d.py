"""@file tests/paraview_bar3d.py
@brief Opens a 3D particle run's .pvd (the Taylor bar) in ParaView (pvbatch), checks the particle
arrays are finite on the last frame, prints the foot's radius by direction (how round the foot
stays on the cubic lattice), and renders the particles of the mid-plane slab |z| < dx seen along
z, coloured by plastic strain.

usage: xvfb-run -a pvbatch tests/paraview_bar3d.py RUN.pvd OUT.png SPACING_M
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pv_common import (check_finite, colour_by_plastic_strain, open_last_frame,  # noqa: E402
                       save_fitted, show_points, white_view)
from paraview.simple import Calculator, Threshold  # noqa: E402

pvd, png, dx = sys.argv[1], sys.argv[2], float(sys.argv[3])
reader, data, last = open_last_frame(pvd)
if data.GetNumberOfPoints() == 0:
    sys.exit("no particles in the last frame")
check_finite(data, ["density_kg_per_m3", "pressure_Pa", "velocity_m_per_s", "plastic_strain"])
points = data.GetPoints()
eps = data.GetPointData().GetArray("plastic_strain").GetRange()
print("frames %d, last t = %.3e s, %d particles, plastic strain %.3f..%.3f"
      % (len(reader.TimestepValues), last, data.GetNumberOfPoints(), eps[0], eps[1]))

# the foot: the outermost particle centre within 2 spacings of the wall, in 8 sectors of 45 degrees
# centred on the lattice's axes (0, 90, ...) and diagonals (45, 135, ...)
outer = [0.0] * 8
for i in range(data.GetNumberOfPoints()):
    x, y, z = points.GetPoint(i)
    if y > 2 * dx:
        continue
    sector = int(round(math.degrees(math.atan2(z, x)) / 45.0)) % 8
    outer[sector] = max(outer[sector], math.hypot(x, z))
axes = [outer[k] for k in (0, 2, 4, 6)]
diagonals = [outer[k] for k in (1, 3, 5, 7)]
print("foot radius (cm, centres): along the lattice axes %s, along its diagonals %s; diagonal / axis %.3f"
      % (" ".join("%.3f" % (100 * r) for r in axes), " ".join("%.3f" % (100 * r) for r in diagonals),
         sum(diagonals) / sum(axes)))

# the two lattice rows at z = -+dx/2 (a row leaves |z| < dx/2 as the foot spreads)
z = Calculator(Input=reader, ResultArrayName="z_m", Function="coordsZ")
slab = Threshold(Input=z, Scalars=["POINTS", "z_m"])
try:  # ParaView >= 5.10
    slab.LowerThreshold, slab.UpperThreshold = -dx, dx
except AttributeError:
    slab.ThresholdRange = [-dx, dx]

view = white_view(900, 900)
display = show_points(slab, view, 9)
colour_by_plastic_strain([display], view, eps[1])
save_fitted(view, png, [0, 0.011, 0], [0, 0.011, 0.08], parallel=True)
