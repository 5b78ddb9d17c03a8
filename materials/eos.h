/**
 * @file materials/eos.h
 * @brief Equations of state: pressure and sound speed from density and specific internal energy.
 *
 * Point functions with no hidden storage. A non-physical input (rho <= 0, a non-finite rho or e, a
 * compression beyond the Hugoniot's singularity) throws materials::NonPhysicalState; the caller adds
 * which particle or element, step and time.
 */
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace materials {

/// Thrown for a state an EOS or strength model cannot evaluate.
class NonPhysicalState : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Pressure p [Pa] and adiabatic sound speed c [m/s].
struct EosState {
  double p;
  double c;
};

class EquationOfState {
public:
  virtual ~EquationOfState() = default;
  /// p(rho, e) and c = sqrt(dp/drho|_e + p / rho^2 dp/de|_rho); c is floored at zero.
  virtual EosState evaluate(double rho, double e) const = 0;
  /// Reference (zero-pressure) density, used to start bodies at rest in equilibrium.
  virtual double reference_density() const = 0;
  virtual std::string name() const = 0;
};

/// Ideal gas, p = (gamma - 1) rho e.
class IdealGas final : public EquationOfState {
public:
  IdealGas(double gamma, double rho_ref);
  EosState evaluate(double rho, double e) const override;
  double gamma() const { return gamma_; }
  double reference_density() const override { return rho_ref_; }
  std::string name() const override { return "ideal_gas"; }

private:
  double gamma_, rho_ref_;
};

/// Stiffened gas, p = (gamma - 1) rho e - gamma p_inf; with gamma = 1 + Gamma it is the linear
/// "acoustic" solid for verification: c^2 = gamma (p + p_inf) / rho.
class StiffenedGas final : public EquationOfState {
public:
  StiffenedGas(double gamma, double p_inf, double rho_ref);
  EosState evaluate(double rho, double e) const override;
  double reference_density() const override { return rho_ref_; }
  std::string name() const override { return "stiffened_gas"; }

private:
  double gamma_, p_inf_, rho_ref_;
};

/// Linear (Tait-like, energy independent) EOS, p = c0^2 (rho - rho0), c = c0.
class LinearEos final : public EquationOfState {
public:
  LinearEos(double rho0, double c0);
  EosState evaluate(double rho, double e) const override;
  double reference_density() const override { return rho0_; }
  std::string name() const override { return "linear"; }

private:
  double rho0_, c0_;
};

/**
 * Mie–Grüneisen on a linear us–up Hugoniot (us = c0 + s up), in the constant-Gamma form of
 * Liu & Liu and PySPH: with mu = rho/rho0 - 1,
 *   p_H = rho0 c0^2 mu (1 + mu) / [1 - (s - 1) mu]^2   (mu >= 0),   p_H = rho0 c0^2 mu   (mu < 0),
 *   p   = p_H (1 - Gamma0 mu / 2) + Gamma0 rho e.
 * p_H is the Hugoniot in closed form; Liu & Liu and PySPH take its cubic expansion in mu,
 * rho0 c0^2 [mu + (2s - 1) mu^2 + (s - 1)(3s - 1) mu^3], lower by 0.3 % at mu = 0.1 (s = 1.8).
 *
 * In tension p >= -tension_limit (spall; infinite: the textbook form, which keeps pulling). The
 * sound speed c^2 = dp/drho|_e + p/rho^2 dp/de|_rho is that of the formula before the limit (as in
 * Tillotson), floored at floor_fraction c0: at e = 0 it is c0^2 [1 - Gamma0 mu + Gamma0 mu (1 -
 * Gamma0 mu / 2) / (1 + mu)], which passes through zero in deep tension (iron, Gamma0 1.81: at
 * rho = 0.587 rho0, where p = -58 GPa, far beyond any spall strength).
 */
class MieGruneisen final : public EquationOfState {
public:
 MieGruneisen(double rho0, double c0, double s, double gamma0,
              double tension_limit = std::numeric_limits<double>::infinity(),
              double floor_fraction = 1e-2);
 EosState evaluate(double rho, double e) const override;
 double reference_density() const override { return rho0_; }
 std::string name() const override { return "mie_gruneisen"; }

private:
 double rho0_, c0_, s_, gamma0_, tension_limit_, floor_fraction_;
};

/**
 * Tillotson (1962), with eta = rho/rho0, mu = eta - 1, chi = 1/eta - 1, omega = 1 + e / (E0 eta^2):
 *   compressed (mu >= 0), or expanded with e <= E_iv:   P_c = (a + b/omega) rho e + A mu + B mu^2
 *   expanded with e >= E_cv:   P_e = a rho e + [b rho e / omega + A mu exp(-beta chi)] exp(-alpha
 * chi^2) expanded with E_iv < e < E_cv: the blend linear in e, ((e - E_iv) P_e + (E_cv - e) P_c) /
 * (E_cv - E_iv) The sound speed c^2 = dP/drho|_e + P/rho^2 dP/de|_rho is analytic in each region
 * and floored at c_floor = floor_fraction sqrt(A / rho0).
 *
 * Negative specific energy (below the reference state, which SPH's pairwise energy exchange can
 * reach in a strongly expanding particle): the thermal terms are evaluated at e = 0, i.e. the cold
 * curve. Unclamped, omega = 1 + e / (E0 eta^2) passes through 0 at e = -E0 eta^2 and P diverges.
 *
 * Strongly expanded states: below rho_cut = cut_ratio rho0 the material is taken as fragmented and
 * carries no tension (P = max(P, 0)); everywhere P >= -tension_limit (spall). Both are parameters;
 * cut_ratio 0 and tension_limit infinite leave the textbook form. The sound speed stays that of
 * the formulae before the cut and the limit (a clipped P = 0 has no slope, and c would fall to the
 * floor): the time step stays the material's, and so does the viscosity's linear term in the
 * fragments.
 */
class Tillotson final : public EquationOfState {
public:
  struct Parameters {
    double rho0, a, b, A, B, alpha, beta, E0, E_iv, E_cv;
    double cut_ratio = 0.0;                                         ///< rho_cut / rho0
    double tension_limit = std::numeric_limits<double>::infinity(); ///< largest tension [Pa]
    double floor_fraction = 1e-2;                                   ///< c_floor / sqrt(A / rho0)
  };
  explicit Tillotson(const Parameters& prm);
  EosState evaluate(double rho, double e) const override;
  double reference_density() const override { return prm_.rho0; }
  std::string name() const override { return "tillotson"; }

  /// The region formulae without cut-off and limit, for tests: {P, dP/drho, dP/de}.
  std::array<double, 3> compressed(double rho, double e) const;
  std::array<double, 3> expanded(double rho, double e) const;

private:
  Parameters prm_;
};

/// Throws NonPhysicalState unless rho > 0 and both rho and e are finite.
void check_state(double rho, double e, const char* eos_name);

} // namespace materials
