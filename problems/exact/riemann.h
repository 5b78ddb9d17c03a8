/**
 * @file problems/exact/riemann.h
 * @brief The exact solution of the Riemann problem for an ideal gas (Toro, "Riemann Solvers and
 *        Numerical Methods for Fluid Dynamics", ch. 4): the star state by Newton iteration on the
 *        pressure function, and the self-similar solution sampled at x/t. Used by the Sod tube.
 */
#pragma once

namespace problems::exact {

struct GasState {
  double rho, u, p;
};

class RiemannSolution {
public:
  RiemannSolution(const GasState& left, const GasState& right, double gamma);

  double p_star() const { return p_star_; }
  double u_star() const { return u_star_; }
  double rho_star_left() const { return rho_star_l_; }
  double rho_star_right() const { return rho_star_r_; }

  /// The state at xi = (x - x0) / t.
  GasState sample(double xi) const;

private:
  /// f_K(p) and its derivative for side K (Toro Eq. 4.6, 4.7).
  void pressure_function(double p, const GasState& k, double c, double& f, double& df) const;

  GasState l_, r_;
  double g_, cl_, cr_;
  double p_star_, u_star_, rho_star_l_, rho_star_r_;
};

} // namespace problems::exact
