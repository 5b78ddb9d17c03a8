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

/**
 * The largest empty disc among the material near the wall, as its diameter over the initial spacing
 * (a perfect square lattice gives sqrt 2). Centres are sampled on a grid of dx/4 in the band up to
 * 3 dx above the wall; the disc radius is the distance to the nearest particle or its mirror image
 * in the wall, and a centre counts only if material lies beyond the disc on the left, on the right
 * and above (so the free surface and the flanks are not voids).
 */
double impact_end_void(const Scene& scene, const sph::Particles<2>& p) {
  const auto walls = build_walls<2>(scene);
  const sph::Vec<2> n = walls[0].normal.normalized(), t(-n[1], n[0]);
  const double dx = body_spacing(scene.bodies[0]);
  std::vector<sph::Vec<2>> local(p.n_real); // (lateral, height above the wall)
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    local[i] = {(p.x[i] - walls[0].point).dot(t), (p.x[i] - walls[0].point).dot(n)};
    if (local[i][1] < 3 * dx) {
      lo = std::min(lo, local[i][0]);
      hi = std::max(hi, local[i][0]);
    }
  }
  double best = 0;
  const double step = 0.25 * dx;
  for (double y = 0; y <= 3 * dx; y += step)
    for (double x = lo; x <= hi; x += step) {
      double r = std::numeric_limits<double>::infinity();
      for (const auto& q : local) {
        r = std::min(r, std::hypot(q[0] - x, q[1] - y));
        r = std::min(r, std::hypot(q[0] - x, -q[1] - y)); // mirror image in the wall
      }
      if (2 * r <= best) continue;
      bool left = false, right = false, above = false;
      for (const auto& q : local) {
        left |= q[0] < x - r && std::abs(q[1] - y) <= r;
        right |= q[0] > x + r && std::abs(q[1] - y) <= r;
        above |= q[1] > y + r && std::abs(q[0] - x) <= r;
      }
      if (left && right && above) best = 2 * r;
    }
  return best / dx;
}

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
  Observables out = {{"final_height_m", top + 0.5 * dx}, {"final_width_m", width}};
  if constexpr (dim == 2) out.push_back({"impact_end_void_over_spacing", impact_end_void(scene, p)});
  return out;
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
