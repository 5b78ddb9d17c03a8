/**
 * @file coupling/convert.cc
 * @brief Element -> particle conversion (see convert.h).
 */
#include "coupling/convert.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

namespace coupling {

namespace {

/// s sqrt(J J^T): the lengths J's columns span, along their principal axes.
template <int dim>
Eigen::Matrix<double, dim, dim> spanned(const Eigen::Matrix<double, dim, dim>& J, double s) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, dim, dim>> es;
  // (the closed form loses digits in 3D where two eigenvalues meet: 3e-9 of a uniform stress
  // left unbalanced in the anisotropic interface test, against 2e-14 iterated)
  if constexpr (dim == 2)
    es.computeDirect(J * J.transpose());
  else
    es.compute(J * J.transpose());
  return s * es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

/// The Gauss points' mass-weighted mean Jacobian.
template <int dim>
Eigen::Matrix<double, dim, dim> mean_jacobian(const fem::Solid<dim>& solid, std::size_t c) {
  const auto points = solid.gauss_points(c);
  double mass = 0;
  for (const auto& g : points)
    mass += g.mass;
  Eigen::Matrix<double, dim, dim> J = Eigen::Matrix<double, dim, dim>::Zero();
  for (const auto& g : points)
    J += (g.mass / mass) * g.J;
  return J;
}

} // namespace

template <int dim>
Eigen::Matrix<double, dim, dim>
sub_cell_smoothing_tensor(const typename fem::Solid<dim>::SubCell& cell, double h_over_dx) {
  return spanned<dim>(cell.J, 0.5 * h_over_dx);
}

template <int dim>
Eigen::Matrix<double, dim, dim> element_smoothing_tensor(const fem::Solid<dim>& solid,
                                                         std::size_t c, double h_over_dx) {
  return spanned<dim>(mean_jacobian(solid, c), h_over_dx);
}

template <int dim>
sph::Particles<dim> convert_element(fem::Solid<dim>& solid, std::size_t c,
                                    const ConvertOptions& options, Transfer<dim>* transfer) {
  using Solid = fem::Solid<dim>;
  constexpr int nq = Solid::qpoints_per_cell;
  if (!solid.alive(c))
    throw std::invalid_argument("element " + std::to_string(c) + " was converted already");
  const int n_out = options.per_element == 0 ? nq : options.per_element;
  if (n_out != 1 && n_out != nq)
    throw std::invalid_argument("particles per element: 1 or " + std::to_string(nq) + ", not " +
                                std::to_string(n_out));
  const auto points = solid.gauss_points(c);
  const double rho = solid.density(c);
  const auto& mat = solid.materials()[std::size_t(solid.cell_material(c))];

  double mass = 0;
  Eigen::Matrix<double, dim, 1> momentum = Eigen::Matrix<double, dim, 1>::Zero();
  for (const auto& g : points) {
    mass += g.mass;
    momentum += g.mass * g.v; // = the element's share of its nodes' momentum, exactly
  }

  // An element folded over (some sub-cell's volume not positive: the inverted elements a run keeps
  // to convert) has no volumes to share its mass by, nor Jacobians to shape H from: its particles
  // take their Gauss points' masses, rho0 dV0, and an isotropic H of their h.
  const auto cells = solid.sub_cells(c);
  bool folded = false;
  double volume = 0;
  for (const auto& sc : cells) {
    folded = folded || !(sc.volume > 0);
    volume += sc.volume;
  }

  sph::Particles<dim> p;
  p.resize(std::size_t(n_out));
  if (options.asph) p.H.resize(std::size_t(n_out));
  if (n_out == nq) {
    // one particle at the centre of each sub-cell, with its share of the element's mass by volume
    // (the density is the element's), its Gauss point's stress and history, and the velocity
    // there shifted by a common increment so that the particles take the nodes' momentum share
    Eigen::Matrix<double, dim, 1> carried = Eigen::Matrix<double, dim, 1>::Zero();
    for (int q = 0; q < nq; ++q) {
      const auto& sc = cells[std::size_t(q)];
      const auto& h = solid.qp_history(c, q);
      p.x[q] = sc.x;
      p.v[q] = sc.v;
      p.m[q] = folded ? points[q].mass : mass * sc.volume / volume;
      carried += p.m[q] * sc.v;
      p.s[q] = h.s;
      p.eps_p[q] = h.eps_p;
      p.T[q] = h.T;
      if (options.asph && !folded) p.H[q] = sub_cell_smoothing_tensor<dim>(sc, options.h_over_dx);
    }
    const Eigen::Matrix<double, dim, 1> shift = (momentum - carried) / mass;
    for (int q = 0; q < nq; ++q) p.v[q] += shift;
  } else {
    // one particle: the Gauss points merged, with the element's momentum
    p.x[0].setZero();
    p.s[0].setZero();
    p.eps_p[0] = p.T[0] = 0;
    for (int q = 0; q < nq; ++q) {
      const auto& g = points[q];
      const auto& h = solid.qp_history(c, q);
      const double w = g.mass / mass;
      p.x[0] += w * g.x;
      p.s[0] += w * h.s;
      p.eps_p[0] += w * h.eps_p;
      p.T[0] += w * h.T;
    }
    p.v[0] = momentum / mass;
    p.m[0] = mass;
    if (options.asph && !folded) p.H[0] = element_smoothing_tensor(solid, c, options.h_over_dx);
  }
  double kinetic = 0;
  for (int q = 0; q < n_out; ++q)
    kinetic += 0.5 * p.m[q] * p.v[q].squaredNorm();
  const double kinetic_share = solid.kinetic_share(c);
  const double e = solid.internal_energy(c) + (kinetic_share - kinetic) / mass;
  materials::EosState st;
  try {
    st = mat.eos->evaluate(rho, e);
  } catch (const materials::NonPhysicalState& err) {
    // a run error like any other element failure: the run loop writes its frame and checkpoint
    throw fem::ElementError("converting element " + std::to_string(c) + ": " + err.what(),
                            long(c));
  }
  for (int q = 0; q < n_out; ++q) {
    p.rho[q] = rho;
    p.e[q] = e;
    p.material[q] = solid.cell_material(c);
    p.origin[q] = int(c);
    p.born[q] = options.time;
    p.h[q] = options.h_over_dx * std::pow(p.m[q] / rho, 1.0 / dim);
    if (options.asph && folded) p.H[q] = p.h[q] * Eigen::Matrix<double, dim, dim>::Identity();
    p.p[q] = st.p;
    p.c[q] = st.c;
  }
  p.n_real = p.size();
  if (transfer) {
    transfer->mass = mass;
    transfer->momentum = momentum;
    transfer->kinetic_removed = kinetic_share;
    transfer->kinetic_added = kinetic;
    transfer->internal = mass * e;
  }
  solid.remove_element(c);
  return p;
}

template Eigen::Matrix2d sub_cell_smoothing_tensor<2>(const fem::Solid<2>::SubCell&, double);
template Eigen::Matrix3d sub_cell_smoothing_tensor<3>(const fem::Solid<3>::SubCell&, double);
template Eigen::Matrix2d element_smoothing_tensor<2>(const fem::Solid<2>&, std::size_t, double);
template Eigen::Matrix3d element_smoothing_tensor<3>(const fem::Solid<3>&, std::size_t, double);
template sph::Particles<2> convert_element<2>(fem::Solid<2>&, std::size_t, const ConvertOptions&,
                                              Transfer<2>*);
template sph::Particles<3> convert_element<3>(fem::Solid<3>&, std::size_t, const ConvertOptions&,
                                              Transfer<3>*);

} // namespace coupling
