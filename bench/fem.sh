#!/usr/bin/env bash
# @file bench/fem.sh
# @brief Speed of the FE solid: the 2D Taylor plate (67 x 20 Q1 elements, fem.prm) and the 3D Taylor
#        bar (800 hexahedra) to 100 us with 1 and 2 threads, frames off, the fastest of REPEATS runs:
#        elements, steps, wall time, element updates per second. Prints; decides nothing.
# usage: bash bench/fem.sh [BUILD_DIR] [OUT_DIR] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-output/bench_fem}
repeats=${3:-3}
printf 'machine: %s, %s hardware threads; each figure the fastest of %s runs\n\n' \
  "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" "$(nproc)" "$repeats"
echo "| scene | threads | elements | nodes | steps | wall (s) | element updates/s |"
echo "|---|---|---|---|---|---|---|"
for scene in taylor_plate/fem taylor_bar_3d/fem; do
  for threads in 1 2; do
    for k in $(seq "$repeats"); do
      "$build"/impact run problems/$scene.prm --output "$out/${scene//\//_}_${threads}_$k" --threads "$threads" \
        --quiet --set "Output/Write frames=false"
    done
    python3 - "$scene" "$threads" "$out/${scene//\//_}_$threads"_*/summary.json <<'PY'
import json, sys
runs = [json.load(open(f))["run"] for f in sys.argv[3:]]
r = min(runs, key=lambda r: r["wall_s"])
print(f"| {sys.argv[1]} | {sys.argv[2]} | {r['elements']} | {r['nodes']} | {r['steps']} | {r['wall_s']:.2f} | "
      f"{r['element_updates_per_s']:.3g} |")
PY
  done
done
