/**
 * @file bench/bench_taylor.cc
 * @brief Speed of the Taylor plate (Liu, Liu & Lam 2006, Sect. 6.1) to 100 us with 1 and 2 threads,
 *        SPH and ASPH, beside the paper's Table 2 (712.5 s SPH, 2765.9 s ASPH), where ASPH's
 *        extra cost goes, and what the 1.5x target leaves an ASPH step against what ASPH's own
 *        work costs. Prints figures; decides nothing.
 *
 * usage: bench_taylor [REPEATS [SPH.prm ASPH.prm]]   (default: 3, problems/taylor_plate/{sph,asph}.prm)
 * Each figure is the fastest of REPEATS rounds (each round runs all four in turn).
 */
#include "apps/simulation.h"
#include "io/parameters.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace {

std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

struct Measured {
  io::RunSummary summary;
  sph::StageTimes stages;
};

/// One run of a scene with `threads` threads, no frames written.
Measured run(const std::string& file, int threads) {
  auto scene = io::read_scene(file);
  scene.threads = threads;
  scene.quiet = true;
  scene.write_frames = false;
  scene.output_dir = (std::filesystem::temp_directory_path() / ("impact_bench_" + scene.variant)).string();
  app::Simulation<2> sim(scene);
  sim.run();
  return {sim.summary(), sim.system().stage_times()};
}

} // namespace

int main(int argc, char** argv) {
  const std::string dir = std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/";
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string sph_file = argc > 3 ? argv[2] : dir + "sph.prm";
  const std::string asph_file = argc > 3 ? argv[3] : dir + "asph.prm";

  std::printf("machine: %s, %u hardware threads; each figure the fastest of %d runs\n\n",
              machine().c_str(), std::thread::hardware_concurrency(), repeats);
  std::printf("| method | threads | particles | steps | wall (s) | particle-steps/s | pair interactions/s "
              "| paper Table 2 (s) | speed-up |\n|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<std::tuple<std::string, std::string, double>> methods{
      {"SPH", sph_file, 712.5}, {"ASPH", asph_file, 2765.9}};
  // The fastest of `repeats` rounds, each round running every method and thread count in turn: this
  // machine is a VM whose neighbours add +-40 % noise, which then falls on all of them alike.
  std::map<std::pair<std::string, int>, Measured> m;
  for (int k = 0; k < repeats; ++k)
    for (const auto& [method, file, paper] : methods)
      for (int threads : {1, 2}) {
        const auto r = run(file, threads);
        auto [at, fresh] = m.try_emplace({method, threads}, r);
        if (!fresh && r.summary.wall_s < at->second.summary.wall_s) at->second = r;
      }
  for (const auto& [method, file, paper] : methods)
    for (int threads : {1, 2}) {
      const auto& s = m[{method, threads}].summary;
      std::printf("| %s | %d | %zu | %ld | %.3f | %.3g | %.3g | %.1f | %.0fx |\n", method.c_str(), threads,
                  s.particles, s.steps, s.wall_s, double(s.particles) * double(s.steps) / s.wall_s,
                  s.pair_interactions_per_s, paper, paper / s.wall_s);
      std::fflush(stdout);
    }

  std::printf("\nASPH / SPH wall time: %.2f with 1 thread, %.2f with 2 (paper: 3.9)\n",
              m[{"ASPH", 1}].summary.wall_s / m[{"SPH", 1}].summary.wall_s,
              m[{"ASPH", 2}].summary.wall_s / m[{"SPH", 2}].summary.wall_s);

  // Where ASPH's extra time goes (1 thread): the extra steps at SPH's cost per step, then the extra
  // cost per step, stage by stage, over ASPH's steps.
  const auto& a = m[{"ASPH", 1}];
  const auto& b = m[{"SPH", 1}];
  const double na = double(a.summary.steps), nb = double(b.summary.steps);
  const double extra = a.stages.total() - b.stages.total();
  const double from_steps = (na - nb) * b.stages.total() / nb;
  auto stage_extra = [&](double sa, double sb) { return na * (sa / na - sb / nb); };
  std::printf("\nASPH's extra solver time with 1 thread: %.3f s (%.3f s ASPH, %.3f s SPH)\n\n", extra,
              a.stages.total(), b.stages.total());
  std::printf("| where | extra (s) | share |\n|---|---|---|\n");
  auto row = [&](const char* what, double s) { std::printf("| %s | %.3f | %.0f %% |\n", what, s, 100 * s / extra); };
  // The pair loop gathers the Shepard sums of G on the steps that smooth: what it costs on those
  // steps beyond its cost on the others belongs to the smoothing.
  const double ns = double(a.stages.smoothing_steps);
  const double in_loop =
      ns > 0 && na > ns ? a.stages.pairs_on_smoothing_steps -
                              ns * (a.stages.pairs - a.stages.pairs_on_smoothing_steps) / (na - ns)
                        : 0.0;
  row("more steps (time step from the compressed axis of H)", from_steps);
  row("pair loop per step (tensor kernel, wider ellipse search)",
      stage_extra(a.stages.pairs, b.stages.pairs) - in_loop);
  row("neighbour lists per step", stage_extra(a.stages.neighbours, b.stages.neighbours));
  row("G-field smoothing (every 2 steps: its pass, and its sums in the pair loop)",
      stage_extra(a.stages.g_smoothing, b.stages.g_smoothing) + in_loop);
  row("integration per step (H update, eigenvalue limits)", stage_extra(a.stages.integrate, b.stages.integrate));
  row("EOS per step", stage_extra(a.stages.eos, b.stages.eos));

  // The same stages per step: what an ASPH step costs beside an SPH step
  std::printf("\n| stage, 1 thread | SPH (us/step) | ASPH (us/step) |\n|---|---|---|\n");
  auto per_step = [&](const char* what, double sa, double sb) {
    std::printf("| %s | %.1f | %.1f |\n", what, 1e6 * sb / nb, 1e6 * sa / na);
  };
  per_step("pair loop", a.stages.pairs, b.stages.pairs);
  per_step("integration", a.stages.integrate, b.stages.integrate);
  per_step("EOS", a.stages.eos, b.stages.eos);
  per_step("neighbour lists", a.stages.neighbours, b.stages.neighbours);
  per_step("G-field smoothing", a.stages.g_smoothing, b.stages.g_smoothing);
  per_step("all stages", a.stages.total(), b.stages.total());
  per_step("wall (with the time step, output, set-up)", a.summary.wall_s, b.summary.wall_s);
  if (ns > 0 && na > ns)
    std::printf("\nASPH pair loop, 1 thread: %.1f us on the %.0f steps that smooth G, %.1f us on "
                "the other %.0f\n",
                1e6 * a.stages.pairs_on_smoothing_steps / ns, ns,
                1e6 * (a.stages.pairs - a.stages.pairs_on_smoothing_steps) / (na - ns), na - ns);

  // The target, 1.5x SPH's wall time, spread over ASPH's steps: what an ASPH step may cost
  // beyond an SPH step, against what ASPH's own work costs a step (1 thread)
  const double wb = b.summary.wall_s;
  const double budget = 1e6 * (1.5 * wb / na - wb / nb);
  const double smoothing = 1e6 * (a.stages.g_smoothing + in_loop) / na;
  const double kernel = 1e6 * ((a.stages.pairs - in_loop) / na - b.stages.pairs / nb);
  const double h_update = 1e6 * (a.stages.integrate / na - b.stages.integrate / nb);
  const double lists = 1e6 * (a.stages.neighbours / na - b.stages.neighbours / nb);
  std::printf(
      "\nASPH's steps alone, at SPH's cost per step: %.3f s, %.2fx SPH's %.3f s.\nThe 1.5x target "
      "leaves %.1f us per ASPH step beyond SPH's %.1f us (%.0f %%); ASPH's own work per step:\n\n",
      wb * na / nb, na / nb, wb, budget, 1e6 * wb / nb, 100 * budget * nb / (1e6 * wb));
  std::printf("| ASPH's own work, 1 thread | us/step |\n|---|---|\n");
  std::printf("| G-field smoothing (its pass, and its sums in the pair loop) | %.1f |\n",
              smoothing);
  std::printf("| H update and limits (integration beyond SPH's) | %.1f |\n", h_update);
  std::printf("| neighbour lists beyond SPH's | %.1f |\n", lists);
  std::printf("| subtotal, outside the pair kernel | %.1f |\n", smoothing + h_update + lists);
  std::printf("| pair loop beyond SPH's (two tensor kernels a pair, G G and det G) | %.1f |\n",
              kernel);
  std::printf("| all | %.1f |\n| the 1.5x budget | %.1f |\n", smoothing + h_update + lists + kernel,
              budget);
  std::printf("\nWith the pair loop at SPH's cost per step, ASPH / SPH would be %.2f.\n",
              (1e6 * wb / nb + smoothing + h_update + lists) * na / (1e6 * wb));
  return 0;
}
