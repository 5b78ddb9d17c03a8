#!/usr/bin/env bash
# @file bench/builds.sh
# @brief The Taylor plate's SPH, ASPH and FE scenes (1 thread, frames off, to 100 us) with builds of
#        other compile flags beside the default build, run in turn so that a slow spell of the
#        machine falls on all of them: the fastest wall time of ROUNDS runs each, and ASPH / SPH.
#        Prints; decides nothing.
# usage: bash bench/builds.sh [BUILD_DIR] [OUT_DIR] [ROUNDS] [FLAGS ...]
#   FLAGS: one CMAKE_CXX_FLAGS value per variant build (default: the two AVX2 builds of
#   docs/performance.md); each is configured and built (the impact target) in OUT_DIR/build_N.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-output/bench_builds}
rounds=${3:-3}
shift $(($# < 3 ? $# : 3))
flags=("$@")
[ ${#flags[@]} -gt 0 ] || flags=("-march=x86-64-v3" "-march=x86-64-v3 -ffp-contract=off")
mkdir -p "$out"
dirs=("$build")
labels=("default (${build})")
for k in "${!flags[@]}"; do
  dir="$out/build_$k"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="${flags[$k]}" > "$dir.log"
  cmake --build "$dir" -j2 --target impact >> "$dir.log"
  dirs+=("$dir")
  labels+=("\`${flags[$k]}\`")
done
for r in $(seq "$rounds"); do
  for k in "${!dirs[@]}"; do
    for variant in sph asph fem; do
      "${dirs[$k]}"/impact run problems/taylor_plate/$variant.prm --output "$out/run_${k}_${variant}_$r" \
        --threads 1 --quiet --set "Output/Write frames=false"
    done
  done
done
printf 'machine: %s; each figure the fastest of %s runs, the builds in turn\n\n' \
  "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" "$rounds"
echo "| build (CMAKE_CXX_FLAGS) | SPH (s) | ASPH (s) | ASPH / SPH | FE plate (s) |"
echo "|---|---|---|---|---|"
for k in "${!dirs[@]}"; do
  python3 - "${labels[$k]}" "$out" "$k" <<'PY'
import glob, json, sys
label, out, k = sys.argv[1:]
best = {v: min(json.load(open(f))["run"]["wall_s"] for f in glob.glob(f"{out}/run_{k}_{v}_*/summary.json"))
        for v in ("sph", "asph", "fem")}
print(f"| {label} | {best['sph']:.3f} | {best['asph']:.3f} | {best['asph'] / best['sph']:.2f} | {best['fem']:.2f} |")
PY
done
