/**
 * @file tests/test_stability.cc
 * @brief The stability suite (CTest label `stability`): stiff and extreme cases. Each asserts no
 *        non-finite value (the run completes: the guard checks every step), its energy bound,
 *        momentum to round-off, no pairing (the smallest pair distance over the spacing stays above
 *        a floor) and a time step that does not collapse (the scene's `Minimum time step fraction`
 *        stops the run otherwise). The measured figures are printed for the README's table.
 */
#include "apps/fem_simulation.h"
#include "apps/simulation.h"
#include "io/parameters.h"
#include "problems/builders.h"
#include "problems/observables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;

namespace {

const std::string src = IMPACT_SOURCE_DIR;

problems::Scene scene_of(const std::string& file, const std::vector<std::string>& overrides = {}) {
  auto scene = io::read_scene(src + "/" + file, overrides);
  scene.output_dir =
      (fs::temp_directory_path() / "impact_stability" / (scene.name + "_" + scene.variant))
          .string();
  scene.quiet = true;
  scene.write_frames = false;
  return scene;
}

struct Measured {
  io::RunSummary summary;
  double pair_floor;
  double rho_min, rho_median, rho_max;
  double energy_end; ///< kinetic + internal at the end [J per m of depth]
  /// particles expanded (rho < rho0) above E_iv = 2.7 MJ/kg (aluminium's): Tillotson's blend or
  /// hot-expanded region
  std::size_t hot_expanded;
};

Measured run_sph(const problems::Scene& scene) {
  app::Simulation<2> sim(scene);
  sim.run();
  const auto& p = sim.system().particles();
  std::vector<double> rho(p.rho.begin(), p.rho.begin() + long(p.n_real));
  std::sort(rho.begin(), rho.end());
  std::size_t hot = 0;
  for (std::size_t i = 0; i < p.n_real; ++i)
    hot += p.e[i] > 2.7e6 && p.rho[i] < sim.system().materials()[p.material[i]].density;
  Measured m{sim.summary(), problems::smallest_pair_distance<2>(scene, p), rho.front(), rho[rho.size() / 2],
             rho.back(),    sim.system().totals().total(), hot};
  std::printf("%s: %ld steps, energy %.2e, momentum %.2e, smallest pair distance %.3f dx, rho %.4g "
              "/ %.4g / %.4g "
              "(min / median / max), %zu hot expanded\n",
              scene.name.c_str(), m.summary.steps, m.summary.energy_rel, m.summary.momentum_rel,
              m.pair_floor, m.rho_min, m.rho_median, m.rho_max, m.hot_expanded);
  return m;
}

/// The suite's contract (the file's header): the run completed, its energy error below
/// `energy_bound`, momentum to round-off, and no pair of particles closer than `pair_floor` dx.
void expect_stable(const Measured& m, double energy_bound, double pair_floor) {
  EXPECT_EQ(m.summary.status, "completed") << m.summary.variant;
  EXPECT_LT(m.summary.energy_rel, energy_bound) << m.summary.variant;
  EXPECT_LT(m.summary.momentum_rel, 1e-12) << m.summary.variant;
  EXPECT_GT(m.pair_floor, pair_floor) << m.summary.variant;
}

} // namespace

TEST(Stability, VeryStiffSolidOverThousandsOfSteps) {
  // bulk modulus 100x steel's: c0 = 45 km/s, a CFL step of 8 ns, 10^4 steps
  const auto m = run_sph(scene_of("problems/stability/stiff_blocks.prm"));
  expect_stable(m, 1e-3, 0.5);
  EXPECT_GT(m.summary.steps, 5000);
}

TEST(Stability, ImpactAt12KmPerSecondIntoTheHotExpandedRegime) {
  // The coarse penetration scene at twice its speed, with variable h: shocked states pass E_cv
  // (the 72 MJ/kg of the impact's kinetic energy per kilogram) and expand as vapour. Treatment of
  // the strongly expanded states: below 0.8 rho0 the Tillotson pressure carries no tension, below
  // 0.5 rho0 no deviatoric stress (fragmented), and the scalar h stops at 10 h0, where the
  // continuity density stops at the particle's own kernel share. Without the cut-off the cold
  // branch's A mu + B mu^2 pulls -10 GPa on particles at 1/300 of rho0; without the h bound the
  // density-rate step collapsed at 1.6 us. Measured: 1049 steps, energy 4.3e-5; at 1 us 13
  // particles are past E_cv (up to 21.7 MJ/kg), at 10 us 727 expanded ones are past E_iv.
  // (The penetration scenes set the same cut-offs; they are named here so that the test keeps
  // them whatever the scene file says.)
  const std::vector<std::string> expanded = {
      "Material 1/Tillotson/Cut-off density ratio=0.8", "Material 2/Tillotson/Cut-off density ratio=0.8",
      "Material 1/Failure density ratio=0.5", "Material 2/Failure density ratio=0.5"};
  std::vector<std::string> overrides = {"Body 1/Velocity=0, -12000", "Time/End time=1e-5",
                                        "Time/Minimum time step fraction=0.05"};
  overrides.insert(overrides.end(), expanded.begin(), expanded.end());
  const auto m = run_sph(scene_of("problems/plate_penetration/sph_coarse.prm", overrides));
  expect_stable(m, 1e-3, 0.05);
  EXPECT_GT(m.hot_expanded, 100u); // the regime of the name is reached (727 at the end)
}

TEST(Stability, GasExpandingIntoVacuum) {
  const auto m = run_sph(scene_of("problems/stability/gas_expansion.prm"));
  expect_stable(m, 1e-3, 0.5);
  // The front falls from 1 to 3.2e-3 (there h reaches its bound, 10 h0, and the density stops at
  // the particle's own kernel share; before that bound it fell to 2e-7); the bulk to 0.073 (median) by t = 3, after which every particle
  // has lost its neighbours and flies ballistically with the density it had (so a longer run
  // changes nothing: t = 30 gives the same energy to all digits).
  EXPECT_LT(m.rho_min, 0.01);
  EXPECT_LT(m.rho_median, 0.1);
  EXPECT_GT(m.rho_min, 0.0);
}

TEST(Stability, GasExpandingIntoVacuumWithAsph) {
  // The same square with the tensor kernel. H follows the velocity gradient (dG/dt = -G L), the
  // continuity density the neighbours' masses; once H is held at its largest axes (10 h0) in
  // every direction it can follow no further, and without a floor the corner particles'
  // continuity density fell on to 1.3e-162 while their neighbours left: the run stopped at
  // t = 1.69 on a non-finite energy, after 1149 steps. With the floor at the particle's own
  // kernel share m |det G| W(0), as for the scalar h, it completes: 188 steps, the front at
  // 3.2e-3 as with SPH, energy 2.5e-4.
  const auto m =
      run_sph(scene_of("problems/stability/gas_expansion.prm", {"Method=asph", "Variant=asph"}));
  expect_stable(m, 1e-3, 0.5);
  EXPECT_GT(m.rho_min, 1e-3);
  EXPECT_LT(m.rho_min, 0.01);
  EXPECT_LT(m.rho_median, 0.1);
}

TEST(Stability, AsphDebrisWhoseNeighboursRecedeFasterThanItsTensor) {
  // The coarse ASPH penetration (Tillotson cut-offs, 250 x 10 plate) to 3 us. The standard
  // continuity sum lowers a stretched particle's density at rho_j / rho_i times the rate at which
  // H (from the velocity gradient) follows: one debris particle's density fell from 586 to
  // 0.015 kg/m^3 in about 100 steps while its neighbours kept 900-2300 and its axes grew by 10 %,
  // and with the floor m |det G| W(0) held only at H's cap the run stopped at step 384, 2.36 us:
  // the density-rate step of particle 2906 fell below the floor. The floor on every particle
  // whose H evolves takes it through: 466 steps, energy 8.6e-6, smallest pair distance 0.29 dx.
  const auto m =
      run_sph(scene_of("problems/plate_penetration/asph_coarse.prm", {"Time/End time=3e-6"}));
  expect_stable(m, 1e-3, 0.05);
  EXPECT_NEAR(m.summary.end_time, 3e-6, 1e-12);
}

TEST(Stability, ElasticBodyBreathingForThousandsOfPeriods) {
  // period 2 L / c_L ~ 3.6 us: 8 ms is over 2000 periods. It starts at rest with e = 0, so the
  // energy is measured against the strain energy of its 1 % compression, K eps^2 / 2 x area.
  const auto m = run_sph(scene_of("problems/stability/elastic_breathing.prm"));
  EXPECT_EQ(m.summary.status, "completed");
  EXPECT_GT(m.summary.steps, 50000);
  const double strain_energy = 0.5 * 7771.5 * 3630.0 * 3630.0 * 0.01 * 0.01 * (0.01 * 0.01);
  std::printf("breathing: energy drift %.2e of the initial strain energy\n",
              std::abs(m.energy_end) / strain_energy);
  EXPECT_LT(std::abs(m.energy_end), 1e-2 * strain_energy);
  EXPECT_LT(m.summary.momentum_rel, 1e-12);
  EXPECT_GT(m.pair_floor, 0.5);
}

namespace {

/// Final height of the Taylor plate to 30 us at Courant number `cfl`, or a negative value if the
/// run does not complete or its energy error passes 1e-2.
double taylor_height(const std::string& variant, double cfl) {
  auto scene = scene_of("problems/taylor_plate/" + variant + ".prm",
                        {"Time/End time=3e-5", "Time/CFL=" + std::to_string(cfl)});
  scene.output_dir += "_cfl";
  try {
    const auto s = app::run_scene(scene);
    if (s.status != "completed" || !(s.energy_rel < 1e-2)) return -1;
    return s.observables[0].second;
  } catch (const app::RunError&) {
    return -1;
  }
}

/// The largest Courant number in [lo, hi] (bisection, `iterations` halvings) whose run completes,
/// keeps its energy within 1e-2 and its height within 1 % of the run at `reference` CFL.
double largest_stable_cfl(const std::string& variant, double reference, double lo, double hi,
                          int iterations) {
  const double h_ref = taylor_height(variant, reference);
  auto stable = [&](double cfl) {
    const double h = taylor_height(variant, cfl);
    return h > 0 && std::abs(h - h_ref) < 0.01 * h_ref;
  };
  if (stable(hi)) return hi;
  for (int k = 0; k < iterations; ++k) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

} // namespace

TEST(Stability, LargestStableCourantNumberOnTheTaylorPlate) {
  for (const auto& [variant, reference] :
       {std::pair{std::string("sph"), 0.3}, std::pair{std::string("asph"), 0.3},
        std::pair{std::string("fem"), 0.5}}) {
    const double cfl = largest_stable_cfl(variant, reference, reference, 1.0, 5);
    std::printf("Taylor plate %s: largest stable CFL %.3f (default %.2f)\n", variant.c_str(), cfl,
                reference);
    // the default keeps a margin of at least half again (measured: SPH 0.93, ASPH and FE at the
    // parameter's end, 1.0; bisection to 0.022)
    EXPECT_GT(cfl, 1.5 * reference) << variant;
  }
}

TEST(Stability, BarInTensionClumpsWithoutTheArtificialStress) {
  // a bar pulled apart from its middle at 2 x 200 m/s (elastic, ~3 GPa of tension): with
  // Monaghan's artificial stress (0.3) the particles keep their spacing; without it SPH's tensile
  // instability pairs them, and the run reports it (summary.json: min_pair_distance_over_spacing).
  // Measured: 0.96 with, 0.50 without; ASPH the same (0.96 / 0.49): the anisotropic kernel does
  // not cure the instability.
  auto reported = [](const io::RunSummary& s) {
    for (const auto& [k, v] : s.observables)
      if (k == "min_pair_distance_over_spacing") return v;
    ADD_FAILURE() << "no min_pair_distance_over_spacing in the summary";
    return 0.0;
  };
  for (const std::string method : {"sph", "asph"}) {
    const auto with = run_sph(scene_of("problems/stability/tension_bar.prm",
                                       {"Method=" + method, "Variant=" + method}));
    const auto without = run_sph(scene_of("problems/stability/tension_bar.prm",
                                          {"Method=" + method, "SPH/Artificial stress=0",
                                           "Variant=" + method + "_no_art"}));
    for (const auto* m : {&with, &without}) {
      EXPECT_EQ(m->summary.status, "completed");
      EXPECT_LT(m->summary.energy_rel, 1e-3);
      EXPECT_LT(m->summary.momentum_rel, 1e-12);
      EXPECT_NEAR(reported(m->summary), m->pair_floor, 1e-12); // the run reports what the test measures
    }
    EXPECT_GT(with.pair_floor, 0.8) << method;   // stable
    EXPECT_LT(without.pair_floor, 0.7) << method; // the instability, detected
  }
}
