"""@file tests/paraview_hybrid.py
@brief Opens a hybrid run's .pvd (per frame: the particles as part 0, the live FE mesh as part 1)
in ParaView (pvbatch), checks both parts are there on the last frame with finite arrays, and renders
the mesh (edges, coloured by plastic strain) with the converted particles as points on top.

usage: xvfb-run -a pvbatch tests/paraview_hybrid.py RUN.pvd OUT.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pv_common import (check_finite, colour_by_plastic_strain, open_last_frame,  # noqa: E402
                       save_fitted, show_points, white_view)
from paraview import servermanager  # noqa: E402
from paraview.simple import ExtractBlock, MergeBlocks, Show  # noqa: E402

pvd, png = sys.argv[1], sys.argv[2]
reader, data, last = open_last_frame(pvd)
if data.GetNumberOfBlocks() < 2:
    sys.exit("the last frame has %d part(s), not particles and mesh" % data.GetNumberOfBlocks())
parts = []
for b in range(2):
    block = ExtractBlock(Input=reader)
    try:
        block.Selectors = ["/Root/Block%d" % b]  # ParaView >= 5.10
    except AttributeError:
        block.BlockIndices = [b + 1]
    merged = MergeBlocks(Input=block)
    parts.append((merged, servermanager.Fetch(merged)))
particles, mesh = parts[0][1], parts[1][1]
if particles.GetNumberOfPoints() == 0 or mesh.GetNumberOfCells() == 0:
    sys.exit("empty part: %d particles, %d elements" % (particles.GetNumberOfPoints(), mesh.GetNumberOfCells()))
check_finite(particles, ["density_kg_per_m3", "pressure_Pa", "velocity_m_per_s", "origin_element",
                         "converted_at_s"])
check_finite(mesh, ["velocity_m_per_s", "plastic_strain", "pressure_Pa", "jacobian_ratio"])
origin = particles.GetPointData().GetArray("origin_element").GetRange()
print("frames %d, last t = %.3e s: %d particles (from elements %d..%d), %d elements"
      % (len(reader.TimestepValues), last, particles.GetNumberOfPoints(), origin[0], origin[1],
         mesh.GetNumberOfCells()))

view = white_view(900, 900)
eps_hi = max(mesh.GetPointData().GetArray("plastic_strain").GetRange()[1],
             particles.GetPointData().GetArray("plastic_strain").GetRange()[1], 1e-6)
shown = Show(parts[1][0], view)
shown.SetRepresentationType("Surface With Edges")
dots = show_points(parts[0][0], view, 4)
colour_by_plastic_strain([shown, dots], view, eps_hi, fixed=True)
bounds = mesh.GetBounds()
centre = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.0]
save_fitted(view, png, centre, [centre[0], centre[1], 0.08])
