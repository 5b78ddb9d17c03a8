/**
 * @file tests/test_regression.cc
 * @brief Regression against Table 1 of Liu, Liu & Lam (2006): reads summary.json of the run made
 *        by the CTest fixture (the real `impact` executable on problems/taylor_plate/sph.prm), and
 *        of the 3D Taylor bar: its mesh and its particles agree.
 */
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

nlohmann::json summary(const std::string& run) {
  const char* root = std::getenv("IMPACT_TEST_OUTPUT");
  const std::string path = std::string(root ? root : "test-output") + "/" + run + "/summary.json";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "no " << path << " (run the fixture first)";
  return nlohmann::json::parse(in);
}

} // namespace

/// A Taylor plate run reached 100 us (every step passed the non-finite guard) with its final shape
/// inside [2.00, 2.25] cm x [1.45, width_max] cm, exact mass and an energy error under energy_max.
static void expect_taylor_plate(const nlohmann::json& s, double width_max, double energy_max,
                                double mass_max = 0) {
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["run"]["end_time_s"].get<double>(), 1e-4, 1e-12);
  const double height = s["observables"]["final_height_m"];
  const double width = s["observables"]["final_width_m"];
  std::printf("final height %.4f cm, width %.4f cm\n", 100 * height, 100 * width);
  EXPECT_GE(height, 0.0200);
  EXPECT_LE(height, 0.0225);
  EXPECT_GE(width, 0.0145);
  EXPECT_LE(width, width_max);
  EXPECT_LE(s["conservation"]["mass_rel"].get<double>(), mass_max);
  EXPECT_LT(s["conservation"]["energy_rel"].get<double>(), energy_max);
}

/// A meshed plate's bottom node row (1/134 of the mass, at 200 m/s) stops at the wall
/// inelastically: the walls take at least its share of the kinetic energy, 7.46e-3 (measured on
/// the symmetry plane: 7.49e-3 FE, 7.47e-3 hybrid).
static void expect_wall_took_the_bottom_row(const nlohmann::json& s) {
  const double walls = s["conservation"]["walls_energy_rel"].get<double>();
  EXPECT_GT(walls, 1.0 / 134);
  EXPECT_LT(walls, 2e-2);
}

TEST(TaylorPlate, SphShapeWithinTheIssueBoundsAroundTable1) {
  // The issue's bounds, [2.00, 2.25] x [1.45, 2.00] cm, around Table 1's spread (heights
  // 2.09-2.18 cm, widths 1.52-1.93 cm): measured 2.075 x 1.927, 0.015 cm below Table 1's lowest
  // height. The bounds alone pass a yield stress a third too high (a reviewer's run: 2.196 x
  // 1.656); TaylorPlate.MethodsAgreeOnTheHeight holds the height to the mesh's. Energy: the rigid
  // ghost wall and the leapfrog, measured 3.8e-5.
  expect_taylor_plate(summary("taylor_plate_sph"), 0.0200, 1e-3);
}

TEST(TaylorPlate, AsphShapeWithinTheIssueBoundsAroundTable1) {
  // The issue's bounds, [2.00, 2.25] x [1.45, 1.85] cm; Table 1: ASPH 2.14 x 1.62, EPIC-2 2.11 x
  // 1.70, Libersky & Petschek 2.18 x 1.52; measured 2.113 x 1.773
  const auto s = summary("taylor_plate_asph");
  std::printf("impact-end void %.2f dx\n", s["observables"]["impact_end_void_over_spacing"].get<double>());
  expect_taylor_plate(s, 0.0185, 1e-3);
}

/// The summary counts every step by what set it; returns the index of the particle that set the
/// most steps (the first of the list, which runs from the most).
static int particle_that_set_most_steps(const nlohmann::json& s) {
  long sum = 0;
  for (const auto& [reason, n] : s["run"]["steps_by_limit"].items())
    sum += n.get<long>();
  EXPECT_EQ(sum, s["run"]["steps"].get<long>());
  const auto& most = s["run"]["step_set_most_by"];
  if (most.empty()) return -1;
  for (std::size_t k = 1; k < most.size(); ++k)
    EXPECT_GE(most[k - 1]["steps"].get<long>(), most[k]["steps"].get<long>());
  const std::string where = most[0]["where"];
  std::printf("step set most by %s (%ld steps)\n", where.c_str(), most[0]["steps"].get<long>());
  return where.rfind("particle ", 0) == 0 ? std::stoi(where.substr(9)) : -1;
}

TEST(TaylorPlate, SphStepIsSetInsideThePlate) {
  // SPH's h shrinks only with the density (h ~ rho^-1/2), not with the rows' gap: the particle
  // that sets the most steps is not in the first row (indices 0-19; traced: particles 235, 299)
  EXPECT_GE(particle_that_set_most_steps(summary("taylor_plate_sph")), 20);
}

TEST(TaylorPlate, AsphStepIsSetAtTheWall) {
  // ASPH's step follows H's smallest axis, the compressed gap between the rows at the foot: the
  // particle that sets the most steps is in the first row (traced: particles 0-19 set every step
  // after the first 2 us)
  const int most = particle_that_set_most_steps(summary("taylor_plate_asph"));
  EXPECT_GE(most, 0);
  EXPECT_LT(most, 20);
}

TEST(TaylorPlate, FemShapeWithinTheIssueBounds) {
  // the issue's bounds [2.00, 2.25] x [1.45, 1.85] cm (EPIC-2 2.11 x 1.70), with the wall a
  // symmetry plane as the particle rows' ghost rows make it: measured 2.074 x 1.779 cm (as an
  // anvil the plate lifts off and its edges flare to 1.905 cm; docs/fem.md). Energy, with what the
  // walls took on the books: measured 1.4e-5, asserted 3e-5 (3.6e-5 while the elements booked
  // the deviatoric power on the end-of-step volume, 2.9e-4 while they booked the bulk viscosity's
  // work once a step instead of as the trapezoid the forces do, docs/fem.md).
  const auto s = summary("taylor_plate_fem");
  EXPECT_EQ(s["run"]["elements"].get<int>(), 1340);
  expect_taylor_plate(s, 0.0185, 3e-5);
  expect_wall_took_the_bottom_row(s);
}

TEST(TaylorPlate, JohnsonCookPlateIsTheSameForParticlesAndElements) {
  // The three plates with Johnson-Cook iron (A 175 MPa, B 380 MPa, n 0.32, C 0.06, m 0.55) heated
  // by 0.9 of their plastic work (c_p 452 J/(kg K)): three discretisations of one material law,
  // whose heights must agree. Measured: SPH 2.060, ASPH 2.085, FE 2.062 cm. What each term of the
  // law moves (one run each, docs/fem.md): without the rate factor (C = 0) SPH 1.876, ASPH 1.905 and
  // FE 1.852 cm; without the heating (c_p = 0) 2.119, 2.124 and 2.112. ASPH stands 1-2 % above FE
  // on this lattice with either law (elastic-perfectly plastic: 2.113 against 2.074; at 134 x 40
  // particles 2.084 against FE's 2.071 on the finer mesh).
  const auto sph = summary("taylor_plate_sph_jc"), asph = summary("taylor_plate_asph_jc"),
             fem = summary("taylor_plate_fem_jc");
  for (const auto* s : {&sph, &asph, &fem}) {
    EXPECT_EQ((*s)["status"], "completed");
    EXPECT_LT((*s)["conservation"]["energy_rel"].get<double>(), 1e-4);
  }
  const double h_sph = sph["observables"]["final_height_m"],
               h_asph = asph["observables"]["final_height_m"],
               h_fem = fem["observables"]["final_height_m"];
  std::printf("Johnson-Cook plate heights: SPH %.4f, ASPH %.4f, FE %.4f cm\n", 100 * h_sph,
              100 * h_asph, 100 * h_fem);
  EXPECT_NEAR(h_sph, h_fem, 0.01 * h_fem);
  EXPECT_NEAR(h_asph, h_fem, 0.025 * h_fem);
}

TEST(TaylorPlate, MethodsAgreeOnTheHeight) {
  // Four discretisations of one plate, each scene with its own copy of the material: SPH, ASPH and
  // the hybrid against the FE mesh (the JC plate's test, for elastic-perfectly plastic iron).
  // Measured: FE 2.074, SPH 2.075, ASPH 2.113, hybrid 2.091 cm (ASPH 1-2 % above the mesh on this
  // lattice, as with Johnson-Cook). A yield stress a third too high in one scene raises its height
  // by 0.10-0.12 cm (5-6 %: a reviewer's runs at 0.8 GPa: SPH 2.196, ASPH 2.209, FE 2.178 cm).
  // The widths are not compared: SPH's gaps near the wall widen it to 1.93 cm against the mesh's
  // 1.78 (the README's void).
  const auto fem = summary("taylor_plate_fem");
  const double h_fem = fem["observables"]["final_height_m"];
  struct Case {
    const char* run;
    double tolerance;
  };
  for (const Case& c : {Case{"taylor_plate_sph", 0.01}, Case{"taylor_plate_asph", 0.025},
                        Case{"taylor_plate_hybrid", 0.015}}) {
    const double h = summary(c.run)["observables"]["final_height_m"];
    std::printf("%s height %.4f cm, FE %.4f cm\n", c.run, 100 * h, 100 * h_fem);
    EXPECT_NEAR(h, h_fem, c.tolerance * h_fem) << c.run;
  }
}

TEST(TaylorPlate, HybridShapeWithinTheIssueBounds) {
  // the FE plate converting into ASPH particles near the impact face: the issue's bounds
  // [2.00, 2.25] x [1.45, 1.85] cm (EPIC-2 2.11 x 1.70); measured 2.091 x 1.728 cm. Energy, the
  // walls' share on the books: measured 1.7e-5, asserted 1e-4 (docs/hybrid.md: 3.1e-5 with the FE's
  // deviatoric power on the end-of-step volume, 1.3e-4 before the FE's bulk viscosity was
  // booked as a trapezoid, 8.0e-5 before the wall nodes' prediction, 6.8e-4
  // with the mesh nodes' G in the particles' G field); mass to the round-off of the conversions.
  const auto s = summary("taylor_plate_hybrid");
  expect_taylor_plate(s, 0.0185, 1e-4, 1e-12);
  expect_wall_took_the_bottom_row(s);
  const auto& k = s["coupling"];
  // the particles' side of the books (their energy change less what the interface gave the mesh
  // and what the conversions gave them): measured -8.1e-6 of the initial energy. With the wall
  // nodes shown to the particles moving into the symmetry plane at dt/2 a (the prediction the
  // next step's walls take back) it was -2.2e-4, and first order in the step (docs/hybrid.md).
  EXPECT_LT(std::abs(k["energy_error_particles_rel"].get<double>()), 5e-5);
  const long conversions = k["conversions"];
  std::printf("%ld conversions, %ld elements left, %zu particles\n", conversions,
              k["elements_alive"].get<long>(), s["run"]["particles"].get<std::size_t>());
  EXPECT_GT(conversions, 0);
  EXPECT_LT(conversions, 1340); // the upper plate stays a mesh
  EXPECT_EQ(s["run"]["particles"].get<long>(), 4 * conversions);
  EXPECT_EQ(k["elements_alive"].get<long>() + conversions, 1340);
  // the element updates a step: between the elements left at the end and the whole mesh
  const double per_step = s["run"]["element_updates_per_s"].get<double>() *
                          s["run"]["wall_s"].get<double>() / s["run"]["steps"].get<double>();
  EXPECT_GE(per_step, k["elements_alive"].get<double>() * (1 - 1e-12));
  EXPECT_LE(per_step, 1340 * (1 + 1e-12));
  // every conversion moved mass, momentum and energy exactly (relative 1e-12)
  EXPECT_LT(k["conversion_mass_rel"].get<double>(), 1e-12);
  EXPECT_LT(k["conversion_momentum_rel"].get<double>(), 1e-12);
  EXPECT_LT(k["conversion_energy_rel"].get<double>(), 1e-12);
}

/// A penetration run reached 20 us with the crater and the debris cloud inside Table 3's ranges,
/// the projectile through and slowed, momentum to round-off and energy within 1e-3.
static void expect_penetration(const nlohmann::json& s) {
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["run"]["end_time_s"].get<double>(), 2e-5, 1e-12);
  const auto& o = s["observables"];
  const double crater = o["crater_diameter_m"], ratio = o["debris_length_over_width"];
  std::printf("crater %.3f cm, debris L/W %.3f, residual velocity %.0f m/s\n", 100 * crater, ratio,
              o["projectile_residual_velocity_m_per_s"].get<double>());
  // Table 3: experiment 2.75 (with lip) - 3.45 cm (without), SPH 3.35-3.5, ASPH 3.15; L/W 1.11-1.39
  EXPECT_GE(crater, 0.026);
  EXPECT_LE(crater, 0.037);
  EXPECT_GE(ratio, 1.1);
  EXPECT_LE(ratio, 1.6);
  // the projectile went through and slowed down, by as much as the three methods agree on: no
  // published figure, measured SPH 3723, ASPH 3758, hybrid 3729 m/s, asserted within 5 % of 3740
  // (a regression bound; at 6 km/s the strength hardly enters it: a yield stress three times the
  // aluminium's gave 3704 m/s)
  EXPECT_NEAR(o["projectile_residual_velocity_m_per_s"].get<double>(), 3740.0, 0.05 * 3740.0);
  // no walls: momentum to round-off; energy: SPH measured 9.8e-5, ASPH 7.9e-5, hybrid 5.6e-5;
  // bound 1e-3
  EXPECT_LT(s["conservation"]["momentum_rel"].get<double>(), 1e-12);
  EXPECT_LT(s["conservation"]["energy_rel"].get<double>(), 1e-3);
}

TEST(PlatePenetration, SphCraterAndDebrisWithinTable3) {
  expect_penetration(summary("plate_penetration_sph"));
}

TEST(PlatePenetration, AsphCraterAndDebrisWithinTable3) {
  // the paper's lattice (the coarse one's crater, 4.35 cm, is not yet settled: README); measured
  // 3.67 cm, L/W 1.33, energy 7.9e-5
  expect_penetration(summary("plate_penetration_asph"));
}

TEST(PlatePenetration, HybridCraterAndDebrisWithinTable3) {
  // the plate a mesh converting into SPH particles around the crater, the projectile particles
  const auto s = summary("plate_penetration_hybrid");
  expect_penetration(s);
  const auto& k = s["coupling"];
  std::printf("%ld conversions, %ld elements left\n", k["conversions"].get<long>(),
              k["elements_alive"].get<long>());
  EXPECT_GT(k["conversions"].get<long>(), 0);
  EXPECT_GT(k["elements_alive"].get<long>(), 0); // the plate away from the crater stays a mesh
  EXPECT_LT(k["conversion_mass_rel"].get<double>(), 1e-12);
  EXPECT_LT(k["conversion_momentum_rel"].get<double>(), 1e-12);
  EXPECT_LT(k["conversion_energy_rel"].get<double>(), 1e-12);
  // the elements convert before the shock crushes them: measured 5.6e-5 (1.8e-4 when they
  // convert at 0.6 of their initial step instead of 0.8: docs/hybrid.md, the conversion sweep)
  EXPECT_LT(s["conservation"]["energy_rel"].get<double>(), 2e-4);
}

TEST(TaylorBar3d, ParticlesAndMeshAgree) {
  // The 3D Taylor bar (a cylinder 0.76 cm across, 2.546 cm long, at 200 m/s) as 800 hexahedra and
  // as 2720 particles (SPH and ASPH, 10 across: half the FE section's resolution): three
  // discretisations of one bar, whose final heights must agree as the Taylor plates' do (2.5 %,
  // the Johnson-Cook plates' bound for ASPH), and whose foot diameters agree within one particle
  // spacing (what the particles' extent, centre plus half a spacing, can resolve). Measured: FE
  // 2.068 cm; SPH 2.107, ASPH 2.088 cm.
  const auto fem = summary("taylor_bar_3d_fem");
  const auto sph = summary("taylor_bar_3d_sph_coarse"), asph = summary("taylor_bar_3d_asph_coarse");
  const double dx = 0.00076;
  EXPECT_EQ(fem["status"], "completed");
  const double h_fem = fem["observables"]["final_height_m"];
  const double d_fem = fem["observables"]["final_diameter_m"];
  for (const auto* s : {&sph, &asph}) {
    EXPECT_EQ((*s)["status"], "completed");
    EXPECT_NEAR((*s)["run"]["end_time_s"].get<double>(), 1e-4, 1e-12);
    EXPECT_EQ((*s)["run"]["particles"].get<int>(), 2720);
    EXPECT_EQ((*s)["conservation"]["mass_rel"].get<double>(), 0.0);
    EXPECT_LT((*s)["conservation"]["energy_rel"].get<double>(), 1e-4);
    const double h = (*s)["observables"]["final_height_m"],
                 d = (*s)["observables"]["final_diameter_m"];
    std::printf("%s: height %.4f cm (FE %.4f), foot diameter %.4f cm (FE %.4f)\n",
                (*s)["method"].get<std::string>().c_str(), 100 * h, 100 * h_fem, 100 * d,
                100 * d_fem);
    EXPECT_NEAR(h, h_fem, 0.025 * h_fem);
    EXPECT_NEAR(d, d_fem, dx);
  }
}

TEST(TaylorBar3d, HybridFootFollowsTheMesh) {
  // The 3D hybrid bar at 30 us (192 of its 800 elements converted into 8 ASPH particles each,
  // the interface the live elements' sub-cells) against the FE bar at 30 us: the same height to
  // 1 %, the foot diameter within one spacing of the coarse particle bar (0.076 cm). Measured:
  // 2.109 x 1.302 against 2.109 x 1.333 cm; with the nodes as interface points the foot came out
  // 1.118 cm, 16 % narrow (docs/hybrid.md), which this bound refuses.
  const auto fem = summary("taylor_bar_3d_fem_30us"), hyb = summary("taylor_bar_3d_hybrid_30us");
  for (const auto* s : {&fem, &hyb}) {
    EXPECT_EQ((*s)["status"], "completed");
    EXPECT_NEAR((*s)["run"]["end_time_s"].get<double>(), 3e-5, 1e-12);
  }
  const auto& k = hyb["coupling"];
  EXPECT_GT(k["conversions"].get<long>(), 0);
  EXPECT_LT(k["conversion_mass_rel"].get<double>(), 1e-12);
  EXPECT_LT(k["conversion_momentum_rel"].get<double>(), 1e-12);
  EXPECT_LT(k["conversion_energy_rel"].get<double>(), 1e-12);
  EXPECT_LT(hyb["conservation"]["energy_rel"].get<double>(), 1e-4);
  const double h = hyb["observables"]["final_height_m"],
               h_fem = fem["observables"]["final_height_m"];
  const double d = hyb["observables"]["final_diameter_m"],
               d_fem = fem["observables"]["final_diameter_m"];
  std::printf(
      "hybrid: height %.4f cm (FE %.4f), foot diameter %.4f cm (FE %.4f), %ld conversions\n",
      100 * h, 100 * h_fem, 100 * d, 100 * d_fem, k["conversions"].get<long>());
  EXPECT_NEAR(h, h_fem, 0.01 * h_fem);
  EXPECT_NEAR(d, d_fem, 0.00076);
}
