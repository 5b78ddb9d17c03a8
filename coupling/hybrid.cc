/**
 * @file coupling/hybrid.cc
 * @brief The hybrid FE–particle step (see hybrid.h).
 */
#include "coupling/hybrid.h"

#include <cmath>
#include <limits>

namespace coupling {

template <int dim>
Hybrid<dim>::Hybrid(fem::Solid<dim>& solid, sph::ParticleSystem<dim>& particles,
                    HybridOptions options)
    : solid_(solid), particles_(particles), opt_(options) {}

template <int dim>
void Hybrid<dim>::update_interface(double dt_predict) {
  iface_nodes_.clear();
  sph::Particles<dim> points;
  // no particles, no interface: the mesh runs as it would alone
  if (particles_.n_real() == 0) {
    particles_.set_interface(points);
    return;
  }
  const auto& m = solid_.nodal_masses();
  for (std::size_t k = 0; k < solid_.n_nodes(); ++k)
    if (m[k] > 0) iface_nodes_.push_back(int(k));
  points.resize(iface_nodes_.size());
  for (std::size_t j = 0; j < iface_nodes_.size(); ++j) {
    const std::size_t k = std::size_t(iface_nodes_[j]);
    const auto st = solid_.node_state(k);
    points.x[j] = solid_.positions()[k];
    points.v[j] = solid_.velocities()[k] + dt_predict * solid_.accelerations()[k];
    points.m[j] = m[k];
    points.rho[j] = st.rho;
    points.p[j] = st.p;
    points.c[j] = st.c;
    points.s[j] = st.s;
    points.material[j] = st.material;
    points.origin[j] = int(k);
    points.h[j] = opt_.convert.h_over_dx * std::pow(m[k] / st.rho, 1.0 / dim);
  }
  particles_.set_interface(points);
}

template <int dim>
void Hybrid<dim>::apply_reactions() {
  const auto& f = particles_.interface_forces();
  const auto& pw = particles_.interface_power();
  power_.assign(solid_.n_nodes(), 0.0);
  if (iface_nodes_.empty()) {
    solid_.set_external_forces({});
    return;
  }
  std::vector<fem::Vec<dim>> forces(solid_.n_nodes(), fem::Vec<dim>::Zero());
  for (std::size_t j = 0; j < iface_nodes_.size(); ++j) {
    forces[std::size_t(iface_nodes_[j])] = f[j];
    power_[std::size_t(iface_nodes_[j])] = pw[j];
  }
  solid_.set_external_forces(std::move(forces));
}

template <int dim>
void Hybrid<dim>::deposit(double hdt) {
  double sum = 0;
  std::vector<double> energy(power_.size());
  for (std::size_t k = 0; k < power_.size(); ++k) {
    energy[k] = hdt * power_[k];
    sum += energy[k];
  }
  if (sum == 0 && iface_nodes_.empty()) return;
  solid_.add_nodal_energy(energy);
  heat_ += sum;
}

template <int dim>
void Hybrid<dim>::initialise() {
  solid_.initialise();
  update_interface(0.0);
  particles_.initialise();
  apply_reactions();
  convert(0.0, 0);
}

template <int dim>
HybridVote Hybrid<dim>::stable_time_step() const {
  const auto fe = solid_.stable_time_step();
  HybridVote vote{fe.dt, fe.reason, "element " + std::to_string(fe.index)};
  if (particles_.n_real() > 0) {
    const auto pv = particles_.stable_time_step();
    if (pv.dt < vote.dt) vote = {pv.dt, pv.reason, "particle " + std::to_string(pv.index)};
  }
  return vote;
}

template <int dim>
void Hybrid<dim>::advance(double dt, double t_end, long step) {
  const double hdt = 0.5 * dt;
  if (particles_.n_real() == 0) {
    solid_.advance(dt);
  } else {
    const std::vector<fem::Vec<dim>> f_old = particles_.interface_forces();
    const std::vector<int> nodes_old = iface_nodes_;
    deposit(hdt);
    particles_.begin_step(dt);
    solid_.begin_step(dt);
    const std::vector<fem::Vec<dim>> v_mid = solid_.velocities();
    solid_.update_elements(dt);
    update_interface(hdt);
    particles_.end_step(dt);
    apply_reactions();
    deposit(hdt);
    solid_.end_step(dt);
    // the work of the interface forces on the nodes over the step (trapezoidal in the force)
    const auto& f_new = particles_.interface_forces();
    for (std::size_t j = 0; j < nodes_old.size(); ++j)
      work_ += hdt * f_old[j].dot(v_mid[std::size_t(nodes_old[j])]);
    for (std::size_t j = 0; j < iface_nodes_.size(); ++j)
      work_ += hdt * f_new[j].dot(v_mid[std::size_t(iface_nodes_[j])]);
  }
  convert(t_end, step);
}

template <int dim>
std::string Hybrid<dim>::criterion(std::size_t c, const std::vector<char>& failed) const {
  const auto& k = opt_.criteria;
  if (failed[c]) return "inverted";
  if (k.plastic_strain > 0 && solid_.mean_plastic_strain(c) > k.plastic_strain)
    return "plastic strain";
  if (k.jacobian_ratio > 0 && solid_.jacobian_ratio(c) < k.jacobian_ratio) return "jacobian ratio";
  if (k.time_step_ratio > 0 && solid_.time_step_ratio(c) < k.time_step_ratio) return "time step";
  return "";
}

template <int dim>
std::size_t Hybrid<dim>::convert(double t, long step) {
  std::vector<char> failed(solid_.n_cells(), 0);
  for (const long c : solid_.failed_elements())
    failed[std::size_t(c)] = 1;
  std::vector<std::size_t> cells;
  std::vector<std::string> why;
  for (std::size_t c = 0; c < solid_.n_cells(); ++c) {
    if (!solid_.alive(c)) continue;
    auto w = criterion(c, failed);
    if (w.empty()) continue;
    cells.push_back(c);
    why.push_back(std::move(w));
  }
  convert_now(cells, why, t, step);
  return cells.size();
}

template <int dim>
void Hybrid<dim>::convert_elements(const std::vector<std::size_t>& cells, double t, long step,
                                   const std::string& criterion) {
  std::vector<std::size_t> live;
  for (const std::size_t c : cells)
    if (solid_.alive(c)) live.push_back(c);
  convert_now(live, std::vector<std::string>(live.size(), criterion), t, step);
}

template <int dim>
void Hybrid<dim>::convert_now(const std::vector<std::size_t>& cells,
                              const std::vector<std::string>& why, double t, long step) {
  if (cells.empty()) return;
  sph::Particles<dim> born;
  for (std::size_t n = 0; n < cells.size(); ++n) {
    const auto before = solid_.totals();
    ConvertOptions co = opt_.convert;
    co.time = t;
    const auto p = convert_element(solid_, cells[n], co);
    const auto after = solid_.totals();
    ConversionEvent ev;
    ev.element = long(cells[n]);
    ev.time = t;
    ev.step = step;
    ev.criterion = why[n];
    ev.particles = int(p.size());
    ev.mass_before = before.mass - after.mass;
    ev.energy_before = before.total() - after.total();
    for (int d = 0; d < dim; ++d)
      ev.momentum_before[std::size_t(d)] = before.momentum[d] - after.momentum[d];
    for (std::size_t i = 0; i < p.size(); ++i) {
      ev.mass_after += p.m[i];
      ev.energy_after += p.m[i] * (0.5 * p.v[i].squaredNorm() + p.e[i]);
      ev.momentum_scale += p.m[i] * p.v[i].norm();
      for (int d = 0; d < dim; ++d)
        ev.momentum_after[std::size_t(d)] += p.m[i] * p.v[i][d];
    }
    log_.push_back(ev);
    const std::size_t first = born.size();
    born.resize(first + p.size());
    if (!p.H.empty()) born.H.resize(born.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      born.assign(first + i, p, i);
  }
  born.n_real = born.size();
  // the interface as the particles will see it (there may have been none before)
  if (particles_.n_real() == 0) {
    particles_.add_particles(born);
    update_interface(0.0);
    particles_.refresh_rates();
  } else {
    update_interface(0.0);
    particles_.add_particles(born);
  }
  apply_reactions();
}

template <int dim>
HybridTotals<dim> Hybrid<dim>::totals() const {
  const auto fe = solid_.totals();
  const auto pt = particles_.totals();
  HybridTotals<dim> t;
  t.mass = fe.mass + pt.mass;
  t.kinetic = fe.kinetic + pt.kinetic;
  t.internal = fe.internal + pt.internal;
  t.momentum = fe.momentum + pt.momentum;
  t.momentum_scale = fe.momentum_scale + pt.momentum_scale;
  return t;
}

template class Hybrid<2>;
template class Hybrid<3>;

} // namespace coupling
