/**
 * @file fem/solid.cc
 * @brief The explicit FE solid (see solid.h).
 */
#include "fem/solid.h"

#include "fem/convert.h"
#include "materials/stress_update.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace fem {

namespace {

/// The dim x dim block of a 3x3 tensor, and a dim x dim tensor embedded in 3x3.
template <int dim>
Eigen::Matrix<double, dim, dim> block(const Mat3& m) {
  return m.template topLeftCorner<dim, dim>();
}
template <int dim>
Mat3 embed(const Eigen::Matrix<double, dim, dim>& m) {
  Mat3 out = Mat3::Zero();
  out.template topLeftCorner<dim, dim>() = m;
  return out;
}

/// The element's characteristic length: V / (sqrt(dim) x its largest face), so that a square or
/// cube of side a gets a / sqrt(dim), the limit of the fully integrated Q1 element with lumped
/// mass; a flattened element gets its thickness. It sizes the bulk viscosity, and is one of the
/// two lengths of the stable step. Unequal nodal masses (an initial shape that is not a
/// parallelogram) raise omega_max by up to sqrt(mean / smallest share), and the step takes that
/// factor (step_mass_factor_). The step's other length (stiffness_length) is the larger on
/// flattened elements. bench/element_step.py compares the step with the exact 2 / omega_max of
/// random elements: this length alone at most 1.0025 of it with equal masses, 1.087 with unequal
/// masses and no factor, 0.948 with the factor; the step taken 0.952 (quads, iron).
template <int dim>
double characteristic_length(const std::array<Vec<dim>, (1 << dim)>& X, double volume) {
  double face = 0;
  if constexpr (dim == 1) {
    face = 1;
  } else if constexpr (dim == 2) {
    for (const auto& [a, b] : {std::pair{0, 1}, std::pair{2, 3}, std::pair{0, 2}, std::pair{1, 3}})
      face = std::max(face, (X[a] - X[b]).norm());
  } else {
    // faces in deal.II's lexicographic vertex order; area of a quad from its diagonals
    constexpr int faces[6][4] = {{0, 2, 4, 6}, {1, 3, 5, 7}, {0, 1, 4, 5},
                                 {2, 3, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}};
    for (const auto& f : faces) {
      const Eigen::Vector3d d1 = X[f[3]] - X[f[0]], d2 = X[f[2]] - X[f[1]];
      face = std::max(face, 0.5 * d1.cross(d2).norm());
    }
  }
  return volume / (std::sqrt(double(dim)) * face);
}

/// The step length 2 c_L / omega from an upper bound of the element's highest frequency with
/// lumped mass M: omega^2 <= K b.M^-1 b / V + (4/3) G sum_q dV_q sum_a |grad N_a(q)|^2 / m_a,
/// b_a = int grad N_a dV. The first term is the mean dilatation's frequency, exactly; the second
/// bounds the deviatoric stiffness's (4/3 is reached by a thin element, in uniaxial strain through
/// its thickness). Tight for flattened elements, where V / (sqrt(dim) x largest face) is not.
template <int dim, std::size_t nq, std::size_t nn>
double stiffness_length(const std::array<std::array<Vec<dim>, nn>, nq>& grad,
                        const std::array<double, nq>& dV, double volume,
                        const std::array<double, nn>& mass, double bulk, double G, double c_l) {
  double s_vol = 0, s_dev = 0;
  for (std::size_t a = 0; a < nn; ++a) {
    Vec<dim> b = Vec<dim>::Zero();
    double g2 = 0;
    for (std::size_t q = 0; q < nq; ++q) {
      b += dV[q] * grad[q][a];
      g2 += dV[q] * grad[q][a].squaredNorm();
    }
    s_vol += b.squaredNorm() / mass[a];
    s_dev += g2 / mass[a];
  }
  const double omega2 = bulk * s_vol / volume + (4.0 / 3.0) * G * s_dev;
  return omega2 > 0 ? 2.0 * c_l / std::sqrt(omega2) : std::numeric_limits<double>::infinity();
}

} // namespace

template <int dim>
Solid<dim>::Solid(std::vector<materials::Material> materials, FemOptions options,
                  std::vector<Wall<dim>> walls)
    : materials_(std::move(materials)), opt_(options), walls_(std::move(walls)),
      fe_(dealii::FE_Q<dim>(1), dim), dof_handler_(tria_) {
  for (auto& w : walls_) {
    w.normal.normalize();
    if (w.symmetry && w.friction > 0)
      throw std::invalid_argument("a symmetry-plane wall has no friction (its coefficient is " +
                                  std::to_string(w.friction) + ")");
  }
}

template <int dim>
void Solid<dim>::setup(const std::vector<Part<dim>>& parts) {
  parts_ = parts;
  for (const auto& part : parts_)
    if (part.material < 0 || part.material >= int(materials_.size()))
      throw std::invalid_argument("FE part with material id " + std::to_string(part.material) +
                                  ", but the scene has " + std::to_string(materials_.size()) +
                                  " materials");
  dof_handler_.distribute_dofs(fe_);

  // the reference Q1 element at the 2^dim Gauss points
  const dealii::FE_Q<dim> q1(1);
  const dealii::QGauss<dim> gauss(2);
  for (int q = 0; q < qpoints_per_cell; ++q) {
    ref_weight_[q] = gauss.weight(q);
    for (int a = 0; a < nodes_per_cell; ++a) {
      ref_grad_[q][a] = to_eigen(q1.shape_grad(a, gauss.point(q)));
      ref_value_[q][a] = q1.shape_value(a, gauss.point(q));
    }
  }
  // sub-cell q: the half-cell (in every reference direction) that holds Gauss point q; its centre
  // lies at 1/4 or 3/4 where the point lies at 1/2 -+ 1/(2 sqrt 3)
  for (int q = 0; q < qpoints_per_cell; ++q) {
    dealii::Point<dim> centre, lower;
    for (int d = 0; d < dim; ++d) {
      const bool upper = gauss.point(q)[d] > 0.5;
      centre[d] = upper ? 0.75 : 0.25;
      lower[d] = upper ? 0.5 : 0.0;
    }
    for (int a = 0; a < nodes_per_cell; ++a) {
      sub_grad_[q][a] = to_eigen(q1.shape_grad(a, centre));
      sub_value_[q][a] = q1.shape_value(a, centre);
      for (int k = 0; k < qpoints_per_cell; ++k) {
        dealii::Point<dim> xi = lower;
        for (int d = 0; d < dim; ++d) xi[d] += 0.5 * gauss.point(k)[d];
        sub_quad_grad_[q][k][a] = to_eigen(q1.shape_grad(a, xi));
      }
    }
  }

  // nodes are the mesh's vertices
  const auto& vertices = tria_.get_vertices();
  x_.resize(vertices.size());
  for (std::size_t k = 0; k < vertices.size(); ++k)
    x_[k] = to_eigen(vertices[k]);
  v_.assign(x_.size(), Vec<dim>::Zero());
  a_.assign(x_.size(), Vec<dim>::Zero());
  m_.assign(x_.size(), 0.0);
  // a symmetry plane holds the nodes that lie on it from the start (to 1e-9 of the mesh's size)
  on_wall_.assign(walls_.size() * x_.size(), 0);
  double size = 0;
  for (const auto& x : x_) size = std::max(size, (x - x_.front()).norm());
  wall_tolerance_ = 1e-9 * size;
  for (std::size_t iw = 0; iw < walls_.size(); ++iw)
    if (walls_[iw].symmetry)
      for (std::size_t k = 0; k < x_.size(); ++k)
        if ((x_[k] - walls_[iw].point).dot(walls_[iw].normal) <= wall_tolerance_)
          on_wall_[iw * x_.size() + k] = 1;
  node_cells_.assign(x_.size(), {});

  const std::size_t n = tria_.n_active_cells();
  cell_nodes_.resize(n);
  part_.resize(n);
  for (auto* v : {&mass_, &volume_, &rho_, &e_, &p_, &c_, &q_, &jac_ratio_, &dt_cell_, &dt_cell0_})
    v->assign(n, 0.0);
  cell_force_.resize(n);
  f_int_.assign(x_.size(), Vec<dim>::Zero());
  alive_.assign(n, 1);
  update_live();
  node_mass_share_.assign(n, {});
  step_mass_factor_.assign(n, 1.0);
  qp_mass_.assign(n, {});
  qp_data_.initialize(tria_.begin_active(), tria_.end(), qpoints_per_cell);
  qp_.resize(n * qpoints_per_cell);

  std::size_t c = 0;
  for (const auto& cell : tria_.active_cell_iterators()) {
    const auto id = cell->material_id();
    if (id >= parts_.size())
      throw std::invalid_argument("element " + std::to_string(c) + " has material id " +
                                  std::to_string(id) + ", but the scene has " +
                                  std::to_string(parts_.size()) + " FE parts");
    part_[c] = int(id);
    const auto& part = parts_[id];
    const auto& mat = materials_[part.material];
    auto data = qp_data_.get_data(cell);
    for (int q = 0; q < qpoints_per_cell; ++q) {
      qp_[c * qpoints_per_cell + q] = data[q].get();
      data[q]->T = mat.initial_temperature;
    }
    std::array<Vec<dim>, nodes_per_cell> X;
    for (int a = 0; a < nodes_per_cell; ++a) {
      cell_nodes_[c][a] = int(cell->vertex_index(a));
      X[a] = x_[cell_nodes_[c][a]];
      node_cells_[cell_nodes_[c][a]].push_back({int(c), a});
      v_[cell_nodes_[c][a]] = part.velocity;
    }
    // row-sum lumped mass: m_a = rho0 int N_a dV
    double volume = 0;
    for (int q = 0; q < qpoints_per_cell; ++q) {
      Eigen::Matrix<double, dim, dim> J = Eigen::Matrix<double, dim, dim>::Zero();
      for (int a = 0; a < nodes_per_cell; ++a)
        J += X[a] * ref_grad_[q][a].transpose();
      const double dv = J.determinant() * ref_weight_[q];
      if (!(dv > 0))
        throw ElementError("element " + std::to_string(c) +
                               " of the initial mesh has a non-positive Jacobian",
                           long(c));
      volume += dv;
      qp_mass_[c][q] = mat.density * dv;
      for (int a = 0; a < nodes_per_cell; ++a) {
        m_[cell_nodes_[c][a]] += mat.density * ref_value_[q][a] * dv;
        node_mass_share_[c][a] += mat.density * ref_value_[q][a] * dv;
      }
    }
    volume_[c] = volume;
    mass_[c] = mat.density * volume;
    const auto& share = node_mass_share_[c];
    // (a parallelogram's shares are equal: its round-off does not move the step)
    const double f = *std::min_element(share.begin(), share.end()) * nodes_per_cell / mass_[c];
    step_mass_factor_[c] = f > 1.0 - 1e-12 ? 1.0 : std::sqrt(f);
    rho_[c] = mat.density;
    e_[c] = part.internal_energy;
    const auto st = mat.eos->evaluate(rho_[c], e_[c]);
    p_[c] = st.p;
    c_[c] = st.c;
    ++c;
  }
}

template <int dim>
void Solid<dim>::initialise() {
  compute_forces(0.0);
  dt_cell0_ = dt_cell_;
}

template <int dim>
void Solid<dim>::cell_geometry(const std::array<Vec<dim>, nodes_per_cell>& X, CellGradients& grad,
                               std::array<double, qpoints_per_cell>& det) const {
  using MatD = Eigen::Matrix<double, dim, dim>;
  for (int q = 0; q < qpoints_per_cell; ++q) {
    MatD J = MatD::Zero();
    for (int a = 0; a < nodes_per_cell; ++a)
      materials::add_outer(J, X[a], ref_grad_[q][a]);
    det[q] = J.determinant();
    const MatD inv_t = J.inverse().transpose();
    for (int a = 0; a < nodes_per_cell; ++a)
      grad[q][a] = inv_t * ref_grad_[q][a];
  }
}

template <int dim>
void Solid<dim>::assemble_cell_force(std::size_t c, const CellGradients& grad,
                                     const std::array<double, qpoints_per_cell>& dV) {
  // f_a = -int sigma grad N_a dV, the pressure (with the bulk viscosity) constant over the element
  auto& f = cell_force_[c];
  for (int a = 0; a < nodes_per_cell; ++a)
    f[a] = Vec<dim>::Zero();
  const double pq = p_[c] + q_[c];
  for (int q = 0; q < qpoints_per_cell; ++q) {
    Eigen::Matrix<double, dim, dim> sigma = block<dim>(history(c, q).s);
    sigma.diagonal().array() -= pq;
    for (int a = 0; a < nodes_per_cell; ++a)
      f[a] -= dV[q] * (sigma * grad[q][a]);
  }
}

template <int dim>
void Solid<dim>::compute_forces(double dt) {
  using MatD = Eigen::Matrix<double, dim, dim>;
  const long n = long(cell_nodes_.size()), n_live = long(live_.size());
  std::vector<char> bad(std::size_t(n), 0);
  // The alive elements only, shared out evenly: the removed ones gather at the impact end, and a
  // loop over all elements left one thread with most of the work. (A removed element's forces
  // were zeroed when it was removed.)
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n_live; ++i) {
    const long c = live_[std::size_t(i)];
    const auto& nodes = cell_nodes_[c];
    std::array<Vec<dim>, nodes_per_cell> X, V;
    for (int a = 0; a < nodes_per_cell; ++a) {
      X[a] = x_[nodes[a]];
      V[a] = v_[nodes[a]];
    }
    // Kinematics: L from v^{n+1/2} on the mid-step mesh x^{n+1/2} = x^{n+1} - dt/2 v^{n+1/2} (then
    // a rigid rotation increment gives an exactly skew L, whose Hughes–Winget rotation is the
    // increment itself); volume and forces on the end-of-step mesh.
    std::array<Vec<dim>, nodes_per_cell> X_mid;
    for (int a = 0; a < nodes_per_cell; ++a)
      X_mid[a] = X[a] - (0.5 * dt) * V[a];
    CellGradients grad, grad_mid;
    std::array<double, qpoints_per_cell> dV, dV_mid, det_end, det_mid;
    cell_geometry(X, grad, det_end);
    cell_geometry(X_mid, grad_mid, det_mid);
    std::array<MatD, qpoints_per_cell> L;
    // det_lo over both meshes (the inversion test), the ratio's over the end-of-step one alone
    constexpr double inf = std::numeric_limits<double>::infinity();
    double volume = 0, div = 0, volume_mid = 0, det_lo = inf, det_lo_end = inf, det_hi = 0;
    for (int q = 0; q < qpoints_per_cell; ++q) {
      const double det = det_end[q];
      det_lo = std::min({det_lo, det, det_mid[q]});
      det_lo_end = std::min(det_lo_end, det);
      det_hi = std::max(det_hi, det);
      L[q] = MatD::Zero();
      for (int a = 0; a < nodes_per_cell; ++a)
        materials::add_outer(L[q], V[a], grad_mid[q][a]);
      dV[q] = det * ref_weight_[q];
      volume += dV[q];
      dV_mid[q] = det_mid[q] * ref_weight_[q];
      volume_mid += dV_mid[q];
      div += L[q].trace() * dV_mid[q];
    }
    if (!(det_lo > 0)) {
      bad[c] = 1; // inverted
      continue;
    }
    div /= volume_mid;
    const auto& mat = materials_[parts_[part_[c]].material];
    const double G = mat.strength->shear_modulus();
    const double rho = mass_[c] / volume;
    const double l = characteristic_length<dim>(X, volume);

    // deviatoric stress at the Gauss points: objective increment, radial return, plastic heating;
    // its power (trapezoidal in s) feeds the element's energy, on the mid-step volume: the forces
    // carried s_old on the step's start mesh and carry s on its end mesh, and the mid-step volume
    // is their mean to second order (the end-of-step volume books s_old : D (V_end - V_start) dt /
    // 2 too much a step, an error of first order in the step wherever the volume changes)
    // (the new history is kept aside until the EOS has taken the element's state: an element it
    // refuses keeps its start-of-step stress, plastic strain and temperature with its energy)
    double dev_power = 0;
    const bool deviatoric = dt > 0 && mat.has_strength();
    std::array<QuadraturePointHistory, qpoints_per_cell> next;
    if (deviatoric)
      for (int q = 0; q < qpoints_per_cell; ++q) {
        auto& h = next[q] = history(std::size_t(c), q);
        const Mat3 L3 = embed<dim>(L[q]);
        const Mat3 D = materials::sym(L3);
        const Mat3 s_old = h.s;
        h.s = materials::jaumann_increment(h.s, L3, G, dt);
        if (mat.temperature_from_energy) h.T = mat.temperature_of_energy(e_[c]);
        const double y = mat.flow_stress({h.eps_p, materials::equivalent_rate(D), h.T}, rho);
        const double d_eps = materials::radial_return(h.s, y, G);
        if (d_eps > 0) {
          h.eps_p += d_eps;
          if (!mat.temperature_from_energy) h.T += mat.plastic_heating(y, d_eps, rho);
        }
        dev_power += 0.5 * ((s_old + h.s).cwiseProduct(D)).sum() * dV_mid[q];
      }

    // element: bulk viscosity, energy (trapezoidal in p and in q, one predictor), EOS. The forces
    // at the step's start carried p0 + q0 and those at its end carry p + q_visc: the leapfrog's
    // work on the nodes over the step is their mean times dV, so that is what the element is given.
    // (q_visc dV alone, q taken once per step, falls short or over by q dt^2 V''/2 a step: an error
    // of first order in the step, where q switches on and off in a shock.)
    double q_visc = 0;
    if (div < 0 && dt > 0)
      q_visc = rho * l *
               (opt_.q_quadratic * opt_.q_quadratic * l * div * div - opt_.q_linear * c_[c] * div);
    try {
      double e = e_[c];
      if (dt > 0) {
        const double dvol = volume - volume_[c];
        const double e0 = e_[c], p0 = p_[c], q_mean = 0.5 * (q_[c] + q_visc);
        const double e_pred = e0 + (dev_power * dt - (p0 + q_mean) * dvol) / mass_[c];
        const double p_pred = mat.eos->evaluate(rho, e_pred).p;
        e = e0 + (dev_power * dt - (0.5 * (p0 + p_pred) + q_mean) * dvol) / mass_[c];
      }
      const auto st = mat.eos->evaluate(rho, e);
      e_[c] = e;
      p_[c] = st.p;
      c_[c] = st.c;
    } catch (const materials::NonPhysicalState&) {
      bad[c] = 2; // the EOS refused its density and energy
      continue;
    }
    if (deviatoric)
      for (int q = 0; q < qpoints_per_cell; ++q)
        history(std::size_t(c), q) = next[q];
    volume_[c] = volume;
    rho_[c] = rho;
    q_[c] = q_visc;
    jac_ratio_[c] = det_lo_end / det_hi;
    const double c_l = std::sqrt(c_[c] * c_[c] + 4.0 * G / (3.0 * rho));
    const double qv =
        div < 0 ? opt_.q_linear * c_[c] + opt_.q_quadratic * opt_.q_quadratic * l * (-div) : 0.0;
    // a second bound from the element's own stiffness (see stiffness_length)
    const double l_step = std::max(step_mass_factor_[c] * l,
                                   stiffness_length(grad, dV, volume, node_mass_share_[c],
                                                    rho * c_[c] * c_[c], G, c_l));
    dt_cell_[c] = l_step / (qv + std::sqrt(qv * qv + c_l * c_l));

    assemble_cell_force(std::size_t(c), grad, dV);
  }
  failed_.clear();
  failed_why_.clear();
  for (long c = 0; c < n; ++c)
    if (bad[c]) {
      failed_.push_back(c);
      failed_why_.push_back(bad[c] == 1 ? "inverted" : "equation of state");
    }
  if (!failed_.empty() && opt_.keep_failed) {
    // Left out of this step's end forces; the caller converts them. The leapfrog gave the nodes
    // the mean of the start and end forces' work over the step, and the end forces are now zero:
    // the element gives up half its start forces' work, dt/2 sum_a f_a . v_a (v at mid-step), so
    // that the energy the nodes gained is the energy it lost (a sound element books the mean of
    // its start and end stress times its volume change, the same work).
    for (const long c : failed_) {
      auto& force = cell_force_[c];
      double work = 0;
      for (int a = 0; a < nodes_per_cell; ++a) {
        work += force[a].dot(v_[cell_nodes_[c][a]]);
        force[a] = Vec<dim>::Zero();
      }
      e_[c] -= 0.5 * dt * work / mass_[c];
    }
  } else if (!failed_.empty()) {
    const long first_bad = failed_.front();
    std::ostringstream msg;
    Vec<dim> centre = Vec<dim>::Zero();
    for (int a = 0; a < nodes_per_cell; ++a)
      centre += x_[cell_nodes_[first_bad][a]] / nodes_per_cell;
    msg << "element " << first_bad << " (centre " << centre.transpose() << ") ";
    if (bad[std::size_t(first_bad)] == 1)
      msg << "inverted (non-positive Jacobian)";
    else
      msg << "reached a density and energy its EOS refuses (at the step's start rho = "
          << rho_[first_bad] << " kg/m^3, e = " << e_[first_bad] << " J/kg)";
    throw ElementError(msg.str(), first_bad);
  }
  // nodal sums in a fixed order: the same for any number of threads
#pragma omp parallel for schedule(static)
  for (long k = 0; k < long(x_.size()); ++k) {
    Vec<dim> f = Vec<dim>::Zero();
    for (const auto& [c, a] : node_cells_[k])
      f += cell_force_[c][a];
    f_int_[k] = f;
    update_acceleration(std::size_t(k));
  }
}

template <int dim>
void Solid<dim>::update_live() {
  live_.clear();
  for (std::size_t c = 0; c < alive_.size(); ++c)
    if (alive_[c]) live_.push_back(long(c));
}

template <int dim>
void Solid<dim>::update_acceleration(std::size_t k) {
  if (!(m_[k] > 0)) {
    a_[k] = Vec<dim>::Zero();
    return;
  }
  a_[k] = f_ext_.empty() ? Vec<dim>(f_int_[k] / m_[k]) : Vec<dim>((f_int_[k] + f_ext_[k]) / m_[k]);
}

template <int dim>
void Solid<dim>::set_external_forces(std::vector<Vec<dim>> forces) {
  if (!forces.empty() && forces.size() != x_.size())
    throw std::invalid_argument("set_external_forces: one force per node");
  f_ext_ = std::move(forces);
  for (std::size_t k = 0; k < x_.size(); ++k)
    update_acceleration(k);
}

template <int dim>
void Solid<dim>::add_nodal_energy(const std::vector<double>& energy) {
  if (energy.size() != x_.size()) throw std::invalid_argument("add_nodal_energy: one value per node");
  std::vector<char> touched(cell_nodes_.size(), 0);
  for (std::size_t k = 0; k < x_.size(); ++k) {
    if (energy[k] == 0 || !(m_[k] > 0)) continue;
    for (const auto& [c, a] : node_cells_[k])
      if (alive_[c]) {
        e_[c] += energy[k] * node_mass_share_[c][a] / (m_[k] * mass_[c]);
        touched[c] = 1;
      }
  }
  for (std::size_t c = 0; c < cell_nodes_.size(); ++c)
    if (touched[c]) update_eos(c);
}

template <int dim>
void Solid<dim>::add_cell_energy(const std::vector<double>& energy) {
  if (energy.size() != cell_nodes_.size())
    throw std::invalid_argument("add_cell_energy: one value per element");
  for (std::size_t c = 0; c < cell_nodes_.size(); ++c) {
    if (energy[c] == 0 || !alive_[c]) continue;
    e_[c] += energy[c] / mass_[c];
    update_eos(c);
  }
}

template <int dim>
void Solid<dim>::update_eos(std::size_t c) {
  const auto st = materials_[parts_[part_[c]].material].eos->evaluate(rho_[c], e_[c]);
  p_[c] = st.p;
  c_[c] = st.c;
}

template <int dim>
void Solid<dim>::apply_walls(double dt) {
  // A node whose drift would cross the wall loses just the normal velocity that would take it
  // through, and lands on the plane; it may leave the wall again. With friction, that normal
  // velocity change dv_n also takes up to friction x dv_n of its tangential velocity (Coulomb, in
  // impulse form: sliding when that does not stop it, sticking when it does).
  // The energy that takes, booked as the walls' share of the balance, is what it changes in the
  // leapfrog's kinetic energy (totals()): with q the half-step velocity before the wall, p after it
  // and a the step's acceleration, 1/2 m (q - p) . (q + p - dt a). (A node resting on a wall, p = 0
  // and q = dt a each step, then takes nothing, as it should; 1/2 m (|q|^2 - |p|^2) would book
  // 1/2 m |dt a|^2 every step.)
  // On a symmetry plane a node that has reached it is put back on it from either side: the plane
  // then pulls as well as pushes, and the same formula books what that does.
  const std::size_t n = x_.size();
  for (std::size_t iw = 0; iw < walls_.size(); ++iw) {
    const Wall<dim>& w = walls_[iw];
    for (std::size_t k = 0; k < n; ++k) {
      const double gap = (x_[k] + dt * v_[k] - w.point).dot(w.normal);
      int& held = on_wall_[iw * n + k];
      if (!(gap < 0) && !held) continue;
      held = w.symmetry;
      const double dv_n = -gap / dt;
      const Vec<dim> q = v_[k];
      v_[k] += dv_n * w.normal;
      if (w.friction > 0) {
        const Vec<dim> vt = v_[k] - v_[k].dot(w.normal) * w.normal;
        const double speed = vt.norm();
        if (speed > 0) v_[k] -= std::min(1.0, w.friction * dv_n / speed) * vt;
      }
      wall_energy_ += 0.5 * m_[k] * (q - v_[k]).dot(q + v_[k] - dt * a_[k]);
    }
  }
}

template <int dim>
std::vector<Vec<dim>> Solid<dim>::predicted_velocities(double dt) const {
  const std::size_t n = x_.size();
  std::vector<Vec<dim>> out(n);
  for (std::size_t k = 0; k < n; ++k)
    out[k] = v_[k] + dt * a_[k];
  for (std::size_t iw = 0; iw < walls_.size(); ++iw) {
    const Wall<dim>& w = walls_[iw];
    for (std::size_t k = 0; k < n; ++k) {
      const double vn = out[k].dot(w.normal);
      if (on_wall_[iw * n + k] || (vn < 0 && (x_[k] - w.point).dot(w.normal) <= wall_tolerance_))
        out[k] -= vn * w.normal;
    }
  }
  return out;
}

template <int dim>
void Solid<dim>::advance(double dt) {
  begin_step(dt);
  update_elements(dt);
  end_step(dt);
}

template <int dim>
void Solid<dim>::begin_step(double dt) {
  const double hdt = 0.5 * dt;
  const long n = long(x_.size());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k)
    v_[k] += hdt * a_[k];
  apply_walls(dt);
  v_mid_ = v_;
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k)
    x_[k] += dt * v_[k];
}

template <int dim>
void Solid<dim>::update_elements(double dt) {
  compute_forces(dt);
}

template <int dim>
void Solid<dim>::end_step(double dt) {
  const double hdt = 0.5 * dt;
  const long n = long(x_.size());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k)
    v_[k] += hdt * a_[k];
  ++steps_;
}

template <int dim>
void Solid<dim>::move_nodes(const std::vector<Vec<dim>>& velocity, double dt) {
  if (velocity.size() != x_.size())
    throw std::invalid_argument("move_nodes: one velocity per node");
  v_ = velocity;
  v_mid_ = v_;
  for (std::size_t k = 0; k < x_.size(); ++k)
    x_[k] += dt * v_[k];
  compute_forces(dt);
  ++steps_;
}

template <int dim>
StepVote Solid<dim>::stable_time_step() const {
  StepVote vote{std::numeric_limits<double>::infinity(), "none", -1};
  for (std::size_t c = 0; c < dt_cell_.size(); ++c)
    if (alive_[c] && opt_.cfl * dt_cell_[c] < vote.dt)
      vote = {opt_.cfl * dt_cell_[c], "element CFL", long(c)};
  return vote;
}

template <int dim>
FemTotals<dim> Solid<dim>::totals() const {
  FemTotals<dim> t;
  for (std::size_t k = 0; k < x_.size(); ++k) {
    t.mass += m_[k];
    t.momentum += m_[k] * v_[k];
    t.momentum_scale += m_[k] * v_[k].norm();
    // the leapfrog's own kinetic energy, 1/2 m v^{n-1/2} . v^{n+1/2} with v^{n+1/2} = 2 v^n -
    // v^{n-1/2} (Hairer, Lubich & Wanner's modified energy; exactly conserved with U for linear
    // elasticity, where 1/2 m |v^n|^2 is not: it counts the front's high-frequency ringing at
    // O((omega dt)^2))
    const Vec<dim>& vm = v_mid_.empty() ? v_[k] : v_mid_[k];
    t.kinetic += 0.5 * m_[k] * vm.dot(2.0 * v_[k] - vm);
  }
  for (std::size_t c = 0; c < mass_.size(); ++c)
    if (alive_[c]) t.internal += mass_[c] * e_[c];
  t.walls = wall_energy_;
  return t;
}

template <int dim>
std::size_t Solid<dim>::n_alive() const {
  return std::size_t(std::count(alive_.begin(), alive_.end(), 1));
}

template <int dim>
auto Solid<dim>::gauss_points(std::size_t c) const -> std::array<GaussPoint, qpoints_per_cell> {
  std::array<GaussPoint, qpoints_per_cell> out;
  for (int q = 0; q < qpoints_per_cell; ++q) {
    auto& g = out[q];
    g.x = Vec<dim>::Zero();
    g.v = Vec<dim>::Zero();
    g.J = Eigen::Matrix<double, dim, dim>::Zero();
    for (int a = 0; a < nodes_per_cell; ++a) {
      const int k = cell_nodes_[c][a];
      g.x += ref_value_[q][a] * x_[k];
      g.v += ref_value_[q][a] * v_[k];
      materials::add_outer(g.J, x_[k], ref_grad_[q][a]);
    }
    g.mass = qp_mass_[c][q];
  }
  return out;
}

template <int dim>
auto Solid<dim>::sub_cells(std::size_t c) const -> std::array<SubCell, qpoints_per_cell> {
  using MatD = Eigen::Matrix<double, dim, dim>;
  std::array<SubCell, qpoints_per_cell> out;
  for (int q = 0; q < qpoints_per_cell; ++q) {
    auto& s = out[q];
    s.x = Vec<dim>::Zero();
    s.v = Vec<dim>::Zero();
    s.J = MatD::Zero();
    for (int a = 0; a < nodes_per_cell; ++a) {
      const int k = cell_nodes_[c][a];
      s.x += sub_value_[q][a] * x_[k];
      s.v += sub_value_[q][a] * v_[k];
      materials::add_outer(s.J, x_[k], sub_grad_[q][a]);
    }
    // the sub-cell's volume: its own Gauss rule, weights scaled by its share 2^-dim
    s.volume = 0;
    for (int g = 0; g < qpoints_per_cell; ++g) {
      MatD J = MatD::Zero();
      for (int a = 0; a < nodes_per_cell; ++a)
        materials::add_outer(J, x_[cell_nodes_[c][a]], sub_quad_grad_[q][g][a]);
      s.volume += J.determinant() * ref_weight_[g] / qpoints_per_cell;
    }
  }
  return out;
}

template <int dim>
double Solid<dim>::kinetic_share(std::size_t c) const {
  double k = 0;
  for (int a = 0; a < nodes_per_cell; ++a) {
    const int n = cell_nodes_[c][a];
    const Vec<dim>& vm = v_mid_.empty() ? v_[n] : v_mid_[n];
    k += 0.5 * node_mass_share_[c][a] * vm.dot(2.0 * v_[n] - vm);
  }
  return k;
}

template <int dim>
auto Solid<dim>::node_state(std::size_t k) const -> NodeState {
  NodeState out;
  double weight = 0, largest = 0;
  for (const auto& [c, a] : node_cells_[k]) {
    if (!alive_[c]) continue;
    const double w = node_mass_share_[c][a];
    out.rho += w * rho_[c];
    out.p += w * p_[c];
    out.c += w * c_[c];
    out.s += w * mean_deviatoric_stress(std::size_t(c));
    weight += w;
    if (w > largest) {
      largest = w;
      out.material = cell_material(std::size_t(c));
    }
  }
  if (weight > 0) {
    out.rho /= weight;
    out.p /= weight;
    out.c /= weight;
    out.s /= weight;
  }
  return out;
}

template <int dim>
Vec<dim> Solid<dim>::momentum_share(std::size_t c) const {
  Vec<dim> p = Vec<dim>::Zero();
  for (int a = 0; a < nodes_per_cell; ++a)
    p += node_mass_share_[c][a] * v_[cell_nodes_[c][a]];
  return p;
}

template <int dim>
void Solid<dim>::remove_element(std::size_t c) {
  if (!alive_[c]) return;
  alive_[c] = 0;
  live_.erase(std::lower_bound(live_.begin(), live_.end(), long(c)));
  for (int a = 0; a < nodes_per_cell; ++a) {
    const int k = cell_nodes_[c][a];
    m_[k] -= node_mass_share_[c][a];
    f_int_[k] -= cell_force_[c][a];
    cell_force_[c][a] = Vec<dim>::Zero();
    bool orphan = true;
    for (const auto& [other, local] : node_cells_[k])
      orphan = orphan && !alive_[other];
    if (orphan) { // (only round-off was left)
      m_[k] = 0;
      f_int_[k] = Vec<dim>::Zero();
    }
    update_acceleration(std::size_t(k));
  }
}

template <int dim>
FemSnapshot<dim> Solid<dim>::snapshot() const {
  FemSnapshot<dim> s{x_,     v_,         a_,       v_mid_,       volume_,  rho_, e_, p_,
                     c_,     jac_ratio_, dt_cell_, dt_cell0_,    {},       {},   {}, m_,
                     alive_, f_ext_,     steps_,   wall_energy_, on_wall_, {},   q_, {}};
  for (const auto& f : cell_force_)
    s.cell_force.insert(s.cell_force.end(), f.begin(), f.end());
  for (const auto* h : qp_) {
    s.qp_s.push_back(h->s);
    s.qp_eps_p.push_back(h->eps_p);
    s.qp_T.push_back(h->T);
  }
  for (const auto& nodes : cell_nodes_)
    s.cell_nodes.insert(s.cell_nodes.end(), nodes.begin(), nodes.end());
  return s;
}

template <int dim>
void Solid<dim>::restore(const FemSnapshot<dim>& s) {
  const std::size_t nn = x_.size(), nc = cell_nodes_.size(), nq = qp_.size();
  auto check = [](std::size_t got, std::size_t want, const char* what) {
    if (got != want)
      throw std::invalid_argument(std::string("restart: the checkpoint has ") +
                                  std::to_string(got) + " " + what + ", the scene " +
                                  std::to_string(want));
  };
  for (const auto* v : {&s.x, &s.v, &s.a})
    check(v->size(), nn, "node values");
  if (!s.v_mid.empty()) check(s.v_mid.size(), nn, "node values");
  for (const auto* v :
       {&s.volume, &s.rho, &s.e, &s.p, &s.c, &s.q, &s.jac_ratio, &s.dt_cell, &s.dt_cell0})
    check(v->size(), nc, "element values");
  check(s.qp_s.size(), nq, "Gauss-point values");
  check(s.qp_eps_p.size(), nq, "Gauss-point values");
  check(s.qp_T.size(), nq, "Gauss-point values");
  check(s.node_mass.size(), nn, "node masses");
  check(s.alive.size(), nc, "element flags");
  if (!s.f_ext.empty()) check(s.f_ext.size(), nn, "external forces");
  check(s.on_wall.size(), on_wall_.size(), "wall-node flags");
  if (!s.cell_force.empty()) check(s.cell_force.size(), nc * nodes_per_cell, "element forces");
  // the same mesh: each element on the same nodes, with the same mass (a mesh of other
  // subdivisions or size can have as many nodes and elements)
  check(s.cell_nodes.size(), nc * nodes_per_cell, "element-node entries");
  for (std::size_t c = 0; c < nc; ++c) {
    auto fail = [&](const std::string& what) {
      throw std::invalid_argument("restart: element " + std::to_string(c) + " " + what +
                                  ": the checkpoint's mesh is not the scene's");
    };
    for (int a = 0; a < nodes_per_cell; ++a)
      if (s.cell_nodes[c * nodes_per_cell + std::size_t(a)] != cell_nodes_[c][std::size_t(a)])
        fail("joins other nodes");
    // (a density or volume that is not positive and finite is the state's guard's to name)
    const double m = s.rho[c] * s.volume[c];
    if (std::isfinite(m) && s.rho[c] > 0 && s.volume[c] > 0 &&
        !(std::abs(m - mass_[c]) <= 1e-9 * mass_[c]))
      fail("has mass " + std::to_string(m) + " kg, in the scene " + std::to_string(mass_[c]));
    if (s.alive[c] != 0 && s.alive[c] != 1) fail("has an alive flag other than 0 or 1");
  }
  for (std::size_t k = 0; k < nn; ++k)
    if (!(s.node_mass[k] >= 0))
      throw std::invalid_argument("restart: node " + std::to_string(k) + " has mass " +
                                  std::to_string(s.node_mass[k]) + " in the checkpoint");
  x_ = s.x;
  v_ = s.v;
  a_ = s.a;
  v_mid_ = s.v_mid;
  volume_ = s.volume;
  rho_ = s.rho;
  e_ = s.e;
  p_ = s.p;
  c_ = s.c;
  q_ = s.q;
  jac_ratio_ = s.jac_ratio;
  dt_cell_ = s.dt_cell;
  dt_cell0_ = s.dt_cell0;
  m_ = s.node_mass;
  alive_ = s.alive;
  update_live();
  f_ext_ = s.f_ext;
  for (std::size_t k = 0; k < nn; ++k) // until the next update (removals use it)
    f_int_[k] = m_[k] * a_[k] - (f_ext_.empty() ? Vec<dim>::Zero() : f_ext_[k]);
  for (std::size_t k = 0; k < nq; ++k) {
    qp_[k]->s = s.qp_s[k];
    qp_[k]->eps_p = s.qp_eps_p[k];
    qp_[k]->T = s.qp_T[k];
  }
  // each element's forces (a removal takes them off its nodes, and an element that fails in the
  // next step gives up their work): as saved, or else the present stress on the present mesh
  for (std::size_t c = 0; c < nc; ++c) {
    if (!alive_[c] || !s.cell_force.empty()) {
      for (int a = 0; a < nodes_per_cell; ++a)
        cell_force_[c][a] =
            alive_[c] ? s.cell_force[c * nodes_per_cell + std::size_t(a)] : Vec<dim>::Zero();
      continue;
    }
    std::array<Vec<dim>, nodes_per_cell> X;
    for (int a = 0; a < nodes_per_cell; ++a)
      X[a] = x_[cell_nodes_[c][a]];
    CellGradients grad;
    std::array<double, qpoints_per_cell> dV;
    cell_geometry(X, grad, dV);
    for (int q = 0; q < qpoints_per_cell; ++q)
      dV[q] *= ref_weight_[q];
    assemble_cell_force(c, grad, dV);
  }
  steps_ = s.steps;
  wall_energy_ = s.wall_energy;
  on_wall_ = s.on_wall;
}

template <int dim>
void Solid<dim>::check_finite() const {
  // every node once, then every element with its nodes' verdicts: the first bad element in order
  const long n_nodes = long(x_.size()), n_cells = long(cell_nodes_.size());
  std::vector<char> node_ok(x_.size());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n_nodes; ++k)
    node_ok[k] = x_[k].allFinite() && v_[k].allFinite();
  const long n_live = long(live_.size());
  long first_bad = n_cells;
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (long i = 0; i < n_live; ++i) {
    const long c = live_[std::size_t(i)];
    if (c > first_bad) continue;
    bool ok = std::isfinite(e_[c]) && std::isfinite(p_[c]) && rho_[c] > 0;
    for (int a = 0; a < nodes_per_cell && ok; ++a)
      ok = node_ok[cell_nodes_[c][a]];
    for (int q = 0; q < qpoints_per_cell && ok; ++q)
      ok = history(std::size_t(c), q).s.allFinite();
    if (!ok) first_bad = std::min(first_bad, c);
  }
  if (first_bad == n_cells) return;
  const std::size_t c = std::size_t(first_bad);
  throw ElementError("non-finite state in element " + std::to_string(c) + " (rho = " +
                         std::to_string(rho_[c]) + ", e = " + std::to_string(e_[c]) + ")",
                     first_bad);
}

template <int dim>
template <class T>
T Solid<dim>::qp_mean(std::size_t c, T QuadraturePointHistory::*field) const {
  T sum = history(c, 0).*field;
  for (int q = 1; q < qpoints_per_cell; ++q)
    sum += history(c, q).*field;
  return sum / double(qpoints_per_cell);
}

template <int dim>
Mat3 Solid<dim>::mean_deviatoric_stress(std::size_t c) const {
  return qp_mean(c, &QuadraturePointHistory::s);
}

template <int dim>
double Solid<dim>::mean_plastic_strain(std::size_t c) const {
  return qp_mean(c, &QuadraturePointHistory::eps_p);
}

template <int dim>
double Solid<dim>::mean_temperature(std::size_t c) const {
  return qp_mean(c, &QuadraturePointHistory::T);
}

template <int dim>
void Solid<dim>::write_vtu(std::ostream& file, double time, long step) {
  // the mesh takes the nodes' present positions (the triangulation is only geometry for DataOut)
  for (const auto& cell : tria_.active_cell_iterators())
    for (unsigned a = 0; a < nodes_per_cell; ++a)
      cell->vertex(a) = to_point<dim>(x_[cell->vertex_index(a)]);

  dealii::Vector<double> velocity(dof_handler_.n_dofs());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (unsigned a = 0; a < nodes_per_cell; ++a)
      for (unsigned d = 0; d < dim; ++d)
        velocity[cell->vertex_dof_index(a, d)] = v_[cell->vertex_index(a)][d];

  const std::size_t n = n_cells();
  std::vector<std::pair<std::string, dealii::Vector<double>>> fields;
  auto field = [&](const std::string& name, auto value) {
    dealii::Vector<double> f(n);
    for (std::size_t c = 0; c < n; ++c)
      f[c] = value(c);
    fields.emplace_back(name, std::move(f));
  };
  field("pressure_Pa", [&](std::size_t c) { return p_[c]; });
  field("density_kg_per_m3", [&](std::size_t c) { return rho_[c]; });
  field("internal_energy_J_per_kg", [&](std::size_t c) { return e_[c]; });
  field("von_mises_Pa",
        [&](std::size_t c) { return materials::von_mises(mean_deviatoric_stress(c)); });
  field("plastic_strain", [&](std::size_t c) { return mean_plastic_strain(c); });
  field("temperature_K", [&](std::size_t c) { return mean_temperature(c); });
  field("jacobian_ratio", [&](std::size_t c) { return jac_ratio_[c]; });
  field("time_step_ratio", [&](std::size_t c) { return time_step_ratio(c); });
  field("material", [&](std::size_t c) { return double(cell_material(c)); });
  field("alive", [&](std::size_t c) { return double(alive_[c]); });
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      field(std::string("stress_") + "xyz"[i] + "xyz"[j] + "_Pa", [&, i, j](std::size_t c) {
        return mean_deviatoric_stress(c)(i, j) - (i == j ? p_[c] : 0.0);
      });

  dealii::DataOut<dim> out;
  out.attach_dof_handler(dof_handler_);
  // converted elements are particles now: the live mesh only
  out.set_cell_selection([this](const typename dealii::Triangulation<dim>::cell_iterator& cell) {
    return cell->is_active() && alive_[cell->active_cell_index()] != 0;
  });
  const std::vector<std::string> names(dim, "velocity_m_per_s");
  const std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation> kinds(
      dim, dealii::DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(velocity, names, dealii::DataOut<dim>::type_dof_data, kinds);
  for (const auto& [name, f] : fields)
    out.add_data_vector(f, name, dealii::DataOut<dim>::type_cell_data);
  out.build_patches();
  out.set_flags(dealii::DataOutBase::VtkFlags(time, unsigned(step)));
  out.write_vtu(file);
}

template class Solid<2>;
template class Solid<3>;

} // namespace fem
