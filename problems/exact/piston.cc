/**
 * @file problems/exact/piston.cc
 * @brief The elastic–plastic piston (see piston.h).
 */
#include "problems/exact/piston.h"

#include <cmath>
#include <stdexcept>

namespace problems::exact {

PistonSolution::PistonSolution(const materials::EquationOfState& eos, double rho0, double g,
                               double y, double up)
    : u2_(up) {
  const double eps1 = y / (2 * g);
  const double rho1 = rho0 / (1 - eps1);
  // the precursor: e1 depends on sigma1 and sigma1 on e1 (weakly): a fixed point
  double e1 = 0;
  for (int k = 0; k < 50; ++k) {
    sigma1_ = -eos.evaluate(rho1, e1).p - 2.0 / 3.0 * y;
    e1 = -sigma1_ * eps1 / (2 * rho0);
  }
  c1_ = std::sqrt(-sigma1_ / (rho0 * eps1));
  u1_ = c1_ * eps1;
  if (!(up > u1_)) throw std::invalid_argument("piston: the piston is slower than the HEL velocity");
  // the plastic shock: the momentum jump's stress against the yield surface's, as U varies
  auto residual = [&](double U, double& sigma2) {
    const double rho2 = rho1 * (U - u1_) / (U - up);
    sigma2 = sigma1_ - rho1 * (U - u1_) * (up - u1_);
    const double e2 = e1 + 0.5 * (sigma1_ + sigma2) * (1 / rho2 - 1 / rho1);
    return sigma2 - (-eos.evaluate(rho2, e2).p - 2.0 / 3.0 * y);
  };
  double lo = up + 0.05 * (c1_ - up), hi = c1_, s; // (rho2 within a few % of rho1 at lo)
  if (residual(lo, s) * residual(hi, s) > 0)
    throw std::invalid_argument("piston: no plastic shock slower than the precursor");
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid, s) * residual(lo, s) > 0 ? lo : hi) = mid;
  }
  U_ = 0.5 * (lo + hi);
  residual(U_, sigma2_);
}

void PistonSolution::sample(double x, double t, double& sigma, double& u) const {
  if (x > c1_ * t) {
    sigma = 0;
    u = 0;
  } else if (x > U_ * t) {
    sigma = sigma1_;
    u = u1_;
  } else {
    sigma = sigma2_;
    u = u2_;
  }
}

} // namespace problems::exact
