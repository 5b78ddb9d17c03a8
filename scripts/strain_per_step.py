# @file scripts/strain_per_step.py
# @brief How much a particle run deforms per time step: the plastic strain each particle gains
#        between two frames, divided by the steps between them; the largest over the frames of its
#        maximum, 99th and 90th percentiles and mean over the particles.
# usage: pvpython scripts/strain_per_step.py RUN_DIR FRAME_INTERVAL
# (RUN_DIR holds frames/particles_*.vtp; FRAME_INTERVAL: the run's Output/Frame interval, in steps;
# the frame at the end time may close a shorter interval, whose figures then come out low.)
# The ASPH G-field smoothing interval is in steps; this says what an interval means in strain, so
# that a setting can be carried from one scene to another (README, plate penetration).
import glob
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

run, steps = sys.argv[1], int(sys.argv[2])
files = sorted(glob.glob(run + "/frames/particles_*.vtp"))
if len(files) < 2:
    sys.exit(f"{run}/frames: fewer than two particle frames")
stats, previous = [], None
for name in files:
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(name)
    reader.Update()
    eps = vtk_to_numpy(reader.GetOutput().GetPointData().GetArray("plastic_strain")).copy()
    if previous is not None and len(previous) == len(eps):
        rate = (eps - previous) / steps
        stats.append([rate.max(), np.percentile(rate, 99), np.percentile(rate, 90), rate.mean()])
    previous = eps
top = np.max(np.array(stats), axis=0)
print(f"{run}: plastic strain per step, largest over {len(stats)} frame intervals: "
      f"max {top[0]:.2e}, p99 {top[1]:.2e}, p90 {top[2]:.2e}, mean {top[3]:.2e}")
