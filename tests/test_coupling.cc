/**
 * @file tests/test_coupling.cc
 * @brief Element -> particle conversion: mass, momentum and energy kept to round-off; the
 *        particles' smoothing lengths follow the element's shape.
 */
#include "coupling/convert.h"
#include "armco_iron.h"

#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

namespace {

materials::Material iron() { return test_scenes::armco_iron(); }

struct Sums {
  double mass = 0, energy = 0;
  Eigen::Vector2d momentum = Eigen::Vector2d::Zero();
};

Sums of(const fem::Solid<2>& solid, const std::vector<sph::Particles<2>>& parts) {
  const auto t = solid.totals();
  Sums s{t.mass, t.total(), t.momentum};
  for (const auto& p : parts)
    for (std::size_t i = 0; i < p.size(); ++i) {
      s.mass += p.m[i];
      s.momentum += p.m[i] * p.v[i];
      s.energy += p.m[i] * (0.5 * p.v[i].squaredNorm() + p.e[i]);
    }
  return s;
}

} // namespace

TEST(Conversion, KeepsMassMomentumAndEnergyToRoundOff) {
  // the Taylor plate on a coarse mesh, 40 us into its impact: stressed, plastic, non-uniform
  // velocity
  fem::Solid<2> solid({iron()}, {}, {{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1)}});
  dealii::GridGenerator::subdivided_hyper_rectangle(solid.triangulation(), {10, 30},
                                                    dealii::Point<2>(-0.0038, 0),
                                                    dealii::Point<2>(0.0038, 0.02546));
  solid.setup({{0, Eigen::Vector2d(0, -200), 0.0}});
  solid.initialise();
  double t = 0;
  while (t < 40e-6) {
    const double dt = solid.stable_time_step().dt;
    solid.advance(dt);
    t += dt;
  }
  const Sums before = of(solid, {});
  std::vector<sph::Particles<2>> parts;
  // the impact row (its corner nodes are left without elements) and a few inside; odd ones with
  // an ASPH tensor, every third into one particle
  for (std::size_t c : {0u, 1u, 2u, 5u, 9u, 10u, 11u, 155u})
    parts.push_back(coupling::convert_element(
        solid, c, {1.2, c % 2 == 1, c % 3 == 0 ? 1 : 0, t}));
  const Sums after = of(solid, parts);
  EXPECT_EQ(solid.n_alive(), 300u - 8u);
  EXPECT_NEAR(after.mass, before.mass, 1e-12 * before.mass);
  EXPECT_LT((after.momentum - before.momentum).norm(), 1e-12 * before.mass * 200);
  EXPECT_NEAR(after.energy, before.energy, 1e-12 * before.energy);
  // the particles carry the element's plastic history
  double eps = 0;
  for (const auto& p : parts)
    for (double e : p.eps_p)
      eps = std::max(eps, e);
  EXPECT_GT(eps, 0.01);
  // the converted elements no longer act: the solid still steps
  solid.advance(solid.stable_time_step().dt);
  solid.check_finite();
}

TEST(Conversion, SmoothingFollowsTheElementShape) {
  // a 2 x 1 mm element: 4 particles at half its size apart; SPH h = 1.2 sqrt(m / rho), ASPH H is
  // 1.2 x half its edges along x and y
  fem::Solid<2> solid({iron()}, {}, {});
  dealii::GridGenerator::hyper_rectangle(solid.triangulation(), dealii::Point<2>(0, 0),
                                         dealii::Point<2>(2e-3, 1e-3));
  solid.setup({{0, Eigen::Vector2d(3, 4), 0.0}});
  solid.initialise();
  const auto p = coupling::convert_element(solid, 0, {1.2, true, 0, 0.0});
  ASSERT_EQ(p.size(), 4u);
  for (std::size_t q = 0; q < 4; ++q) {
    EXPECT_NEAR(p.h[q], 1.2 * std::sqrt(0.5e-6), 1e-15);
    EXPECT_NEAR(p.H[q](0, 0), 1.2 * 1e-3, 1e-15);
    EXPECT_NEAR(p.H[q](1, 1), 1.2 * 0.5e-3, 1e-15);
    EXPECT_NEAR(p.H[q](0, 1), 0.0, 1e-15);
    EXPECT_NEAR(p.v[q][0], 3.0, 1e-12);
    EXPECT_EQ(p.origin[q], 0);
  }
  EXPECT_EQ(solid.n_alive(), 0u);
  EXPECT_EQ(solid.totals().mass, 0.0); // every node orphaned
}

TEST(Conversion, OneParticlePerElementSpansIt) {
  fem::Solid<2> solid({iron()}, {}, {});
  dealii::GridGenerator::hyper_rectangle(solid.triangulation(), dealii::Point<2>(0, 0),
                                         dealii::Point<2>(2e-3, 1e-3));
  solid.setup({{0, Eigen::Vector2d(3, 4), 0.0}});
  solid.initialise();
  const auto p = coupling::convert_element(solid, 0, {1.2, true, 1, 5e-6});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p.m[0], 7850 * 2e-6, 1e-15);
  EXPECT_NEAR(p.x[0][0], 1e-3, 1e-15);
  EXPECT_NEAR(p.x[0][1], 0.5e-3, 1e-15);
  EXPECT_NEAR(p.h[0], 1.2 * std::sqrt(2e-6), 1e-15);
  EXPECT_NEAR(p.H[0](0, 0), 1.2 * 2e-3, 1e-15);
  EXPECT_NEAR(p.H[0](1, 1), 1.2 * 1e-3, 1e-15);
  EXPECT_EQ(p.born[0], 5e-6);
  EXPECT_THROW(coupling::convert_element(solid, 0, {1.2, true, 1, 0.0}), std::invalid_argument);
}
