/**
 * @file materials/material.h
 * @brief A material: its EOS, its strength model and the thermal constants for plastic heating.
 */
#pragma once

#include "materials/eos.h"
#include "materials/strength.h"

#include <memory>
#include <string>

namespace materials {

struct Material {
  std::string name;
  std::shared_ptr<const EquationOfState> eos;
  std::shared_ptr<const StrengthModel> strength; ///< never null: NoStrength for a fluid
  double density = 0.0;               ///< initial density of bodies made of it [kg/m^3]
  double specific_heat = 0.0;         ///< c_p [J/(kg K)]; 0 disables plastic heating
  double taylor_quinney = 0.9;        ///< fraction of plastic work that heats
  double initial_temperature = 294.0; ///< [K]
  /// Temperature from the specific internal energy, T = T0 + e / c_p (all the stress power heats),
  /// instead of from the plastic work alone, T = T0 + sum chi Y d_eps_p / (rho c_p).
  bool temperature_from_energy = false;
  /// Below this rho / rho0 the material is fragmented (spalled or vapour): it carries no
  /// deviatoric stress. 0: never.
  double failure_density_ratio = 0.0;

  /// The flow stress at density rho: the strength model's, or 0 once fragmented.
  double flow_stress(const FlowState& state, double rho) const {
    return rho < failure_density_ratio * density ? 0.0 : strength->yield_stress(state);
  }

  /// The temperature of a point with specific internal energy e, if temperature_from_energy.
  double temperature_of_energy(double e) const {
    return specific_heat > 0.0 ? initial_temperature + e / specific_heat : initial_temperature;
  }

  bool has_strength() const { return strength->shear_modulus() > 0.0; }

  /// Temperature rise from a plastic strain increment at flow stress Y: chi Y d_eps_p / (rho c_p).
  double plastic_heating(double yield, double d_eps_p, double rho) const {
    return specific_heat > 0.0 ? taylor_quinney * yield * d_eps_p / (rho * specific_heat) : 0.0;
  }
};

} // namespace materials
