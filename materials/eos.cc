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

MieGruneisen::MieGruneisen(double rho0, double c0, double s, double gamma0, double tension_limit,
                           double floor_fraction)
    : rho0_(rho0), c0_(c0), s_(s), gamma0_(gamma0), tension_limit_(tension_limit),
      floor_fraction_(floor_fraction) {}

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
  const double c_floor = floor_fraction_ * c0_;
  const double c2 = std::max(dp_drho + p / (rho * rho) * dp_de, c_floor * c_floor);
  return {std::max(p, -tension_limit_), std::sqrt(c2)};
}

Tillotson::Tillotson(const Parameters& prm) : prm_(prm) {}

std::array<double, 3> Tillotson::compressed(double rho, double e) const {
  const auto& q = prm_;
  const double eta = rho / q.rho0, mu = eta - 1.0;
  const double omega = 1.0 + e / (q.E0 * eta * eta);
  const double domega_drho = -2.0 * e / (q.E0 * eta * eta * eta * q.rho0);
  const double domega_de = 1.0 / (q.E0 * eta * eta);
  const double p = (q.a + q.b / omega) * rho * e + q.A * mu + q.B * mu * mu;
  const double dp_drho = (q.a + q.b / omega) * e - q.b * rho * e / (omega * omega) * domega_drho +
                         (q.A + 2.0 * q.B * mu) / q.rho0;
  const double dp_de = (q.a + q.b / omega) * rho - q.b * rho * e / (omega * omega) * domega_de;
  return {p, dp_drho, dp_de};
}

std::array<double, 3> Tillotson::expanded(double rho, double e) const {
  const auto& q = prm_;
  const double eta = rho / q.rho0, mu = eta - 1.0, chi = 1.0 / eta - 1.0;
  const double omega = 1.0 + e / (q.E0 * eta * eta);
  const double domega_drho = -2.0 * e / (q.E0 * eta * eta * eta * q.rho0);
  const double domega_de = 1.0 / (q.E0 * eta * eta);
  const double dchi_drho = -1.0 / (q.rho0 * eta * eta);
  const double x = std::exp(-q.beta * chi), y = std::exp(-q.alpha * chi * chi);
  const double bracket = q.b * rho * e / omega + q.A * mu * x;
  const double dbracket_drho = q.b * e / omega - q.b * rho * e / (omega * omega) * domega_drho +
                               q.A * x / q.rho0 - q.A * mu * x * q.beta * dchi_drho;
  const double p = q.a * rho * e + bracket * y;
  const double dp_drho = q.a * e + dbracket_drho * y + bracket * y * (-2.0 * q.alpha * chi * dchi_drho);
  const double dp_de = q.a * rho + (q.b * rho / omega - q.b * rho * e / (omega * omega) * domega_de) * y;
  return {p, dp_drho, dp_de};
}

EosState Tillotson::evaluate(double rho, double e_in) const {
  check_state(rho, e_in, "Tillotson");
  const auto& q = prm_;
  const double e = std::max(e_in, 0.0); // below the reference state: the cold curve
  std::array<double, 3> r;
  if (rho >= q.rho0 || e <= q.E_iv) {
    r = compressed(rho, e);
  } else if (e >= q.E_cv) {
    r = expanded(rho, e);
  } else {
    const auto c = compressed(rho, e), x = expanded(rho, e);
    const double w = (e - q.E_iv) / (q.E_cv - q.E_iv);
    r = {w * x[0] + (1 - w) * c[0], w * x[1] + (1 - w) * c[1],
         w * x[2] + (1 - w) * c[2] + (x[0] - c[0]) / (q.E_cv - q.E_iv)};
  }
  const double c2 = r[1] + r[0] / (rho * rho) * r[2];
  const double c_floor = q.floor_fraction * std::sqrt(q.A / q.rho0);
  double p = r[0];
  if (rho < q.cut_ratio * q.rho0) p = std::max(p, 0.0); // fragmented: no tension
  p = std::max(p, -q.tension_limit);
  return {p, std::max(std::sqrt(std::max(c2, 0.0)), c_floor)};
}

} // namespace materials
