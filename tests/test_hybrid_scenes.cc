/**
 * @file tests/test_hybrid_scenes.cc
 * @brief Hybrid scenes through the scene reader and the run loop: the Taylor plate's mesh
 *        converted whole at t = 0 behaves like the same plate built as particles, and keeps a
 *        uniform stress; runs are bitwise the same for one and two threads, and through a restart
 *        (the Taylor plate, the penetration and the 3D bar).
 */
#include "apps/simulation.h"
#include "io/checkpoint.h"
#include "io/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace {

const fs::path dir = fs::temp_directory_path() / "impact_test_hybrid_scenes";

io::RunSummary run(const std::string& variant, const std::vector<std::string>& overrides,
                   const std::string& out) {
  auto scene = io::read_scene(std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/" +
                                  variant + ".prm",
                              overrides);
  scene.output_dir = (dir / out).string();
  scene.quiet = true;
  return app::run_scene(scene);
}

double observable(const io::RunSummary& s, const std::string& name) {
  for (const auto& [k, v] : s.observables)
    if (k == name) return v;
  ADD_FAILURE() << "no observable " << name;
  return 0;
}

} // namespace

TEST(HybridScenes, MeshConvertedAtStartBehavesLikeParticles) {
  // 20 us of the impact: the plate of 20 x 67 elements converted at t = 0 into 4 ASPH particles
  // per element (at the sub-cells' centres: a lattice of half an element), against the ASPH plate
  // of 40 x 134 particles; and into one particle per element (on the centroids), against the ASPH
  // scene's own 20 x 67 lattice. Both are the same lattices, masses and kernels: equal to 1e-6.
  // (When the 4 particles sat on the Gauss points, the first pair differed by 0.5 %.)
  const std::vector<std::string> common{"Time/End time=2e-5", "Output/Write frames=false"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.end(), common.begin(), common.end());
    return more;
  };
  const auto fine = run("asph", with({"Body 1/Particles=40, 134"}), "asph_fine");
  const auto gauss = run("hybrid", with({"Coupling/Convert at start=true"}), "hybrid_gauss");
  const auto coarse = run("asph", with({}), "asph");
  const auto centroid = run(
      "hybrid", with({"Coupling/Convert at start=true", "Coupling/Particles per element=1"}),
      "hybrid_centroid");
  for (const auto* s : {&fine, &gauss, &coarse, &centroid})
    ASSERT_EQ(s->status, "completed");
  EXPECT_EQ(gauss.particles, 4 * 1340u);
  EXPECT_EQ(centroid.particles, 1340u);
  for (const char* q : {"final_height_m", "final_width_m"}) {
    std::printf("%s: particles %.5f cm, converted %.5f cm; particles %.5f cm, converted %.5f cm\n",
                q, 100 * observable(fine, q), 100 * observable(gauss, q),
                100 * observable(coarse, q), 100 * observable(centroid, q));
    EXPECT_NEAR(observable(gauss, q), observable(fine, q), 1e-6 * observable(fine, q)) << q;
    EXPECT_NEAR(observable(centroid, q), observable(coarse, q), 1e-6 * observable(coarse, q)) << q;
  }
}

TEST(HybridScenes, ConversionKeepsAUniformStress) {
  // the plate at rest at 0.99 GPa (e = 70 kJ/kg), converted at t = 0 into 4 particles per element,
  // SPH and ASPH: 0.5 us on, before the release from the free sides (c_L ~ 5.9 km/s, 2.8 mm away)
  // reaches |x| < 1 mm, the interior keeps its pressure. With the particles on the Gauss points
  // (spacings 0.58 and 0.42 of an element) it fell to 0.37 GPa.
  for (const char* method : {"sph", "asph"}) {
    const std::string out = std::string("uniform_stress_") + method;
    run("hybrid",
        {"Body 1/Velocity=0, 0", "Body 1/Specific internal energy=70000",
         "Coupling/Convert at start=true", std::string("Coupling/Particle method=") + method,
         "Time/End time=5e-7", "Output/Write frames=false"},
        out);
    const auto c = io::read_hybrid_checkpoint<2>((dir / out / "checkpoint.h5").string());
    const auto& p = c.particles.particles;
    double p0 = 0, sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < p.n_real; ++i) {
      p0 = std::max(p0, p.p[i]);
      if (std::abs(p.x[i][0]) < 1e-3 && p.x[i][1] > 10e-3 && p.x[i][1] < 15e-3) {
        sum += p.p[i];
        ++n;
      }
    }
    ASSERT_GT(n, 100);
    std::printf("%s: interior pressure %.4e Pa, the largest %.4e Pa\n", method, sum / n, p0);
    EXPECT_GT(p0, 0.99e9);
    // (two-sided: a conversion that made the particles denser would raise it, 1 % of density
    // by some 1 GPa: K = rho0 c0^2 = 1.0e11 Pa)
    EXPECT_NEAR(sum / n, 0.9946e9, 0.03 * 0.9946e9) << method;
  }
}

namespace {

/// The checkpoint after `steps` steps of a hybrid scene (problems/SCENE/hybrid.prm, with
/// `overrides`), written to dir/out, optionally from a restart.
template <int dim>
io::HybridCheckpoint<dim> hybrid_run(const std::string& scene_name, long steps,
                                     std::vector<std::string> overrides, const std::string& out,
                                     int threads, const std::string& restart = "") {
  overrides.push_back("Time/Maximum steps=" + std::to_string(steps));
  overrides.push_back("Output/Write frames=false");
  auto scene = io::read_scene(
      std::string(IMPACT_SOURCE_DIR) + "/problems/" + scene_name + "/hybrid.prm", overrides);
  scene.output_dir = (dir / out).string();
  scene.quiet = true;
  scene.threads = threads;
  scene.restart_file = restart;
  app::run_scene(scene);
  return io::read_hybrid_checkpoint<dim>(scene.output_dir + "/checkpoint.h5");
}

/// The hybrid Taylor plate with this kind of interface point, written to dir/name_mode.
io::HybridCheckpoint<2> hybrid_plate(long steps, const std::string& mode, const std::string& name,
                                     int threads, const std::string& restart = "") {
  return hybrid_run<2>("taylor_plate", steps, {"Coupling/Interface points=" + mode},
                       name + "_" + mode, threads, restart);
}

/// Particles, mesh, conversions and interface work equal to the bit.
template <int dim>
void expect_same_state(const io::HybridCheckpoint<dim>& a, const io::HybridCheckpoint<dim>& b,
                       const std::string& mode) {
  auto same = [](const auto& u, const auto& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
  };
  EXPECT_TRUE(same(a.particles.particles.x, b.particles.particles.x)) << mode;
  EXPECT_TRUE(same(a.particles.particles.v, b.particles.particles.v)) << mode;
  EXPECT_TRUE(same(a.particles.particles.e, b.particles.particles.e)) << mode;
  EXPECT_TRUE(same(a.particles.particles.H, b.particles.particles.H)) << mode;
  EXPECT_TRUE(same(a.mesh.x, b.mesh.x)) << mode;
  EXPECT_TRUE(same(a.mesh.v, b.mesh.v)) << mode;
  EXPECT_TRUE(same(a.mesh.e, b.mesh.e)) << mode;
  EXPECT_TRUE(same(a.mesh.alive, b.mesh.alive)) << mode;
  EXPECT_EQ(a.coupling.log.size(), b.coupling.log.size()) << mode;
  EXPECT_EQ(a.coupling.work, b.coupling.work) << mode;
  EXPECT_EQ(a.coupling.heat, b.coupling.heat) << mode;
}

/// `steps` steps in one run against `first` steps, a checkpoint and the rest from it: elements
/// must convert before the checkpoint and after it.
template <int dim>
void expect_restart_bitwise(const std::string& scene_name, long first_steps, long steps,
                            const std::vector<std::string>& overrides, const std::string& tag) {
  const auto whole = hybrid_run<dim>(scene_name, steps, overrides, tag + "_whole", 0);
  const auto first = hybrid_run<dim>(scene_name, first_steps, overrides, tag + "_first", 0);
  const auto resumed = hybrid_run<dim>(scene_name, steps, overrides, tag + "_resumed", 0,
                                       (dir / (tag + "_first") / "checkpoint.h5").string());
  ASSERT_GT(first.coupling.log.size(), 0u) << tag; // the checkpoint has converted particles
  ASSERT_GT(whole.coupling.log.size(), first.coupling.log.size()) << tag; // more convert after
  EXPECT_EQ(resumed.step, steps) << tag;
  EXPECT_TRUE(fs::exists(dir / (tag + "_resumed") /
                         ("history_restart_" + std::to_string(first_steps) + ".csv")))
      << tag;
  EXPECT_EQ(whole.time, resumed.time) << tag;
  expect_same_state(whole, resumed, tag);
}

} // namespace

TEST(HybridScenes, RunIsBitwiseIdenticalForOneAndTwoThreads) {
  // 800 steps of the hybrid Taylor plate, past its first conversions (the element loops run over
  // the alive elements; the interface reactions are computed in parallel and summed in list order)
  for (const std::string mode : {"nodes", "sub-cells"}) {
    const auto one = hybrid_plate(800, mode, "threads_1", 1),
               two = hybrid_plate(800, mode, "threads_2", 2);
    ASSERT_GT(one.coupling.log.size(), 0u) << mode; // elements did convert
    expect_same_state(one, two, mode);
  }
}

TEST(HybridScenes, PenetrationAnd3DBarAreBitwiseIdenticalForOneAndTwoThreads) {
  // the penetration (ASPH, sub-cells, artificial stress, particles from the start) and the 3D bar
  // (sub-cells), past conversions
  const std::vector<std::string> asph = {"Coupling/Particle method=asph",
                                         "Coupling/Interface points=sub-cells"};
  const auto one = hybrid_run<2>("plate_penetration", 300, asph, "pen_threads_1", 1),
             two = hybrid_run<2>("plate_penetration", 300, asph, "pen_threads_2", 2);
  ASSERT_GT(one.coupling.log.size(), 0u);
  expect_same_state(one, two, "penetration");
  const std::vector<std::string> sub = {"Coupling/Interface points=sub-cells"};
  const auto bar_one = hybrid_run<3>("taylor_bar_3d", 1100, sub, "bar_threads_1", 1),
             bar_two = hybrid_run<3>("taylor_bar_3d", 1100, sub, "bar_threads_2", 2);
  ASSERT_GT(bar_one.coupling.log.size(), 0u);
  expect_same_state(bar_one, bar_two, "3D bar");
}

TEST(HybridScenes, RestartContinuesBitwise) {
  // 800 steps of the hybrid Taylor plate (elements convert from step ~357 on) in one run equal
  // 400 steps, a checkpoint, and 400 more from it; with either kind of interface point
  for (const std::string mode : {"nodes", "sub-cells"}) {
    const auto whole = hybrid_plate(800, mode, "whole", 0);
    const auto first = hybrid_plate(400, mode, "first", 0);
    const auto resumed =
        hybrid_plate(800, mode, "resumed", 0, (dir / ("first_" + mode) / "checkpoint.h5").string());
    ASSERT_GT(first.coupling.log.size(), 0u);             // the checkpoint has particles
    ASSERT_GT(whole.coupling.log.size(), first.coupling.log.size()); // and more converted after
    EXPECT_EQ(whole.step, 800);
    EXPECT_EQ(resumed.step, 800);
    // it did start at 400
    EXPECT_TRUE(fs::exists(dir / ("resumed_" + mode) / "history_restart_400.csv"));
    EXPECT_EQ(whole.time, resumed.time);
    expect_same_state(whole, resumed, mode);
  }
  // a hybrid checkpoint is neither a particle nor an FE one
  const std::string path = (dir / "whole_nodes" / "checkpoint.h5").string();
  EXPECT_THROW(io::read_checkpoint<2>(path), io::CheckpointError);
  EXPECT_THROW(io::read_fem_checkpoint<2>(path), io::CheckpointError);
}

TEST(HybridScenes, RestartContinuesBitwiseThroughThePenetrationAndThe3DBar) {
  // Beyond the Taylor plate: the penetration, whose projectile is particles from the start, with
  // artificial stress and one particle per element (SPH, nodes; ASPH, sub-cells), and the 3D bar
  // (sub-cells), each through a checkpoint with elements converting on both sides of it
  expect_restart_bitwise<2>("plate_penetration", 250, 400, {}, "penetration_sph");
  expect_restart_bitwise<2>(
      "plate_penetration", 170, 300,
      {"Coupling/Particle method=asph", "Coupling/Interface points=sub-cells"}, "penetration_asph");
  expect_restart_bitwise<3>("taylor_bar_3d", 1100, 1800, {"Coupling/Interface points=sub-cells"},
                            "bar_3d");
}
