#!/usr/bin/env bash
# @file tests/cli_checks.sh
# @brief End-to-end checks of `impact` on bad input and bad runs: exit codes, messages, and that a
#        stopped run leaves its last frame and summary behind.
# usage: bash tests/cli_checks.sh IMPACT SOURCE_DIR WORK_DIR
set -u
impact=$1 src=$2 work=$3
scene=$src/problems/taylor_plate/sph.prm
rm -rf "$work" && mkdir -p "$work"
fail=0 passed=0
check() { # name, expected exit code, grep pattern for stderr ("": any), command...
  local name=$1 code=$2 pattern=$3; shift 3
  "$@" > "$work/$name.out" 2> "$work/$name.err"
  local got=$?
  if [ "$got" -ne "$code" ]; then echo "FAIL $name: exit $got, expected $code"; cat "$work/$name.err"; fail=1; return; fi
  if [ -n "$pattern" ] && ! grep -q -- "$pattern" "$work/$name.err"; then echo "FAIL $name: stderr lacks '$pattern'"; cat "$work/$name.err"; fail=1; return; fi
  echo "ok   $name"; passed=$((passed + 1))
}
check missing_scene 2 "no_such_scene.prm" "$impact" run "$work/no_such_scene.prm"
check bad_override 2 "CFL" "$impact" run "$scene" --set "Time/CFL=9" -q
check unknown_override 2 "Smoothing factr" "$impact" run "$scene" --set "SPH/Smoothing factr=1" -q
check too_many_particles 2 "Maximum particles" "$impact" run "$scene" --set "Body 1/Particles=100000, 100000" -q
check bad_threads 2 "threads" "$impact" run "$scene" --threads 0 -q
check particle_friction 2 "Wall 1/Friction coefficient" "$impact" run "$scene" -q --set "Wall 1/Friction coefficient=0.1"
check particle_symmetry_plane 2 "Wall 1/Symmetry plane" "$impact" run "$scene" -q --set "Wall 1/Symmetry plane=true"
check symmetry_plane_friction 2 "no friction" "$impact" run "$src/problems/taylor_plate/fem.prm" -q \
  --set "Wall 1/Friction coefficient=0.1"
check empty_blast 2 "Body 1/Blast radius" "$impact" run "$src/problems/verification/sedov2d_sph.prm" -q \
  --output "$work/empty_blast" --set "Body 1/Blast radius=0.001"
# a time step below its floor stops the run with exit 3, naming the particle, after the last frame
check dt_floor 3 "fell below the floor" "$impact" run "$scene" --output "$work/dt_floor" -q \
  --set "Time/Minimum time step=1e-6"
if [ -f "$work/dt_floor/taylor_plate_sph.pvd" ] && grep -q '"status": "error' "$work/dt_floor/summary.json" \
   && grep -q "particle" "$work/dt_floor.err"; then
  echo "ok   dt_floor_leaves_frame_and_summary"; passed=$((passed + 1))
else
  echo "FAIL dt_floor_leaves_frame_and_summary"; fail=1
fi

# scene-file slips deal.II's reader lets through, and bodies a wall or a mesh cannot take
small=(-q --set "Body 1/Particles=6, 20" --set "Time/End time=2e-6"
       --set "Output/Write frames=false")
printf 'include %s\n' "$work/self.prm" > "$work/self.prm"
check include_cycle 2 "include cycle" "$impact" run "$work/self.prm" -q
sed '/set CFL/p' "$scene" > "$work/twice.prm"
check key_set_twice 2 "Time/CFL is set a second time" "$impact" run "$work/twice.prm" -q
printf 'include %s\nsubsection Time\n  set CFL = 0.25\nend\n' "$scene" > "$work/over.prm"
check include_then_override 0 "Maximum steps = 2" "$impact" run "$work/over.prm" "${small[@]}" \
  --output "$work/over" --set "Time/Maximum steps=2"
if grep -q "set CFL *= 0.25" "$work/over/parameters.prm"; then
  echo "ok   include_then_override_takes_the_override"; passed=$((passed + 1))
else
  echo "FAIL include_then_override_takes_the_override"; fail=1
fi
check params_patterns 0 "" "$impact" params --patterns
if grep -q "set CFL *= *A floating point number v such that" "$work/params_patterns.out"; then
  echo "ok   params_patterns_names_the_allowed_values"; passed=$((passed + 1))
else
  echo "FAIL params_patterns_names_the_allowed_values"; fail=1
fi
check missing_body 2 "no subsection Body 2" "$impact" run "$scene" -q --set "Number of bodies=2"
check behind_wall 2 "behind Wall 1" "$impact" run "$scene" -q --set "Wall 1/Normal=0, -1"
printf '%s\n' '$MeshFormat' '2.2 0 8' '$EndMeshFormat' '$Nodes' 4 '1 0 0 0' '2 0.01 0 0' \
  '3 0 0.01 0' '4 0.01 0.01 0' '$EndNodes' '$Elements' 2 '1 2 2 0 1 1 2 3' '2 2 2 0 1 2 4 3' \
  '$EndElements' > "$work/triangles.msh"
check triangle_mesh 2 "Body 1/Mesh file: .*quadrilaterals only" "$impact" run "$scene" -q \
  --set Method=fem \
  --set "Body 1/Shape=mesh_file" --set "Body 1/Mesh file=$work/triangles.msh"
check output_is_a_file 2 "(--output or Output/Directory)" "$impact" run "$scene" -q \
  --output "$work/self.prm"
mkdir -p "$work/fe_frame/frames/mesh_000000.vtu" # a mesh frame that cannot be written is named
check fe_frame_unwritable 2 "cannot write .*mesh_000000.vtu (Is a directory)" "$impact" run \
  "$src/problems/taylor_plate/fem.prm" -q --set "Time/End time=1e-7" --output "$work/fe_frame"
if ls "$work/fe_frame/frames" | grep -q tmp; then
  echo "FAIL fe_frame_unwritable_leaves_no_tmp"; fail=1
else
  echo "ok   fe_frame_unwritable_leaves_no_tmp"; passed=$((passed + 1))
fi
# a zero time step stops the run (it used to step at dt = 0 for ever)
check zero_step 3 "is not positive" timeout 120 "$impact" run "$scene" "${small[@]}" \
  --output "$work/zero_step" --set "Body 1/Specific internal energy=1e300"
# a particle flung out of the search grid is a run that went bad, not bad input
check runaway 3 "neighbour search: particle" "$impact" run "$scene" "${small[@]}" \
  --output "$work/runaway" --set "Number of bodies=2" --set "Body 2/Lower corner=0.01, 0" \
  --set "Body 2/Size=0.005, 0.005" --set "Body 2/Particles=3, 3" --set "Body 2/Velocity=1e12, 0"
check overlap_mesh 2 "lies inside element" "$impact" run \
  "$src/problems/plate_penetration/hybrid.prm" -q --set "Body 1/Centre=0, 0.001"
# a stopped run's checkpoint holds a good state: restarting from it meets the same failure
# (overlapping bodies are refused first)
check overlap 2 "overlap" "$impact" run "$scene" "${small[@]}" --set "Number of bodies=2" \
  --set "Body 2/Lower corner=-0.002, 0.001" --set "Body 2/Size=0.002, 0.002" \
  --set "Body 2/Particles=4, 4"
bad=(--set "Body 1/Specific internal energy=-1e20")
check eos_failure 3 "at particle" "$impact" run "$scene" "${small[@]}" "${bad[@]}" \
  --output "$work/eos_failure"
check eos_failure_again 3 "at particle" "$impact" run "$scene" "${small[@]}" "${bad[@]}" \
  --output "$work/eos_again" --restart "$work/eos_failure/checkpoint.h5"
if [ -s "$work/eos_failure.err" ] && diff <(grep "run stopped" "$work/eos_failure.err") \
   <(grep "run stopped" "$work/eos_failure_again.err") > /dev/null; then
  echo "ok   failure_checkpoint_reproduces_the_failure"; passed=$((passed + 1))
else
  echo "FAIL failure_checkpoint_reproduces_the_failure"; fail=1
fi
# the stopped run's checkpoint is never older than the last periodic one (it was the state held
# every 100 steps: step 200 here, where a checkpoint of step 245 had been written)
crash=(-q --set "Output/Write frames=false" --set "Body 1/Elements=6, 20" --set "Body 1/Velocity=0, -3000"
       --set "Output/Checkpoint interval=7")
check fe_crash 3 "step 248, .*element 20 .*inverted" "$impact" run "$src/problems/taylor_plate/fem.prm" \
  "${crash[@]}" --output "$work/fe_crash"
check fe_crash_again 3 "step 248, .*element 20 .*inverted" "$impact" run \
  "$src/problems/taylor_plate/fem.prm" "${crash[@]}" --output "$work/fe_crash_again" \
  --restart "$work/fe_crash/checkpoint.h5"
if [ -e "$work/fe_crash_again/parameters_restart_245.prm" ]; then
  echo "ok   stopped_checkpoint_is_the_newest"; passed=$((passed + 1))
else
  echo "FAIL stopped_checkpoint_is_the_newest"; ls "$work/fe_crash_again"; fail=1
fi
# numbers the patterns take are read as they are (a subnormal used to stop the reader with
# deal.II's banner, naming no file or key); a zero wall normal is still refused by name
check subnormal_value 0 "Maximum steps = 2" "$impact" run "$scene" "${small[@]}" \
  --output "$work/subnormal" --set "Material 1/Yield stress=1e-310" --set "Time/Maximum steps=2"
check subnormal_normal 2 "Wall 1/Normal must not be zero" "$impact" run "$scene" "${small[@]}" \
  --set "Wall 1/Normal=0, 1e-320"
# a scene with no wave speed anywhere has no stable step (it used to take one step to the end)
check infinite_step 3 "the stable time step is infinite" "$impact" run \
  "$src/problems/taylor_plate/fem.prm" -q --output "$work/infinite_step" \
  --set "Output/Write frames=false" --set "Material 1/Strength=none" \
  --set "Material 1/Equation of state=ideal_gas"
check mie_gruneisen_c0 2 "Material 1/Mie-Gruneisen/c0" "$impact" run "$scene" "${small[@]}" \
  --set "Material 1/Mie-Gruneisen/c0=0"
# keys the material's own models do not read are said
check unused_material_key 0 "note: .*Material 1/Yield stress is set, but Material 1/Strength = none" \
  "$impact" run "$scene" "${small[@]}" --output "$work/unused_material_key" \
  --set "Material 1/Strength=none" --set "Time/Maximum steps=2"
check oblique_walls 0 "note: .*Wall 1 and Wall 2 meet at 135 degrees: particles near where they meet" \
  "$impact" run "$scene" -q --output "$work/oblique_walls" --set "Time/Maximum steps=2" \
  --set "Output/Write frames=false" --set "Number of walls=2" --set "Wall 2/Point=-1, 0" \
  --set "Wall 2/Normal=1, 1"
check unused_key 0 "note: .*Coupling/Plastic strain limit is set, but Method = fem does not use it" \
  "$impact" run "$src/problems/taylor_plate/fem.prm" -q --output "$work/unused_key" \
  --set "Time/Maximum steps=2" --set "Output/Write frames=false" \
  --set "Coupling/Plastic strain limit=0.1"
check initial_eos 2 "sph.prm: the initial state: Mie-Gruneisen EOS" "$impact" run "$scene" \
  "${small[@]}" --set "Material 1/Mie-Gruneisen/Reference density=1000"
check end_time_zero 2 "Time/End time = 0" "$impact" run "$scene" "${small[@]}" \
  --set "Time/End time=0"
# restarts: one that cannot run leaves the run directory as it was
check short_run 0 "Maximum steps = 3" "$impact" run "$scene" "${small[@]}" --output "$work/short" \
  --set "Time/Maximum steps=3"
cp "$work/short/parameters.prm" "$work/short_parameters.prm"
# absurd in-range values: a shear modulus of 1e300 Pa gives a step of 1e-152 s; the run says at once
# that it will not reach its end time
check step_budget 0 "note: the first step.*would take 5.7.e+145 steps to reach End time" "$impact" run "$scene" \
  "${small[@]}" --output "$work/budget" --set "Material 1/Shear modulus=1e300" \
  --set "Time/Maximum steps=5"
check restart_past_end 2 "nothing to run" "$impact" run "$scene" "${small[@]}" \
  --output "$work/short" --set "Time/End time=1e-8" --restart "$work/short/checkpoint.h5"
check restart_mismatch 2 "the checkpoint has 120 particles" "$impact" run "$scene" "${small[@]}" \
  --output "$work/short" --set "Body 1/Particles=7, 20" --restart "$work/short/checkpoint.h5"
check restart_other_bodies 2 "particle 0 has mass .* the checkpoint's bodies are not the scene's" \
  "$impact" run "$scene" "${small[@]}" --output "$work/short" --set "Material 1/Density=7000" \
  --restart "$work/short/checkpoint.h5"
fem=$src/problems/taylor_plate/fem.prm
check fem_short 0 "Maximum steps = 20" "$impact" run "$fem" -q --output "$work/fem_short" \
  --set "Time/Maximum steps=20" --set "Output/Write frames=false"
check restart_other_mesh 2 "checkpoint.h5: restart: element 0 joins other nodes" "$impact" run \
  "$fem" -q --output "$work/fem_short" --set "Body 1/Elements=67, 20" \
  --restart "$work/fem_short/checkpoint.h5"
hybrid=$src/problems/taylor_plate/hybrid.prm
check hybrid_short 0 "Maximum steps = 20" "$impact" run "$hybrid" -q --output "$work/hybrid_short" \
  --set "Time/Maximum steps=20" --set "Output/Write frames=false"
check restart_other_interface 2 "checkpoint.h5: .*Interface points = nodes, the scene has sub-cells" \
  "$impact" run "$hybrid" -q --output "$work/hybrid_short" \
  --set "Coupling/Interface points=sub-cells" --restart "$work/hybrid_short/checkpoint.h5"
if cmp -s "$work/short/parameters.prm" "$work/short_parameters.prm"; then
  echo "ok   refused_restart_keeps_parameters"; passed=$((passed + 1))
else
  echo "FAIL refused_restart_keeps_parameters"; fail=1
fi
# a frame that cannot be written mid-run stops the run (exit 3) with its checkpoint and summary
mkdir -p "$work/frame_fails/frames/particles_000002.vtp"
check frame_fails 3 "step 2, t = .* s: cannot write .*particles_000002.vtp (Is a directory)" \
  "$impact" run "$scene" -q --set "Body 1/Particles=6, 20" --set "Time/End time=2e-6" \
  --set "Output/Frame interval=1" --output "$work/frame_fails"
if grep -q '"status": "error: step 2' "$work/frame_fails/summary.json" \
   && [ -s "$work/frame_fails/checkpoint.h5" ] && ! ls "$work/frame_fails/frames" | grep -q tmp; then
  echo "ok   frame_fails_leaves_checkpoint_and_summary"; passed=$((passed + 1))
else
  echo "FAIL frame_fails_leaves_checkpoint_and_summary"; ls -R "$work/frame_fails"; fail=1
fi
# and so does the end state's frame
mkdir -p "$work/last_frame_fails/frames/particles_000001.vtp"
check last_frame_fails 3 "step 3, t = .* s: cannot write .*particles_000001.vtp" \
  "$impact" run "$scene" -q --set "Body 1/Particles=6, 20" --set "Time/Maximum steps=3" \
  --output "$work/last_frame_fails"
if grep -q '"status": "error: step 3' "$work/last_frame_fails/summary.json" \
   && [ -s "$work/last_frame_fails/checkpoint.h5" ]; then
  echo "ok   last_frame_fails_leaves_checkpoint_and_summary"; passed=$((passed + 1))
else
  echo "FAIL last_frame_fails_leaves_checkpoint_and_summary"; fail=1
fi
# a fresh run into a used directory leaves one run there: the earlier run's files (a restart's,
# frames past the new run's last, a killed write's .tmp) go, other files stay; a fresh run refused
# as bad input (its initial state) touches nothing
mkdir -p "$work/reuse/frames"
touch "$work/reuse/frames/particles_000999.vtp" "$work/reuse/frames/mesh_r50_000001.vtu" \
  "$work/reuse/history_restart_50.csv" "$work/reuse/checkpoint.h5.tmp" "$work/reuse/notes.txt"
check reuse_dir 0 "Maximum steps = 2" "$impact" run "$scene" "${small[@]}" --output "$work/reuse" \
  --set "Time/Maximum steps=2"
if [ ! -e "$work/reuse/frames/particles_000999.vtp" ] && [ ! -e "$work/reuse/frames/mesh_r50_000001.vtu" ] \
   && [ ! -e "$work/reuse/history_restart_50.csv" ] && [ ! -e "$work/reuse/checkpoint.h5.tmp" ] \
   && [ -e "$work/reuse/notes.txt" ] && [ -s "$work/reuse/summary.json" ]; then
  echo "ok   reuse_dir_holds_one_run"; passed=$((passed + 1))
else
  echo "FAIL reuse_dir_holds_one_run"; ls -R "$work/reuse"; fail=1
fi
cp "$work/reuse/summary.json" "$work/reuse_summary.json"
check reuse_refused 2 "the initial state" "$impact" run "$scene" "${small[@]}" --output "$work/reuse" \
  --set "Material 1/Mie-Gruneisen/Reference density=1000"
if cmp -s "$work/reuse/summary.json" "$work/reuse_summary.json"; then
  echo "ok   refused_fresh_run_keeps_the_earlier_one"; passed=$((passed + 1))
else
  echo "FAIL refused_fresh_run_keeps_the_earlier_one"; fail=1
fi
# SIGINT stops a run after its step with a frame, a checkpoint and the summary (exit 130), and a
# restart from that checkpoint runs to the end
"$impact" run "$scene" -q --output "$work/interrupted" --set "Output/Write frames=false" \
  --set "Time/End time=1" > "$work/interrupted.out" 2> "$work/interrupted.err" &
pid=$!
for _ in $(seq 1 200); do [ -s "$work/interrupted/parameters.prm" ] && break; sleep 0.05; done
sleep 0.3
kill -INT $pid
wait $pid
code=$?
if [ "$code" -eq 130 ] && grep -q '"status": "interrupted by signal 2 at step' "$work/interrupted/summary.json" \
   && grep -q "stopping after this step" "$work/interrupted.err" && [ -s "$work/interrupted/checkpoint.h5" ]; then
  echo "ok   sigint_stops_with_checkpoint_and_summary"; passed=$((passed + 1))
else
  echo "FAIL sigint_stops_with_checkpoint_and_summary: exit $code"; cat "$work/interrupted.err"
  cat "$work/interrupted/summary.json"; fail=1
fi
# (on to 1 us past where it stopped)
t_stop=$(sed -n 's/.*"end_time_s": *\([-+.0-9eE]*\).*/\1/p' "$work/interrupted/summary.json")
t_end=$(awk -v t="$t_stop" 'BEGIN { printf "%.9e", t + 1e-6 }')
check sigint_restart 0 "summary in" "$impact" run "$scene" --output "$work/interrupted" \
  --set "Output/Write frames=false" --set "Time/End time=$t_end" \
  --restart "$work/interrupted/checkpoint.h5"
if grep -q '"status": "completed"' "$work/interrupted/summary.json"; then
  echo "ok   sigint_restart_completes"; passed=$((passed + 1))
else
  echo "FAIL sigint_restart_completes"; fail=1
fi
# `impact list`: every scene file of the source tree reads; a broken one is named, exit 2
expect_out() { # name, pattern, file
  if grep -q -- "$2" "$3"; then echo "ok   $1"; passed=$((passed + 1)); else echo "FAIL $1: no '$2' in $3"; cat "$3"; fail=1; fi
}
check list_scenes 0 "" "$impact" list "$src/problems"
expect_out list_names_the_hybrid_plate "taylor_plate/hybrid.prm *hybrid *2 " "$work/list_scenes.out"
mkdir -p "$work/scenes"
cp "$scene" "$work/scenes/good.prm"
sed 's/set CFL = .*/set CFL = 9/' "$scene" > "$work/scenes/bad.prm"
check list_broken_scene 2 "1 of 2 scene files do not read" "$impact" list "$work/scenes"
expect_out list_names_the_broken_file "bad.prm *error: .*CFL" "$work/list_broken_scene.out"
# the progress line names what it counts: particles, elements, or both in a hybrid run
check progress_particles 0 "  particles 1340  ETA" "$impact" run "$scene" -o "$work/progress_sph" \
  --set "Time/End time=1e-7" --set "Output/Write frames=false"
check progress_elements 0 "  elements 1340  ETA" "$impact" run "$src/problems/taylor_plate/fem.prm" \
  -o "$work/progress_fem" --set "Time/End time=1e-7" --set "Output/Write frames=false"
check progress_hybrid 0 "  particles 0, elements 1340  ETA" "$impact" run \
  "$src/problems/taylor_plate/hybrid.prm" -o "$work/progress_hybrid" --set "Time/End time=1e-7" \
  --set "Output/Write frames=false"
# `impact check`: sets the scene up and reports it, writes nothing
check check_hybrid 0 "" "$impact" check "$src/problems/taylor_plate/hybrid.prm" \
  --set "Output/Directory=$work/check_out"
expect_out check_counts_the_mesh "1340 elements, 1428 nodes" "$work/check_hybrid.out"
expect_out check_gives_the_first_step "first step .* s (element CFL, element" "$work/check_hybrid.out"
check check_particles 0 "" "$impact" check "$scene" --set "Output/Directory=$work/check_out"
expect_out check_counts_the_particles "1340 particles, 0 elements" "$work/check_particles.out"
if [ ! -e "$work/check_out" ]; then echo "ok   check_writes_nothing"; passed=$((passed + 1)); else echo "FAIL check_writes_nothing"; fail=1; fi
check check_bad_override 2 "CFL" "$impact" check "$scene" --set "Time/CFL=9"
# every scene of the source tree sets up (bodies, walls, mesh, initial state) with a finite step
bad_setups=0 setups=0
while IFS= read -r f; do
  setups=$((setups + 1))
  if ! "$impact" check "$f" > "$work/setup.out" 2> "$work/setup.err" \
     || ! grep -q "first step [0-9][-+.0-9e]* s" "$work/setup.out"; then
    echo "FAIL check $f"; cat "$work/setup.err" "$work/setup.out"; bad_setups=$((bad_setups + 1))
  fi
done < <(find "$src/problems" -name '*.prm' | sort)
if [ "$bad_setups" -eq 0 ] && [ "$setups" -gt 20 ]; then
  echo "ok   every_scene_sets_up ($setups)"; passed=$((passed + 1))
else
  echo "FAIL every_scene_sets_up: $bad_setups of $setups"; fail=1
fi

echo "$passed passed, $fail failed"
exit $fail
