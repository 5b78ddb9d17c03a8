#!/usr/bin/env bash
# @file bench/sweep.sh
# @brief The hybrid plate penetration's conversion sweep: `problems/plate_penetration/hybrid.prm`
#        to 20 us with the step criterion's fraction (`Coupling/Time step ratio limit`) at 0.5 to
#        0.95 for the `nodes` interface and 0.5 to 0.9 for `sub-cells`, 2 threads, frames off; one
#        run each. Prints the sweep table of docs/hybrid.md (crater, debris, residual velocity, conversions,
#        steps, the energy error and its two sides). Prints; decides nothing.
# usage: bash bench/sweep.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-output/sweep}
scene=problems/plate_penetration/hybrid.prm
# the scene's own step limit, printed in bold
own=$(sed -n 's/^ *set Time step ratio limit *= *//p' "$scene")
runs=()
for iface in nodes sub-cells; do
  limits="0.5 0.6 0.7 0.8 0.9"
  [[ $iface == nodes ]] && limits="$limits 0.95"
  for x in $limits; do
    dir="$out/${iface}_$x"
    "$build"/impact run "$scene" --output "$dir" --threads 2 --quiet --set "Output/Write frames=false" \
      --set "Coupling/Time step ratio limit=$x" --set "Coupling/Interface points=$iface"
    runs+=("$iface" "$x" "$dir/summary.json")
  done
done
python3 - "$own" "${runs[@]}" <<'PY'
import json, sys
own = float(sys.argv[1])
def sci(v):  # 1.8e-4, as the docs' prose writes it
    return f"{v:.1e}".replace("e-0", "e-").replace("e+0", "e+")
print("| step limit | interface | crater (cm) | L/W | residual (m/s) | conversions / elements left "
      "| steps | energy error (mesh, particles) |")
print("|---|---|---|---|---|---|---|---|")
args = sys.argv[2:]
for iface, x, path in zip(args[0::3], map(float, args[1::3]), args[2::3]):
    s = json.load(open(path))
    o, r, c, k = s["observables"], s["run"], s["conservation"], s["coupling"]
    label = f"**{x:g}**" if x == own and iface == "nodes" else f"{x:g}"
    print(f"| {label} | `{iface}` | {100*o['crater_diameter_m']:.2f} | {o['debris_length_over_width']:.2f} | "
          f"{o['projectile_residual_velocity_m_per_s']:.0f} | {k['conversions']} / {k['elements_alive']} | "
          f"{r['steps']} | {sci(c['energy_rel'])} ({sci(k['energy_error_mesh_rel'])}, "
          f"{sci(k['energy_error_particles_rel'])}) |")
PY
