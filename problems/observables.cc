/**
 * @file problems/observables.cc
 * @brief Scene observables (see observables.h).
 */
#include "problems/observables.h"

#include "problems/builders.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace problems {

namespace {

template <int dim>
Observables taylor_shape(const Scene& scene, const sph::Particles<dim>& p) {
  if (scene.walls.empty() || scene.bodies.empty() || p.n_real == 0) return {};
  const auto walls = build_walls<dim>(scene);
  sph::Vec<dim> n = walls[0].normal.normalized();
  const double dx = body_spacing(scene.bodies[0]);
  double top = -std::numeric_limits<double>::infinity();
  sph::Vec<dim> centroid = sph::Vec<dim>::Zero();
  for (std::size_t i = 0; i < p.n_real; ++i) {
    top = std::max(top, (p.x[i] - walls[0].point).dot(n));
    centroid += p.x[i];
  }
  centroid /= double(p.n_real);
  double width = 0;
  if constexpr (dim == 1) {
    width = 0;
  } else if constexpr (dim == 2) {
    const sph::Vec<dim> t(-n[1], n[0]);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < p.n_real; ++i) {
      lo = std::min(lo, p.x[i].dot(t));
      hi = std::max(hi, p.x[i].dot(t));
    }
    width = hi - lo + dx;
  } else {
    double r_max = 0;
    for (std::size_t i = 0; i < p.n_real; ++i) {
      const sph::Vec<dim> d = p.x[i] - centroid;
      r_max = std::max(r_max, (d - d.dot(n) * n).norm());
    }
    width = 2 * r_max + dx;
  }
  return {{"final_height_m", top + 0.5 * dx}, {"final_width_m", width}};
}

} // namespace

template <int dim>
Observables measure(const Scene& scene, const sph::Particles<dim>& particles) {
  if (scene.name == "taylor_plate" || scene.name == "taylor_bar_3d")
    return taylor_shape<dim>(scene, particles);
  return {};
}

template Observables measure<1>(const Scene&, const sph::Particles<1>&);
template Observables measure<2>(const Scene&, const sph::Particles<2>&);
template Observables measure<3>(const Scene&, const sph::Particles<3>&);

} // namespace problems
