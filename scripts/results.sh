#!/usr/bin/env bash
# @file scripts/results.sh
# @brief Regenerates the results of the README: runs the Taylor plate scenes, the speed bench and
#        the ParaView pictures, writes docs/results.md, the README's tables between their markers,
#        and those of docs/fem.md (Johnson–Cook) and docs/hybrid.md (the conversion sweep).
# usage: bash scripts/results.sh [BUILD_DIR [STAGE ...]]   (after the README's build command)
# STAGEs (default: all, in this order): taylor bench_taylor fem bar3d penetration bench_penetration
# bench_hybrid sweep johnson_cook study; `tables` runs none. (bar3d: the 3D Taylor bar as particles
# and as the hybrid; its FE row comes from the fem stage.) The tables are always rebuilt, from what
# output/results holds: a stage re-runs its own part and leaves the others' outputs as they were.
# A table whose outputs are not there (a fresh clone that ran one stage) is kept as
# docs/results.md has it, between its <!-- NAME --> markers, and the script says so.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
stages=" ${*:-taylor bench_taylor fem bar3d penetration bench_penetration bench_hybrid sweep johnson_cook study} "
want() { [[ "$stages" == *" $1 "* ]]; }
out=output/results
mkdir -p "$out" docs/img

# scenes SCENE VARIANT ...: run problems/SCENE/VARIANT.prm into $out/SCENE_VARIANT
scenes() {
  local scene=$1 variant
  shift
  for variant in "$@"; do
    "$build"/impact run problems/$scene/$variant.prm --output "$out/${scene}_$variant" --quiet
  done
}
# picture SCRIPT RUN IMAGE [ARGS]: tests/SCRIPT.py on the series of $out/RUN into docs/img/IMAGE.png
picture() {
  local script=$1 run=$2 image=$3
  shift 3
  xvfb-run -a pvbatch tests/$script.py "$out/$run/$run.pvd" docs/img/$image.png "$@"
}

if want taylor; then
  scenes taylor_plate sph sph_fine asph asph_fine asph_ideal fem fem_fine hybrid
  picture paraview_check taylor_plate_sph taylor_plate_sph
  picture paraview_ellipses taylor_plate_asph taylor_plate_asph_ellipses
  picture paraview_mesh taylor_plate_fem taylor_plate_fem
  picture paraview_hybrid taylor_plate_hybrid taylor_plate_hybrid
fi
if want bench_taylor; then "$build"/bench_taylor > "$out/bench_taylor.md"; fi
if want fem; then
  scenes taylor_bar_3d fem
  picture paraview_mesh taylor_bar_3d_fem taylor_bar_3d_fem
  bash bench/fem.sh "$build" "$out/bench_fem" 2 > "$out/bench_fem.md"
fi
if want bar3d; then
  scenes taylor_bar_3d sph asph hybrid
  picture paraview_bar3d taylor_bar_3d_sph taylor_bar_3d_sph 0.00038
  picture paraview_bar3d taylor_bar_3d_asph taylor_bar_3d_asph 0.00038
  for variant in sph asph; do
    "$build"/impact run problems/taylor_bar_3d/$variant.prm --output "$out/taylor_bar_3d_${variant}_coarse" \
      --quiet --set "Variant=${variant}_coarse" --set "Output/Write frames=false" --set "Body 1/Spacing=0.00076"
  done
fi
if want penetration; then
  scenes plate_penetration sph asph sph_coarse asph_coarse hybrid
  picture paraview_penetration plate_penetration_sph plate_penetration_sph
  picture paraview_penetration plate_penetration_asph plate_penetration_asph
  picture paraview_penetration plate_penetration_sph plate_penetration_sph_crater -0.002 0.025
fi
if want bench_penetration; then bash bench/penetration.sh "$build" "$out/bench_penetration" > "$out/bench_penetration.md"; fi
if want bench_hybrid; then bash bench/hybrid.sh "$build" "$out/bench_hybrid" > "$out/bench_hybrid.md"; fi
if want sweep; then bash bench/sweep.sh "$build" "$out/sweep" > "$out/sweep.md"; fi
if want johnson_cook; then bash bench/johnson_cook.sh "$build" "$out/johnson_cook" > "$out/johnson_cook.md"; fi
if want study; then
  mkdir -p docs/study
  for study in sod piston taylor penetration; do
    /usr/bin/python3 bench/study.py "$study" "$build" "$out/study" > /dev/null
    cp "$out/study/$study.png" "docs/img/study_$study.png"
    cp "$out/study/$study.md" "$out/study/$study.csv" docs/study/
  done
fi

python3 - "$out" <<'PY'
import json, os, re, sys
out = sys.argv[1]
previous = open("docs/results.md").read() if os.path.exists("docs/results.md") else ""
def piece(name, make):
    # one table of the results, between its markers: made from this run's outputs, or, if one of
    # them is missing here, the one the last docs/results.md has
    try:
        text = make()
    except FileNotFoundError as e:
        m = re.search(rf"<!-- {name} -->\n(.*?)\n<!-- /{name} -->", previous, re.S)
        if not m:
            sys.exit(f"results.sh: {e.filename} is missing and docs/results.md has no {name} table: "
                     f"run the stage that makes it")
        print(f"results.sh: {e.filename} is not here: {name} kept from docs/results.md", file=sys.stderr)
        text = m.group(1)
    return f"<!-- {name} -->\n{text}\n<!-- /{name} -->"
def read(path):
    return lambda: open(path).read().strip()
def shape_row(run, label, width_key, void_column):
    # a Taylor run's row: height, width (or diameter), the plate's impact-end void, what it was
    # made of, steps, wall time, energy error
    s = json.load(open(f"{out}/{run}/summary.json"))
    o, r, c = s["observables"], s["run"], s["conservation"]
    if "coupling" in s:  # a hybrid run: the mesh left and the particles it made
        k = s["coupling"]
        void, count = "(mesh)", f"{k['elements_alive']} elements + {r['particles']} ({k['conversions']} converted)"
    elif "elements" in r:  # an FE run: no particles, no void measure
        void, count = "(mesh)", f"{r['elements']} elements"
    else:
        void, count = (f"{o['impact_end_void_over_spacing']:.1f}" if void_column else ""), f"{r['particles']}"
    cells = [label, f"{100*o['final_height_m']:.3f}", f"{100*o[width_key]:.3f}", *([void] if void_column else []),
             count, f"{r['steps']}", f"{r['wall_s']:.1f}", f"{c['energy_rel']:.1e}"]
    return "| " + " | ".join(cells) + " |"
def row(variant, label):
    return shape_row(f"taylor_plate_{variant}", label, "final_width_m", True)
table = piece("table1", lambda: "\n".join([
    "| Taylor plate, 200 m/s, t = 100 us | final height (cm) | final width (cm) | impact-end void (dx) "
    "| particles | steps | wall (s) | energy error |",
    "|---|---|---|---|---|---|---|---|",
    row("sph", "**this code, SPH** (67 x 20)"),
    row("asph", "**this code, ASPH** (67 x 20)"),
    row("sph_fine", "this code, SPH, fine (134 x 40)"),
    row("asph_fine", "this code, ASPH, fine (134 x 40)"),
    row("asph_ideal", "this code, ASPH with ideal-H blend (67 x 20)"),
    row("fem", "**this code, FE** (20 x 67 Q1)"),
    row("fem_fine", "this code, FE, fine (40 x 134 Q1)"),
    row("hybrid", "**this code, hybrid FE -> ASPH** (20 x 67 Q1)"),
    "| SPH, Liu, Liu & Lam 2006 | 2.09 | 1.93 | voids | 1340 | | 712.5 (2006 CPU) | |",
    "| ASPH, Liu, Liu & Lam 2006 | 2.14 | 1.62 | none | 1340 | | 2765.9 (2006 CPU) | |",
    "| SPH, Libersky & Petschek | 2.18 | 1.52 | | | | | |",
    "| EPIC-2 (Lagrangian FE), Johnson | 2.11 | 1.70 | | | | | |",
]))
def bar_row(run, label):
    return shape_row(run, label, "final_diameter_m", False)
bar3d = piece("bar3d", lambda: "\n".join([
    "| 3D Taylor bar, 200 m/s, t = 100 us | final height (cm) | foot diameter (cm) | particles | steps "
    "| wall (s) | energy error |",
    "|---|---|---|---|---|---|---|",
    bar_row("taylor_bar_3d_fem", "**this code, FE** (800 hexahedra)"),
    bar_row("taylor_bar_3d_sph", "**this code, SPH** (lattice 0.038 cm, 20 across)"),
    bar_row("taylor_bar_3d_asph", "**this code, ASPH** (lattice 0.038 cm)"),
    bar_row("taylor_bar_3d_hybrid", "**this code, hybrid FE -> ASPH** (800 hexahedra, sub-cell interface)"),
    bar_row("taylor_bar_3d_sph_coarse", "this code, SPH, coarse (0.076 cm, 10 across; the test's)"),
    bar_row("taylor_bar_3d_asph_coarse", "this code, ASPH, coarse (0.076 cm; the test's)"),
]))
bench = piece("bench_taylor", read(f"{out}/bench_taylor.md"))
bench_fem = piece("bench_fem", read(f"{out}/bench_fem.md"))
def prow(variant, label):
    s = json.load(open(f"{out}/plate_penetration_{variant}/summary.json"))
    o, r, c = s["observables"], s["run"], s["conservation"]
    return (f"| {label} | {100*o['crater_diameter_m']:.2f} | {100*o['crater_clear_opening_m']:.2f} | "
            f"{o['debris_length_over_width']:.2f} | "
            f"{100*o['debris_length_m']:.1f} x {100*o['debris_width_m']:.1f} | "
            f"{o['projectile_residual_velocity_m_per_s']:.0f} | {r['particles']} | {r['steps']} | {c['energy_rel']:.1e} |")
table3 = piece("table3", lambda: "\n".join([
    "| plate penetration, 6180 m/s, t = 20 us | crater diameter, mid-plane (cm) | clear opening (cm) "
    "| debris L/W | debris L x W (cm) | projectile velocity (m/s) | particles | steps | energy error |",
    "|---|---|---|---|---|---|---|---|---|",
    prow("sph", "**this code, SPH** (500 x 20 plate)"),
    prow("asph", "**this code, ASPH** (500 x 20 plate)"),
    prow("sph_coarse", "this code, SPH, coarse (250 x 10)"),
    prow("asph_coarse", "this code, ASPH, coarse (250 x 10)"),
    prow("hybrid", "**this code, hybrid FE -> SPH** (500 x 20 Q1 plate)"),
    "| experiment (Hiermaier et al. 1997, a sphere) | 3.45 (without lip) | 2.75 (with lip) | 1.39 | | | | | |",
    "| SPH, Hiermaier et al. 1997 | 3.5 | | 1.11 | | | | | |",
    "| ASPH, Liu, Liu & Lam 2006 | 3.15 | | 1.38 | | | 11956 | | |",
    "| SPH, Liu, Liu & Lam 2006 | 3.35 | | 1.33 | | | 11956 | | |",
]))
bench_pen = piece("bench_penetration", read(f"{out}/bench_penetration.md"))
bench_hybrid = piece("bench_hybrid", read(f"{out}/bench_hybrid.md"))
sweep = piece("sweep", read(f"{out}/sweep.md"))
johnson_cook = piece("johnson_cook", read(f"{out}/johnson_cook.md"))
md = ("# Results\n\nRegenerated by `bash scripts/results.sh` after the README's build command.\n\n"
      "## Table 1: the Taylor plate\n\n" + table + "\n\n![SPH Taylor plate at 100 us](img/taylor_plate_sph.png)\n\n"
      "![ASPH ellipses at the impact end, 100 us](img/taylor_plate_asph_ellipses.png)\n\n"
      "## The 3D Taylor bar: the mesh and the particles\n\n" + bar3d + "\n\n"
      "## Speed: the Taylor plate to 100 us (Table 2 of the paper: 712.5 s SPH, 2765.9 s ASPH)\n\n" + bench + "\n\n"
      "![FE Taylor plate at 100 us](img/taylor_plate_fem.png)\n\n![3D FE Taylor bar at 100 us](img/taylor_bar_3d_fem.png)\n\n"
      "## Speed: the FE solid\n\n" + bench_fem + "\n\n"
      "## Table 3: the plate penetration\n\n" + table3 + "\n\n"
      "![SPH debris cloud at 20 us, coloured by material](img/plate_penetration_sph.png)\n\n"
      "## Speed: the plate penetration to 20 us\n\n" + bench_pen + "\n\n"
      "![Hybrid Taylor plate at 100 us](img/taylor_plate_hybrid.png)\n\n"
      "## Speed: hybrid scenes beside the pure runs\n\n" + bench_hybrid + "\n\n"
      "## The hybrid penetration's conversion sweep (`bench/sweep.sh`)\n\n" + sweep + "\n\n"
      "## The Taylor plate with Johnson–Cook iron (`bench/johnson_cook.sh`)\n\n" + johnson_cook + "\n")
open("docs/results.md", "w").write(md)
readme = open("README.md").read()
block = ("<!-- results:begin -->\n" + table + "\n\n" + bar3d + "\n\n" + bench + "\n\n" + bench_fem + "\n\n" + table3 + "\n\n" + bench_pen
         + "\n\n" + bench_hybrid + "\n<!-- results:end -->")
readme = re.sub(r"<!-- results:begin -->.*?<!-- results:end -->", lambda m: block, readme, flags=re.S)
# tables that stand in the sections of docs/, each in a block of its own (in a list item each line
# keeps the marker's indent)
def in_block(doc, name, text):
    def indented(m):
        lines = [f"<!-- {name}:begin -->", *text.split("\n"), f"<!-- {name}:end -->"]
        return "\n".join(m.group(1) + line for line in lines)
    return re.sub(rf"^([ \t]*)<!-- {name}:begin -->.*?<!-- {name}:end -->", indented, doc, flags=re.S | re.M)
open("README.md", "w").write(readme)
for path, name, text in [("docs/hybrid.md", "sweep", sweep), ("docs/fem.md", "johnson_cook", johnson_cook)]:
    doc = in_block(open(path).read(), name, text)
    open(path, "w").write(doc)
PY
