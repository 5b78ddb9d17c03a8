/**
 * @file problems/observables.cc
 * @brief Scene observables (see observables.h).
 */
#include "problems/observables.h"

#include "problems/builders.h"
#include "problems/exact/piston.h"
#include "problems/exact/sedov.h"
#include "problems/exact/riemann.h"
#include "sph/neighbour_search.h"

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
  // a band over 1000 spacings wide (a run that stopped with particles flung away) is not the
  // impact end: not measured
  if (!(hi - lo < 1000 * dx)) return std::numeric_limits<double>::quiet_NaN();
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
  [[maybe_unused]] double diameter = 0;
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
    // as the FE bar's: the extent along x, and the diameter about the body's axis (its Centre,
    // along the wall's normal; the centroid's line if it has none), plus one spacing
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, r_max = 0;
    sph::Vec<dim> axis = centroid;
    if (scene.bodies[0].centre.size() == std::size_t(dim))
      for (int d = 0; d < dim; ++d)
        axis[d] = scene.bodies[0].centre[std::size_t(d)];
    for (std::size_t i = 0; i < p.n_real; ++i) {
      lo = std::min(lo, p.x[i][0]);
      hi = std::max(hi, p.x[i][0]);
      const sph::Vec<dim> d = p.x[i] - axis;
      r_max = std::max(r_max, (d - d.dot(n) * n).norm());
    }
    width = hi - lo + dx;
    diameter = 2 * r_max + dx;
  }
  Observables out = {{"final_height_m", top + 0.5 * dx}, {"final_width_m", width}};
  if constexpr (dim == 2) out.push_back({"impact_end_void_over_spacing", impact_end_void(scene, p)});
  if constexpr (dim == 3) out.push_back({"final_diameter_m", diameter});
  return out;
}

} // namespace

/**
 * plate_penetration (2D): the plate is the scene's block body, the projectile its disc body; the
 * impact runs along -y. With y_mid the plate's initial mid-plane, t its thickness, dx its spacing:
 *   crater_diameter_m: among the plate particles within t/4 of y_mid, the widest gap in x whose
 *     centre lies within one projectile radius of the axis, less dx (the particles' own extent).
 *     Material bent out of the plate's middle band does not narrow it;
 *   crater_clear_opening_m: the clear opening seen along the impact: columns of width dx across the
 *     plate, each holding the plate mass within t of the plate's initial faces; a column is clear
 *     below a quarter of the plate's areal mass (a stray fragment does not close it); the widest
 *     run of clear columns whose centre lies within one projectile radius of the axis. A lip bent
 *     into the opening on either face narrows this one (a "with lip" figure), not the first;
 *   debris: every particle more than t behind the plate's initial rear surface y_rear;
 *     debris_length_m = y_rear - min y, debris_width_m = max x - min x over the debris;
 *   projectile_residual_velocity_m_per_s: the projectile's mean velocity along the impact.
 */
Observables penetration(const Scene& scene, const sph::Particles<2>& p) {
  const BodySpec* plate = nullptr;
  const BodySpec* projectile = nullptr;
  for (const auto& b : scene.bodies)
    (b.shape == BodySpec::Shape::block ? plate : projectile) = &b;
  if (!plate || !projectile) return {};
  const double t = plate->size[1], dx = body_spacing(*plate);
  const double y_mid = plate->lower_corner[1] + 0.5 * t, y_rear = plate->lower_corner[1];
  const double axis = projectile->centre[0];
  std::vector<double> xs;
  double debris_min_y = std::numeric_limits<double>::infinity();
  double debris_lo = debris_min_y, debris_hi = -debris_min_y;
  double proj_mass = 0, proj_momentum = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.material[i] == plate->material && std::abs(p.x[i][1] - y_mid) <= 0.25 * t)
      xs.push_back(p.x[i][0]);
    if (p.x[i][1] < y_rear - t) {
      debris_min_y = std::min(debris_min_y, p.x[i][1]);
      debris_lo = std::min(debris_lo, p.x[i][0]);
      debris_hi = std::max(debris_hi, p.x[i][0]);
    }
    if (p.material[i] == projectile->material) {
      proj_mass += p.m[i];
      proj_momentum += p.m[i] * p.v[i][1];
    }
  }
  // columns of width dx for the opening with lip, centred on the axis
  const double half = 0.5 * plate->size[0];
  const int n_col = 2 * int(std::ceil(half / dx)) + 1;
  std::vector<double> column(std::size_t(n_col), 0.0);
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.material[i] != plate->material) continue;
    if (p.x[i][1] < y_rear - t || p.x[i][1] > y_rear + 2 * t) continue;
    const long c = std::lround((p.x[i][0] - axis) / dx) + n_col / 2;
    if (c >= 0 && c < n_col) column[std::size_t(c)] += p.m[i];
  }
  const double areal = scene.materials[plate->material].density * t * dx; // an intact column
  double with_lip = 0;
  for (int a = 0; a < n_col;) {
    if (!(column[std::size_t(a)] < 0.25 * areal)) {
      ++a;
      continue;
    }
    int b = a;
    while (b < n_col && column[std::size_t(b)] < 0.25 * areal) ++b;
    const double centre = (0.5 * (a + b - 1) - n_col / 2) * dx;
    if (std::abs(centre) <= projectile->radius) with_lip = std::max(with_lip, (b - a) * dx);
    a = b;
  }
  std::sort(xs.begin(), xs.end());
  double crater = 0;
  for (std::size_t k = 1; k < xs.size(); ++k)
    if (std::abs(0.5 * (xs[k] + xs[k - 1]) - axis) <= projectile->radius)
      crater = std::max(crater, xs[k] - xs[k - 1] - dx);
  const bool debris = debris_hi > debris_lo;
  const double length = debris ? y_rear - debris_min_y : 0.0;
  const double width = debris ? debris_hi - debris_lo : 0.0;
  return {{"crater_diameter_m", crater},
          {"crater_clear_opening_m", with_lip},
          {"debris_length_m", length},
          {"debris_width_m", width},
          {"debris_length_over_width", width > 0 ? length / width : 0.0},
          {"projectile_residual_velocity_m_per_s", proj_mass > 0 ? -proj_momentum / proj_mass : 0.0}};
}

/// Volume-weighted L1 errors, sum_i V_i |q_i - q_exact(x_i - x0)|, of density, velocity and
/// pressure over the particles within half a unit of x0 (the 1D verification problems).
template <class Exact>
Observables l1_errors(const sph::Particles<1>& p, double x0, const Exact& exact) {
  double e_rho = 0, e_u = 0, e_p = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const double d = p.x[i][0] - x0;
    if (std::abs(d) > 0.5) continue;
    const exact::GasState q = exact(d);
    const double vol = p.m[i] / p.rho[i];
    e_rho += vol * std::abs(p.rho[i] - q.rho);
    e_u += vol * std::abs(p.v[i][0] - q.u);
    e_p += vol * std::abs(p.p[i] - q.p);
  }
  return {{"l1_density", e_rho}, {"l1_velocity", e_u}, {"l1_pressure", e_p}};
}

/**
 * sod (1D): the volume-weighted L1 errors, sum_i V_i |q_i - q_exact(x_i)|, of density, velocity and
 * pressure against the exact Riemann solution at the scene's end time, over one unit of length
 * centred on the initial interface (the end of body 1); bodies 1 and 2 are the left and right gas.
 */
Observables sod(const Scene& scene, const sph::Particles<1>& p) {
  if (scene.bodies.size() != 2) return {};
  const auto& bl = scene.bodies[0];
  const auto& br = scene.bodies[1];
  const auto* gas = dynamic_cast<const materials::IdealGas*>(scene.materials[bl.material].eos.get());
  if (!gas) return {};
  const double g = gas->gamma();
  const double rl = scene.materials[bl.material].density, rr = scene.materials[br.material].density;
  const exact::RiemannSolution exact({rl, bl.velocity[0], (g - 1) * rl * bl.internal_energy},
                                     {rr, br.velocity[0], (g - 1) * rr * br.internal_energy}, g);
  const double x0 = bl.lower_corner[0] + bl.size[0], t = scene.end_time;
  return l1_errors(p, x0, [&](double d) { return exact.sample(d / t); });
}

/**
 * noh (1D): two cold ideal-gas streams of density rho0 meeting at the end of body 1 with speeds
 * +-u0 (Noh 1987). Exact: a shock leaves the centre at (gamma - 1) u0 / 2; behind it the gas rests
 * at rho0 (gamma + 1)/(gamma - 1), p = rho0 u0^2 (gamma + 1)/2; ahead of it the inflow (rho0, -+u0, 0).
 * L1 errors as for Sod, over |x - x0| < 0.5.
 */
Observables noh(const Scene& scene, const sph::Particles<1>& p) {
  if (scene.bodies.size() != 2) return {};
  const auto& bl = scene.bodies[0];
  const auto* gas = dynamic_cast<const materials::IdealGas*>(scene.materials[bl.material].eos.get());
  if (!gas) return {};
  const double g = gas->gamma(), rho0 = scene.materials[bl.material].density, u0 = bl.velocity[0];
  const double x0 = bl.lower_corner[0] + bl.size[0], t = scene.end_time;
  const double shock = 0.5 * (g - 1.0) * u0 * t;
  const double rho_s = rho0 * (g + 1.0) / (g - 1.0), p_s = 0.5 * (g + 1.0) * rho0 * u0 * u0;
  return l1_errors(p, x0, [&](double d) {
    return std::abs(d) < shock ? exact::GasState{rho_s, 0.0, p_s}
                               : exact::GasState{rho0, d < 0 ? u0 : -u0, 0.0};
  });
}

/**
 * piston (1D, or a 2D strip in uniaxial strain): the bar moves at -u_p onto a rigid wall at x = 0,
 * which is the piston of problems/exact/piston.h seen from the piston. Over the points (particles,
 * or element centres with volume V), with x_m = x + u_p t the distance from the piston's start in
 * the frame of the material ahead:
 *   l1_stress_rel   = sum V |sigma_xx - sigma_exact(x_m)| / (|sigma_2| c_1 t A),
 *   l1_velocity_rel = sum V |(u + u_p) - u_exact(x_m)| / (u_p c_1 t A),
 * A the cross-section (1 in 1D), c_1 t the length the precursor has crossed.
 */
Observables piston(const Scene& scene, const std::vector<PistonPoint>& points) {
  if (scene.bodies.empty()) return {};
  const auto& body = scene.bodies[0];
  const auto& mat = scene.materials[std::size_t(body.material)];
  const double up = -body.velocity[0], t = scene.end_time;
  const exact::PistonSolution ex(*mat.eos, mat.density, mat.strength->shear_modulus(),
                                 mat.strength->yield_stress({0, 0, mat.initial_temperature}), up);
  double area = 1;
  for (std::size_t d = 1; d < body.size.size(); ++d) area *= body.size[d];
  double es = 0, eu = 0;
  for (const auto& q : points) {
    double sigma, u;
    ex.sample(q.x + up * t, t, sigma, u);
    es += q.volume * std::abs(q.sigma_xx - sigma);
    eu += q.volume * std::abs(q.u + up - u);
  }
  const double length = ex.precursor_speed() * t * area;
  return {{"l1_stress_rel", es / (std::abs(ex.shocked_stress()) * length)},
          {"l1_velocity_rel", eu / (up * length)},
          {"exact_precursor_speed_m_per_s", ex.precursor_speed()},
          {"exact_hel_stress_Pa", ex.hel_stress()},
          {"exact_shock_speed_m_per_s", ex.shock_speed()},
          {"exact_shocked_stress_Pa", ex.shocked_stress()}};
}

template <int dim>
double smallest_pair_distance(const Scene& scene, const sph::Particles<dim>& p) {
  const double dx = body_spacing(scene.bodies[0]);
  std::vector<sph::Vec<dim>> x(p.x.begin(), p.x.begin() + long(p.n_real));
  sph::NeighbourSearch<dim> search;
  search.build(x, x.size(), dx);
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int j : search.neighbours(i)) d = std::min(d, (x[i] - x[std::size_t(j)]).norm());
  return std::min(d, dx) / dx;
}

/**
 * noh_2d: a disc of cold ideal gas (rho0, e = 0) streaming at u0 towards its centre. Exact at time
 * t (Noh 1987): a shock at r_s = (gamma - 1) / 2 u0 t; inside, rho0 ((gamma + 1) / (gamma - 1))^2
 * at rest with p = (gamma - 1) rho u0^2 / 2; outside, rho0 (1 + u0 t / r), -u0 radially, p = 0.
 * Area-weighted L1 errors of density, radial velocity and pressure over the particles within
 * r_max = R - u0 t - 2 h0 (away from the disc's edge), normalised by that area.
 */
Observables noh_2d(const Scene& scene, const sph::Particles<2>& p) {
  if (scene.bodies.size() != 1) return {};
  const auto& b = scene.bodies[0];
  const auto* gas = dynamic_cast<const materials::IdealGas*>(scene.materials[b.material].eos.get());
  if (!gas) return {};
  const double g = gas->gamma(), rho0 = scene.materials[b.material].density;
  const double u0 = -b.radial_velocity, t = scene.end_time;
  const double shock = 0.5 * (g - 1) * u0 * t, ratio = (g + 1) / (g - 1);
  const double rho_s = rho0 * ratio * ratio, p_s = (g - 1) * rho_s * 0.5 * u0 * u0;
  const double r_max = b.radius - u0 * t - 2 * scene.smoothing_factor * b.spacing;
  double er = 0, eu = 0, ep = 0, area = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const sph::Vec<2> d(p.x[i][0] - b.centre[0], p.x[i][1] - b.centre[1]);
    const double r = d.norm();
    if (r >= r_max) continue;
    const double v = r > 0 ? p.v[i].dot(d) / r : 0.0;
    const double rho = r < shock ? rho_s : rho0 * (1 + u0 * t / r);
    const double u = r < shock ? 0.0 : -u0, pe = r < shock ? p_s : 0.0;
    const double vol = p.m[i] / p.rho[i];
    er += vol * std::abs(p.rho[i] - rho);
    eu += vol * std::abs(v - u);
    ep += vol * std::abs(p.p[i] - pe);
    area += vol;
  }
  if (!(area > 0)) return {};
  return {{"l1_density", er / area}, {"l1_velocity", eu / area}, {"l1_pressure", ep / area}};
}

/**
 * sedov: a point blast (Body 1/Blast energy E at its Centre) in a cold ideal gas at rest; exact:
 * problems/exact/sedov.h with nu = dim. Volume-weighted L1 errors of density, radial velocity and
 * pressure over the particles at 0.3 R(t) <= r < 1.25 R(t) from the centre (the shocked gas and a
 * rim of the gas at rest ahead), normalised by their volume; also the exact shock radius. Inside
 * 0.3 R the exact solution holds 1.2e-4 of the swept mass (2D, gamma 1.4): less than one particle
 * even at 20000, so the few hot particles left there are noise, not a sample of the flow.
 */
template <int dim>
Observables sedov(const Scene& scene, const sph::Particles<dim>& p) {
  if (scene.bodies.size() != 1 || !(scene.bodies[0].blast_energy > 0)) return {};
  const auto& b = scene.bodies[0];
  const auto* gas = dynamic_cast<const materials::IdealGas*>(scene.materials[b.material].eos.get());
  if (!gas) return {};
  const double t = scene.end_time;
  const exact::SedovSolution ex(dim, gas->gamma(), scene.materials[b.material].density, b.blast_energy);
  const double r_min = 0.3 * ex.shock_radius(t), r_max = 1.25 * ex.shock_radius(t);
  double er = 0, eu = 0, ep = 0, volume = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    sph::Vec<dim> d = p.x[i];
    for (int k = 0; k < dim; ++k) d[k] -= b.centre[k];
    const double r = d.norm();
    if (r < r_min || r >= r_max) continue;
    const auto q = ex.sample(r, t);
    const double v = r > 0 ? p.v[i].dot(d) / r : 0.0, vol = p.m[i] / p.rho[i];
    er += vol * std::abs(p.rho[i] - q.rho);
    eu += vol * std::abs(v - q.u);
    ep += vol * std::abs(p.p[i] - q.p);
    volume += vol;
  }
  if (!(volume > 0)) return {};
  return {{"l1_density", er / volume},
          {"l1_velocity", eu / volume},
          {"l1_pressure", ep / volume},
          {"exact_shock_radius_m", ex.shock_radius(t)}};
}

template <int dim>
Observables measure(const Scene& scene, const sph::Particles<dim>& particles) {
  if (scene.name == "sedov") return sedov<dim>(scene, particles);
  if constexpr (dim == 2)
    if (scene.name == "noh_2d") return noh_2d(scene, particles);
  if (scene.name == "piston") {
    std::vector<PistonPoint> points;
    for (std::size_t i = 0; i < particles.n_real; ++i)
      points.push_back({particles.x[i][0], particles.v[i][0],
                        particles.s[i](0, 0) - particles.p[i], particles.m[i] / particles.rho[i]});
    return piston(scene, points);
  }
  if (scene.name == "tension_bar")
    return {{"min_pair_distance_over_spacing", smallest_pair_distance<dim>(scene, particles)}};
  if constexpr (dim == 1)
    if (scene.name == "noh") return noh(scene, particles);
  if constexpr (dim == 1)
    if (scene.name == "sod") return sod(scene, particles);
  if (scene.name == "taylor_plate" || scene.name == "taylor_bar_3d")
    return taylor_shape<dim>(scene, particles);
  if constexpr (dim == 2)
    if (scene.name == "plate_penetration") return penetration(scene, particles);
  return {};
}

template double smallest_pair_distance<2>(const Scene&, const sph::Particles<2>&);
template double smallest_pair_distance<3>(const Scene&, const sph::Particles<3>&);
template Observables measure<1>(const Scene&, const sph::Particles<1>&);
template Observables measure<2>(const Scene&, const sph::Particles<2>&);
template Observables measure<3>(const Scene&, const sph::Particles<3>&);

} // namespace problems
