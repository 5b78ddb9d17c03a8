/**
 * @file problems/observables.h
 * @brief The measured quantities of each scene, written into summary.json's "observables".
 *
 * taylor_plate (and taylor_bar): with n the normal of the scene's first wall and dx the initial
 * spacing of the first body,
 *   final_height_m = max_i (x_i - x_wall) . n + dx / 2      (the top surface above the wall),
 *   final_width_m  = lateral extent of the particle centres + dx  (2D: max - min across the axis;
 *                    3D: twice the largest distance from the axis through the centroid, + dx).
 * Both equal the body's edge lengths at t = 0.
 */
#pragma once

#include "problems/scene.h"
#include "sph/particles.h"

#include <string>
#include <utility>
#include <vector>

namespace problems {

using Observables = std::vector<std::pair<std::string, double>>;

template <int dim>
Observables measure(const Scene& scene, const sph::Particles<dim>& particles);

/// The smallest distance between two real particles over the first body's spacing (at most 1):
/// pairing and clumping (the tensile instability) show as values well below 1. The tension_bar
/// scene reports it as min_pair_distance_over_spacing.
template <int dim>
double smallest_pair_distance(const Scene& scene, const sph::Particles<dim>& particles);

/// A point of the piston problem's solution: position and velocity along x, stress sigma_xx,
/// and the volume it stands for.
struct PistonPoint {
  double x, u, sigma_xx, volume;
};
/// The piston's L1 errors against the two-wave solution (see observables.cc), for particles and
/// for FE element centres alike.
Observables piston(const Scene& scene, const std::vector<PistonPoint>& points);

} // namespace problems
