"""@file tests/paraview_foot_axes.py
@brief Does an ASPH plate's H follow its particle spacing at the wall? Per frame of a particle run
of a block on a wall (particles numbered row by row from the wall, ROW to a row, as the block
generator makes them): the first row's spacing across (its width / (ROW - 1)) and its gap to the
second row (over the rows' central halves), in units of the initial spacing DX; the mean smallest
and largest axis of H over the first row's central half, and the smallest axis of any particle, in
units of the initial h H0. Then, at the last frame, the same mean axes row by row up the plate.
usage: xvfb-run -a pvbatch tests/paraview_foot_axes.py RUN.pvd DX H0 ROW
(docs/performance.md, why ASPH takes 1.35x the steps: the G smoothing and the time step.)
"""
import sys

from paraview import servermanager
from paraview.simple import OpenDataFile, UpdatePipeline

pvd, dx, h0, row = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
reader = OpenDataFile(pvd)
print("| t (us) | row gap / dx | spacing across / dx | smallest axis / h0 | largest axis / h0 "
      "| smallest axis anywhere / h0 |")
print("|---|---|---|---|---|---|")
for t in reader.TimestepValues:
    UpdatePipeline(time=t, proxy=reader)
    data = servermanager.Fetch(reader)
    axes = data.GetPointData().GetArray("H_eigenvalues_m")
    if axes is None:
        sys.exit("no H_eigenvalues_m in " + pvd + ": an ASPH run's frames carry it")
    n = data.GetNumberOfPoints()
    if n < 2 * row:
        sys.exit("%d particles: fewer than two rows of %d" % (n, row))
    centre = range(row // 4, row - row // 4)
    xs = [data.GetPoint(i)[0] for i in range(row)]
    mean_y = lambda ids: sum(data.GetPoint(i)[1] for i in ids) / len(ids)
    gap = (mean_y([row + i for i in centre]) - mean_y(centre)) / dx
    across = (max(xs) - min(xs)) / (row - 1) / dx

    def extremes(i):
        values = [axes.GetComponent(i, c) for c in range(axes.GetNumberOfComponents())]
        return min(values), max(values)

    def row_axes(r):
        ids = [r * row + i for i in centre]
        return (sum(extremes(i)[0] for i in ids) / len(ids) / h0,
                sum(extremes(i)[1] for i in ids) / len(ids) / h0)

    lo, hi = row_axes(0)
    lowest = min(extremes(i)[0] for i in range(n)) / h0
    print("| %.1f | %.3f | %.3f | %.3f | %.3f | %.3f |" % (1e6 * t, gap, across, lo, hi, lowest))

print()
print("| row (from the wall), at %.1f us | smallest axis / h0 | largest axis / h0 |" % (1e6 * t))
print("|---|---|---|")
r = 0
while (r + 1) * row <= n:
    print("| %d | %.3f | %.3f |" % ((r,) + row_axes(r)))
    r = 2 * r if r else 1
