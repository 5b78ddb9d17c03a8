#!/usr/bin/env bash
# @file bench/johnson_cook.sh
# @brief The Taylor plate with Johnson-Cook iron (the `Johnson-Cook` defaults, heated by 0.9 of
#        its plastic work, c_p 452 J/(kg K)) for SPH, ASPH and FE, and the same without its rate
#        factor (C = 0) and without its heating (c_p = 0), beside the scenes' elastic-perfectly
#        plastic iron; 2 threads, frames off, one run each. Prints docs/fem.md's table (final
#        height x width). Prints; decides nothing.
# usage: bash bench/johnson_cook.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-output/johnson_cook}
jc=(--set "Material 1/Strength=johnson_cook" --set "Material 1/Specific heat=452")
labels=("Johnson–Cook with heating (the regression test's runs)"
        "without the rate factor (\`Johnson-Cook/C=0\`)"
        "without the heating (\`Specific heat=0\`)"
        "elastic–perfectly plastic (the scenes)")
extras=("" "Material 1/Johnson-Cook/C=0" "Material 1/Specific heat=0" "")
echo "| Taylor plate, 100 us | SPH (cm) | ASPH (cm) | FE (cm) |"
echo "|---|---|---|---|"
for k in 0 1 2 3; do
  row="| ${labels[$k]} |"
  for method in sph asph fem; do
    args=(--set "Output/Write frames=false")
    [[ $k -lt 3 ]] && args+=("${jc[@]}")
    [[ -n ${extras[$k]} ]] && args+=(--set "${extras[$k]}")
    dir="$out/${method}_$k"
    "$build"/impact run problems/taylor_plate/$method.prm --output "$dir" --threads 2 --quiet "${args[@]}"
    row+=$(python3 -c "import json, sys; o = json.load(open(sys.argv[1]))['observables']
print(f\" {100*o['final_height_m']:.3f} x {100*o['final_width_m']:.3f} |\", end='')" "$dir/summary.json")
  done
  echo "$row"
done
