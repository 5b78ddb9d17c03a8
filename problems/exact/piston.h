/**
 * @file problems/exact/piston.h
 * @brief The two-wave solution of a piston driven at constant speed into an elastic–perfectly
 *        plastic solid at rest in uniaxial strain: an elastic precursor to the Hugoniot elastic
 *        limit, then a plastic shock to the piston's velocity. Both are jumps (Rankine–Hugoniot
 *        with the full stress sigma = -p(rho, e) + s_xx and the material's own EOS):
 *   precursor: strain eps1 = Y / (2 G) (s_xx = -2/3 Y), rho1 = rho0 / (1 - eps1),
 *              sigma1 = -p(rho1, e1) - 2/3 Y, speed c1 = sqrt(-sigma1 / (rho0 eps1)),
 *              u1 = c1 eps1, e1 = -sigma1 eps1 / (2 rho0);
 *   plastic shock (speed U, to u2 = piston): rho1 (U - u1) = rho2 (U - u2),
 *              sigma2 = sigma1 - rho1 (U - u1)(u2 - u1), e2 = e1 + (sigma1 + sigma2)/2 (1/rho2 - 1/rho1),
 *              and sigma2 = -p(rho2, e2) - 2/3 Y (on the yield surface), solved for U by bisection.
 * With a linear EOS the precursor is c_L = sqrt((K + 4G/3) / rho0) and sigma1 the textbook HEL,
 * (K + 4G/3) / (2G) Y.
 */
#pragma once

#include "materials/eos.h"

namespace problems::exact {

class PistonSolution {
public:
  /// A piston at `piston_speed` (> 0, into the solid) from x = 0 at t = 0; the solid at rest ahead.
  PistonSolution(const materials::EquationOfState& eos, double rho0, double shear_modulus,
                 double yield, double piston_speed);

  double precursor_speed() const { return c1_; }
  double shock_speed() const { return U_; }
  double hel_stress() const { return sigma1_; }     ///< sigma_xx behind the precursor (< 0)
  double shocked_stress() const { return sigma2_; } ///< sigma_xx behind the plastic shock
  double hel_velocity() const { return u1_; }

  /// Stress sigma_xx and particle velocity at distance x ahead of the piston's start, time t.
  void sample(double x, double t, double& sigma, double& u) const;

private:
  double c1_, u1_, sigma1_, U_, u2_, sigma2_;
};

} // namespace problems::exact
