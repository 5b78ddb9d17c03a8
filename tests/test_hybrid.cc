/**
 * @file tests/test_hybrid.cc
 * @brief The hybrid step (coupling/hybrid.h): with no particles it is the pure FE step, bit for
 *        bit; a mesh striking particles conserves momentum to round-off through the interface,
 *        with the energy accounted; elements that meet a criterion convert and are logged.
 */
#include "coupling/hybrid.h"
#include "armco_iron.h"

#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

materials::Material iron() { return test_scenes::armco_iron(); }

/// A 10 x 30 mesh of the Taylor plate at 200 m/s onto a wall at y = 0.
void taylor_mesh(fem::Solid<2>& solid) {
  dealii::GridGenerator::subdivided_hyper_rectangle(solid.triangulation(), {10u, 30u},
                                                    dealii::Point<2>(-0.0038, 0),
                                                    dealii::Point<2>(0.0038, 0.02546));
  solid.setup({{0, Eigen::Vector2d(0, -200), 0.0}});
}

/// A lattice of particles of iron at rest: nx x ny in the box [x0, x0 + lx] x [y0, y0 + ly].
sph::Particles<2> lattice(double x0, double y0, double lx, double ly, int nx, int ny) {
  sph::Particles<2> p;
  const double dx = lx / nx, dy = ly / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = p.size();
      p.resize(k + 1);
      p.x[k] = Eigen::Vector2d(x0 + (i + 0.5) * dx, y0 + (j + 0.5) * dy);
      p.v[k].setZero();
      p.rho[k] = 7850;
      p.m[k] = 7850 * dx * dy;
      p.h[k] = 1.2 * dx;
      p.e[k] = 0;
    }
  p.n_real = p.size();
  return p;
}

/// A solid that keeps its inverted elements (for the coupling to convert), meshed as nx x ny
/// elements over [0, lx] x [0, ly] of iron at rest.
std::unique_ptr<fem::Solid<2>> block_at_rest(unsigned nx, unsigned ny, double lx, double ly) {
  fem::FemOptions keep;
  keep.keep_failed = true;
  auto solid = std::make_unique<fem::Solid<2>>(std::vector<materials::Material>{iron()}, keep,
                                               std::vector<fem::Wall<2>>{});
  dealii::GridGenerator::subdivided_hyper_rectangle(solid->triangulation(), {nx, ny},
                                                    dealii::Point<2>(0, 0),
                                                    dealii::Point<2>(lx, ly));
  solid->setup({{0, Eigen::Vector2d::Zero(), 0.0}});
  return solid;
}

} // namespace

TEST(Hybrid, WithoutParticlesItIsThePureFeStep) {
  const std::vector<fem::Wall<2>> wall{{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1)}};
  fem::FemOptions keep;
  keep.keep_failed = true;
  fem::Solid<2> alone({iron()}, {}, wall), meshed({iron()}, keep, wall);
  taylor_mesh(alone);
  taylor_mesh(meshed);
  sph::ParticleSystem<2> none({iron()}, {}, {}, {});
  coupling::Hybrid<2> hybrid(meshed, none, {}); // every criterion off
  alone.initialise();
  hybrid.initialise();
  double t = 0;
  for (long step = 1; step <= 400; ++step) {
    const double dt = alone.stable_time_step().dt;
    ASSERT_EQ(dt, hybrid.stable_time_step().dt);
    alone.advance(dt);
    t += dt;
    hybrid.advance(dt, t, step);
  }
  EXPECT_TRUE(hybrid.log().empty());
  for (std::size_t k = 0; k < alone.n_nodes(); ++k) {
    ASSERT_EQ(alone.positions()[k], meshed.positions()[k]) << "node " << k;
    ASSERT_EQ(alone.velocities()[k], meshed.velocities()[k]) << "node " << k;
  }
  EXPECT_EQ(alone.totals().internal, meshed.totals().internal);
}

TEST(Hybrid, MeshStrikingParticlesConservesMomentumAndEnergy) {
  // a meshed block at 100 m/s along x into a particle block at rest, no walls: the interface
  // forces are the only coupling, and they are equal and opposite pair by pair (with either kind
  // of interface point)
  for (const auto mode : {coupling::InterfacePoints::nodes, coupling::InterfacePoints::sub_cells}) {
    fem::Solid<2> solid({iron()}, {}, {});
    dealii::GridGenerator::subdivided_hyper_rectangle(
        solid.triangulation(), {8u, 8u}, dealii::Point<2>(-4e-3, 0), dealii::Point<2>(0, 4e-3));
    solid.setup({{0, Eigen::Vector2d(100, 0), 0.0}});
    sph::ParticleSystem<2> particles({iron()}, {}, {},
                                     lattice(0.5e-3 * 0.5, 0, 4e-3, 4e-3, 16, 16));
    coupling::HybridOptions opt;
    opt.convert.asph = false;
    opt.interface = mode;
    coupling::Hybrid<2> hybrid(solid, particles, opt);
    hybrid.initialise();
    const auto start = hybrid.totals();
    const auto books0 = hybrid.energy_books();
    const double scale = start.momentum_scale;
    double t = 0;
    for (long step = 1; step <= 600; ++step) {
      const double dt = hybrid.stable_time_step().dt;
      t += dt;
      hybrid.advance(dt, t, step);
    }
    const auto end = hybrid.totals();
    // each side's books: what the mesh lost through the interface (its work and heat: 49 % of the
    // energy with nodes, 57 % with sub-cells) the particles gained, within each side's own
    // integration error (measured: mesh 4.7e-6 and 2.9e-6, particles 8.7e-6 and 4.1e-6)
    const auto books = hybrid.energy_books();
    const double given = books.to_mesh - books0.to_mesh;
    const auto side = books.errors_since(books0);
    std::printf("given to the mesh %.4e J; errors: mesh %.3e, particles %.3e\n", given,
                side.mesh / start.total(), side.particles / start.total());
    EXPECT_LT(given, -0.3 * start.total());
    EXPECT_LT(std::abs(side.mesh), 2e-5 * start.total());
    EXPECT_LT(std::abs(side.particles), 2e-5 * start.total());
    const auto moved = particles.totals();
    std::printf("particle momentum %.4e of %.4e, interface work %.3e J, heat %.3e J, energy %.3e\n",
                moved.momentum[0], start.momentum[0], hybrid.interface_work(),
                hybrid.interface_heat(), std::abs(end.total() - start.total()) / start.total());
    EXPECT_GT(moved.momentum[0], 0.1 * start.momentum[0]); // the impact went through the interface
    EXPECT_LT((end.momentum - start.momentum).norm(), 1e-12 * scale);
    EXPECT_NEAR(end.mass, start.mass, 1e-14 * start.mass);
    // measured 4.1e-6 (nodes), 7.0e-6 (sub-cells); without the interface heat in the elements it
    // would be ~13 %
    EXPECT_LT(std::abs(end.total() - start.total()), 2e-5 * start.total());
  }
}

TEST(Hybrid, ElementsPastTheirLimitConvertAndAreLogged) {
  fem::FemOptions keep;
  keep.keep_failed = true;
  fem::Solid<2> solid({iron()}, keep, {{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1)}});
  taylor_mesh(solid);
  sph::ParticleSystem<2> particles({iron()}, {}, {{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1)}},
                                   {});
  coupling::HybridOptions opt;
  opt.criteria.plastic_strain = 0.3;
  opt.convert.asph = false;
  coupling::Hybrid<2> hybrid(solid, particles, opt);
  hybrid.initialise();
  const double mass = hybrid.totals().mass;
  double t = 0;
  for (long step = 1; t < 20e-6; ++step) {
    const double dt = hybrid.stable_time_step().dt;
    t += dt;
    hybrid.advance(dt, t, step);
  }
  ASSERT_FALSE(hybrid.log().empty());
  EXPECT_EQ(particles.n_real(), 4 * hybrid.log().size());
  EXPECT_EQ(solid.n_alive() + hybrid.log().size(), solid.n_cells());
  for (const auto& ev : hybrid.log()) {
    EXPECT_EQ(ev.criterion, "plastic strain");
    EXPECT_NEAR(ev.mass_after, ev.mass_before, 1e-12 * ev.mass_before);
    EXPECT_NEAR(ev.energy_after, ev.energy_before, 1e-12 * ev.energy_before);
    EXPECT_GT(ev.element, -1);
  }
  // the converted particles sit where the impact face was, and everything is still there
  for (std::size_t i = 0; i < particles.n_real(); ++i)
    EXPECT_LT(particles.particles().x[i][1], 0.01);
  EXPECT_NEAR(hybrid.totals().mass, mass, 1e-12 * mass);
}

TEST(Hybrid, AnInvertedElementConvertsInsteadOfStoppingTheRun) {
  // One node of a 2 x 2 mesh driven through its element in one step, by three distances: past the
  // far corner (3 mm, all four sub-cells still of positive volume, one turned inside out) and
  // into the element (1.5 and 0.8 mm: some sub-cells of negative volume). The element converts
  // into 4 particles, SPH and ASPH, each of positive mass, finite h and positive definite H, which
  // together carry the element's mass. (Shared by volume, the folded sub-cells' particles had
  // negative masses and NaN h, and the run stopped on them.)
  for (const double move : {3e-3, 1.5e-3, 0.8e-3})
    for (const bool asph : {false, true}) {
      SCOPED_TRACE("corner moved " + std::to_string(move * 1e3) + " mm, " +
                   (asph ? "ASPH" : "SPH"));
      const auto mesh = block_at_rest(2, 2, 2e-3, 2e-3);
      fem::Solid<2>& solid = *mesh;
      sph::SphOptions so;
      so.asph = asph;
      sph::ParticleSystem<2> particles({iron()}, so, {}, {});
      coupling::HybridOptions opt; // no criterion: only inversion converts
      opt.convert.asph = asph;
      coupling::Hybrid<2> hybrid(solid, particles, opt);
      hybrid.initialise();
      double element_mass = 0;
      for (const auto& g : solid.gauss_points(0))
        element_mass += g.mass;
      std::vector<fem::Vec<2>> v(solid.n_nodes(), fem::Vec<2>::Zero());
      std::size_t corner = 0; // the node at the origin: a corner of element 0 only
      for (std::size_t k = 0; k < solid.n_nodes(); ++k)
        if (solid.positions()[k].norm() < 1e-12) corner = k;
      v[corner] = fem::Vec<2>(move, move) / 1e-6;
      solid.move_nodes(v, 1e-6);
      ASSERT_EQ(solid.failed_elements().size(), 1u);
      ASSERT_EQ(solid.failed_elements()[0], 0L);
      EXPECT_EQ(hybrid.convert(1e-6, 1), 1u);
      ASSERT_EQ(hybrid.log().size(), 1u);
      EXPECT_EQ(hybrid.log()[0].criterion, "inverted");
      EXPECT_EQ(hybrid.log()[0].element, 0);
      EXPECT_EQ(solid.n_alive(), 3u);
      ASSERT_EQ(particles.n_real(), 4u);
      const auto& p = particles.particles();
      double mass = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_GT(p.m[i], 0) << "particle " << i;
        EXPECT_TRUE(std::isfinite(p.h[i]) && p.h[i] > 0) << "particle " << i << ": h " << p.h[i];
        if (asph) {
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(p.H[i]);
          EXPECT_TRUE(p.H[i].allFinite() && es.eigenvalues().minCoeff() > 0) << "particle " << i;
        }
        mass += p.m[i];
      }
      EXPECT_NEAR(mass, element_mass, 1e-14 * element_mass);
    }
}

TEST(Hybrid, AnElementItsEosRefusesConvertsAndIsLoggedSo) {
  // The corner node of element 0 (1 x 1 mm) moved 0.6 mm towards the opposite corner: the element
  // keeps a positive Jacobian but falls to 0.4 of its volume, a compression mu = 1.5 beyond the
  // Hugoniot's limit 1 / (s - 1) = 1.25 of iron's Mie-Gruneisen EOS, which refuses it
  const auto mesh = block_at_rest(2, 2, 2e-3, 2e-3);
  fem::Solid<2>& solid = *mesh;
  sph::ParticleSystem<2> particles({iron()}, {}, {}, {});
  coupling::Hybrid<2> hybrid(solid, particles, {});
  hybrid.initialise();
  std::vector<fem::Vec<2>> v(solid.n_nodes(), fem::Vec<2>::Zero());
  for (std::size_t k = 0; k < solid.n_nodes(); ++k)
    if (solid.positions()[k].norm() < 1e-12) v[k] = fem::Vec<2>(0.6e-3, 0.6e-3) / 1e-6;
  solid.move_nodes(v, 1e-6);
  ASSERT_EQ(solid.failed_elements(), std::vector<long>{0});
  EXPECT_STREQ(solid.failure_reasons()[0], "equation of state");
  // it keeps the stress, plastic strain and temperature that go with its (start-of-step) energy
  // (the step's increment, from a velocity gradient of order 6e5 /s, would have put it at yield)
  for (int q = 0; q < 4; ++q) {
    EXPECT_EQ(solid.qp_history(0, q).s.norm(), 0.0) << "Gauss point " << q;
    EXPECT_EQ(solid.qp_history(0, q).eps_p, 0.0) << "Gauss point " << q;
  }
  EXPECT_EQ(hybrid.convert(1e-6, 1), 1u);
  ASSERT_EQ(hybrid.log().size(), 1u);
  EXPECT_EQ(hybrid.log()[0].criterion, "equation of state");
}

TEST(Hybrid, AnElementThatFailsGivesUpTheWorkItsStartForcesDidOverTheStep) {
  // One 1 x 1 mm element of hot iron (e = 2e5 J/kg: 2.8 GPa), its corner at the origin driven
  // into it, 0.8 mm in one step of 0.1 us (it inverts) or 0.6 mm (the EOS refuses 0.4 of the
  // volume). The step's first kick gave the nodes half the work of the start forces f; the failed
  // element's end forces are zero, so it must give up that half itself, dt/2 sum f . v(mid-step).
  // The kinetic energy then changes by that less dt^2/8 sum m a^2 (a = f / m: (v_mid^2 - v^2) / 2
  // with v_mid = v + dt/2 a), and that is the whole change of the mesh's energy. (Kept at its start
  // energy, the element lost nothing while the nodes lost 1.1 and 0.8 kJ/m.)
  for (const double move : {0.8e-3, 0.6e-3}) {
    SCOPED_TRACE("corner moved " + std::to_string(move * 1e3) + " mm");
    fem::FemOptions keep;
    keep.keep_failed = true;
    fem::Solid<2> solid({iron()}, keep, {});
    dealii::GridGenerator::hyper_rectangle(solid.triangulation(), dealii::Point<2>(0, 0),
                                           dealii::Point<2>(1e-3, 1e-3));
    solid.setup({{0, Eigen::Vector2d::Zero(), 2e5}});
    solid.initialise();
    const double dt = 1e-7;
    auto snap = solid.snapshot();
    for (std::size_t k = 0; k < solid.n_nodes(); ++k)
      if (solid.positions()[k].norm() < 1e-12) snap.v[k] = fem::Vec<2>(move, move) / dt;
    solid.restore(snap);
    double leapfrog = 0; // dt^2/8 sum m a^2
    for (std::size_t k = 0; k < solid.n_nodes(); ++k)
      leapfrog += dt * dt / 8 * solid.nodal_masses()[k] * solid.accelerations()[k].squaredNorm();
    const auto start = solid.totals();
    solid.advance(dt);
    ASSERT_EQ(solid.failed_elements(), std::vector<long>{0});
    const auto end = solid.totals();
    const double kinetic_change = end.kinetic - start.kinetic;
    std::printf("%s: kinetic energy %+.4e J/m, internal %+.4e J/m, total %+.4e J/m (leapfrog "
                "-%.4e)\n",
                solid.failure_reasons()[0], kinetic_change, end.internal - start.internal,
                end.total() - start.total(), leapfrog);
    EXPECT_GT(std::abs(kinetic_change), 50 * leapfrog); // the forces did work
    EXPECT_NEAR(end.total() - start.total(), -leapfrog, 1e-9 * std::abs(kinetic_change));
  }
}

/// Iron whose EOS, once `refuse` is set, refuses every state (as one refuses a state beyond its
/// range): to make a conversion fail on demand.
struct RefusingIron final : materials::EquationOfState {
  std::shared_ptr<bool> refuse = std::make_shared<bool>(false);
  materials::MieGruneisen iron{7850, 3630, 1.8, 1.81};
  materials::EosState evaluate(double rho, double e) const override {
    if (*refuse) throw materials::NonPhysicalState("refused on demand");
    return iron.evaluate(rho, e);
  }
  double reference_density() const override { return 7850; }
  std::string name() const override { return "refusing_iron"; }
};

TEST(Hybrid, AConversionThatFailsPartWayKeepsTheMassOfTheElementsBeforeIt) {
  // A 2 x 2 mesh at rest, its upper-right element of an iron whose EOS then refuses every state.
  // Converting elements 0 and 3 in one batch: 0 converts, 3 throws. The error reaches the caller
  // (the run loop writes its last frame and checkpoint), with element 0's particles added: before,
  // element 0 was gone from the mesh and its particles were never added, so the frame lacked its
  // mass.
  auto eos = std::make_shared<RefusingIron>();
  materials::Material refusing = iron();
  refusing.eos = eos;
  fem::FemOptions keep;
  keep.keep_failed = true;
  fem::Solid<2> solid({iron(), refusing}, keep, {});
  dealii::GridGenerator::subdivided_hyper_rectangle(
      solid.triangulation(), {2u, 2u}, dealii::Point<2>(0, 0), dealii::Point<2>(2e-3, 2e-3));
  for (const auto& cell : solid.triangulation().active_cell_iterators())
    if (cell->center()[0] > 1e-3 && cell->center()[1] > 1e-3) cell->set_material_id(1);
  solid.setup({{0, Eigen::Vector2d::Zero(), 0.0}, {1, Eigen::Vector2d::Zero(), 0.0}});
  ASSERT_EQ(solid.cell_material(3), 1);
  sph::ParticleSystem<2> particles({iron(), refusing}, {}, {}, {});
  coupling::Hybrid<2> hybrid(solid, particles, {});
  hybrid.initialise();
  const double mass = hybrid.totals().mass;
  *eos->refuse = true;
  EXPECT_THROW(hybrid.convert_elements({0, 3}, 0.0, 0, "test"), fem::ElementError);
  EXPECT_EQ(hybrid.log().size(), 1u);
  EXPECT_EQ(particles.n_real(), 4u);
  EXPECT_EQ(solid.n_alive(), 3u);
  EXPECT_TRUE(solid.alive(3));
  EXPECT_NEAR(hybrid.totals().mass, mass, 1e-14 * mass);
}

TEST(Hybrid, ParticlesBesideTheMeshKeepTheirOwnSmoothingTensor) {
  // An 8 x 8 mesh at rest with its lower half converted into 4 ASPH particles per element: with
  // no flow, H changes only by the G-field smoothing, and a uniform lattice's own field is
  // uniform, so H must stay 1.2 x the particle spacing. The interface nodes are a lattice of twice
  // that spacing: when their G entered the particles' averages, the particles' H beside the mesh
  // grew towards the nodes' over the smoothings (by 45 % in these 200 steps).
  const auto mesh = block_at_rest(8, 8, 4e-3, 4e-3);
  fem::Solid<2>& solid = *mesh;
  sph::SphOptions so;
  so.asph = true;
  so.g_smoothing_interval = 2;
  sph::ParticleSystem<2> particles({iron()}, so, {}, {});
  coupling::HybridOptions opt;
  opt.convert.asph = true;
  coupling::Hybrid<2> hybrid(solid, particles, opt); // no criterion: nothing converts by itself
  hybrid.initialise();
  std::vector<std::size_t> lower;
  for (std::size_t c = 0; c < solid.n_cells(); ++c)
    if (solid.gauss_points(c)[0].x[1] < 2e-3) lower.push_back(c);
  ASSERT_EQ(lower.size(), 32u);
  hybrid.convert_elements(lower, 0.0, 0, "test");
  ASSERT_EQ(particles.n_real(), 128u);
  const double h0 = 1.2 * 0.25e-3;
  double t = 0;
  for (long step = 1; step <= 200; ++step) {
    const double dt = hybrid.stable_time_step().dt;
    t += dt;
    hybrid.advance(dt, t, step);
  }
  double worst = 0;
  for (std::size_t i = 0; i < particles.n_real(); ++i) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(particles.particles().H[i]);
    for (int a = 0; a < 2; ++a)
      worst = std::max(worst, std::abs(es.eigenvalues()[a] / h0 - 1));
  }
  std::printf("largest change of an eigenvalue of H: %.2e\n", worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(Hybrid, ParticlesBornFarFromTheOthersFindTheirInterfaceNodesAtOnce) {
  // A 16 x 4 mesh at rest; one element at the left end converts, then one at the right end,
  // 7 mm (over 10 supports) from the first's particles. The right one's particles must meet the
  // nodes around them as interface points from their first evaluation: before, the nodes were
  // chosen near the particles that existed, and these were left out until the next step.
  const auto mesh = block_at_rest(16, 4, 8e-3, 2e-3);
  fem::Solid<2>& solid = *mesh;
  sph::ParticleSystem<2> particles({iron()}, {}, {}, {});
  coupling::Hybrid<2> hybrid(solid, particles, {});
  hybrid.initialise();
  auto cell_at = [&](double x, double y) {
    for (std::size_t c = 0; c < solid.n_cells(); ++c) {
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const auto& g : solid.gauss_points(c))
        centre += 0.25 * g.x;
      if ((centre - Eigen::Vector2d(x, y)).norm() < 1e-4) return c;
    }
    return std::size_t(-1);
  };
  const std::size_t left = cell_at(0.25e-3, 0.75e-3), right = cell_at(7.75e-3, 0.75e-3);
  ASSERT_NE(left, std::size_t(-1));
  ASSERT_NE(right, std::size_t(-1));
  hybrid.convert_elements({left}, 0.0, 0, "test");
  hybrid.convert_elements({right}, 0.0, 0, "test");
  ASSERT_EQ(particles.n_real(), 8u);
  const auto iface = hybrid.snapshot().iface_nodes;
  for (const int k : solid.cell_nodes(right))
    EXPECT_NE(std::find(iface.begin(), iface.end(), k), iface.end())
        << "node " << k << " of the converted element " << right << " is not an interface point";
}

/// Net forces at t = 0 beside the interface of a block of iron at rest at 0.99 GPa (e = 70 kJ/kg),
/// n^(dim-1) x 2m elements of side a (`stretch` a along x), whose lower m layers have converted
/// into 2^dim SPH (or ASPH) particles per element; over p times the area a row's point carries, on
/// the rows within 1.5 a of the interface (y = m a), and on those 1.5 a to 4 a from it, within
/// `lateral` of the block's axis (away from its free sides). Returns {nodes, particles, further
/// in}.
template <int dim>
std::array<double, 3> interface_residuals(coupling::InterfacePoints mode, unsigned n, unsigned m,
                                          double lateral, int per_element = 1 << dim,
                                          double band = 1.5, bool asph = false,
                                          double stretch = 1) {
  const double a = 0.5e-3;
  fem::FemOptions keep;
  keep.keep_failed = true;
  fem::Solid<dim> solid({iron()}, keep, {});
  std::vector<unsigned> counts(dim, n);
  counts[1] = 2 * m;
  dealii::Point<dim> hi;
  for (int d = 0; d < dim; ++d)
    hi[d] = counts[std::size_t(d)] * a * (d == 0 ? stretch : 1);
  dealii::GridGenerator::subdivided_hyper_rectangle(solid.triangulation(), counts,
                                                    dealii::Point<dim>(), hi);
  solid.setup({{0, fem::Vec<dim>::Zero(), 70000.0}});
  sph::SphOptions so;
  so.asph = asph;
  sph::ParticleSystem<dim> particles({iron()}, so, {}, {});
  coupling::HybridOptions opt;
  opt.interface = mode;
  opt.convert.per_element = per_element;
  opt.convert.asph = asph;
  coupling::Hybrid<dim> hybrid(solid, particles, opt);
  hybrid.initialise();
  std::vector<std::size_t> lower;
  for (std::size_t c = 0; c < solid.n_cells(); ++c)
    if (solid.gauss_points(c)[0].x[1] < m * a) lower.push_back(c);
  hybrid.convert_elements(lower, 0.0, 0, "test");
  EXPECT_EQ(particles.n_real(), std::size_t(per_element) * lower.size());
  const double spacing = per_element == 1 ? a : 0.5 * a;
  const double p = solid.pressure(solid.n_cells() - 1), y0 = m * a;
  EXPECT_GT(p, 0.99e9);
  auto inside = [&](const auto& x) {
    for (int d = 0; d < dim; ++d)
      if (d != 1 && std::abs(x[d] - 0.5 * n * a * (d == 0 ? stretch : 1)) > lateral)
        return false;
    return true;
  };
  auto area = [&](double s) { return std::pow(s, dim - 1) * stretch; };
  std::array<double, 3> worst{0, 0, 0};
  for (std::size_t k = 0; k < solid.n_nodes(); ++k) {
    const auto& x = solid.positions()[k];
    const double f =
        solid.nodal_masses()[k] * solid.accelerations()[k].norm() / (p * area(a));
    if (!inside(x) || x[1] - y0 > 4 * a) continue;
    double& w = x[1] - y0 < 1.5 * a ? worst[0] : worst[2];
    w = std::max(w, f);
  }
  for (std::size_t i = 0; i < particles.n_real(); ++i) {
    const auto& x = particles.particles().x[i];
    const double f = particles.particles().m[i] * particles.rates().dv[i].norm() /
                     (p * area(spacing));
    if (!inside(x) || y0 - x[1] > (band + 2.5) * a) continue;
    double& w = y0 - x[1] < band * a ? worst[1] : worst[2];
    w = std::max(w, f);
  }
  return worst;
}

TEST(Hybrid, SubCellInterfaceHoldsAUniformStress) {
  // A block at rest at 0.99 GPa with its lower half converted (interface_residuals). Interior rows
  // hold round-off on either side; so must the rows at the interface when the mesh shows its
  // sub-cells (a continuation of the particles' lattice; its element centres for one particle
  // per element) and the reactions act where each pair's line leaves the mesh. Measured, 2D
  // (20 x 16 elements): particles 1.8e-14, nodes 9.2e-3 (one per element: 7.2e-15, 9.2e-3); 3D
  // (12 x 12 x 12): particles 2.0e-14, nodes 1.8e-2, the same on every
  // interface node, along the normal: the pair sums across a lattice plane carry 0.991 (2D) and
  // 0.982 (3D) of the traction, where the elements need all of it. With the nodes as interface
  // points: particles 0.39 and 0.40, nodes 0.22 and 0.20 (one per element: 0.085 and 0.38). With
  // the reactions through the point's own element's faces only, one per element: nodes 6.6e-2
  // (the second row's centres interact too, and loaded the first row's inner face). With the
  // sub-cells' reactions on their own element's nodes by the shape functions at the sub-cell,
  // 2D: particles 1.8e-14 but nodes 0.28 (a load spread through the layer where the elements'
  // forces need a face load).
  for (const auto mode : {coupling::InterfacePoints::nodes, coupling::InterfacePoints::sub_cells}) {
    const bool sub = mode == coupling::InterfacePoints::sub_cells;
    const auto r2 = interface_residuals<2>(mode, 20, 8, 5 * 0.5e-3);
    const auto r3 = interface_residuals<3>(mode, 12, 6, 2 * 0.5e-3);
    const auto r1 = interface_residuals<2>(mode, 20, 8, 5 * 0.5e-3, 1, 2.5);
    for (const auto& [what, r] : {std::pair{"2D", r2}, std::pair{"3D", r3},
                                  std::pair{"2D, one particle per element", r1}}) {
      std::printf("%s, %s: net force / (p spacing^(dim-1)) at the interface: nodes %.2e, "
                  "particles %.2e; further in %.2e\n",
                  what, sub ? "sub-cells" : "nodes", r[0], r[1], r[2]);
      EXPECT_LT(r[2], 1e-12) << what; // the lattice and the mesh alone hold it
      if (sub) {
        EXPECT_LT(r[1], 1e-12) << what;
        // the lattice plane's traction deficit: 9.2e-3 (2D), 1.8e-2 (3D)
        EXPECT_LT(r[0], what[0] == '3' ? 2.5e-2 : 1.2e-2) << what;
      }
    }
  }
}

TEST(Hybrid, AnisotropicSubCellInterfaceHoldsAUniformStress) {
  // The same block, its elements twice as wide as tall, converted into ASPH particles: their H is
  // the sub-cell's shape (1.2 a along x, 0.6 a along y), and the sub-cell interface points must
  // carry that H too for the particles beside the mesh to see a continuation of their lattice.
  // Measured: particles 9.6e-15 (2D), 2.1e-14 (3D); nodes 9.2e-3 and 1.8e-2, the traction deficit
  // of the isotropic test. With the points' H isotropic, h from their volume: particles 0.10 (2D)
  // and 7.0e-2 (3D), and one per element 7.5e-3 on the third row (a centre's circle of radius
  // 2.4 sqrt(2) a reached it, where the particles' ellipses reach 2.4 a across the rows).
  const double a = 0.5e-3;
  for (const int per : {4, 1}) {
    const auto r = interface_residuals<2>(coupling::InterfacePoints::sub_cells, 20, 8, 10 * a, per,
                                          per == 1 ? 2.5 : 1.5, true, 2.0);
    std::printf("2D ASPH, elements 2:1, %d per element: nodes %.2e, particles %.2e; further in "
                "%.2e\n",
                per, r[0], r[1], r[2]);
    EXPECT_LT(r[2], 1e-12);
    EXPECT_LT(r[1], 1e-12);
  }
  const auto r3 = interface_residuals<3>(coupling::InterfacePoints::sub_cells, 12, 6, 4 * a, 8,
                                         1.5, true, 2.0);
  std::printf("3D ASPH, elements 2:1:1: nodes %.2e, particles %.2e; further in %.2e\n", r3[0],
              r3[1], r3[2]);
  EXPECT_LT(r3[2], 1e-12);
  EXPECT_LT(r3[1], 1e-12);
}
