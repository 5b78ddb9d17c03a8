/**
 * @file tests/test_walls.cc
 * @brief Mirrored-ghost walls: a lattice under uniform pressure, at rest in the corner of two walls
 *        (2D) or three (3D), is in balance up to the walls, corner included, with SPH and ASPH.
 */
#include "problems/builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace {

/// An n^dim lattice of spacing dx filling the corner x_k >= 0 of the walls x_k = 0 (each a
/// mirror), at rest, at 1.1 x the reference density of a linear EOS (p = 1e8 Pa): the largest
/// acceleration of the particles at least 4 spacings from the free faces, over p / (rho dx).
/// `walls` of the dim planes are present (the first ones).
template <int dim>
double corner_imbalance(bool asph, int walls) {
  const double dx = 1e-3, c0 = 1000, rho0 = 1000;
  const int n = 12;
  problems::Scene sc;
  sc.dim = dim;
  sc.smoothing_factor = 1.2;
  sc.sph.asph = asph;
  sc.sph.g_smoothing_interval = 0;
  materials::Material m;
  m.density = rho0;
  m.eos = std::make_shared<materials::LinearEos>(rho0, c0);
  m.strength = std::make_shared<materials::NoStrength>();
  sc.materials = {m};
  problems::BodySpec b;
  b.lower_corner.assign(dim, 0.0);
  b.size.assign(dim, n * dx);
  b.counts.assign(dim, n);
  b.velocity.assign(dim, 0.0);
  sc.bodies = {b};
  for (int k = 0; k < walls; ++k) {
    problems::WallSpec w;
    w.point.assign(dim, 0.0);
    w.normal.assign(dim, 0.0);
    w.normal[std::size_t(k)] = 1;
    sc.walls.push_back(w);
  }
  auto particles = problems::build_particles<dim>(sc);
  for (auto& rho : particles.rho)
    rho = 1.1 * rho0;
  sph::ParticleSystem<dim> sys(sc.materials, sc.sph, problems::build_walls<dim>(sc), particles);
  sys.initialise();
  const auto& p = sys.particles();
  const double scale = c0 * c0 * 0.1 * rho0 / (1.1 * rho0 * dx);
  double worst = 0;
  int checked = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.x[i].maxCoeff() > (n - 4) * dx) continue;
    ++checked;
    worst = std::max(worst, sys.rates().dv[i].norm() / scale);
  }
  EXPECT_EQ(checked, int(std::pow(n - 4, dim)));
  return worst;
}

} // namespace

TEST(Walls, ALatticeUnderPressureIsInBalanceInTheCornerOfTwoWalls) {
  for (bool asph : {false, true}) {
    EXPECT_LT(corner_imbalance<2>(asph, 2), 1e-12) << (asph ? "ASPH" : "SPH");
    // with one wall, the particles at the other face (x = 0, no mirror) are pushed out
    EXPECT_GT(corner_imbalance<2>(asph, 1), 1e-2) << (asph ? "ASPH" : "SPH");
  }
}

TEST(Walls, ALatticeUnderPressureIsInBalanceInTheCornerOfThreeWalls) {
  for (bool asph : {false, true})
    EXPECT_LT(corner_imbalance<3>(asph, 3), 1e-12) << (asph ? "ASPH" : "SPH");
}
