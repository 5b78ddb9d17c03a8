#!/usr/bin/env bash
# @file bench/penetration.sh
# @brief Speed of the plate penetration (Liu, Liu & Lam 2006, Sect. 6.2) to 20 us with 2 threads,
#        SPH and ASPH: wall time, particles, steps, pair interactions per second. Prints; decides nothing.
# usage: bash bench/penetration.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-output/bench_penetration}
printf 'machine: %s, %s hardware threads\n\n' "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" "$(nproc)"
echo "| scene | threads | particles | steps | wall (s) | pair interactions/s | crater (cm) | L/W |"
echo "|---|---|---|---|---|---|---|---|"
for variant in sph asph; do
  "$build"/impact run problems/plate_penetration/$variant.prm --output "$out/$variant" --threads 2 --quiet \
    --set "Output/Write frames=false"
  python3 - "$out/$variant/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r, o = s["run"], s["observables"]
print(f"| plate_penetration/{s['variant']} | {r['threads']} | {r['particles']} | {r['steps']} | {r['wall_s']:.1f} | "
      f"{r['pair_interactions_per_s']:.3g} | {100*o['crater_diameter_m']:.2f} | {o['debris_length_over_width']:.2f} |")
PY
done
