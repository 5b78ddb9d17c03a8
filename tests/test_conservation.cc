/**
 * @file tests/test_conservation.cc
 * @brief Two elastic–plastic blocks colliding with no walls: total momentum to round-off, total
 *        energy within a stated bound, and an energy error that falls with the time step.
 */
#include "problems/builders.h"
#include "sph/particle_system.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

problems::Scene two_blocks(double cfl, double artificial_stress = 0) {
  problems::Scene sc;
  sc.name = "two_blocks";
  sc.dim = 2;
  sc.smoothing_factor = 1.2;
  sc.sph.cfl = cfl;
  sc.sph.artificial_stress = artificial_stress;
  materials::Material iron;
  iron.name = "armco_iron";
  iron.density = 7850;
  iron.eos = std::make_shared<materials::MieGruneisen>(7850, 3630, 1.8, 1.81);
  iron.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(80e9, 0.6e9);
  sc.materials = {iron};
  const double dx = 0.5e-3;
  problems::BodySpec a; // 12 x 10 block moving right at 300 m/s
  a.lower_corner = {0.0, 0.0};
  a.size = {12 * dx, 10 * dx};
  a.counts = {12, 10};
  a.velocity = {300.0, 20.0};
  problems::BodySpec b = a; // 8 x 14 block moving left, offset: an oblique, unequal collision
  b.lower_corner = {12 * dx + 1.0 * dx, -3 * dx};
  b.size = {8 * dx, 14 * dx};
  b.counts = {8, 14};
  b.velocity = {-250.0, 0.0};
  sc.bodies = {a, b};
  return sc;
}

struct Outcome {
  double momentum_rel, energy_rel;
  double plastic_strain_max;
};

Outcome collide(double cfl, double t_end, double artificial_stress = 0) {
  const auto sc = two_blocks(cfl, artificial_stress);
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, problems::build_particles<2>(sc));
  sys.initialise();
  const auto t0 = sys.totals();
  double t = 0;
  while (t < t_end) {
    const double dt = std::min(sys.stable_time_step().dt, t_end - t);
    sys.advance(dt);
    t += dt;
  }
  sys.check_finite();
  const auto t1 = sys.totals();
  double eps_max = 0;
  for (std::size_t i = 0; i < sys.n_real(); ++i) eps_max = std::max(eps_max, sys.particles().eps_p[i]);
  return {(t1.momentum - t0.momentum).norm() / t0.momentum_scale,
          std::abs(t1.total() - t0.total()) / t0.total(), eps_max};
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
