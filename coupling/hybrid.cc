/**
 * @file coupling/hybrid.cc
 * @brief The hybrid FE–particle step (see hybrid.h).
 */
#include "coupling/hybrid.h"

#include "sph/kernel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <unordered_map>

namespace coupling {

namespace {

/// The multilinear shape function a at reference coordinates xi (deal.II's vertex order).
template <int dim>
double shape(const fem::Vec<dim>& xi, int a) {
  double w = 1;
  for (int d = 0; d < dim; ++d)
    w *= (a >> d) & 1 ? xi[d] : 1 - xi[d];
  return w;
}

/// Where interface point q of an element sits in reference coordinates: sub-cell q's centre
/// (1/4 or 3/4 along each axis, bit d of q choosing; the Gauss points' order), or for
/// q = 2^dim the element's centre.
template <int dim>
fem::Vec<dim> reference_point(int q) {
  fem::Vec<dim> xi;
  for (int d = 0; d < dim; ++d)
    xi[d] = q == fem::Solid<dim>::qpoints_per_cell ? 0.5 : (q >> d) & 1 ? 0.75 : 0.25;
  return xi;
}

/// Element c's reference map at xi: the position, and its Jacobian.
template <int dim>
fem::Vec<dim> position(const fem::Solid<dim>& solid, std::size_t c, const fem::Vec<dim>& xi) {
  fem::Vec<dim> x = fem::Vec<dim>::Zero();
  for (int a = 0; a < fem::Solid<dim>::nodes_per_cell; ++a)
    x += shape<dim>(xi, a) * solid.positions()[std::size_t(solid.cell_nodes(c)[std::size_t(a)])];
  return x;
}

template <int dim>
Eigen::Matrix<double, dim, dim> jacobian(const fem::Solid<dim>& solid, std::size_t c,
                                         const fem::Vec<dim>& xi) {
  Eigen::Matrix<double, dim, dim> J = Eigen::Matrix<double, dim, dim>::Zero();
  for (int a = 0; a < fem::Solid<dim>::nodes_per_cell; ++a) {
    fem::Vec<dim> grad;
    for (int d = 0; d < dim; ++d) {
      double g = (a >> d) & 1 ? 1.0 : -1.0;
      for (int e = 0; e < dim; ++e)
        if (e != d) g *= (a >> e) & 1 ? xi[e] : 1 - xi[e];
      grad[d] = g;
    }
    materials::add_outer(J, solid.positions()[std::size_t(solid.cell_nodes(c)[std::size_t(a)])],
                         grad);
  }
  return J;
}

} // namespace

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
  // (node_support_: the interface points' reach at the last evaluation, an ellipse's longest)
  support_sel_ = std::max({particles_.largest_support(), sph::CubicSpline<dim>::support * h_node,
                           sph::CubicSpline<dim>::support * h_born, node_support_});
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
int Hybrid<dim>::point_nodes(std::size_t j, std::array<int, fem::Solid<dim>::nodes_per_cell>& nodes,
                             std::array<double, fem::Solid<dim>::nodes_per_cell>& weights) const {
  constexpr int nn = fem::Solid<dim>::nodes_per_cell;
  const int origin = iface_nodes_[j];
  if (opt_.interface == InterfacePoints::nodes) {
    nodes[0] = origin;
    weights[0] = 1;
    return 1;
  }
  nodes = solid_.cell_nodes(std::size_t(origin / point_stride));
  const fem::Vec<dim> xi = reference_point<dim>(origin % point_stride);
  for (int a = 0; a < nn; ++a)
    weights[std::size_t(a)] = shape<dim>(xi, a);
  return nn;
}

template <int dim>
fem::Vec<dim> Hybrid<dim>::at_point(std::size_t j, const std::vector<fem::Vec<dim>>& nodal) const {
  std::array<int, fem::Solid<dim>::nodes_per_cell> nodes;
  std::array<double, fem::Solid<dim>::nodes_per_cell> w;
  const int n = point_nodes(j, nodes, w);
  fem::Vec<dim> out = fem::Vec<dim>::Zero();
  for (int a = 0; a < n; ++a)
    out += w[std::size_t(a)] * nodal[std::size_t(nodes[std::size_t(a)])];
  return out;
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
  double support = 0;
  node_v_ = solid_.predicted_velocities(dt_predict);
  point_v_.clear();
  point_jinv_.clear();
  if (opt_.interface == InterfacePoints::nodes) {
    for (const int k : near_nodes_)
      if (m[std::size_t(k)] > 0) iface_nodes_.push_back(k);
    points.resize(iface_nodes_.size());
    for (std::size_t j = 0; j < iface_nodes_.size(); ++j) {
      const std::size_t k = std::size_t(iface_nodes_[j]);
      const auto st = solid_.node_state(k);
      points.x[j] = solid_.positions()[k];
      points.v[j] = node_v_[k];
      points.m[j] = m[k];
      points.rho[j] = st.rho;
      points.p[j] = st.p;
      points.c[j] = st.c;
      points.s[j] = st.s;
      points.material[j] = st.material;
      points.origin[j] = int(k);
      points.h[j] = opt_.convert.h_over_dx * std::pow(m[k] / st.rho, 1.0 / dim);
    }
  } else {
    // the sub-cells of every live element with a node near the particles (or, where elements
    // convert into one particle each, the element's centre)
    constexpr int nq = fem::Solid<dim>::qpoints_per_cell, nn = fem::Solid<dim>::nodes_per_cell;
    const bool whole = opt_.convert.per_element == 1;
    std::vector<char> near(solid_.n_nodes(), 0);
    for (const int k : near_nodes_)
      near[std::size_t(k)] = 1;
    std::vector<std::size_t> chosen;
    for (std::size_t c = 0; c < solid_.n_cells(); ++c) {
      if (!solid_.alive(c)) continue;
      bool any = false;
      for (const int k : solid_.cell_nodes(c))
        any = any || near[std::size_t(k)];
      if (any) chosen.push_back(c);
    }
    // each element's points in their slots, in parallel: the same points for any number of threads
    const int per = whole ? 1 : nq;
    const std::size_t n_points = chosen.size() * std::size_t(per);
    points.resize(n_points);
    if (opt_.convert.asph) points.H.resize(n_points);
    iface_nodes_.resize(n_points);
    point_jinv_.resize(n_points);
    point_v_.resize(n_points);
#pragma omp parallel for schedule(static)
    for (long e = 0; e < long(chosen.size()); ++e) {
      const std::size_t c = chosen[std::size_t(e)];
      const auto cells = solid_.sub_cells(c);
      double volume = 0;
      for (const auto& sc : cells)
        volume += sc.volume;
      for (int r = 0; r < per; ++r) {
        const int q = whole ? nq : r;
        const std::size_t j = std::size_t(e) * std::size_t(per) + std::size_t(r);
        iface_nodes_[j] = int(c) * point_stride + q;
        if (whole) {
          points.x[j] = fem::Vec<dim>::Zero();
          for (const int k : solid_.cell_nodes(c))
            points.x[j] += solid_.positions()[std::size_t(k)] / nn;
          points.m[j] = solid_.cell_mass(c);
          points.s[j] = solid_.mean_deviatoric_stress(c);
          point_jinv_[j] = jacobian(solid_, c, reference_point<dim>(nq)).inverse();
        } else {
          const auto& sc = cells[std::size_t(q)];
          points.x[j] = sc.x;
          points.m[j] = solid_.cell_mass(c) * sc.volume / volume;
          points.s[j] = solid_.qp_history(c, q).s;
          point_jinv_[j] = sc.J.inverse();
        }
        points.v[j] = at_point(j, node_v_);
        points.rho[j] = solid_.density(c);
        points.p[j] = solid_.pressure(c);
        points.c[j] = solid_.sound_speed(c);
        points.material[j] = solid_.cell_material(c);
        points.origin[j] = int(c);
        points.h[j] = opt_.convert.h_over_dx * std::pow(points.m[j] / points.rho[j], 1.0 / dim);
        if (opt_.convert.asph)
          points.H[j] =
              whole ? element_smoothing_tensor(solid_, c, opt_.convert.h_over_dx)
                    : sub_cell_smoothing_tensor<dim>(cells[std::size_t(q)], opt_.convert.h_over_dx);
        point_v_[j] = points.v[j];
      }
    }
  }
  particles_.set_interface(points);
  // a point's longest kernel axis reaches, its shortest sets the step
  const auto& axes = particles_.interface_axes();
  node_h_.resize(axes.size());
  for (std::size_t j = 0; j < axes.size(); ++j) {
    node_h_[j] = axes[j][0];
    support = std::max(support, sph::CubicSpline<dim>::support * axes[j][1]);
  }
  node_support_ = support;
}

template <int dim>
void Hybrid<dim>::update_neighbours() {
  if (neighbours_.size() == solid_.n_cells() && neighbours_at_ == log_.size()) return;
  constexpr int nn = fem::Solid<dim>::nodes_per_cell, nf = nn / 2;
  // a face by its sorted nodes; a face two live elements share is inside the mesh
  auto face = [&](std::size_t c, int d, int side) {
    std::array<int, nf> f{};
    int i = 0;
    for (int a = 0; a < nn; ++a)
      if (((a >> d) & 1) == side) f[std::size_t(i++)] = solid_.cell_nodes(c)[std::size_t(a)];
    std::sort(f.begin(), f.end());
    return f;
  };
  std::map<std::array<int, nf>, std::vector<std::pair<int, int>>> owners; // (element, face)
  for (std::size_t c = 0; c < solid_.n_cells(); ++c)
    if (solid_.alive(c))
      for (int f = 0; f < 2 * dim; ++f)
        owners[face(c, f / 2, f % 2)].push_back({int(c), f});
  std::array<int, 2 * dim> none;
  none.fill(-1);
  neighbours_.assign(solid_.n_cells(), none);
  for (const auto& [key, list] : owners)
    if (list.size() == 2) {
      neighbours_[std::size_t(list[0].first)][std::size_t(list[0].second)] = list[1].first;
      neighbours_[std::size_t(list[1].first)][std::size_t(list[1].second)] = list[0].first;
    }
  neighbours_at_ = log_.size();
}

template <int dim>
void Hybrid<dim>::apply_reactions() {
  const auto& f = particles_.interface_forces();
  const auto& pw = particles_.interface_power();
  const bool per_cell = opt_.interface == InterfacePoints::sub_cells;
  power_.assign(per_cell ? solid_.n_cells() : solid_.n_nodes(), 0.0);
  if (iface_nodes_.empty()) {
    forces_.clear();
    solid_.set_external_forces({});
    return;
  }
  forces_ = f;
  std::vector<fem::Vec<dim>> forces(solid_.n_nodes(), fem::Vec<dim>::Zero());
  if (!per_cell) {
    for (std::size_t j = 0; j < iface_nodes_.size(); ++j) {
      forces[std::size_t(iface_nodes_[j])] = f[j];
      power_[std::size_t(iface_nodes_[j])] = pw[j];
    }
    solid_.set_external_forces(std::move(forces));
    return;
  }
  // Sub-cells: each pair's force acts where the line from the point to the particle leaves the
  // live mesh, followed element by element (each element's map linearised, the crossing clamped
  // to it), on the nodes with the shape functions there: on the boundary face, its nodes alone.
  // The mesh's power then differs from the point's side of the pair work by
  // f . (v_point - v_there), which the element takes.
  update_neighbours();
  constexpr int nn = fem::Solid<dim>::nodes_per_cell;
  const auto& px = particles_.particles().x;
  for (std::size_t j = 0; j < iface_nodes_.size(); ++j)
    power_[std::size_t(iface_nodes_[j] / point_stride)] += pw[j];
  // where each pair's force acts (element, reference point), in parallel; then the sums, in the
  // pairs' order: the same for any number of threads
  const auto& pairs = particles_.interface_pairs();
  std::vector<std::pair<std::size_t, fem::Vec<dim>>> there(pairs.size());
#pragma omp parallel for schedule(static)
  for (long p = 0; p < long(pairs.size()); ++p) {
    const auto& pair = pairs[std::size_t(p)];
    const std::size_t j = pair.point;
    const fem::Vec<dim>& target = px[pair.particle];
    // from the point towards the particle, element by element, to the live mesh's boundary (or
    // the element the particle lies in)
    std::size_t cell = std::size_t(iface_nodes_[j] / point_stride);
    fem::Vec<dim> xi = reference_point<dim>(iface_nodes_[j] % point_stride);
    fem::Vec<dim> from = particles_.interface_points().x[j];
    Eigen::Matrix<double, dim, dim> jinv = point_jinv_[j];
    for (int hop = 0;; ++hop) {
      const fem::Vec<dim> dxi = jinv * (target - from);
      double t = 1;
      int exit = -1;
      for (int d = 0; d < dim; ++d) {
        const double td = dxi[d] > 0 ? (1 - xi[d]) / dxi[d] : dxi[d] < 0 ? -xi[d] / dxi[d] : 2;
        if (td < t) t = td, exit = 2 * d + (dxi[d] > 0);
      }
      xi = (xi + t * dxi).cwiseMax(0.0).cwiseMin(1.0);
      if (exit < 0 || hop == 8) break;
      const int next = neighbours_[cell][std::size_t(exit)];
      if (next < 0) break;
      from = position(solid_, cell, xi);
      cell = std::size_t(next);
      xi.setConstant(0.5); // the entry point in the next element's reference coordinates
      for (int it = 0; it < 4; ++it)
        xi += jacobian(solid_, cell, xi).inverse() * (from - position(solid_, cell, xi));
      xi = xi.cwiseMax(0.0).cwiseMin(1.0);
      jinv = jacobian(solid_, cell, xi).inverse();
    }
    there[std::size_t(p)] = {cell, xi};
  }
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto& pair = pairs[p];
    const std::size_t j = pair.point;
    const std::size_t c = std::size_t(iface_nodes_[j] / point_stride);
    const auto& [cell, xi] = there[p];
    const auto& nodes = solid_.cell_nodes(cell);
    fem::Vec<dim> v_there = fem::Vec<dim>::Zero();
    for (int a = 0; a < nn; ++a) {
      const double w = shape<dim>(xi, a);
      const std::size_t k = std::size_t(nodes[std::size_t(a)]);
      forces[k] += w * pair.force;
      v_there += w * node_v_[k];
    }
    power_[c] += pair.force.dot(point_v_[j] - v_there);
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
  if (opt_.interface == InterfacePoints::sub_cells)
    solid_.add_cell_energy(energy);
  else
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
  // an interface point moves like a particle: the particles' acceleration limit, sqrt(h / |a|),
  // with the largest acceleration of the nodes that carry it
  std::array<int, fem::Solid<dim>::nodes_per_cell> nodes;
  std::array<double, fem::Solid<dim>::nodes_per_cell> w;
  for (std::size_t j = 0; j < iface_nodes_.size() && j < forces_.size(); ++j) {
    double a = 0;
    for (int b = 0, n = point_nodes(j, nodes, w); b < n; ++b)
      a = std::max(a, solid_.accelerations()[std::size_t(nodes[std::size_t(b)])].norm());
    if (!(a > 0)) continue;
    const double dt = opt_.cfl * std::sqrt(node_h_[j] / a);
    if (dt < vote.dt)
      vote = {dt, "interface acceleration",
              opt_.interface == InterfacePoints::nodes
                  ? "node " + std::to_string(iface_nodes_[j])
                  : "element " + std::to_string(iface_nodes_[j] / point_stride)};
  }
  return vote;
}

template <int dim>
void Hybrid<dim>::advance(double dt, double t_end, long step) {
  const double hdt = 0.5 * dt;
  if (particles_.n_real() == 0) {
    solid_.advance(dt);
  } else {
    deposit(hdt);
    particles_.begin_step(dt);
    solid_.begin_step(dt);
    // the work of the interface forces on the nodes over the step (trapezoidal in the force, the
    // nodes at their mid-step velocities): the last evaluation's half now, the new one's below
    const std::vector<fem::Vec<dim>> v_mid = solid_.velocities();
    auto add_work = [&] {
      const auto& f = solid_.external_forces();
      for (std::size_t k = 0; k < f.size(); ++k)
        work_ += hdt * f[k].dot(v_mid[k]);
    };
    add_work();
    solid_.update_elements(dt);
    update_interface(hdt);
    particles_.end_step(dt);
    apply_reactions();
    deposit(hdt);
    solid_.end_step(dt);
    add_work();
  }
  convert(t_end, step);
}

template <int dim>
std::string Hybrid<dim>::criterion(std::size_t c, const std::vector<const char*>& failed) const {
  const auto& k = opt_.criteria;
  if (failed[c])
    return failed[c]; // inverted, or refused by its EOS: converts whatever the criteria
  if (k.plastic_strain > 0 && solid_.mean_plastic_strain(c) > k.plastic_strain)
    return "plastic strain";
  if (k.jacobian_ratio > 0 && solid_.jacobian_ratio(c) < k.jacobian_ratio) return "jacobian ratio";
  if (k.time_step_ratio > 0 && solid_.time_step_ratio(c) < k.time_step_ratio) return "time step";
  return "";
}

template <int dim>
std::size_t Hybrid<dim>::convert(double t, long step) {
  std::vector<const char*> failed(solid_.n_cells(), nullptr);
  for (std::size_t k = 0; k < solid_.failed_elements().size(); ++k)
    failed[std::size_t(solid_.failed_elements()[k])] = solid_.failure_reasons()[k];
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
  // an element that fails to convert (its EOS refuses the state) stops the run, after the ones
  // before it in the batch, already gone from the mesh, have had their particles added: the run's
  // last frame and checkpoint then hold all the mass
  std::exception_ptr failure;
  for (std::size_t n = 0; n < cells.size(); ++n) {
    // what the mesh loses, from the element's own shares at its nodes
    const std::size_t c = cells[n];
    const double mass = solid_.cell_mass(c);
    const double energy = solid_.kinetic_share(c) + mass * solid_.internal_energy(c);
    const auto momentum = solid_.momentum_share(c);
    ConvertOptions co = opt_.convert;
    co.time = t;
    sph::Particles<dim> p;
    try {
      p = convert_element(solid_, c, co);
    } catch (...) {
      failure = std::current_exception();
      break;
    }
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
  if (born.size() == 0) { // the batch's first element failed
    if (failure) std::rethrow_exception(failure);
    return;
  }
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
  if (failure) std::rethrow_exception(failure);
}

template <int dim>
EnergyBooks Hybrid<dim>::energy_books() const {
  const auto fe = solid_.totals();
  EnergyBooks b;
  b.mesh = fe.kinetic + fe.internal + fe.walls;
  b.particles = particles_.totals().total();
  b.to_mesh = work_ + heat_;
  for (const auto& ev : log_) {
    b.converted_out += ev.energy_before;
    b.converted_in += ev.energy_after;
  }
  return b;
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
  return {iface_nodes_, near_nodes_, forces_,       power_, node_h_, node_x_sel_, particle_x_sel_,
          support_sel_, margin_,     node_support_, work_,  heat_,   log_,        opt_.interface};
}

template <int dim>
void Hybrid<dim>::restore(const HybridSnapshot<dim>& s) {
  auto name = [](InterfacePoints k) { return k == InterfacePoints::nodes ? "nodes" : "sub-cells"; };
  if (s.interface != opt_.interface)
    throw std::invalid_argument(std::string("restart: the checkpoint's run had Coupling/Interface "
                                            "points = ") +
                                name(s.interface) + ", the scene has " + name(opt_.interface));
  const std::size_t nn = solid_.n_nodes();
  const bool per_cell = opt_.interface == InterfacePoints::sub_cells;
  const std::size_t n_origins = per_cell ? solid_.n_cells() * std::size_t(point_stride) : nn;
  const std::size_t n_power = per_cell ? solid_.n_cells() : nn;
  auto below = [](const std::vector<int>& v, std::size_t n) {
    for (const int k : v)
      if (k < 0 || std::size_t(k) >= n) return false;
    return true;
  };
  if (!below(s.iface_nodes, n_origins) || !below(s.near_nodes, nn) ||
      s.forces.size() != s.iface_nodes.size() || s.node_h.size() != s.iface_nodes.size() ||
      (!s.power.empty() && s.power.size() != n_power) ||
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
