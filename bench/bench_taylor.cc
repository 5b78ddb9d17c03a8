/**
 * @file bench/bench_taylor.cc
 * @brief Speed of the Taylor plate (Liu, Liu & Lam 2006, Sect. 6.1) to 100 us with 1 and 2 threads,
 *        beside the paper's Table 2 (712.5 s for SPH). Prints figures; decides nothing.
 *
 * usage: bench_taylor SCENE.prm [SCENE.prm ...]   (default: problems/taylor_plate/sph.prm)
 */
#include "apps/simulation.h"
#include "io/parameters.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace {

std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenes;
  for (int k = 1; k < argc; ++k) scenes.push_back(argv[k]);
  if (scenes.empty()) scenes.push_back(std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/sph.prm");

  std::printf("machine: %s, %u hardware threads\n\n", machine().c_str(),
              std::thread::hardware_concurrency());
  std::printf("| scene | threads | particles | steps | wall (s) | particle-steps/s | pair interactions/s "
              "| paper Table 2 (s) | speed-up |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& file : scenes) {
    for (int threads : {1, 2}) {
      auto scene = io::read_scene(file);
      scene.threads = threads;
      scene.quiet = true;
      scene.write_frames = false;
      scene.output_dir = (std::filesystem::temp_directory_path() / ("impact_bench_" + scene.variant)).string();
      const auto s = app::run_scene(scene);
      // Table 2 of the paper: 712.5 s (SPH) and 2765.9 s (ASPH) to 100 us, 1340 particles
      const double paper = scene.variant.rfind("asph", 0) == 0 ? 2765.9 : 712.5;
      const bool comparable = s.particles == 1340 && std::abs(s.end_time - 1e-4) < 1e-12;
      std::printf("| %s | %d | %zu | %ld | %.3f | %.3g | %.3g | %s | %s |\n",
                  (scene.name + "/" + scene.variant).c_str(), threads, s.particles, s.steps, s.wall_s,
                  double(s.particles) * double(s.steps) / s.wall_s, s.pair_interactions_per_s,
                  comparable ? std::to_string(paper).substr(0, 6).c_str() : "-",
                  comparable ? (std::to_string(int(paper / s.wall_s)) + "x").c_str() : "-");
      std::fflush(stdout);
    }
  }
  return 0;
}
