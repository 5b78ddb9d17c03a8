#!/usr/bin/env bash
# @file scripts/sanitize.sh
# @brief Builds the code with AddressSanitizer and UndefinedBehaviorSanitizer and runs tests and
#        short scenes under them: any out-of-bounds access, use after free, signed overflow,
#        misaligned load or bad shift stops the run with a report.
# usage: bash scripts/sanitize.sh [BUILD_DIR [LABELS]]   (after scripts/setup.sh)
# BUILD_DIR: default build-sanitize. LABELS: a ctest label regex, default "unit"; "all" runs every
# test. Not part of the README's test command: on 2 cores the build takes 13 min, the unit tests
# 10 min, the stability and verification tests 32 min (the regression runs were not timed).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-sanitize}
labels=${2:-unit}
flags="-fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="-O1 $flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$build" -j2
# MPI and Trilinos keep allocations to the end of the process: leaks are not reported
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
[ "$labels" = all ] && labels=.
ctest --test-dir "$build" --output-on-failure -j2 --timeout 7200 -L "$labels"
# every shipped scene for its first microsecond, frames off (3 min; the penetration converts
# from 0.2 us on)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for prm in problems/*/*.prm; do
  name=$(basename "$(dirname "$prm")")_$(basename "$prm" .prm)
  echo "sanitize: $prm"
  "$build"/impact run "$prm" --quiet --output "$out/$name" --set "Time/End time=1e-6" \
    --set "Output/Write frames=false"
done
# the hybrid Taylor plate to 12 us, past its first conversions, with the frame writers (VTP
# particles, VTU mesh), then a restart from its checkpoint
echo "sanitize: problems/taylor_plate/hybrid.prm to 12 us with frames, and its restart"
"$build"/impact run problems/taylor_plate/hybrid.prm --quiet --output "$out/frames" \
  --set "Time/End time=1.2e-5" --set "Output/Frame interval=400"
"$build"/impact run problems/taylor_plate/hybrid.prm --quiet --output "$out/restart" \
  --restart "$out/frames/checkpoint.h5" --set "Time/End time=1.6e-5"
echo "sanitize: no reports"
