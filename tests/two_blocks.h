/**
 * @file tests/two_blocks.h
 * @brief The test scene of two elastic–plastic iron blocks colliding obliquely with no walls, and a
 *        driver that runs it and measures conservation. Shared by the SPH and ASPH tests.
 */
#pragma once

#include "armco_iron.h"
#include "problems/builders.h"
#include "sph/particle_system.h"

#include <algorithm>
#include <cmath>

namespace test_scenes {

inline problems::Scene two_blocks(double cfl, double artificial_stress = 0, bool asph = false) {
  problems::Scene sc;
  sc.name = "two_blocks";
  sc.dim = 2;
  sc.smoothing_factor = 1.2;
  sc.sph.cfl = cfl;
  sc.sph.artificial_stress = artificial_stress;
  sc.sph.asph = asph;
  sc.materials = {armco_iron()};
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
  sph::Particles<2> final_state;
};

/// Run the scene to t_end with the stable time step; relative momentum and energy errors.
inline Outcome collide(const problems::Scene& sc, double t_end) {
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
          std::abs(t1.total() - t0.total()) / t0.total(), eps_max, sys.particles()};
}

} // namespace test_scenes
