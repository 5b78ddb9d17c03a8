/**
 * @file apps/impact.cc
 * @brief The `impact` executable: `impact run SCENE.prm [--output DIR] [--set Section/Key=value]
 *        [--threads N] [--quiet]`, `impact params`.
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

#include <csignal>
#include <cstdio>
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

  auto* params = cli.add_subcommand("params", "print every parameter with its documentation");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (params->parsed()) {
    std::cout << io::describe_parameters();
    return 0;
  }

  try {
    std::string effective;
    problems::Scene scene = io::read_scene(scene_file, overrides, &effective);
    for (const auto& note : scene.notes) std::fprintf(stderr, "impact: note: %s\n", note.c_str());
    if (!output_dir.empty()) scene.output_dir = output_dir;
    scene.threads = threads;
    scene.quiet = quiet;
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
