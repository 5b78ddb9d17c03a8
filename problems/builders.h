/**
 * @file problems/builders.h
 * @brief Geometry builders: particles of a block lattice, of a disc on concentric rings, or of a
 *        cylinder (3D) on a clipped lattice.
 */
#pragma once

#include "problems/scene.h"
#include "sph/particles.h"

#include <array>
#include <vector>

namespace problems {

/// Append the particles of one body (spacing dx gets h = factor * dx; mass = rho * dx^dim).
template <int dim>
void add_body(const Scene& scene, const BodySpec& body, sph::Particles<dim>& out);

/// All bodies of the scene.
template <int dim>
sph::Particles<dim> build_particles(const Scene& scene);

/// The walls of the scene as the particle solver's type.
template <int dim>
std::vector<sph::Wall<dim>> build_walls(const Scene& scene);

/**
 * Throws std::invalid_argument (naming the body, the point and the wall) if a point of body
 * `body` (0-based) lies behind one of the scene's walls: a body starts on a wall's normal side,
 * touching it at most (to 1e-9 of the points' extent).
 */
void check_in_front_of_walls(const Scene& scene, std::size_t body,
                             const std::vector<std::array<double, 3>>& points, const char* what);

/// The lattice spacing of a body (block: the smallest of size/count; disc: the ring spacing;
/// cylinder of particles: its Spacing).
double body_spacing(const BodySpec& body);

} // namespace problems
