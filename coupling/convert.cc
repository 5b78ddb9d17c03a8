/**
 * @file coupling/convert.cc
 * @brief Element -> particle conversion (see convert.h).
 */
#include "coupling/convert.h"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace coupling {

template <int dim>
sph::Particles<dim> convert_element(fem::Solid<dim>& solid, std::size_t c, double h_over_dx,
                                    bool asph, Transfer<dim>* transfer) {
  using Solid = fem::Solid<dim>;
  if (!solid.alive(c))
    throw std::invalid_argument("element " + std::to_string(c) + " was converted already");
  const auto points = solid.gauss_points(c);
  const double rho = solid.density(c);
  const auto& mat = solid.materials()[std::size_t(solid.cell_material(c))];

  double kinetic = 0, mass = 0;
  for (const auto& g : points) {
    kinetic += 0.5 * g.mass * g.v.squaredNorm();
    mass += g.mass;
  }
  const double kinetic_share = solid.kinetic_share(c);
  const double e = solid.internal_energy(c) + (kinetic_share - kinetic) / mass;

  sph::Particles<dim> p;
  p.resize(Solid::qpoints_per_cell);
  if (asph) p.H.resize(Solid::qpoints_per_cell);
  for (int q = 0; q < Solid::qpoints_per_cell; ++q) {
    const auto& g = points[q];
    const auto& h = solid.qp_history(c, q);
    p.x[q] = g.x;
    p.v[q] = g.v;
    p.m[q] = g.mass;
    p.rho[q] = rho;
    p.e[q] = e;
    p.s[q] = h.s;
    p.eps_p[q] = h.eps_p;
    p.T[q] = h.T;
    p.material[q] = solid.cell_material(c);
    p.origin[q] = int(c);
    p.h[q] = h_over_dx * std::pow(g.mass / rho, 1.0 / dim);
    if (asph) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, dim, dim>> es(g.J * g.J.transpose());
      p.H[q] = (0.5 * h_over_dx) * es.operatorSqrt();
    }
    const auto st = mat.eos->evaluate(rho, e);
    p.p[q] = st.p;
    p.c[q] = st.c;
  }
  p.n_real = p.size();
  if (transfer) {
    transfer->mass = mass;
    transfer->momentum = Eigen::Matrix<double, dim, 1>::Zero();
    for (const auto& g : points)
      transfer->momentum += g.mass * g.v;
    transfer->kinetic_removed = kinetic_share;
    transfer->kinetic_added = kinetic;
    transfer->internal = mass * e;
  }
  solid.remove_element(c);
  return p;
}

template sph::Particles<2> convert_element<2>(fem::Solid<2>&, std::size_t, double, bool,
                                              Transfer<2>*);
template sph::Particles<3> convert_element<3>(fem::Solid<3>&, std::size_t, double, bool,
                                              Transfer<3>*);

} // namespace coupling
