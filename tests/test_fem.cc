/**
 * @file tests/test_fem.cc
 * @brief The explicit FE solid: patch test, objectivity, elastic bar wave (arrival and energy),
 *        the elastic–plastic copper piston (precursor speed and HEL), Johnson–Cook with adiabatic
 *        heating against its own curve, the elements' energy books against the nodal work.
 */
#include "fem/solid.h"
#include "materials/eos.h"
#include "materials/strength.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

namespace {

using materials::Mat3;

materials::Material elastic(double rho0, double c0, double G, double yield = 1e30) {
  materials::Material m;
  m.name = "test";
  m.density = rho0;
  m.eos = std::make_shared<materials::LinearEos>(rho0, c0);
  m.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(G, yield);
  return m;
}

/// A strip [0, length] x [0, height] of nx x ny elements, all of part 0 moving at `velocity`.
template <int dim>
void strip(fem::Solid<dim>& solid, double length, double height, unsigned nx, unsigned ny,
           const fem::Vec<dim>& velocity) {
  if constexpr (dim == 2)
    dealii::GridGenerator::subdivided_hyper_rectangle(
        solid.triangulation(), {nx, ny}, dealii::Point<2>(0, 0), dealii::Point<2>(length, height));
  solid.setup({{0, velocity, 0.0}});
}

} // namespace

TEST(FemSolid, PatchTestUniformStrainRateGivesUniformStress) {
  // a distorted 4 x 4 mesh driven by v = L x: every Gauss point gets the same stress, every element
  // the same pressure, and the interior nodes feel no net force
  fem::Solid<2> solid({elastic(7850, 4000, 80e9)}, {}, {});
  auto& tria = solid.triangulation();
  dealii::GridGenerator::subdivided_hyper_rectangle(tria, {4, 4}, dealii::Point<2>(0, 0),
                                                    dealii::Point<2>(1, 1));
  dealii::GridTools::distort_random(0.25, tria, /*keep_boundary=*/true, /*seed=*/7);
  solid.setup({{0, fem::Vec<2>::Zero(), 0.0}});
  solid.initialise();
  Eigen::Matrix2d L;
  L << 1e-3, 4e-4, -2e-4, -5e-4;
  std::vector<fem::Vec<2>> v(solid.n_nodes());
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = L * solid.positions()[k];
  solid.move_nodes(v, 1e-3);
  const Mat3 s0 = solid.qp_history(0, 0).s;
  ASSERT_GT(s0.norm(), 1e5);
  for (std::size_t c = 0; c < solid.n_cells(); ++c) {
    // (round-off of the volume, at the scale of the bulk modulus rho0 c0^2)
    EXPECT_NEAR(solid.pressure(c), solid.pressure(0), 1e-12 * 7850 * 4000 * 4000);
    for (int q = 0; q < 4; ++q)
      EXPECT_LT((solid.qp_history(c, q).s - s0).norm(), 1e-9 * s0.norm()) << c << " " << q;
  }
  // interior nodes: |a| m against the boundary nodes' forces
  double interior = 0, boundary = 0;
  for (std::size_t k = 0; k < solid.n_nodes(); ++k) {
    const auto& x = solid.positions()[k];
    const fem::Vec<2> x0 = (Eigen::Matrix2d::Identity() + 1e-3 * L).inverse() * x;
    const bool on_boundary = std::min({x0[0], x0[1], 1 - x0[0], 1 - x0[1]}) < 1e-9;
    const double f = solid.accelerations()[k].norm() * solid.nodal_masses()[k];
    (on_boundary ? boundary : interior) = std::max(on_boundary ? boundary : interior, f);
  }
  EXPECT_GT(boundary, 0);
  EXPECT_LT(interior, 1e-8 * boundary);
}

TEST(FemSolid, AnUndistortedElementKeepsAJacobianRatioOfOneAsItExpands) {
  // a 2 x 2 mesh of rectangles in uniform expansion v = a x, one step with dt a = 0.02: every
  // element stays a rectangle, so its Jacobian ratio (smallest over largest Gauss-point
  // determinant of the end-of-step mesh) is 1 (it mixed in the mid-step mesh's, 1 - dt a / 2 less)
  fem::Solid<2> solid({elastic(7850, 4000, 80e9)}, {}, {});
  strip<2>(solid, 2e-3, 1e-3, 2, 2, fem::Vec<2>::Zero());
  solid.initialise();
  std::vector<fem::Vec<2>> v(solid.n_nodes());
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = 100.0 * solid.positions()[k];
  solid.move_nodes(v, 2e-4);
  for (std::size_t c = 0; c < solid.n_cells(); ++c)
    EXPECT_NEAR(solid.jacobian_ratio(c), 1.0, 1e-12) << "element " << c;
}

TEST(FemSolid, RigidRotationOfAPrestressedElementKeepsItsStressInvariants) {
  fem::Solid<2> solid({elastic(7850, 4000, 80e9)}, {}, {});
  dealii::GridGenerator::hyper_rectangle(solid.triangulation(), dealii::Point<2>(-0.5, -0.5),
                                         dealii::Point<2>(0.5, 0.5));
  solid.setup({{0, fem::Vec<2>::Zero(), 0.0}});
  Mat3 s0;
  s0 << 2e8, 1e8, 0, 1e8, -0.5e8, 0, 0, 0, -1.5e8;
  for (int q = 0; q < 4; ++q)
    solid.qp_history(0, q).s = s0;
  solid.initialise();
  const double p0 = solid.pressure(0);
  // a quarter turn in 400 steps, each step the exact rotation increment of the nodes
  const int steps = 400;
  const double dtheta = 0.5 * M_PI / steps, dt = 1e-6;
  const Eigen::Rotation2Dd R(dtheta);
  for (int n = 0; n < steps; ++n) {
    std::vector<fem::Vec<2>> v(solid.n_nodes());
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = (R * solid.positions()[k] - solid.positions()[k]) / dt;
    solid.move_nodes(v, dt);
  }
  Mat3 Q = Mat3::Identity();
  Q.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(0.5 * M_PI).toRotationMatrix();
  const Mat3 expected = Q * s0 * Q.transpose();
  for (int q = 0; q < 4; ++q) {
    const Mat3& s = solid.qp_history(0, q).s;
    EXPECT_NEAR(materials::von_mises(s), materials::von_mises(s0), 1e-9 * materials::von_mises(s0));
    EXPECT_NEAR(s.determinant(), s0.determinant(), 1e-9 * std::abs(s0.determinant()));
    EXPECT_LT((s - expected).norm(), 1e-9 * s0.norm());
  }
  EXPECT_NEAR(solid.pressure(0), p0, 1e-12 * 7850 * 4000 * 4000); // volume kept to round-off
}

namespace {

/// A strip under uniaxial strain along x: frictionless walls at y = 0 and y = height, a rigid
/// wall at x = 0, the strip [0, length] moving at -v0 into it (a piston at v0, seen from the
/// piston).
struct UniaxialBar {
  fem::Solid<2> solid;
  std::vector<double> x0; ///< each element's initial centroid x (the Lagrangian coordinate)
  double length;

  UniaxialBar(materials::Material m, double length_, unsigned n, double v0,
              fem::FemOptions opt = {})
      : solid({std::move(m)}, opt,
              {{fem::Vec<2>(0, 0), fem::Vec<2>(1, 0)},
               {fem::Vec<2>(0, 0), fem::Vec<2>(0, 1)},
               {fem::Vec<2>(0, length_ / n), fem::Vec<2>(0, -1)}}),
        length(length_) {
    strip<2>(solid, length, length / n, n, 1, fem::Vec<2>(-v0, 0));
    for (std::size_t c = 0; c < solid.n_cells(); ++c) {
      double x = 0;
      for (int node : solid.cell_nodes(c))
        x += solid.positions()[node][0] / 4;
      x0.push_back(x);
    }
    solid.initialise();
  }

  void run_to(double& t, double t_end) {
    while (t < t_end) {
      const double dt = std::min(solid.stable_time_step().dt, t_end - t);
      solid.advance(dt);
      t += dt;
    }
  }

  /// sigma_xx of element c (tension positive)
  double sigma_xx(std::size_t c) const {
    return solid.mean_deviatoric_stress(c)(0, 0) - solid.pressure(c);
  }

  /// The largest Lagrangian coordinate where the compression exceeds `level`.
  double front(double level) const {
    double x = 0;
    for (std::size_t c = 0; c < solid.n_cells(); ++c)
      if (-sigma_xx(c) > level) x = std::max(x, x0[c]);
    return x;
  }
};

} // namespace

TEST(FemSolid, ElasticWaveInABarArrivesAtLOverCL) {
  const double rho0 = 8930, c0 = 3940, G = 45e9, v0 = 1.0, L = 0.1;
  const double c_l = std::sqrt((rho0 * c0 * c0 + 4.0 * G / 3.0) / rho0);
  fem::FemOptions no_viscosity;
  no_viscosity.q_linear = no_viscosity.q_quadratic = 0;
  UniaxialBar bar(elastic(rho0, c0, G), L, 400, v0, no_viscosity);
  // the free end's node: its velocity turns from -v0 to +v0 when the compression wave reflects
  // there
  std::size_t end = 0;
  for (std::size_t k = 0; k < bar.solid.n_nodes(); ++k)
    if (bar.solid.positions()[k][0] > bar.solid.positions()[end][0]) end = k;
  const double e0 = bar.solid.totals().total();
  double t = 0, arrival = 0, worst = 0;
  const double t_a = L / c_l;
  while (t < 1.5 * t_a) {
    const double dt = bar.solid.stable_time_step().dt;
    bar.solid.advance(dt);
    t += dt;
    if (arrival == 0 && bar.solid.velocities()[end][0] > 0) arrival = t;
    worst = std::max(worst, std::abs(bar.solid.totals().total() - e0) / e0);
  }
  double row_mass = 0; // the nodes that start on the wall at x = 0
  for (std::size_t k = 0; k < bar.solid.n_nodes(); ++k)
    if (bar.solid.positions()[k][0] < 1e-3 * L) row_mass += bar.solid.nodal_masses()[k];
  const double walls = bar.solid.totals().walls, row = 0.5 * row_mass * v0 * v0;
  std::printf("elastic bar: arrival %.4g us, L/c_L %.4g us, energy error %.2e, walls took %.3e J "
              "(the first row's kinetic energy %.3e J)\n",
              arrival * 1e6, t_a * 1e6, worst, walls, row);
  EXPECT_NEAR(arrival, t_a, 0.02 * t_a);
  // No viscosity. The rigid walls take energy (the first node row's inelastic stop, and the
  // contact's ringing thereafter: 4.2e-3 of the total with 400 elements); with what they took on
  // the books (Solid::totals), the leapfrog's energy is kept to 1.5e-5 with 200, 400 and 800
  // elements (a node resting on a side wall takes nothing; booked as 1/2 m |q|^2 - 1/2 m |p|^2
  // of the half-step velocity, the error is 1.5e2).
  EXPECT_LT(worst, 5e-5);
  EXPECT_GT(walls, row);
}

/// One free iron element (vertices in deal.II's lexicographic order), rung by a small deviatoric
/// stress at each Gauss point and run 400 steps at `cfl` with no bulk viscosity: its peak kinetic
/// energy over the strain energy it started with (infinite if it inverted).
template <int dim>
double ring_element(const std::vector<dealii::Point<dim>>& vertices, double cfl) {
  fem::FemOptions opt;
  opt.cfl = cfl;
  opt.q_linear = opt.q_quadratic = 0;
  const double G = 80e9;
  fem::Solid<dim> solid({elastic(7850, 3630, G)}, opt, {});
  std::vector<dealii::CellData<dim>> cells(1);
  for (unsigned v = 0; v < vertices.size(); ++v)
    cells[0].vertices[v] = v;
  solid.triangulation().create_triangulation(vertices, cells, dealii::SubCellData());
  solid.setup({{0, fem::Vec<dim>::Zero(), 0.0}});
  double strain_energy = 0;
  for (int q = 0; q < fem::Solid<dim>::qpoints_per_cell; ++q) {
    Mat3 s = Mat3::Zero();
    s(0, 0) = 1e6 * (q + 1);
    s(1, 1) = -0.5e6 * (3 - q);
    s(2, 2) = -s(0, 0) - s(1, 1);
    s(0, 1) = s(1, 0) = 0.7e6 * (q % 2 ? 1 : -1);
    solid.qp_history(0, q).s = s;
    strain_energy += s.squaredNorm() / (4 * G) * solid.gauss_points(0)[q].mass / 7850;
  }
  solid.initialise();
  double peak = 0;
  try {
    for (int n = 0; n < 400; ++n) {
      solid.advance(solid.stable_time_step().dt);
      peak = std::max(peak, solid.totals().kinetic);
    }
  } catch (const fem::ElementError&) {
    return std::numeric_limits<double>::infinity();
  }
  EXPECT_GT(peak, 1e-3 * strain_energy); // it did ring
  return peak / strain_energy;
}

TEST(FemSolid, StableStepHoldsOnAnElementWithUnequalNodalMasses) {
  // A thin skewed quad (in mm) from a random search (bench/element_step.py) with iron's moduli:
  // its initial shape gives its nodes unequal lumped masses (the lightest 0.68 of the mean), and
  // without the mass factor its highest mode has omega dt / 2 = 1.06 at CFL 1,
  // which the leapfrog amplifies about twofold a step. With the step's factor sqrt(smallest /
  // mean share) omega dt / 2 is 0.88 (0.93 from the stiffness length, the larger, taken). At
  // CFL 1 its kinetic energy must stay below the strain energy it started with. (Without the
  // factor and the stiffness length: its kinetic energy reaches 6e9 times that before it inverts.)
  const double peak = ring_element<2>({{0.0, 0.0},
                                       {0.8216e-3, -0.0546e-3},
                                       {0.6645e-3, 0.0958e-3},
                                       {1.4666e-3, 0.2025e-3}},
                                      1.0);
  std::printf("element with unequal masses at CFL 1: peak kinetic / initial strain energy %.3e\n",
              peak);
  EXPECT_LT(peak, 1.0);
}

TEST(FemSolid, StepComesCloseToItsBoundOnFlattenedElements) {
  // A 1 x 0.2 mm rectangle and a 1 x 1 x 0.2 mm box of iron: the stiffness length gives them
  // 0.908 and 0.817 of the exact 2 / omega_max at CFL 1 (bench/element_step.py), where
  // V / (sqrt(dim) x largest face) gives 0.708 and 0.579. So each is stable at CFL 1, and unstable
  // at CFL 1.2 (2D, 1.09 of the bound) and 1.35 (3D, 1.10): there the face length alone would
  // still be stable (0.85, 0.78 of the bound).
  const std::vector<dealii::Point<2>> rect = {{0, 0}, {1e-3, 0}, {0, 0.2e-3}, {1e-3, 0.2e-3}};
  std::vector<dealii::Point<3>> box;
  for (int v = 0; v < 8; ++v)
    box.emplace_back(v & 1 ? 1e-3 : 0.0, v & 2 ? 1e-3 : 0.0, v & 4 ? 0.2e-3 : 0.0);
  const double r2 = ring_element<2>(rect, 1.0), r2_over = ring_element<2>(rect, 1.2);
  const double r3 = ring_element<3>(box, 1.0), r3_over = ring_element<3>(box, 1.35);
  std::printf("flattened elements, peak kinetic / initial strain energy: quad %.3e at CFL 1, "
              "%.3e at 1.2; hexahedron %.3e at CFL 1, %.3e at 1.35\n",
              r2, r2_over, r3, r3_over);
  EXPECT_LT(r2, 1.0);
  EXPECT_LT(r3, 1.0);
  EXPECT_GT(r2_over, 1e6);
  EXPECT_GT(r3_over, 1e6);
}

TEST(FemSolid, TheNonFiniteGuardNamesTheFirstBadElement) {
  UniaxialBar bar(elastic(8930, 3940, 45e9), 0.1, 40, 1.0);
  bar.solid.advance(bar.solid.stable_time_step().dt);
  EXPECT_NO_THROW(bar.solid.check_finite());
  const auto good = bar.solid.snapshot();
  auto first_bad = [&](auto spoil) {
    auto s = good;
    spoil(s);
    bar.solid.restore(s);
    try {
      bar.solid.check_finite();
    } catch (const fem::ElementError& e) {
      EXPECT_NE(std::string(e.what()).find("element " + std::to_string(e.element())),
                std::string::npos);
      return e.element();
    }
    return -1L;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(first_bad([&](auto& s) { s.e[17] = nan; }), 17);
  EXPECT_EQ(first_bad([&](auto& s) { s.rho[5] = -1; }), 5);
  EXPECT_EQ(first_bad([&](auto& s) { s.qp_s[4 * 30 + 2](1, 1) = nan; }), 30);
  // a node belongs to two elements of the strip: the lower one is named, before a later element
  const int node = bar.solid.cell_nodes(12)[1];
  long lowest = 40;
  for (std::size_t c = 0; c < bar.solid.n_cells(); ++c)
    for (int k : bar.solid.cell_nodes(c))
      if (k == node) lowest = std::min(lowest, long(c));
  EXPECT_EQ(first_bad([&](auto& s) {
              s.v[std::size_t(node)][1] = std::numeric_limits<double>::infinity();
              s.e[20] = nan;
            }),
            lowest);
  bar.solid.restore(good);
  EXPECT_NO_THROW(bar.solid.check_finite());
}

TEST(FemSolid, AnElementRemovedRightAfterARestartTakesItsRestoredForcesOffItsNodes) {
  // A copper bar 10 us into its impact (the wave half-way up), checkpointed, and restored into a
  // fresh solid whose own forces are those of its unstressed start: with the element forces the
  // snapshot carries, and without them (an older checkpoint's: rebuilt from the state). Removing
  // an element behind the wave front at once must leave the nodes the same accelerations as in
  // the run that went on (before, the restored solid took its start's zero forces off the nodes,
  // and its accelerations there kept the removed element's pull).
  const auto copper = elastic(8930, 3940, 45e9);
  UniaxialBar run(copper, 0.1, 40, 100.0);
  double t = 0;
  run.run_to(t, 10e-6);
  const auto snap = run.solid.snapshot();
  ASSERT_EQ(snap.cell_force.size(), 4 * run.solid.n_cells());
  auto older = snap;
  older.cell_force.clear();
  UniaxialBar restarted(copper, 0.1, 40, 100.0), rebuilt(copper, 0.1, 40, 100.0);
  restarted.solid.restore(snap);
  rebuilt.solid.restore(older);
  const std::size_t c = 5; // x = 0.0125 m: stressed (the front is near x = 0.04 m)
  ASSERT_GT(std::abs(run.sigma_xx(c)), 1e8);
  for (auto* s : {&run.solid, &restarted.solid, &rebuilt.solid})
    s->remove_element(c);
  double scale = 0;
  for (const auto& a : run.solid.accelerations())
    scale = std::max(scale, a.norm());
  ASSERT_GT(scale, 0);
  for (std::size_t k = 0; k < run.solid.n_nodes(); ++k) {
    EXPECT_EQ(restarted.solid.accelerations()[k], run.solid.accelerations()[k]) << "node " << k;
    EXPECT_LT((rebuilt.solid.accelerations()[k] - run.solid.accelerations()[k]).norm(),
              1e-12 * scale)
        << "node " << k;
  }
}

TEST(FemSolid, CopperPistonElasticPrecursorAndHel) {
  // REFERENCES: Cu, Mie-Gruneisen (8930, 3940, s 1.49, Gamma0 2), G 45 GPa, Y0 90 MPa, piston 20
  // m/s: precursor c_L = 4716 m/s, HEL = (K + 4G/3) / (2G) Y0 = 198.6 MPa
  materials::Material cu;
  cu.name = "copper";
  cu.density = 8930;
  cu.eos = std::make_shared<materials::MieGruneisen>(8930, 3940, 1.49, 2.0);
  cu.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(45e9, 90e6);
  UniaxialBar bar(cu, 0.1, 1000, 20.0);
  double t = 0;
  bar.run_to(t, 10e-6);
  const double hel_expected = 198.6e6;
  const double x1 = bar.front(0.5 * hel_expected), t1 = t;
  bar.run_to(t, 15e-6);
  const double x2 = bar.front(0.5 * hel_expected);
  const double speed = (x2 - x1) / (t - t1);
  // the plateau between the plastic wave (~ 3970 m/s) and the precursor
  std::vector<double> plateau;
  for (std::size_t c = 0; c < bar.solid.n_cells(); ++c)
    if (bar.x0[c] > 0.87 * x2 && bar.x0[c] < 0.97 * x2) plateau.push_back(-bar.sigma_xx(c));
  ASSERT_GT(plateau.size(), 10u);
  std::nth_element(plateau.begin(), plateau.begin() + long(plateau.size() / 2), plateau.end());
  const double hel = plateau[plateau.size() / 2];
  std::printf(
      "copper piston: precursor %.1f m/s (4716), HEL %.2f MPa (198.6), %zu plateau elements\n",
      speed, hel * 1e-6, plateau.size());
  EXPECT_NEAR(speed, 4716, 0.03 * 4716);
  EXPECT_NEAR(hel, hel_expected, 0.03 * hel_expected);
}

TEST(FemSolid, JohnsonCookFlowStressFollowsItsAdiabaticCurveInPureShear) {
  // One element of Armco iron (Johnson & Cook 1983, as REFERENCES.md quotes it) driven in
  // plane-strain pure shear, x stretched and y shortened by the same factor each step: D = diag(b,
  // -b, 0) with no volume change, so the pressure stays at zero and the loading is proportional. On
  // the yield surface the von Mises stress is sigma = 3 G (eps_eq - eps_p) = Y(eps_p, rate, T),
  // with T = T0 + chi / (rho c_p) int Y d eps_p (all of the heat stays: adiabatic). That curve is
  // integrated here on its own, 4x finer, and the element must follow it: hardening, the rate
  // factor and the thermal softening of the plastic work each move it by 10 % or more.
  materials::JohnsonCook::Parameters jc{80e9, 175e6, 380e6, 0.32, 0.06, 0.55, 273.0, 1811.0, 1.0};
  materials::Material iron;
  iron.name = "armco_iron_jc";
  iron.density = 7890;
  iron.eos = std::make_shared<materials::LinearEos>(7890, 4600);
  iron.strength = std::make_shared<materials::JohnsonCook>(jc);
  iron.specific_heat = 452;
  iron.taylor_quinney = 0.9;
  iron.initial_temperature = 294;
  fem::Solid<2> solid({iron}, {}, {});
  dealii::GridGenerator::hyper_rectangle(solid.triangulation(), dealii::Point<2>(0, 0),
                                         dealii::Point<2>(0.01, 0.01));
  solid.setup({{0, fem::Vec<2>::Zero(), 0.0}});
  solid.initialise();

  const double a = 5e3, dt = 5e-8; // 1/s, s: a strain of 2.5e-4 a step
  const int steps = 2400;          // to eps_eq = 0.69
  // x -> (1 + a dt) x, y -> y / (1 + a dt); L on the mid-step mesh is then diag(b, -b)
  const double b = a / (1 + 0.5 * a * dt), rate = 2 * b / std::sqrt(3.0), G = jc.shear_modulus;
  const double heat = iron.taylor_quinney / (iron.density * iron.specific_heat);
  const materials::JohnsonCook model(jc);

  // the curve: at each eps_eq, eps_p and T from 3 G (eps_eq - eps_p) = Y(eps_p, rate, T(eps_p)),
  // T by the trapezoid in eps_p, by bisection in eps_p
  double eps_p = 0, T = iron.initial_temperature, y = model.yield_stress({0, rate, T});
  auto curve_to = [&](double eps_eq) {
    const double eps0 = eps_p, T0 = T, y0 = y;
    auto residual = [&](double e, double& T_e, double& y_e) {
      // (the trapezoid's T is implicit in Y: a few fixed-point passes settle it to round-off)
      T_e = T0, y_e = y0;
      for (int k = 0; k < 4; ++k) {
        T_e = T0 + heat * 0.5 * (y0 + y_e) * (e - eps0);
        y_e = model.yield_stress({e, rate, T_e});
      }
      return 3 * G * (eps_eq - e) - y_e;
    };
    double T_e, y_e;
    if (residual(eps0, T_e, y_e) <= 0) return; // elastic
    double lo = eps0, hi = eps_eq;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (residual(mid, T_e, y_e) > 0 ? lo : hi) = mid;
    }
    eps_p = lo;
    residual(lo, T, y);
  };
  auto mises = [](const Mat3& s) { return std::sqrt(1.5 * (s.cwiseProduct(s)).sum()); };
  const int fine = 4;
  for (int n = 1; n <= steps; ++n) {
    std::vector<fem::Vec<2>> v(solid.n_nodes());
    for (std::size_t k = 0; k < v.size(); ++k) {
      const auto& x = solid.positions()[k];
      v[k] = fem::Vec<2>(a * x[0], -a / (1 + a * dt) * x[1]);
    }
    solid.move_nodes(v, dt);
    for (int f = 1; f <= fine; ++f)
      curve_to(rate * dt * (n - 1 + double(f) / fine));
    if (n % 600 == 0) {
      const auto& h = solid.qp_history(0, 0);
      const double sigma = mises(h.s);
      std::printf("JC pure shear, eps_eq %.3f: sigma %.2f MPa (curve %.2f), eps_p %.4f (%.4f), "
                  "T %.2f K (%.2f), p %.2e Pa\n",
                  rate * dt * n, sigma * 1e-6, y * 1e-6, h.eps_p, eps_p, h.T, T, solid.pressure(0));
      EXPECT_NEAR(sigma, y, 2e-3 * y) << "step " << n;
      EXPECT_NEAR(h.eps_p, eps_p, 2e-3 * eps_p) << "step " << n;
      EXPECT_NEAR(h.T - iron.initial_temperature, T - iron.initial_temperature,
                  2e-3 * (T - iron.initial_temperature))
          << "step " << n;
      for (int q = 1; q < 4; ++q)
        EXPECT_LT((solid.qp_history(0, q).s - h.s).norm(), 1e-9 * h.s.norm());
    }
  }
  // the loading reached the parts of the curve each term shapes
  EXPECT_GT(T - iron.initial_temperature, 80.0);
  EXPECT_GT(eps_p, 0.6);
}

namespace {
/// A distorted 2 x 2 mesh of Armco iron (Mie-Gruneisen, elastic-perfectly plastic) driven by
/// v = L(t) x through two periods of compression and expansion, `steps` steps a period. Returns
/// the elements' internal energy gained, sum m (e - e0), and the work the nodes did on them,
/// -sum_n sum_k (f_k^n + f_k^n+1) / 2 . (x_k^n+1 - x_k^n), the leapfrog's work with the nodal
/// forces f = m a at each step's two ends.
std::pair<double, double> energy_and_work(int steps) {
  materials::Material iron;
  iron.name = "armco_iron";
  iron.density = 7850;
  iron.eos = std::make_shared<materials::MieGruneisen>(7850, 3630, 1.8, 1.81);
  iron.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(80e9, 0.6e9);
  fem::Solid<2> solid({iron}, {}, {});
  dealii::GridGenerator::subdivided_hyper_rectangle(
      solid.triangulation(), {2, 2}, dealii::Point<2>(0, 0), dealii::Point<2>(0.01, 0.01));
  dealii::GridTools::distort_random(0.2, solid.triangulation(), /*keep_boundary=*/false,
                                    /*seed=*/3);
  solid.setup({{0, fem::Vec<2>::Zero(), 0.0}});
  solid.initialise();
  auto internal = [&] {
    double e = 0;
    for (std::size_t c = 0; c < solid.n_cells(); ++c)
      e += solid.cell_mass(c) * solid.internal_energy(c);
    return e;
  };
  auto forces = [&] {
    std::vector<fem::Vec<2>> f(solid.n_nodes());
    for (std::size_t k = 0; k < f.size(); ++k)
      f[k] = solid.nodal_masses()[k] * solid.accelerations()[k];
    return f;
  };
  const double e0 = internal(), period = 4e-6, a = 1e5, dt = period / steps; // 1/s: q ~ p / 2
  Eigen::Matrix2d shape;
  shape << 1.0, 0.2, 0.1, -0.4; // trace 0.6: the volume breathes, with shear
  double work = 0;
  auto f_old = forces();
  for (int n = 0; n < 2 * steps; ++n) {
    const Eigen::Matrix2d L = a * std::sin(2 * M_PI * (n + 0.5) * dt / period) * shape;
    std::vector<fem::Vec<2>> v(solid.n_nodes());
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = L * solid.positions()[k];
    solid.move_nodes(v, dt);
    const auto f_new = forces();
    for (std::size_t k = 0; k < v.size(); ++k)
      work -= 0.5 * (f_old[k] + f_new[k]).dot(dt * v[k]);
    f_old = f_new;
  }
  return {internal() - e0, work};
}
} // namespace

TEST(FemSolid, ElementEnergyIsTheWorkOfItsNodalForcesToSecondOrder) {
  // The elements book p, q and s over a step as the trapezoid of their values at its two ends,
  // as the nodal forces carry them; the books then differ from the work only by the mesh's
  // change of shape within the step, of second order in it: the signed gap keeps its sign and
  // falls 4x each time the step halves (measured -5.6e-7, -1.4e-7, -3.3e-8, -8.2e-9). A first-order
  // term shows at the small steps, where the second-order one has gone: the bulk viscosity taken
  // once a step (q dV; 5.2e-5 to 4.9e-6 here) or the deviatoric power on the end-of-step volume
  // (-2.7e-7, 6.8e-8, 8.3e-8, 5.4e-8: through zero and then halving at most) both fail this.
  double last = 0;
  for (const int steps : {400, 800, 1600, 3200}) {
    const auto [energy, work] = energy_and_work(steps);
    const double gap = (energy - work) / work;
    std::printf("%d steps a period: internal energy %.8e J, nodal work %.8e J, gap %.2e\n", steps,
                energy, work, gap);
    EXPECT_GT(work, 0);
    if (last != 0) {
      EXPECT_GT(last / gap, 3.5) << "second order in the step, one sign: " << steps << " steps";
    }
    last = gap;
  }
  EXPECT_LT(std::abs(last), 1e-7);
}

namespace {
/// A 1 cm elastic block of 4 x 4 elements on a wall at y = 0 (its bottom row on it), sliding at
/// 50 m/s along it and moving onto it at 10 m/s (or at `velocity`).
std::unique_ptr<fem::Solid<2>> sliding_block(const fem::Wall<2>& wall,
                                             const fem::Vec<2>& velocity = fem::Vec<2>(50, -10)) {
  auto solid = std::make_unique<fem::Solid<2>>(std::vector<materials::Material>{elastic(7850, 4600, 80e9)},
                                               fem::FemOptions{}, std::vector<fem::Wall<2>>{wall});
  dealii::GridGenerator::subdivided_hyper_rectangle(solid->triangulation(), {4, 4}, dealii::Point<2>(0, 0),
                                                    dealii::Point<2>(0.01, 0.01));
  solid->setup({{0, velocity, 0.0}});
  solid->initialise();
  return solid;
}

fem::Vec<2> momentum(const fem::Solid<2>& solid) {
  fem::Vec<2> p = fem::Vec<2>::Zero();
  for (std::size_t k = 0; k < solid.n_nodes(); ++k) p += solid.nodal_masses()[k] * solid.velocities()[k];
  return p;
}
} // namespace

TEST(FemSolid, WallFrictionTakesCoulombsShareOfTheNormalImpulse) {
  // an elastic block sliding at 50 m/s along a wall (y = 0) onto which it moves at 10 m/s: while
  // its nodes slide, the wall's tangential impulse is friction x its normal impulse (Coulomb), so
  // the block's momentum changes in that ratio; frictionless, its tangential momentum stays.
  for (const double mu : {0.0, 0.2}) {
    const auto block = sliding_block({fem::Vec<2>(0, 0), fem::Vec<2>(0, 1), mu});
    fem::Solid<2>& solid = *block;
    const fem::Vec<2> p0 = momentum(solid);
    double t = 0;
    while (t < 2e-6) {
      const double dt = solid.stable_time_step().dt;
      solid.advance(dt);
      t += dt;
    }
    const fem::Vec<2> dp = momentum(solid) - p0;
    ASSERT_GT(dp[1], 0.1 * std::abs(p0[1])); // the wall has pushed back
    if (mu == 0)
      EXPECT_NEAR(dp[0], 0.0, 1e-12 * std::abs(p0[0]));
    else
      EXPECT_NEAR(-dp[0] / (mu * dp[1]), 1.0, 1e-9);
  }
}

TEST(FemSolid, SymmetryPlaneHoldsTheNodesThatReachItAndAnAnvilLetsThemGo) {
  // an elastic block (1 cm, c_L ~ 5.9 km/s) sliding at 50 m/s along a wall at y = 0 onto which it
  // moves at 10 m/s, run to 6 us (3.5 crossings of its height). On an anvil it rebounds: its
  // bottom leaves the wall and its momentum turns upwards. On a symmetry plane its bottom nodes
  // stay on the wall (the plane pulls them back in the tension that follows the release) and
  // slide freely: the tangential momentum stays.
  for (const bool symmetry : {false, true}) {
    const auto block = sliding_block({fem::Vec<2>(0, 0), fem::Vec<2>(0, 1), 0.0, symmetry});
    fem::Solid<2>& solid = *block;
    std::vector<std::size_t> bottom;
    for (std::size_t k = 0; k < solid.n_nodes(); ++k)
      if (solid.positions()[k][1] == 0) bottom.push_back(k);
    ASSERT_EQ(bottom.size(), 5u);
    const fem::Vec<2> p0 = momentum(solid);
    double t = 0, highest = 0, pulled = 0;
    while (t < 6e-6) {
      const double dt = solid.stable_time_step().dt;
      solid.advance(dt);
      t += dt;
      for (const std::size_t k : bottom) {
        highest = std::max(highest, solid.positions()[k][1]);
        // the block pulling its bottom node off the wall (a > 0): the plane holds it there
        pulled = std::max(pulled, solid.accelerations()[k][1]);
      }
    }
    const fem::Vec<2> p = momentum(solid);
    std::printf("%s: highest bottom node %.3e m, largest pull off the wall %.3e m/s^2, y-momentum "
                "%.3f of the initial, x %.15f\n",
                symmetry ? "symmetry plane" : "anvil", highest, pulled, p[1] / p0[1], p[0] / p0[0]);
    EXPECT_NEAR(p[0], p0[0], 1e-12 * std::abs(p0[0])); // frictionless either way
    if (symmetry) {
      EXPECT_LT(highest, 1e-15);
      // and in tension: the release pulls the bottom row with about the impact stress, rho c_L v
      // = 7850 x 5900 x 10 = 4.6e8 Pa, on its 2.5 mm share of an edge and its lumped mass rho
      // (2.5 mm)^2 / 2: 4.7e7 m/s^2 (measured 6.2e7); asserted half that
      EXPECT_GT(pulled, 0.5 * 2 * 4.6e8 / (7850 * 2.5e-3));
    } else {
      EXPECT_GT(highest, 1e-6);          // it left the wall
      EXPECT_LT(p[1] / p0[1], -0.5);     // and flies off upwards
    }
  }
}

TEST(FemSolid, PredictedVelocitiesMoveAlongTheWallsNotThroughThem) {
  // The velocities the coupling shows the particles for the end of a step, v + dt a, as the walls
  // will leave them: a node held on a symmetry plane moves along it either way, a node on an
  // anvil keeps a velocity off it but not into it, every other node is v + dt a as it is. (The
  // unstressed block has a = 0 at the start, so the prediction is its velocity.)
  for (const bool symmetry : {false, true})
    for (const double vy : {-10.0, 10.0}) {
      const auto block =
          sliding_block({fem::Vec<2>(0, 0), fem::Vec<2>(0, 1), 0.0, symmetry}, fem::Vec<2>(50, vy));
      const auto v = block->predicted_velocities(1e-7);
      for (std::size_t k = 0; k < block->n_nodes(); ++k) {
        const bool on_wall = block->positions()[k][1] == 0;
        const double expected_vy = on_wall && (symmetry || vy < 0) ? 0.0 : vy;
        EXPECT_EQ(v[k][0], 50.0) << "node " << k;
        EXPECT_EQ(v[k][1], expected_vy) << "node " << k << (symmetry ? ", symmetry" : ", anvil");
      }
    }
}
