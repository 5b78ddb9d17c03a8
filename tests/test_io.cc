/**
 * @file tests/test_io.cc
 * @brief Scene files (declared patterns, ranges, errors that name key and file, --set) and the
 *        run's independence of the thread count.
 */
#include "apps/simulation.h"
#include "io/checkpoint.h"
#include "io/parameters.h"
#include "io/progress.h"
#include "problems/builders.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>

namespace fs = std::filesystem;

namespace {

const std::string taylor = std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/sph.prm";

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The Taylor scene with one line replaced (or appended), written to a temporary file.
std::string variant_file(const std::string& from, const std::string& to, const std::string& name) {
  std::string text = read(taylor);
  if (from.empty()) text += "\n" + to + "\n";
  else text = std::regex_replace(text, std::regex(from), to);
  const fs::path dir = fs::temp_directory_path() / "impact_test_io";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

void expect_bitwise_equal(const sph::Particles<2>& a, const sph::Particles<2>& b) {
  ASSERT_EQ(a.n_real, b.n_real);
  const std::size_t n = a.n_real;
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), n * sizeof(a.x[0])), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), n * sizeof(a.v[0])), 0);
  EXPECT_EQ(std::memcmp(a.rho.data(), b.rho.data(), n * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.e.data(), b.e.data(), n * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.s.data(), b.s.data(), n * sizeof(a.s[0])), 0);
  EXPECT_EQ(std::memcmp(a.eps_p.data(), b.eps_p.data(), n * sizeof(double)), 0);
  ASSERT_EQ(a.H.size(), b.H.size());
  if (!a.H.empty()) {
    EXPECT_EQ(std::memcmp(a.H.data(), b.H.data(), n * sizeof(a.H[0])), 0);
  }
}

/// The ParameterError message of reading `file`, or "" if it reads.
std::string error_of(const std::string& file, const std::vector<std::string>& overrides = {}) {
  try {
    io::read_scene(file, overrides);
  } catch (const io::ParameterError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(Parameters, TaylorSceneReads) {
  const auto sc = io::read_scene(taylor);
  EXPECT_EQ(sc.name, "taylor_plate");
  EXPECT_EQ(sc.dim, 2);
  ASSERT_EQ(sc.bodies.size(), 1u);
  EXPECT_EQ(sc.bodies[0].counts, (std::vector<int>{20, 67}));
  EXPECT_DOUBLE_EQ(sc.bodies[0].velocity[1], -200.0);
  ASSERT_EQ(sc.materials.size(), 1u);
  EXPECT_EQ(sc.materials[0].eos->name(), "mie_gruneisen");
  EXPECT_DOUBLE_EQ(sc.materials[0].strength->shear_modulus(), 80e9);
}

TEST(Parameters, UnknownKeyNamesKeyAndFile) {
  const auto f = variant_file("", "set Smoothing factr = 1.2", "unknown.prm");
  const auto msg = error_of(f);
  EXPECT_NE(msg.find("Smoothing factr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown.prm"), std::string::npos) << msg;
}

TEST(Parameters, OutOfRangeNamesKey) {
  const auto f = variant_file("set CFL = 0.3", "set CFL = 5", "range.prm");
  const auto msg = error_of(f);
  EXPECT_NE(msg.find("CFL"), std::string::npos) << msg;
  EXPECT_NE(msg.find("range.prm"), std::string::npos) << msg;
}

TEST(Parameters, MalformedValueNamesKey) {
  const auto f = variant_file("set Shear modulus = 80e9", "set Shear modulus = eighty", "bad.prm");
  EXPECT_NE(error_of(f).find("Shear modulus"), std::string::npos) << error_of(f);
}

TEST(Parameters, WrongLengthForDimensionNamesKey) {
  const auto f = variant_file("set Velocity = 0, -200", "set Velocity = 0, -200, 0", "len.prm");
  const auto msg = error_of(f);
  EXPECT_NE(msg.find("Body 1/Velocity"), std::string::npos) << msg;
}

TEST(Parameters, MissingFile) {
  EXPECT_NE(error_of("/nonexistent/scene.prm").find("/nonexistent/scene.prm"), std::string::npos);
}

TEST(Parameters, MaterialNumberOutOfRange) {
  const auto f = variant_file("set Material = 1", "set Material = 3", "mat.prm");
  EXPECT_NE(error_of(f).find("Body 1/Material"), std::string::npos) << error_of(f);
}

TEST(Parameters, JohnsonCookThermalExponentMustBePositive) {
  // m = 0 would make 1 - T*^m zero at every temperature: a fluid, silently
  const std::vector<std::string> jc = {"Material 1/Strength=johnson_cook"};
  EXPECT_EQ(error_of(taylor, jc), "");
  auto zero = jc;
  zero.push_back("Material 1/Johnson-Cook/m=0");
  const auto msg = error_of(taylor, zero);
  EXPECT_NE(msg.find("Material 1/Johnson-Cook/m must be positive"), std::string::npos) << msg;
}

TEST(Parameters, ParticleCylinderIsTheClippedLattice) {
  // the 3D Taylor bar as particles, at twice its spacing: radius 5 dx, length 33.5 dx
  const std::string bar = std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_bar_3d/sph.prm";
  const auto sc = io::read_scene(bar, {"Body 1/Spacing=0.00076"});
  const auto p = problems::build_particles<3>(sc);
  const double r = 0.0038, length = 0.02546, dx = 0.00076, rho = 7850;
  const int layers = 34; // round(33.5)
  const double dy = length / layers;
  // the cells of the square lattice across the axis whose centres lie inside the radius, counted
  // here on their own: (a + 1/2)^2 + (c + 1/2)^2 < 25 for a, c in [-5, 5)
  int per_layer = 0;
  for (int a = -5; a < 5; ++a)
    for (int c = -5; c < 5; ++c)
      per_layer += (a + 0.5) * (a + 0.5) + (c + 0.5) * (c + 0.5) < 25;
  EXPECT_EQ(per_layer, 80);
  ASSERT_EQ(p.n_real, std::size_t(per_layer * layers));
  double mass = 0, y_min = 1, y_max = -1;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    EXPECT_LT(std::hypot(p.x[i][0], p.x[i][2]), r);
    EXPECT_DOUBLE_EQ(p.m[i], rho * dx * dx * dy);
    EXPECT_DOUBLE_EQ(p.h[i], 1.2 * dx);
    EXPECT_DOUBLE_EQ(p.v[i][1], -200.0);
    // on the layers (l + 1/2) dy
    const double l = p.x[i][1] / dy - 0.5;
    EXPECT_NEAR(l, std::round(l), 1e-9);
    y_min = std::min(y_min, p.x[i][1]);
    y_max = std::max(y_max, p.x[i][1]);
    mass += p.m[i];
  }
  EXPECT_NEAR(y_min, 0.5 * dy, 1e-12);
  EXPECT_NEAR(y_max, length - 0.5 * dy, 1e-12);
  // the staircase of 80 cells against pi 25 = 78.5: the bar's mass 1.9 % over the cylinder's
  EXPECT_NEAR(mass / (rho * M_PI * r * r * length), 80 / (25 * M_PI), 1e-12);
  // a spacing over the radius, or a cylinder in 2D, is refused by name
  EXPECT_NE(error_of(bar, {"Body 1/Spacing=0.005"}).find("Body 1/Spacing"), std::string::npos);
  EXPECT_NE(error_of(bar, {"Body 1/Spacing=0"}).find("Body 1/Spacing"), std::string::npos);
}

TEST(Parameters, OverridesApplyAndAreChecked) {
  const auto sc = io::read_scene(taylor, {"Time/End time=5e-6", "Body 1/Velocity=0, -100"});
  EXPECT_DOUBLE_EQ(sc.end_time, 5e-6);
  EXPECT_DOUBLE_EQ(sc.bodies[0].velocity[1], -100.0);
  EXPECT_NE(error_of(taylor, {"Time/Ending=1"}).find("Ending"), std::string::npos);
  EXPECT_NE(error_of(taylor, {"Time/CFL=2"}).find("CFL"), std::string::npos);
  EXPECT_NE(error_of(taylor, {"no equals sign"}).find("no equals sign"), std::string::npos);
  EXPECT_DOUBLE_EQ(io::read_scene(taylor, {"SPH/Neighbour skin=0.3"}).sph.neighbour_skin, 0.3);
  EXPECT_NE(error_of(taylor, {"SPH/Neighbour skin=-1"}).find("Neighbour skin"), std::string::npos);
}

TEST(Parameters, ALaterOverrideOfAKeyWins) {
  const auto sc = io::read_scene(taylor, {"Time/CFL=0.2", "Time/CFL=0.25"});
  EXPECT_DOUBLE_EQ(sc.sph.cfl, 0.25);
}

TEST(Parameters, KeysTheMethodDoesNotUseAreNoted) {
  const auto fem = std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/fem.prm";
  const auto sc = io::read_scene(fem, {"Coupling/Plastic strain limit=0.1"});
  ASSERT_EQ(sc.notes.size(), 1u);
  EXPECT_NE(sc.notes[0].find("Coupling/Plastic strain limit is set, but Method = fem"),
            std::string::npos);
  const auto sph = io::read_scene(taylor, {"SPH/G smoothing interval=1", "FEM/Linear viscosity=0"});
  EXPECT_EQ(sph.notes.size(), 2u);
  // the scenes the project ships set nothing their method ignores, but the Sod and Noh scenes'
  // G smoothing, set for their runs with --set Method=asph
  for (const auto& entry : fs::recursive_directory_iterator(std::string(IMPACT_SOURCE_DIR) +
                                                            "/problems"))
    if (entry.path().extension() == ".prm") {
      const auto s = io::read_scene(entry.path().string());
      for (const auto& note : s.notes)
        EXPECT_NE(note.find("SPH/G smoothing interval is set, but Method = sph"),
                  std::string::npos)
            << note;
    }
}

TEST(Progress, DurationsReadInTheirUnits) {
  EXPECT_EQ(io::format_duration(12.34), "12.3 s");
  EXPECT_EQ(io::format_duration(300), "5.0 min");
  EXPECT_EQ(io::format_duration(3 * 3600), "3.0 h");
  EXPECT_EQ(io::format_duration(5 * 86400), "5.0 days");
  EXPECT_EQ(io::format_duration(3.15576e7 * 2e140), "2.0e+140 years");
  EXPECT_EQ(io::format_duration(std::numeric_limits<double>::quiet_NaN()), "?");
}

TEST(Parameters, EffectiveParametersAreComplete) {
  std::string effective;
  io::read_scene(taylor, {}, &effective);
  EXPECT_NE(effective.find("subsection Material 1"), std::string::npos);
  EXPECT_NE(effective.find("Yield stress"), std::string::npos);
  // and they read back to the same scene
  const fs::path f = fs::temp_directory_path() / "impact_test_io" / "effective.prm";
  fs::create_directories(f.parent_path());
  std::ofstream(f) << effective;
  const auto again = io::read_scene(f.string());
  EXPECT_EQ(again.bodies[0].counts, (std::vector<int>{20, 67}));
}

TEST(Threads, RunIsBitwiseIdenticalForOneAndTwoThreads) {
  auto scene = io::read_scene(taylor, {"Time/End time=8e-6"});
  scene.write_frames = false;
  scene.quiet = true;
  std::vector<sph::Particles<2>> finals;
  for (int threads : {1, 2}) {
    scene.threads = threads;
    scene.output_dir = (fs::temp_directory_path() / ("impact_threads_" + std::to_string(threads))).string();
    app::Simulation<2> sim(scene);
    sim.run();
    EXPECT_EQ(omp_get_max_threads(), threads);
    finals.push_back(sim.system().particles());
  }
  const auto& a = finals[0];
  expect_bitwise_equal(a, finals[1]);
  // and the run did something: the plate is deforming plastically
  double eps_max = 0;
  for (std::size_t i = 0; i < a.n_real; ++i) eps_max = std::max(eps_max, a.eps_p[i]);
  EXPECT_GT(eps_max, 0.01);
}

namespace {

/// The final particles of the Taylor scene `variant` after `steps` steps, optionally from a restart.
sph::Particles<2> run_steps(const std::string& variant, long steps, const std::string& dir,
                            const std::string& restart = "") {
  auto scene = io::read_scene(std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/" + variant + ".prm",
                              {"Time/End time=1"});
  scene.max_steps = steps;
  scene.write_frames = false;
  scene.quiet = true;
  scene.threads = 2;
  scene.output_dir = dir;
  scene.restart_file = restart;
  app::Simulation<2> sim(scene);
  sim.run();
  return sim.system().particles();
}

} // namespace

TEST(Checkpoint, RestartContinuesBitwiseSphAndAsph) {
  for (const std::string variant : {"sph", "asph"}) {
    const fs::path dir = fs::temp_directory_path() / ("impact_restart_" + variant);
    fs::remove_all(dir);
    const auto straight = run_steps(variant, 400, (dir / "straight").string());
    run_steps(variant, 200, (dir / "first").string());
    const auto resumed = run_steps(variant, 400, (dir / "second").string(),
                                   (dir / "first" / "checkpoint.h5").string());
    SCOPED_TRACE(variant);
    expect_bitwise_equal(straight, resumed);
  }
}

TEST(Checkpoint, TruncatedOrForeignFilesGetAClearError) {
  const fs::path dir = fs::temp_directory_path() / "impact_restart_bad";
  fs::remove_all(dir);
  run_steps("sph", 5, (dir / "ok").string());
  const std::string good = (dir / "ok" / "checkpoint.h5").string();
  // truncated to half
  std::string bytes = read(good);
  const std::string half = (dir / "half.h5").string();
  std::ofstream(half, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  // not HDF5 at all
  const std::string junk = (dir / "junk.h5").string();
  std::ofstream(junk, std::ios::binary) << "this is not a checkpoint";
  for (const auto& f : {half, junk, (dir / "missing.h5").string()}) {
    try {
      io::read_checkpoint<2>(f);
      ADD_FAILURE() << f << " was read";
    } catch (const io::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
  // a checkpoint of another scene, or of the other method, is refused at restart
  EXPECT_THROW(run_steps("asph", 10, (dir / "other").string(), good), io::CheckpointError);
  EXPECT_EQ(io::read_checkpoint<2>(good).step, 5);
  EXPECT_THROW(io::read_checkpoint<3>(good), io::CheckpointError);
  // the format before this one (its ghost codes all single walls) still reads; an older one is
  // refused with both names (the attribute's bytes changed in place: same length, no checksum)
  auto with_format = [&](const std::string& name) {
    std::string b = read(good);
    const auto at = b.find("impact-checkpoint-3");
    EXPECT_NE(at, std::string::npos);
    if (at != std::string::npos) b.replace(at, name.size(), name);
    const std::string f = (dir / (name + ".h5")).string();
    std::ofstream(f, std::ios::binary) << b;
    return f;
  };
  EXPECT_EQ(io::read_checkpoint<2>(with_format("impact-checkpoint-2")).step, 5);
  try {
    io::read_checkpoint<2>(with_format("impact-checkpoint-1"));
    ADD_FAILURE() << "a checkpoint of format impact-checkpoint-1 was read";
  } catch (const io::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("format impact-checkpoint-1, this build reads "
                                         "impact-checkpoint-3 and impact-checkpoint-2"),
              std::string::npos)
        << e.what();
  }
  // a NaN in the state (a file damaged, or written by hand) is refused when read, not steps later
  auto c = io::read_checkpoint<2>(good);
  c.state.particles.e[7] = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = (dir / "nan.h5").string();
  io::write_checkpoint<2>(nan, c);
  try {
    io::read_checkpoint<2>(nan);
    ADD_FAILURE() << "a checkpoint with a NaN energy was read";
  } catch (const io::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("NaN in row 7"), std::string::npos) << e.what();
  }
}
