/**
 * @file tests/test_conservation.cc
 * @brief Two elastic–plastic blocks colliding with no walls: total momentum to round-off, total
 *        energy within a stated bound, and an energy error that falls with the time step.
 */
#include "problems/builders.h"
#include "two_blocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace {

using test_scenes::two_blocks;

test_scenes::Outcome collide(double cfl, double t_end, double artificial_stress = 0) {
  return test_scenes::collide(two_blocks(cfl, artificial_stress), t_end);
}

} // namespace

TEST(Conservation, TwoBlocksCollidingNoWalls) {
  const auto out = collide(0.3, 4e-6);
  // the collision is violent enough to yield: the test exercises the plastic branch
  EXPECT_GT(out.plastic_strain_max, 1e-3);
  // every pair force is antisymmetric: momentum is conserved to round-off
  EXPECT_LT(out.momentum_rel, 1e-12);
  // stated bound: the semi-discrete equations conserve energy exactly, so what remains is the
  // leapfrog's O(dt^2) error; measured 3.8e-5 at CFL 0.3 (see README), asserted below 2e-4.
  EXPECT_LT(out.energy_rel, 2e-4);
  std::printf("momentum_rel %.3e energy_rel %.3e eps_p max %.3f\n", out.momentum_rel,
              out.energy_rel, out.plastic_strain_max);
}

TEST(Conservation, EnergyErrorFallsWithTheTimeStep) {
  const auto coarse = collide(0.3, 4e-6);
  const auto fine = collide(0.1, 4e-6);
  std::printf("energy_rel: CFL 0.3 %.3e, CFL 0.1 %.3e\n", coarse.energy_rel, fine.energy_rel);
  EXPECT_LT(fine.energy_rel, 0.5 * coarse.energy_rel);
}

TEST(Conservation, ArtificialStressKeepsMomentumAndEnergy) {
  const auto out = collide(0.3, 4e-6, 0.3);
  EXPECT_LT(out.momentum_rel, 1e-12);
  // its force is symmetric in i, j and its work is paired in the energy equation
  EXPECT_LT(out.energy_rel, 2e-4);
  std::printf("artificial stress: momentum_rel %.3e energy_rel %.3e\n", out.momentum_rel, out.energy_rel);
}

TEST(Vacuum, ParticleWithoutNeighboursMovesBallistically) {
  // one particle far from a small block: no neighbours, no division by zero, a straight line
  auto sc = two_blocks(0.3);
  sc.bodies.resize(1);
  auto particles = problems::build_particles<2>(sc);
  const std::size_t lone = particles.size();
  problems::add_body<2>(sc, sc.bodies[0], particles); // a copy of the block ...
  for (std::size_t i = lone; i < particles.size(); ++i) particles.x[i][1] += 1.0; // ... 1 m away
  particles.resize(lone + 1);                                                  // keep one of it
  particles.n_real = particles.size();
  particles.v[lone] = {1000.0, -3000.0};
  const sph::Vec<2> x0 = particles.x[lone];
  for (const bool asph : {false, true}) {
    auto opt = sc.sph;
    opt.asph = asph;
    sph::ParticleSystem<2> sys(sc.materials, opt, {}, particles);
    sys.initialise();
    double t = 0;
    for (int k = 0; k < 200; ++k) {
      const double dt = std::min(sys.stable_time_step().dt, 1e-8);
      sys.advance(dt);
      t += dt;
    }
    sys.check_finite();
    const auto& p = sys.particles();
    EXPECT_LT((p.x[lone] - (x0 + t * sph::Vec<2>(1000.0, -3000.0))).norm(), 1e-12);
    EXPECT_EQ(p.rho[lone], 7850.0);
    EXPECT_EQ(p.v[lone], sph::Vec<2>(1000.0, -3000.0));
  }
}

TEST(Guard, TheNonFiniteGuardNamesTheFirstBadParticle) {
  const auto sc = two_blocks(0.3, 0, true); // ASPH: the smoothing tensor is checked too
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, problems::build_particles<2>(sc));
  sys.initialise();
  sys.advance(sys.stable_time_step().dt);
  EXPECT_NO_THROW(sys.check_finite());
  const auto good = sys.snapshot();
  auto first_bad = [&](auto spoil) -> std::pair<long, std::string> {
    auto s = good;
    spoil(s.particles);
    sys.restore(s);
    try {
      sys.check_finite();
    } catch (const sph::StateError& e) {
      return {e.particle(), e.what()};
    }
    return {-1, ""};
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto [i1, m1] = first_bad([&](auto& p) { p.e[150] = nan; });
  EXPECT_EQ(i1, 150);
  EXPECT_NE(m1.find("internal energy at particle 150"), std::string::npos) << m1;
  // the lowest index is named, whatever comes first in the check's order of quantities
  const auto [i2, m2] = first_bad([&](auto& p) {
    p.H[200](0, 1) = nan;
    p.x[90][0] = std::numeric_limits<double>::infinity();
    p.rho[40] = 0;
  });
  EXPECT_EQ(i2, 40);
  EXPECT_NE(m2.find("density at particle 40"), std::string::npos) << m2;
  const auto [i3, m3] = first_bad([&](auto& p) { p.H[200](0, 1) = nan; });
  EXPECT_EQ(i3, 200);
  EXPECT_NE(m3.find("smoothing tensor at particle 200"), std::string::npos) << m3;
  sys.restore(good);
  EXPECT_NO_THROW(sys.check_finite());
}
