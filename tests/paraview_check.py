"""@file tests/paraview_check.py
@brief Opens a run's .pvd in ParaView (pvbatch), checks that the particle arrays exist with finite
values on the last frame, and renders it coloured by plastic strain.

usage: xvfb-run -a pvbatch tests/paraview_check.py RUN.pvd OUT.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pv_common import (check_finite, colour_by_plastic_strain, open_last_frame,  # noqa: E402
                       save_fitted, show_points, white_view)

REQUIRED = ["density_kg_per_m3", "pressure_Pa", "velocity_m_per_s", "deviatoric_stress_Pa", "von_mises_Pa",
            "plastic_strain", "internal_energy_J_per_kg", "smoothing_length_m", "material"]

pvd, png = sys.argv[1], sys.argv[2]
reader, data, last = open_last_frame(pvd)
if data.GetNumberOfPoints() == 0:
    sys.exit("no particles in the last frame")
check_finite(data, REQUIRED)
eps = data.GetPointData().GetArray("plastic_strain").GetRange()
print("frames %d, last t = %.3e s, %d particles, plastic strain %.3f..%.3f"
      % (len(reader.TimestepValues), last, data.GetNumberOfPoints(), eps[0], eps[1]))

view = white_view(900, 900)
display = show_points(reader, view, 6)
colour_by_plastic_strain([display], view, eps[1])
save_fitted(view, png, [0, 0.011, 0], [0, 0.011, 0.08])
