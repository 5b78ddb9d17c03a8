/**
 * @file coupling/convert.h
 * @brief Turning an element of the FE solid into particles (one per Gauss point, or one per
 *        element), conserving mass, momentum and energy exactly.
 *
 * Particle q of element c takes the Gauss point's position, the velocity interpolated from the
 * nodes, v_q = sum_a N_a(q) v_a, and the point's mass m_q = rho0 dV0_q. Since sum_q m_q N_a(q) is
 * the element's lumped mass at node a, the momentum the nodes lose is exactly what the particles
 * get. Interpolation smooths the velocity, so the particles' kinetic energy is at most the nodes'
 * share: the difference goes to the particles' internal energy, spread by mass. The particles keep
 * the element's density and specific energy and the point's deviatoric stress, plastic strain and
 * temperature, and remember the element (`origin`) and the time (`born`). SPH:
 * h = (h/dx) (m_q / rho)^(1/dim); ASPH: H = (h/dx) / 2 sqrt(J J^T), the element's deformed shape at
 * the point (each particle spans half the element along each reference axis), so a flattened
 * element gives flattened kernels. One particle per element: the Gauss points merged (mass-weighted
 * position, velocity, stress, plastic strain, temperature; H = (h/dx) sqrt(J J^T) of their mean J).
 */
#pragma once

#include "fem/solid.h"
#include "sph/particles.h"

namespace coupling {

/// Mass, momentum and energy moved by one conversion, for the conversion log.
template <int dim>
struct Transfer {
  double mass = 0;
  Eigen::Matrix<double, dim, 1> momentum = Eigen::Matrix<double, dim, 1>::Zero();
  double kinetic_removed = 0; ///< the nodes' kinetic-energy share of the element
  double kinetic_added = 0;   ///< the particles' kinetic energy
  double internal = 0; ///< the particles' internal energy (the element's, plus the difference)
};

struct ConvertOptions {
  double h_over_dx = 1.2;    ///< smoothing length over particle spacing
  bool asph = false;         ///< give the particles H
  int per_element = 0;       ///< 1, or 2^dim (one per Gauss point); 0: 2^dim
  double time = 0;           ///< the particles' birth time
};

/// Convert element c of `solid` (which loses it) into particles.
template <int dim>
sph::Particles<dim> convert_element(fem::Solid<dim>& solid, std::size_t c,
                                    const ConvertOptions& options,
                                    Transfer<dim>* transfer = nullptr);

} // namespace coupling
