/**
 * @file tests/test_fuzz.cc
 * @brief Several hundred mutated scene files (random values, keys, deleted and repeated lines,
 *        truncations, binary junk): each ends in a clean error or a valid (short) run, never a crash.
 */
#include "apps/simulation.h"
#include "io/parameters.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string mutate(std::vector<std::string> lines, std::mt19937& rng) {
  static const std::vector<std::string> tokens = {
      "", "-1", "0", "1e400", "-1e308", "nan", "inf", "abc", "1e-300", "3, 4", "0, 0, 0", "1,", ",",
      "true", "2147483648", "99999", "0.5", "-0.0", "7 8", "\t", "subsection", "end", "=", "#"};
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const int edits = 1 + int(pick(3));
  for (int k = 0; k < edits && !lines.empty(); ++k) {
    auto& line = lines[pick(lines.size())];
    switch (pick(8)) {
    case 0: { // a value replaced by a token
      const auto eq = line.find('=');
      if (eq != std::string::npos) line = line.substr(0, eq + 1) + " " + tokens[pick(tokens.size())];
      break;
    }
    case 1: // a line deleted
      lines.erase(lines.begin() + long(&line - lines.data()));
      break;
    case 2: // a line repeated
      lines.insert(lines.begin() + long(&line - lines.data()), line);
      break;
    case 3: { // a key misspelt
      const auto pos = line.find("set ");
      if (pos != std::string::npos && line.size() > pos + 6) line[pos + 4 + pick(2)] = 'Q';
      break;
    }
    case 4: { // binary junk
      std::string junk;
      for (std::size_t n = pick(16) + 1; n > 0; --n) junk += char(pick(256));
      line.insert(pick(line.size() + 1), junk);
      break;
    }
    case 5: // a numeric value scaled wildly
      if (const auto eq = line.find('='); eq != std::string::npos)
        line += (pick(2) ? "e30" : "e-30");
      break;
    case 6: // a stray end / subsection
      line = pick(2) ? "end" : "subsection Nowhere";
      break;
    default: { // the file truncated here
      const std::size_t at = std::size_t(&line - lines.data());
      lines.resize(at + 1);
      line = line.substr(0, pick(line.size() + 1));
      break;
    }
    }
  }
  std::ostringstream out;
  for (const auto& l : lines) out << l << "\n";
  return out.str();
}

} // namespace

TEST(Fuzz, MutatedScenesEndInACleanErrorOrAValidRun) {
  const fs::path dir = fs::temp_directory_path() / "impact_fuzz";
  fs::create_directories(dir);
  std::mt19937 rng(20261213);
  int parse_errors = 0, runs = 0, run_errors = 0;
  for (const char* base : {"/problems/taylor_plate/sph.prm", "/problems/plate_penetration/sph_coarse.prm",
                           "/problems/taylor_plate/asph.prm"}) {
    const auto original = lines_of(std::string(IMPACT_SOURCE_DIR) + base);
    ASSERT_FALSE(original.empty());
    for (int k = 0; k < 120; ++k) {
      const std::string file = (dir / ("mutant_" + std::to_string(k) + ".prm")).string();
      std::ofstream(file, std::ios::binary) << mutate(original, rng);
      problems::Scene scene;
      try {
        scene = io::read_scene(file, {"Time/Maximum steps=3"});
      } catch (const io::ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find("mutant_"), std::string::npos) << e.what();
        ++parse_errors;
        continue;
      }
      // valid: run it briefly (a few steps, no frames); it must finish or stop cleanly
      scene.quiet = true;
      scene.write_frames = false;
      scene.threads = 2;
      scene.output_dir = (dir / "run").string();
      if (scene.bodies.empty() || scene.max_particles < 1) continue;
      try {
        app::run_scene(scene);
        ++runs;
      } catch (const app::RunError&) {
        ++run_errors;
      } catch (const std::exception& e) { // e.g. an absurd geometry the neighbour search refuses
        ++run_errors;
        EXPECT_GT(std::string(e.what()).size(), 10u);
      }
    }
  }
  std::printf("mutants: %d parse errors, %d valid runs, %d runs stopped cleanly\n", parse_errors, runs,
              run_errors);
  EXPECT_GT(parse_errors, 50); // the mutations do reach the reader's checks
  EXPECT_GT(runs, 20);         // and some stay valid scenes that run
}
