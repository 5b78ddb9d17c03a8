/**
 * @file materials/strength.cc
 * @brief Strength models (see strength.h).
 */
#include "materials/strength.h"

#include <algorithm>
#include <cmath>

namespace materials {

ElasticPerfectlyPlastic::ElasticPerfectlyPlastic(double shear_modulus, double yield_stress)
    : g_(shear_modulus), y0_(yield_stress) {}

JohnsonCook::JohnsonCook(const Parameters& prm) : prm_(prm) {}

double JohnsonCook::yield_stress(const FlowState& st) const {
  const double hardening = prm_.A + prm_.B * std::pow(std::max(st.eps_p, 0.0), prm_.n);
  const double rate = std::max(st.eps_rate / prm_.eps_rate0, 1.0);
  const double rate_factor = 1.0 + prm_.C * std::log(rate);
  const double t_star =
      std::clamp((st.T - prm_.T_ref) / (prm_.T_melt - prm_.T_ref), 0.0, 1.0);
  const double thermal = 1.0 - std::pow(t_star, prm_.m);
  return hardening * rate_factor * thermal;
}

} // namespace materials
