/**
 * @file problems/exact/riemann.cc
 * @brief Exact ideal-gas Riemann solver (see riemann.h).
 */
#include "problems/exact/riemann.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace problems::exact {

RiemannSolution::RiemannSolution(const GasState& left, const GasState& right, double gamma)
    : l_(left), r_(right), g_(gamma) {
  cl_ = std::sqrt(g_ * l_.p / l_.rho);
  cr_ = std::sqrt(g_ * r_.p / r_.rho);
  if (2.0 * (cl_ + cr_) / (g_ - 1.0) <= r_.u - l_.u)
    throw std::invalid_argument("Riemann problem: the initial states create a vacuum");
  double p = std::max(1e-12, 0.5 * (l_.p + r_.p));
  for (int it = 0; it < 100; ++it) {
    double fl, dfl, fr, dfr;
    pressure_function(p, l_, cl_, fl, dfl);
    pressure_function(p, r_, cr_, fr, dfr);
    const double step = (fl + fr + r_.u - l_.u) / (dfl + dfr);
    const double next = std::max(1e-12 * p, p - step);
    const bool done = std::abs(next - p) < 1e-14 * (next + p);
    p = next;
    if (done) break;
  }
  p_star_ = p;
  double fl, dfl, fr, dfr;
  pressure_function(p, l_, cl_, fl, dfl);
  pressure_function(p, r_, cr_, fr, dfr);
  u_star_ = 0.5 * (l_.u + r_.u) + 0.5 * (fr - fl);
  const double gm = (g_ - 1.0) / (g_ + 1.0);
  auto star_density = [&](const GasState& k) {
    const double ratio = p_star_ / k.p;
    return ratio > 1.0 ? k.rho * (ratio + gm) / (gm * ratio + 1.0) // shock
                       : k.rho * std::pow(ratio, 1.0 / g_);        // rarefaction
  };
  rho_star_l_ = star_density(l_);
  rho_star_r_ = star_density(r_);
}

void RiemannSolution::pressure_function(double p, const GasState& k, double c, double& f,
                                        double& df) const {
  if (p > k.p) { // shock
    const double a = 2.0 / ((g_ + 1.0) * k.rho), b = (g_ - 1.0) / (g_ + 1.0) * k.p;
    const double s = std::sqrt(a / (p + b));
    f = (p - k.p) * s;
    df = s * (1.0 - 0.5 * (p - k.p) / (p + b));
  } else { // rarefaction
    const double e = (g_ - 1.0) / (2.0 * g_);
    f = 2.0 * c / (g_ - 1.0) * (std::pow(p / k.p, e) - 1.0);
    df = 1.0 / (k.rho * c) * std::pow(p / k.p, -(g_ + 1.0) / (2.0 * g_));
  }
}

GasState RiemannSolution::sample(double xi) const {
  const double g = g_, e = (g - 1.0) / (2.0 * g);
  // by symmetry: mirror the right side onto the left
  const bool left = xi <= u_star_;
  const GasState k = left ? l_ : GasState{r_.rho, -r_.u, r_.p};
  const double c = left ? cl_ : cr_, x = left ? xi : -xi, us = left ? u_star_ : -u_star_;
  const double rho_star = left ? rho_star_l_ : rho_star_r_;
  GasState out;
  if (p_star_ > k.p) { // shock
    const double s = k.u - c * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / k.p + e);
    out = x < s ? k : GasState{rho_star, us, p_star_};
  } else { // rarefaction
    const double head = k.u - c, tail = us - c * std::pow(p_star_ / k.p, e);
    if (x < head) {
      out = k;
    } else if (x > tail) {
      out = {rho_star, us, p_star_};
    } else {
      const double u = 2.0 / (g + 1.0) * (c + 0.5 * (g - 1.0) * k.u + x);
      const double cf = 2.0 / (g + 1.0) * (c + 0.5 * (g - 1.0) * (k.u - x));
      out = {k.rho * std::pow(cf / c, 2.0 / (g - 1.0)), u, k.p * std::pow(cf / c, 2.0 * g / (g - 1.0))};
    }
  }
  if (!left) out.u = -out.u;
  return out;
}

} // namespace problems::exact
