/**
 * @file coupling/hybrid.cc
 * @brief The hybrid FE–particle step (see hybrid.h).
 */
#include "coupling/hybrid.h"

#include "sph/kernel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace coupling {

template <int dim>
Hybrid<dim>::Hybrid(fem::Solid<dim>& solid, sph::ParticleSystem<dim>& particles,
                    HybridOptions options)
    : solid_(solid), particles_(particles), opt_(options) {}

template <int dim>
double Hybrid<dim>::node_h(std::size_t k) const {
  return opt_.convert.h_over_dx *
         std::pow(solid_.nodal_masses()[k] / solid_.node_state(k).rho, 1.0 / dim);
}

template <int dim>
void Hybrid<dim>::select_nodes(const sph::Particles<dim>* born) {
  const auto& m = solid_.nodal_masses();
  const auto& x = solid_.positions();
  const std::size_t n = particles_.n_real();
  // the particles, and those about to be added
  std::vector<sph::Vec<dim>> px(particles_.particles().x.begin(),
                                particles_.particles().x.begin() + long(n));
  double h_node = 0, h_born = 0;
  if (born)
    for (std::size_t i = 0; i < born->size(); ++i) {
      px.push_back(born->x[i]);
      double h = born->h[i];
      if (!born->H.empty()) {
        Eigen::SelfAdjointEigenSolver<sph::MatD<dim>> es(born->H[i], Eigen::EigenvaluesOnly);
        h = es.eigenvalues().maxCoeff();
      }
      h_born = std::max(h_born, h);
    }
  for (std::size_t k = 0; k < solid_.n_nodes(); ++k)
    if (m[k] > 0) h_node = std::max(h_node, node_h(k));
  support_sel_ = std::max({particles_.largest_support(), sph::CubicSpline<dim>::support * h_node,
                           sph::CubicSpline<dim>::support * h_born});
  margin_ = 0.5 * support_sel_;
  const double cell = support_sel_ + margin_;
  // the particles in cells of that size; a node is near if a particle is in its 3^dim cells
  auto key = [&](const Eigen::Matrix<double, dim, 1>& p, const std::array<int, 3>& shift) {
    long long k = 0;
    for (int d = 0; d < dim; ++d)
      k = k * 2000003 + (long long)(std::floor(p[d] / cell)) + shift[std::size_t(d)];
    return k;
  };
  std::unordered_map<long long, std::vector<int>> grid;
  for (std::size_t i = 0; i < px.size(); ++i)
    grid[key(px[i], {0, 0, 0})].push_back(int(i));
  near_nodes_.clear();
  for (std::size_t k = 0; k < solid_.n_nodes(); ++k) {
    if (!(m[k] > 0)) continue;
    bool near = false;
    std::array<int, 3> s{0, 0, 0};
    const int span = dim == 2 ? 9 : 27;
    for (int c = 0; c < span && !near; ++c) {
      s = {c % 3 - 1, (c / 3) % 3 - 1, dim == 3 ? c / 9 - 1 : 0};
      const auto it = grid.find(key(x[k], s));
      if (it == grid.end()) continue;
      for (const int i : it->second)
        if ((px[std::size_t(i)] - x[k]).norm() < cell) {
          near = true;
          break;
        }
    }
    if (near) near_nodes_.push_back(int(k));
  }
  node_x_sel_ = x;
  // (with particles born, the count differs after they are added: chosen again at the next step)
  particle_x_sel_.assign(px.begin(), px.begin() + long(n));
}

template <int dim>
bool Hybrid<dim>::selection_valid() const {
  const std::size_t n = particles_.n_real();
  if (particle_x_sel_.size() != n || node_x_sel_.size() != solid_.n_nodes()) return false;
  double d_node = 0, d_particle = 0;
  const auto& x = solid_.positions();
  for (std::size_t k = 0; k < x.size(); ++k)
    d_node = std::max(d_node, (x[k] - node_x_sel_[k]).squaredNorm());
  const auto& px = particles_.particles().x;
  for (std::size_t i = 0; i < n; ++i)
    d_particle = std::max(d_particle, (px[i] - particle_x_sel_[i]).squaredNorm());
  const double growth = std::max(particles_.largest_support(), node_support_) - support_sel_;
  return std::sqrt(d_node) + std::sqrt(d_particle) + std::max(growth, 0.0) < margin_;
}

template <int dim>
void Hybrid<dim>::update_interface(double dt_predict) {
  iface_nodes_.clear();
  sph::Particles<dim> points;
  // no particles, no interface: the mesh runs as it would alone
  if (particles_.n_real() == 0) {
    particles_.set_interface(points);
    return;
  }
  if (!selection_valid()) select_nodes();
  const auto& m = solid_.nodal_masses();
  for (const int k : near_nodes_)
    if (m[std::size_t(k)] > 0) iface_nodes_.push_back(k);
  points.resize(iface_nodes_.size());
  double support = 0;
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
    support = std::max(support, sph::CubicSpline<dim>::support * points.h[j]);
  }
  node_h_ = points.h;
  node_support_ = support;
  particles_.set_interface(points);
}

template <int dim>
void Hybrid<dim>::apply_reactions() {
  const auto& f = particles_.interface_forces();
  const auto& pw = particles_.interface_power();
  power_.assign(solid_.n_nodes(), 0.0);
  if (iface_nodes_.empty()) {
    forces_.clear();
    solid_.set_external_forces({});
    return;
  }
  forces_ = f;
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
  // an interface node moves like a particle: the particles' acceleration limit, sqrt(h / |a|)
  for (std::size_t j = 0; j < iface_nodes_.size() && j < forces_.size(); ++j) {
    const std::size_t k = std::size_t(iface_nodes_[j]);
    const double a = solid_.accelerations()[k].norm();
    if (!(a > 0)) continue;
    const double dt = opt_.cfl * std::sqrt(node_h_[j] / a);
    if (dt < vote.dt) vote = {dt, "interface acceleration", "node " + std::to_string(k)};
  }
  return vote;
}

template <int dim>
void Hybrid<dim>::advance(double dt, double t_end, long step) {
  const double hdt = 0.5 * dt;
  if (particles_.n_real() == 0) {
    solid_.advance(dt);
  } else {
    const std::vector<fem::Vec<dim>> f_old = forces_;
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
    const auto& f_new = forces_;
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
    // what the mesh loses, from the element's own shares at its nodes
    const std::size_t c = cells[n];
    const double mass = solid_.cell_mass(c);
    const double energy = solid_.kinetic_share(c) + mass * solid_.internal_energy(c);
    const auto momentum = solid_.momentum_share(c);
    ConvertOptions co = opt_.convert;
    co.time = t;
    const auto p = convert_element(solid_, c, co);
    ConversionEvent ev;
    ev.element = long(cells[n]);
    ev.time = t;
    ev.step = step;
    ev.criterion = why[n];
    ev.particles = int(p.size());
    ev.mass_before = mass;
    ev.energy_before = energy;
    for (int d = 0; d < dim; ++d)
      ev.momentum_before[std::size_t(d)] = momentum[d];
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
    // the nodes near the new particles too, before add_particles evaluates the rates with them
    select_nodes(&born);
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
  t.walls = fe.walls;
  t.momentum = fe.momentum + pt.momentum;
  t.momentum_scale = fe.momentum_scale + pt.momentum_scale;
  return t;
}

template <int dim>
HybridSnapshot<dim> Hybrid<dim>::snapshot() const {
  return {iface_nodes_, near_nodes_,   forces_,       power_,       node_h_, node_x_sel_,
          particle_x_sel_, support_sel_, margin_, node_support_, work_,   heat_,
          log_};
}

template <int dim>
void Hybrid<dim>::restore(const HybridSnapshot<dim>& s) {
  const std::size_t nn = solid_.n_nodes();
  auto nodes_ok = [nn](const std::vector<int>& v) {
    for (const int k : v)
      if (k < 0 || std::size_t(k) >= nn) return false;
    return true;
  };
  if (!nodes_ok(s.iface_nodes) || !nodes_ok(s.near_nodes) || s.forces.size() != s.iface_nodes.size() ||
      s.node_h.size() != s.iface_nodes.size() || (!s.power.empty() && s.power.size() != nn) ||
      (!s.node_x_sel.empty() && s.node_x_sel.size() != nn))
    throw std::invalid_argument("restart: the coupling state does not fit the scene's mesh");
  iface_nodes_ = s.iface_nodes;
  near_nodes_ = s.near_nodes;
  forces_ = s.forces;
  power_ = s.power;
  node_h_ = s.node_h;
  node_x_sel_ = s.node_x_sel;
  particle_x_sel_ = s.particle_x_sel;
  support_sel_ = s.support_sel;
  margin_ = s.margin;
  node_support_ = s.node_support;
  work_ = s.work;
  heat_ = s.heat;
  log_ = s.log;
}

template class Hybrid<2>;
template class Hybrid<3>;

} // namespace coupling
