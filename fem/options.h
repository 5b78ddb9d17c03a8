/**
 * @file fem/options.h
 * @brief Numerical options of the FE solid (plain data: the scene holds them without deal.II).
 */
#pragma once

namespace fem {

struct FemOptions {
  double cfl = 0.5;         ///< fraction of the element stable time step
  double q_linear = 0.06;   ///< bulk viscosity, linear coefficient (LS-DYNA's Q2)
  double q_quadratic = 1.5; ///< bulk viscosity, quadratic coefficient (LS-DYNA's Q1)
  /// An inverted element (or one in a non-physical state) is set aside for the caller
  /// (failed_elements(): the coupling converts it) instead of stopping the run.
  bool keep_failed = false;
};

} // namespace fem
