/**
 * @file apps/impact.cc
 * @brief The `impact` executable: `impact run SCENE.prm [--output DIR] [--set Section/Key=value]
 *        [--threads N] [--quiet]`, `impact check SCENE.prm [--set ...]` (set up, report, write
 *        nothing), `impact list [DIR]` (the scenes under DIR, default problems/), `impact params`.
 *
 * Exit codes: 0 done, 2 bad input (scene file, parameter, command line), 3 the run went bad
 * (non-finite or non-physical state; its last frame and summary are written), 128 + the signal
 * for a run stopped by SIGINT or SIGTERM (after the step it was in, with a frame, a checkpoint
 * and the summary of that state; a second signal kills it at once).
 */
#include "apps/simulation.h"
#include "io/checkpoint.h"
#include "io/parameters.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <unistd.h>

namespace {

extern "C" void request_stop(int sig) {
  app::stop_signal = sig;
  static const char msg[] = "\nimpact: stopping after this step (a frame, a checkpoint, the "
                            "summary); signal again to kill\n";
  [[maybe_unused]] const auto n = write(STDERR_FILENO, msg, sizeof msg - 1);
}

/// SIGINT and SIGTERM stop the run cleanly once; the handler then gives way to the default.
void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = request_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// The first line of a scene file's opening comment, without its "# " (clipped to 72 characters).
std::string first_comment(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find_first_not_of(" \t");
    if (at == std::string::npos) continue;
    if (line[at] != '#') return "";
    line = line.substr(std::min(line.size(), line.find_first_not_of("# \t", at)));
    return line.size() > 72 ? line.substr(0, 69) + "..." : line;
  }
  return "";
}

/// `impact list`: every .prm under `dir`, read and checked as `impact run` reads it, a line each
/// (its method, dimension, end time and what its opening comment says); 2 if one does not read.
int list_scenes(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    std::fprintf(stderr, "impact: error: list: %s is not a directory\n", dir.c_str());
    return 2;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".prm") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int bad = 0;
  std::printf("%-48s %-7s %-4s %-9s %s\n", "scene file", "method", "dim", "end (s)", "what");
  for (const auto& f : files) {
    try {
      const auto scene = io::read_scene(f.string());
      std::printf("%-48s %-7s %-4d %-9.3g %s\n", f.string().c_str(),
                  problems::to_string(scene.method).c_str(), scene.dim, scene.end_time,
                  first_comment(f).c_str());
    } catch (const std::exception& e) {
      // (on one line: deal.II's messages span several)
      std::string why = e.what();
      std::replace(why.begin(), why.end(), '\n', ' ');
      why.erase(
          std::unique(why.begin(), why.end(), [](char a, char b) { return a == ' ' && b == ' '; }),
          why.end());
      std::printf("%-48s error: %s\n", f.string().c_str(), why.c_str());
      ++bad;
    }
  }
  if (bad)
    std::fprintf(stderr, "impact: error: %d of %zu scene files do not read\n", bad, files.size());
  return bad ? 2 : 0;
}

/// `impact check`: what the scene sets up, and its first step.
void print_preview(const problems::Scene& scene, const app::Preview& p) {
  std::printf("%s: %s%s%s%s, Method = %s, Dimension = %d\n", scene.file.c_str(), scene.name.c_str(),
              scene.variant.empty() ? "" : " (", scene.variant.c_str(),
              scene.variant.empty() ? "" : ")", problems::to_string(scene.method).c_str(),
              scene.dim);
  std::printf("  bodies %zu, walls %zu: %zu particles, %zu elements, %zu nodes\n",
              scene.bodies.size(), scene.walls.size(), p.particles, p.elements, p.nodes);
  for (const auto& m : scene.materials)
    std::printf("  material %s: %g kg/m^3, %s, %s\n", m.name.c_str(), m.density,
                m.eos ? m.eos->name().c_str() : "no EOS",
                m.strength && m.has_strength() ? m.strength->name().c_str() : "no strength");
  // (the step changes as the run goes: an estimate of the steps, not a promise)
  if (std::isinf(p.dt))
    std::printf("  first step: none limits it (every wave speed is zero): the run would stop\n");
  else
    std::printf("  first step %.4g s (%s, %s); End time %g s at that step: %.0f steps\n", p.dt,
                p.reason.c_str(), p.where.c_str(), scene.end_time,
                std::ceil(scene.end_time / p.dt));
  std::printf("  output directory %s (check writes nothing)\n", scene.output_dir.c_str());
}

} // namespace

int main(int argc, char** argv) {
  CLI::App cli{"impact: SPH / FE solids under high-velocity impact"};
  cli.require_subcommand(1);

  std::string scene_file, output_dir;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  auto* run = cli.add_subcommand("run", "run a scene file");
  run->add_option("scene", scene_file, "the scene's .prm file")->required();
  run->add_option("--output,-o", output_dir, "run directory (default: the scene's Output/Directory)");
  run->add_option("--set", overrides, "override a parameter: Section/Key=value (repeatable)");
  run->add_option("--threads,-j", threads, "threads (default: OpenMP's)")->check(CLI::Range(1, 1024));
  run->add_flag("--quiet,-q", quiet, "no progress line");
  std::string restart;
  run->add_option("--restart", restart, "continue from this HDF5 checkpoint (written as checkpoint.h5)");

  auto* check = cli.add_subcommand(
      "check", "set a scene up and report it, without running it or writing anything");
  check->add_option("scene", scene_file, "the scene's .prm file")->required();
  check->add_option("--set", overrides, "override a parameter: Section/Key=value (repeatable)");
  check->add_option("--threads,-j", threads, "threads (default: OpenMP's)")
      ->check(CLI::Range(1, 1024));

  std::string list_dir =
      std::filesystem::is_directory("problems") ? "problems" : IMPACT_PROBLEMS_DIR;
  auto* list =
      cli.add_subcommand("list", "list the scene files under a folder, each read and checked");
  list->add_option("dir", list_dir, "the folder (default: ./problems, else the source tree's)");

  auto* params = cli.add_subcommand(
      "params", "print every parameter with its documentation, as a parameter file of defaults");
  bool patterns = false;
  params->add_flag("--patterns", patterns,
                   "instead: each parameter's allowed values and documentation");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (params->parsed()) {
    std::cout << io::describe_parameters(patterns);
    return 0;
  }
  if (list->parsed()) return list_scenes(list_dir);

  try {
    std::string effective;
    problems::Scene scene = io::read_scene(scene_file, overrides, &effective);
    for (const auto& note : scene.notes) std::fprintf(stderr, "impact: note: %s\n", note.c_str());
    if (!output_dir.empty()) scene.output_dir = output_dir;
    scene.threads = threads;
    scene.quiet = quiet;
    if (check->parsed()) {
      print_preview(scene, app::check_scene(scene));
      return 0;
    }
    scene.restart_file = restart;
    install_stop_handlers();
    const auto summary = app::run_scene(scene, effective);
    if (summary.status != "completed")
      std::fprintf(stderr, "impact: %s: %s\n", scene_file.c_str(), summary.status.c_str());
    if (!quiet)
      std::fprintf(stderr, "impact: %s done in %.2f s, %ld steps; summary in %s/summary.json\n",
                   scene_file.c_str(), summary.wall_s, summary.steps, scene.output_dir.c_str());
    // (a signal during the last step leaves a completed run)
    return app::stop_signal != 0 && summary.status != "completed" ? 128 + int(app::stop_signal) : 0;
  } catch (const io::ParameterError& e) {
    std::fprintf(stderr, "impact: error: %s\n", e.what());
    return 2;
  } catch (const io::CheckpointError& e) {
    std::fprintf(stderr, "impact: error: %s\n", e.what());
    return 2;
  } catch (const app::RunError& e) {
    std::fprintf(stderr, "\nimpact: run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impact: error: %s\n", e.what());
    return 2;
  }
}
