#!/usr/bin/env bash
# @file bench/hybrid.sh
# @brief Wall time of the hybrid scenes beside the pure runs of the same scene: the Taylor plate
#        (SPH, ASPH, FE, hybrid FE -> ASPH) to 100 us and the plate penetration (SPH, hybrid
#        FE -> SPH) to 20 us, 2 threads, frames off, the fastest of REPEATS runs. Prints; decides
#        nothing.
# usage: bash bench/hybrid.sh [BUILD_DIR] [OUT_DIR] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-output/bench_hybrid}
repeats=${3:-1}
printf 'machine: %s, %s hardware threads; 2 threads; each figure the fastest of %s runs\n\n' \
  "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" "$(nproc)" "$repeats"
echo "| scene | method | particles at the end | elements left | conversions | steps | wall (s) |"
echo "|---|---|---|---|---|---|---|"
for scene in taylor_plate/sph taylor_plate/asph taylor_plate/fem taylor_plate/hybrid \
             plate_penetration/sph plate_penetration/hybrid; do
  for k in $(seq "$repeats"); do
    "$build"/impact run problems/$scene.prm --output "$out/${scene//\//_}_$k" --threads 2 \
      --quiet --set "Output/Write frames=false"
  done
  python3 - "$scene" "$out/${scene//\//_}"_*/summary.json <<'PY'
import json, sys
runs = [json.load(open(f)) for f in sys.argv[2:]]
s = min(runs, key=lambda s: s["run"]["wall_s"])
r, k = s["run"], s.get("coupling", {})
elements = k.get("elements_alive", r.get("elements", ""))
print(f"| {s['scene']} | {s['method']} | {r['particles']} | {elements} | {k.get('conversions', '')} | "
      f"{r['steps']} | {r['wall_s']:.1f} |")
PY
done
