"""@file tests/paraview_mesh.py
@brief Opens an FE run's .pvd (VTU frames of the deal.II mesh) in ParaView (pvbatch), checks the
nodal velocity and the element arrays are finite on the last frame, and renders the deformed mesh
coloured by plastic strain, with its edges.

usage: xvfb-run -a pvbatch tests/paraview_mesh.py RUN.pvd OUT.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pv_common import (check_finite, colour_by_plastic_strain, open_last_frame,  # noqa: E402
                       save_fitted, white_view)
from paraview.simple import MergeBlocks, Show  # noqa: E402

CELL_ARRAYS = ["pressure_Pa", "density_kg_per_m3", "von_mises_Pa", "plastic_strain", "temperature_K",
               "jacobian_ratio", "time_step_ratio", "stress_yy_Pa"]

pvd, png = sys.argv[1], sys.argv[2]
reader, data, last = open_last_frame(pvd)
merged = MergeBlocks(Input=reader)
from paraview import servermanager  # noqa: E402
data = servermanager.Fetch(merged)
if data.GetNumberOfCells() == 0:
    sys.exit("no elements in the last frame")
# deal.II's DataOut writes each cell as its own patch: element values arrive as point data
check_finite(data, ["velocity_m_per_s"] + CELL_ARRAYS)
eps = data.GetPointData().GetArray("plastic_strain").GetRange()
quality = data.GetPointData().GetArray("jacobian_ratio").GetRange()
print("frames %d, last t = %.3e s, %d elements, plastic strain %.3f..%.3f, Jacobian ratio %.3f..%.3f"
      % (len(reader.TimestepValues), last, data.GetNumberOfCells(), eps[0], eps[1], quality[0], quality[1]))

view = white_view(900, 900)
display = Show(merged, view)
display.SetRepresentationType("Surface With Edges")
colour_by_plastic_strain([display], view, eps[1])
bounds = data.GetBounds()
three_d = bounds[5] - bounds[4] > 1e-12
centre = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])]
save_fitted(view, png, centre, ([centre[0] + 0.05, centre[1] + 0.03, centre[2] + 0.06] if three_d
                                 else [centre[0], centre[1], 0.08]))
