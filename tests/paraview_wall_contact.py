"""@file tests/paraview_wall_contact.py
@brief How a plate sits on a wall at y = 0 over a run: per frame, the width of its points (mesh
nodes or particle centres), the height of the widest above the wall, and the span of those on the
wall (within 1e-7 m: nodes land on it; particle centres stay half a spacing above).
usage: xvfb-run -a pvbatch tests/paraview_wall_contact.py RUN.pvd
(docs/fem.md, the wall's normal condition: the anvil's plate lifts off, the symmetry plane's stays.)
"""
import sys

from paraview import servermanager
from paraview.simple import OpenDataFile, UpdatePipeline


def points_of(data):
    """Every point of the frame (of each block of a multiblock: mesh and particles)."""
    if data.IsA("vtkMultiBlockDataSet"):
        out = []
        for b in range(data.GetNumberOfBlocks()):
            block = data.GetBlock(b)
            if block is not None:
                out += points_of(block)
        return out
    if not data.IsA("vtkPointSet"):
        return []
    return [data.GetPoint(i) for i in range(data.GetNumberOfPoints())]


reader = OpenDataFile(sys.argv[1])
print("| t (us) | width (cm) | widest point above the wall (cm) | span of the points on it (cm) |")
print("|---|---|---|---|")
for t in reader.TimestepValues:
    UpdatePipeline(time=t, proxy=reader)
    pts = points_of(servermanager.Fetch(reader))
    if not pts:
        sys.exit("no points in the frame at t = %g s" % t)
    xs = [p[0] for p in pts]
    widest = max(pts, key=lambda p: abs(p[0]))
    on = [p[0] for p in pts if p[1] <= 1e-7]
    span = max(on) - min(on) if on else 0.0
    print("| %.1f | %.4f | %.4f | %.4f |" % (t * 1e6, 100 * (max(xs) - min(xs)), 100 * widest[1],
                                              100 * span))
