/**
 * @file materials/eos.cc
 * @brief Equations of state (see eos.h for the formulae).
 */
#include "materials/eos.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace materials {

void check_state(double rho, double e, const char* eos_name) {
  if (!(rho > 0.0) || !std::isfinite(rho) || !std::isfinite(e)) {
    std::ostringstream msg;
    msg << eos_name << " EOS: non-physical state rho = " << rho << " kg/m^3, e = " << e << " J/kg";
    throw NonPhysicalState(msg.str());
  }
}

namespace {
double floored_sqrt(double c2) { return std::sqrt(std::max(c2, 0.0)); }
} // namespace

IdealGas::IdealGas(double gamma, double rho_ref) : gamma_(gamma), rho_ref_(rho_ref) {}

EosState IdealGas::evaluate(double rho, double e) const {
  check_state(rho, e, "ideal gas");
  const double p = (gamma_ - 1.0) * rho * e;
  // dp/drho = (gamma-1) e, dp/de = (gamma-1) rho  =>  c^2 = gamma (gamma-1) e = gamma p / rho
  return {p, floored_sqrt(gamma_ * p / rho)};
}

StiffenedGas::StiffenedGas(double gamma, double p_inf, double rho_ref)
    : gamma_(gamma), p_inf_(p_inf), rho_ref_(rho_ref) {}

EosState StiffenedGas::evaluate(double rho, double e) const {
  check_state(rho, e, "stiffened gas");
  const double p = (gamma_ - 1.0) * rho * e - gamma_ * p_inf_;
  return {p, floored_sqrt(gamma_ * (p + p_inf_) / rho)};
}

LinearEos::LinearEos(double rho0, double c0) : rho0_(rho0), c0_(c0) {}

EosState LinearEos::evaluate(double rho, double e) const {
  check_state(rho, e, "linear");
  return {c0_ * c0_ * (rho - rho0_), c0_};
}

MieGruneisen::MieGruneisen(double rho0, double c0, double s, double gamma0)
    : rho0_(rho0), c0_(c0), s_(s), gamma0_(gamma0) {}

EosState MieGruneisen::evaluate(double rho, double e) const {
  check_state(rho, e, "Mie-Gruneisen");
  const double mu = rho / rho0_ - 1.0;
  const double k0 = rho0_ * c0_ * c0_;
  double p_h, dph_dmu;
  if (mu >= 0.0) {
    const double den = 1.0 - (s_ - 1.0) * mu;
    if (!(den > 0.0)) {
      std::ostringstream msg;
      msg << "Mie-Gruneisen EOS: compression mu = " << mu << " at or beyond the Hugoniot's limit "
          << 1.0 / (s_ - 1.0) << " (rho = " << rho << " kg/m^3)";
      throw NonPhysicalState(msg.str());
    }
    p_h = k0 * mu * (1.0 + mu) / (den * den);
    dph_dmu = k0 * ((1.0 + 2.0 * mu) * den + 2.0 * (s_ - 1.0) * mu * (1.0 + mu)) / (den * den * den);
  } else {
    p_h = k0 * mu;
    dph_dmu = k0;
  }
  const double p = p_h * (1.0 - 0.5 * gamma0_ * mu) + gamma0_ * rho * e;
  const double dp_drho = (dph_dmu * (1.0 - 0.5 * gamma0_ * mu) - 0.5 * gamma0_ * p_h) / rho0_ +
                         gamma0_ * e;
  const double dp_de = gamma0_ * rho;
  return {p, floored_sqrt(dp_drho + p / (rho * rho) * dp_de)};
}

} // namespace materials
