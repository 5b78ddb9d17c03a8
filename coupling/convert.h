/**
 * @file coupling/convert.h
 * @brief Turning an element of the FE solid into particles (one per sub-cell, or one per
 *        element), conserving mass and momentum exactly, and energy by its books.
 *
 * Particle q of element c sits at the centre of sub-cell q (the element's half along every
 * reference axis that holds Gauss point q: reference coordinates 1/4 and 3/4), so that on a
 * regular mesh the particles of neighbouring elements make one uniform lattice of spacing half an
 * element, on which the SPH sums hold a uniform stress. (At the Gauss points, 1/2 -+ 1/(2 sqrt 3),
 * spacings alternate 0.58 and 0.42 of an element; there a uniform pressure pushes particles apart,
 * and a block converted at 1 GPa lost 60 % of its pressure in 55 steps.) Its mass is the
 * element's in proportion to the sub-cell's present volume (the element's density), its velocity
 * the nodes' interpolated there, v_q = sum_a N_a(x_q) v_a, plus one shift common to the element's
 * particles that gives them exactly the element's share of the nodes' momentum, sum_a m_a v_a.
 * The particles' kinetic energy differs from the nodes' share (interpolation smooths the
 * velocity): the difference goes to their internal energy, spread by mass, so the total is kept.
 * The particles keep the element's density and specific energy and Gauss point q's deviatoric
 * stress, plastic strain and temperature, and remember the element (`origin`) and the time
 * (`born`). SPH: h = (h/dx) (m_q / rho)^(1/dim); ASPH: H = (h/dx) / 2 sqrt(J J^T), the element's
 * deformed shape at the sub-cell's centre (each particle spans half the element along each
 * reference axis), so a flattened element gives flattened kernels. One particle per element: the
 * Gauss points merged (mass-weighted position, velocity, stress, plastic strain, temperature;
 * H = (h/dx) sqrt(J J^T) of their mean J).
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
  int per_element = 0;       ///< 1, or 2^dim (one per sub-cell); 0: 2^dim
  double time = 0;           ///< the particles' birth time
};

/// The ASPH smoothing tensors convert_element gives: a sub-cell's particle, (h/dx) / 2 sqrt(J J^T)
/// of the sub-cell's J, and an element's one particle, (h/dx) sqrt(J J^T) of its Gauss points'
/// mass-weighted mean J. The sub-cell interface points carry them too, so that particles beside
/// the mesh meet a continuation of their own kernels.
template <int dim>
Eigen::Matrix<double, dim, dim>
sub_cell_smoothing_tensor(const typename fem::Solid<dim>::SubCell& cell, double h_over_dx);
template <int dim>
Eigen::Matrix<double, dim, dim> element_smoothing_tensor(const fem::Solid<dim>& solid,
                                                         std::size_t c, double h_over_dx);

/// Convert element c of `solid` (which loses it) into particles.
template <int dim>
sph::Particles<dim> convert_element(fem::Solid<dim>& solid, std::size_t c,
                                    const ConvertOptions& options,
                                    Transfer<dim>* transfer = nullptr);

} // namespace coupling
