/**
 * @file sph/particle_system.cc
 * @brief The SPH solid (see particle_system.h for the equations).
 */
#include "sph/particle_system.h"

#include "materials/stress_update.h"
#include "sph/kernel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>

namespace sph {

namespace {

/// Adds the wall time of its scope to a counter.
class ScopedTimer {
public:
  explicit ScopedTimer(double& sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

private:
  double& sink_;
  std::chrono::steady_clock::time_point start_;
};

/// Upper-left dim x dim block of the total stress sigma = -p I + s, divided by rho^2.
template <int dim>
MatD<dim> stress_over_rho2(double p, const Mat3& s, double rho) {
  MatD<dim> a = s.template topLeftCorner<dim, dim>();
  a.diagonal().array() -= p;
  return a / (rho * rho);
}

/// A dim-D velocity gradient embedded in 3x3.
template <int dim>
Mat3 embed(const MatD<dim>& l) {
  Mat3 out = Mat3::Zero();
  out.template topLeftCorner<dim, dim>() = l;
  return out;
}

} // namespace

template <int dim>
void ParticleSystem<dim>::ideal_h_update() {
  ScopedTimer timer(times_.g_smoothing);
  using K = CubicSpline<dim>;
  const long n = long(p_.n_real);
  std::vector<MatD<dim>> next(p_.n_real);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    MatD<dim> psi = MatD<dim>::Zero();
    for (const int j : search_.neighbours(i)) {
      const Vec<dim> eta = G_[i] * (p_.x[i] - p_.x[j]);
      const double q2 = eta.squaredNorm();
      if (q2 <= 0 || q2 >= K::support * K::support) continue;
      materials::add_outer(psi, ((K::f(std::sqrt(q2)) / q2) * eta).eval(), eta);
    }
    if (psi.trace() <= 0) { // no neighbours: keep H
      next[i] = p_.H[i];
      continue;
    }
    const MatD<dim> ideal = ideal_smoothing_tensor<dim>(G_[i], psi, p_.m[i] / p_.rho[i], opt_.h_over_dx);
    next[i] = (1 - opt_.ideal_h_blend) * p_.H[i] + opt_.ideal_h_blend * ideal;
  }
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    p_.H[i] = next[i];
    limit_tensor(std::size_t(i));
  }
}

template <int dim>
ParticleSystem<dim>::ParticleSystem(std::vector<materials::Material> materials,
                                    SphOptions options, std::vector<Wall<dim>> walls,
                                    Particles<dim> initial)
    : materials_(std::move(materials)), opt_(options), walls_(std::move(walls)),
      p_(std::move(initial)) {
  for (auto& w : walls_) w.normal.normalize();
  p_.n_real = p_.size();
  for (std::size_t i = 0; i < p_.n_real; ++i)
    if (p_.material[i] < 0 || p_.material[i] >= int(materials_.size()))
      throw std::invalid_argument("particle " + std::to_string(i) + " has material id " +
                                  std::to_string(p_.material[i]) + ", but the scene has " +
                                  std::to_string(materials_.size()) + " materials");
  r_.resize(p_.n_real);
  if (opt_.asph) {
    if (p_.H.size() != p_.size()) {
      p_.H.resize(p_.size());
      for (std::size_t i = 0; i < p_.size(); ++i) p_.H[i] = p_.h[i] * MatD<dim>::Identity();
    }
    r_.resize_tensor(p_.n_real);
    h_lo_.resize(p_.n_real);
    h_hi_.resize(p_.n_real);
    for (std::size_t i = 0; i < p_.n_real; ++i) limit_tensor(i);
  } else {
    p_.H.clear();
  }
  set_h_range(0);
}

template <int dim>
void ParticleSystem<dim>::add_particles(const Particles<dim>& more) {
  const std::size_t n0 = p_.n_real, k = more.size();
  for (std::size_t i = 0; i < k; ++i)
    if (more.material[i] < 0 || more.material[i] >= int(materials_.size()))
      throw std::invalid_argument("added particle " + std::to_string(i) + " has material id " +
                                  std::to_string(more.material[i]) + ", but the scene has " +
                                  std::to_string(materials_.size()) + " materials");
  if (k == 0) return;
  p_.resize(n0); // drop the ghosts
  p_.resize(n0 + k);
  if (opt_.asph) p_.H.resize(n0 + k);
  for (std::size_t i = 0; i < k; ++i) {
    p_.assign(n0 + i, more, i);
    if (opt_.asph) p_.H[n0 + i] = more.H.empty() ? MatD<dim>(more.h[i] * MatD<dim>::Identity()) : more.H[i];
  }
  p_.n_real = n0 + k;
  r_.resize(p_.n_real);
  set_h_range(n0);
  if (opt_.asph) {
    r_.resize_tensor(p_.n_real);
    h_lo_.resize(p_.n_real);
    h_hi_.resize(p_.n_real);
    for (std::size_t i = n0; i < p_.n_real; ++i) limit_tensor(i);
  }
  x_at_build_.clear(); // the lists and the ghost set are rebuilt
  compute_rates();
}

template <int dim>
inline void ParticleSystem<dim>::limit_tensor(std::size_t i) {
  const auto [lo, hi] = limit_smoothing_tensor<dim>(p_.H[i], p_.h[i], opt_.limits);
  h_lo_[i] = lo;
  h_hi_[i] = hi;
}

template <int dim>
void ParticleSystem<dim>::set_h_range(std::size_t first) {
  h_range_.resize(p_.n_real);
  for (std::size_t i = first; i < p_.n_real; ++i) {
    // the limits of H's eigenvalues, in units of the h of the particle's mass at its material's
    // reference density, with the lattice's h / dx
    const double volume = p_.m[i] / materials_[p_.material[i]].density;
    double spacing = volume;
    if constexpr (dim == 2) spacing = std::sqrt(volume);
    if constexpr (dim == 3) spacing = std::cbrt(volume);
    const double h0 = opt_.h_over_dx * spacing;
    h_range_[i] = {opt_.limits.min_factor * h0, opt_.limits.max_factor * h0};
  }
}

template <int dim>
void ParticleSystem<dim>::bound_scalar_h(std::size_t i) {
  if (opt_.asph || !opt_.variable_h) return;
  const auto [lo, hi] = h_range_[i];
  p_.h[i] = std::max(p_.h[i], lo);
  if (p_.h[i] < hi) return;
  // held at its largest h, the continuity density would fall on while the neighbours leave
  // (to zero in finite time): it stops at the particle's own kernel share m W(0, h), all that a
  // summation density would give it with no neighbours left
  p_.h[i] = hi;
  if (!opt_.summation_density)
    p_.rho[i] = std::max(p_.rho[i], p_.m[i] * CubicSpline<dim>::norm(p_.h[i]) * CubicSpline<dim>::f(0));
}

template <int dim>
void ParticleSystem<dim>::floor_asph_density(std::size_t i) {
  if (!opt_.asph || opt_.summation_density) return;
  // A summation density is never below the particle's own kernel share m |det G| W(0), the
  // continuity density is held there too. H that evolves with the velocity gradient keeps
  // |det G| in step with the density, so the floor sits near a third of it (2D, h = 1.2 dx) and
  // only a particle whose neighbours recede faster than its H can follow reaches it; H at its
  // largest in every direction can follow no further (as the scalar h at its bound,
  // bound_scalar_h). The ideal-H blend sets H from the neighbours' spacing, not the density, and
  // a floor tied to it would add mass where the spacing is tighter than m / rho: there the floor
  // holds only at the cap.
  if (opt_.ideal_h && h_lo_[i] < (1 - 1e-12) * opt_.limits.max_factor * p_.h[i]) return;
  p_.rho[i] = std::max(p_.rho[i], p_.m[i] * CubicSpline<dim>::sigma() * CubicSpline<dim>::f(0) /
                                      std::abs(p_.H[i].determinant()));
}

template <int dim>
double ParticleSystem<dim>::reach_length(std::size_t i) const {
  return opt_.asph ? h_hi_[i] : p_.h[i];
}

template <int dim>
double ParticleSystem<dim>::largest_support() const {
  double r = 0;
  for (std::size_t i = 0; i < p_.n_real; ++i) r = std::max(r, reach_length(i));
  return CubicSpline<dim>::support * r;
}

template <int dim>
void ParticleSystem<dim>::update_inverse_tensors() {
  const long n = long(p_.size());
  G_.resize(std::size_t(n));
  G2_.resize(std::size_t(n));
  det_g_.resize(std::size_t(n));
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    // G in registers, each result stored once: storing G and reading it back at once for G G, in
    // loads wider than its stores, stalls the store forwarding of every particle
    const MatD<dim> g = p_.H[i].inverse();
    for (int b = 0; b < dim; ++b)
      G2_[i].col(b) = g * g.col(b);
    det_g_[i] = std::abs(g.determinant());
    G_[i] = g;
  }
}

template <int dim>
void ParticleSystem<dim>::smooth_tensor_field() {
  // the Shepard averages of G were summed in this step's pair loop (smooth_due_)
  ScopedTimer timer(times_.g_smoothing);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < long(p_.n_real); ++i) {
    p_.H[i] = g_smoothed_[i].inverse();
    limit_tensor(std::size_t(i));
  }
}

template <int dim>
void ParticleSystem<dim>::initialise() {
  compute_rates();
}

template <int dim>
void ParticleSystem<dim>::evaluate_eos() {
  ScopedTimer timer(times_.eos);
  const long n = long(p_.n_real);
  sig_.resize(p_.size());
  vol_.resize(p_.size());
  long first_bad = std::numeric_limits<long>::max();
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (long i = 0; i < n; ++i) {
    try {
      const auto st = materials_[p_.material[i]].eos->evaluate(p_.rho[i], p_.e[i]);
      p_.p[i] = st.p;
      p_.c[i] = st.c;
      sig_[i] = stress_over_rho2<dim>(st.p, p_.s[i], p_.rho[i]);
      vol_[i] = p_.m[i] / p_.rho[i];
    } catch (const materials::NonPhysicalState&) {
      first_bad = std::min(first_bad, i);
    }
  }
  if (first_bad != std::numeric_limits<long>::max()) {
    try { // evaluate the first failing particle again, outside the threads, for its message
      materials_[p_.material[first_bad]].eos->evaluate(p_.rho[first_bad], p_.e[first_bad]);
    } catch (const materials::NonPhysicalState& e) {
      std::ostringstream msg;
      msg << e.what() << " at particle " << first_bad << " (x = " << p_.x[first_bad].transpose()
          << ")";
      throw StateError(msg.str(), first_bad);
    }
  }
}

template <int dim>
bool ParticleSystem<dim>::lists_valid() const {
  if (x_at_build_.size() != p_.n_real || iface_x_at_build_.size() != iface_.size()) return false;
  const bool ellipses = prune_to_ellipses();
  if (ellipses && H_at_build_.size() != p_.n_real + iface_.size()) return false;
  // the particles, then the interface points (at the end of the list radii of the build)
  const std::size_t n = p_.n_real, first = list_radius_.size() - iface_.size();
  const long n_all = long(n + iface_.size());
  double d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : d2)
  for (long k = 0; k < n_all; ++k) {
    const std::size_t i = std::size_t(k);
    d2 = std::max(d2, i < n ? (p_.x[i] - x_at_build_[i]).squaredNorm()
                            : (iface_.x[i - n] - iface_x_at_build_[i - n]).squaredNorm());
  }
  // A pair left out had r >= max(R_i, R_j) at the build and can have closed by twice the largest
  // displacement since; it still lies outside both supports while 2 h_k + 2 d_max <= R_k for all k.
  // (Measured: bounding the closing by the displacements' spread about their common centre instead
  // builds as often in the Taylor plate and 1 % less often in the penetration (3273 against 3313
  // builds), whose bodies stop or split at once.)
  //
  // A pair left out of an ASPH list had |G_k^b x^b| >= S (1 + skin) for both k (b: at the build).
  // Now |G_k^b x| >= S (1 + skin) - |G_k^b|_2 closing, and |G_k x| >= |G_k^b x| / |G_k^b H_k|_2,
  // with |B|_2 <= 1 + |B - I|_F; the pair is still outside both supports while that bound is >= S.
  // (A ghost has its source's bounds: both are mirrored. The interface points' H, set anew each
  // step, likewise.)
  const double closing = 2.0 * std::sqrt(d2);
  constexpr double S = CubicSpline<dim>::support;
  bool inside = true;
#pragma omp parallel for schedule(static) reduction(&& : inside)
  for (long k = 0; k < n_all; ++k) {
    const std::size_t i = std::size_t(k);
    const double reach = S * (i < n ? reach_length(i) : iface_axes_[i - n][1]);
    bool ok = !(reach + closing > list_radius_[i < n ? i : first + i - n]);
    if (ellipses && ok) {
      const MatD<dim> B = G_at_build_[i] * (i < n ? p_.H[i] : iface_.H[i - n]);
      const double stretch = 1.0 + (B - MatD<dim>::Identity()).norm();
      ok = !(S * (1.0 + opt_.neighbour_skin) - g_norm_at_build_[i] * closing < S * stretch);
    }
    inside = inside && ok;
  }
  return inside;
}

template <int dim>
void ParticleSystem<dim>::invert_build_tensors() {
  const std::size_t n = H_at_build_.size();
  G_at_build_.resize(n);
  g_norm_at_build_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    G_at_build_[i] = H_at_build_[i].inverse();
    Eigen::SelfAdjointEigenSolver<MatD<dim>> es;
    es.computeDirect(0.5 * (H_at_build_[i] + H_at_build_[i].transpose()), Eigen::EigenvaluesOnly);
    g_norm_at_build_[i] = 1.0 / es.eigenvalues().minCoeff();
  }
}

template <int dim>
void ParticleSystem<dim>::set_interface(const Particles<dim>& points) {
  for (std::size_t k = 0; k < points.size(); ++k)
    if (points.material[k] < 0 || points.material[k] >= int(materials_.size()))
      throw std::invalid_argument("interface point " + std::to_string(k) + " has material id " +
                                  std::to_string(points.material[k]) + ", but the scene has " +
                                  std::to_string(materials_.size()) + " materials");
  iface_ = points;
  iface_.n_real = iface_.size();
  const bool own_h = opt_.asph && iface_.H.size() == iface_.size(); // the caller's ellipses
  iface_axes_.resize(iface_.size());
#pragma omp parallel for schedule(static) if (own_h)
  for (std::size_t k = 0; k < iface_.size(); ++k) {
    iface_axes_[k] = {iface_.h[k], iface_.h[k]};
    if (!own_h) continue;
    Eigen::SelfAdjointEigenSolver<MatD<dim>> es; // (to a few digits is enough here)
    es.computeDirect(iface_.H[k], Eigen::EigenvaluesOnly);
    iface_axes_[k] = {es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff()};
  }
  if (opt_.asph && !own_h) { // circles of radius h
    iface_.H.resize(iface_.size());
    for (std::size_t k = 0; k < iface_.size(); ++k) iface_.H[k] = iface_.h[k] * MatD<dim>::Identity();
  }
  if (!opt_.asph) iface_.H.clear();
  // they join p_ behind the ghosts at the next evaluation (update_neighbours)
}

template <int dim>
void ParticleSystem<dim>::make_ghosts(bool rebuild, double reach) {
  p_.resize(p_.n_real);
  auto near = [&](std::size_t i, std::size_t w) {
    const double d = (p_.x[i] - walls_[w].point).dot(walls_[w].normal);
    return d >= 0.0 && d < reach;
  };
  if (rebuild) {
    ghost_source_.clear();
    for (std::size_t w = 0; w < walls_.size(); ++w)
      for (std::size_t i = 0; i < p_.n_real; ++i)
        if (near(i, w)) ghost_source_.push_back({int(i), int(w)});
    // corner ghosts: a particle within reach of two or three walls at right angles to each other
    // is also mirrored across each set of them in turn (its image in the corner), coded as minus
    // the set's bit mask. (Walls at another angle need more images than these, and some of these
    // would fall inside the material: their corners get the walls' own ghosts alone.)
    std::vector<unsigned> square(walls_.size(), 0); // the walls at right angles to wall w
    for (std::size_t a = 0; a < walls_.size(); ++a)
      for (std::size_t b = 0; b < walls_.size(); ++b)
        if (walls_at_right_angles(walls_[a].normal.dot(walls_[b].normal))) square[a] |= 1u << b;
    auto square_set = [&](unsigned set) {
      for (std::size_t w = 0; w < walls_.size(); ++w)
        if ((set & (1u << w)) && (set & ~(1u << w) & ~square[w])) return false;
      return true;
    };
    if (walls_.size() > 1)
      for (std::size_t i = 0; i < p_.n_real; ++i) {
        unsigned all = 0;
        for (std::size_t w = 0; w < walls_.size(); ++w)
          if (near(i, w)) all |= 1u << w;
        for (unsigned set = all; set != 0; set = (set - 1) & all)
          if ((set & (set - 1)) && square_set(set)) ghost_source_.push_back({int(i), -int(set)});
      }
  }
  p_.resize(p_.n_real + ghost_source_.size());
  for (std::size_t k = 0; k < ghost_source_.size(); ++k) {
    const auto [i, code] = ghost_source_[k];
    const unsigned set = code >= 0 ? 1u << code : unsigned(-code);
    // reflection across each wall plane of the set: x' = x - 2 ((x - x0).n) n, v' = P v,
    // s' = P s P^T, H' = P H P^T (P the product of the reflections)
    const std::size_t g = p_.n_real + k;
    p_.copy(std::size_t(i), g);
    Mat3 P = Mat3::Identity();
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      if (!(set & (1u << w))) continue;
      const auto& wall = walls_[w];
      Mat3 R = Mat3::Identity();
      R.template topLeftCorner<dim, dim>() -= 2.0 * wall.normal * wall.normal.transpose();
      p_.x[g] -= 2.0 * (p_.x[g] - wall.point).dot(wall.normal) * wall.normal;
      P = R * P;
    }
    const MatD<dim> Pd = P.template topLeftCorner<dim, dim>();
    p_.v[g] = Pd * p_.v[std::size_t(i)];
    p_.s[g] = P * p_.s[std::size_t(i)] * P.transpose();
    if (opt_.asph) p_.H[g] = Pd * p_.H[std::size_t(i)] * Pd.transpose();
  }
  // the interface points stand behind the ghosts
  const std::size_t first = p_.size();
  p_.resize(first + iface_.size());
  for (std::size_t k = 0; k < iface_.size(); ++k) p_.assign(first + k, iface_, k);
}

template <int dim>
void ParticleSystem<dim>::update_neighbours() {
  using Kernel = CubicSpline<dim>;
  // Verlet lists: the candidate lists (and the ghost set) are built with a skin and kept until a
  // particle could have crossed it; the exact support test is in the pair loop below.
  auto neighbours_start = std::chrono::steady_clock::now();
  const bool rebuild = !lists_valid();
  if (rebuild) {
    list_radius_.resize(p_.n_real);
    search_radius_ = 0;
    for (std::size_t i = 0; i < p_.n_real; ++i) {
      list_radius_[i] = Kernel::support * reach_length(i) * (1.0 + opt_.neighbour_skin);
      search_radius_ = std::max(search_radius_, list_radius_[i]);
    }
  }
  make_ghosts(rebuild, search_radius_);
  if (rebuild) {
    list_radius_.resize(p_.size());
    const std::size_t first = interface_begin();
    for (std::size_t g = p_.n_real; g < first; ++g) list_radius_[g] = list_radius_[ghost_source_[g - p_.n_real][0]];
    for (std::size_t g = first; g < p_.size(); ++g)
      list_radius_[g] = Kernel::support * iface_axes_[g - first][1] * (1.0 + opt_.neighbour_skin);
    ++list_builds_;
    // ASPH with H evolved by the flow: keep the pairs inside either inflated ellipse (ghosts carry
    // mirrored H). The ideal-H blend moves H every step, which would rebuild every step: circles.
    if (prune_to_ellipses()) {
      std::vector<MatD<dim>> G(p_.size());
#pragma omp parallel for schedule(static)
      for (long i = 0; i < long(p_.size()); ++i) G[std::size_t(i)] = p_.H[std::size_t(i)].inverse();
      const double reach2 = std::pow(Kernel::support * (1.0 + opt_.neighbour_skin), 2);
      search_.build(p_.x, p_.n_real, list_radius_, G, reach2);
      H_at_build_.assign(p_.H.begin(), p_.H.begin() + long(p_.n_real));
      H_at_build_.insert(H_at_build_.end(), iface_.H.begin(), iface_.H.end());
      invert_build_tensors();
    } else {
      search_.build(p_.x, p_.n_real, list_radius_);
    }
    build_pair_index();
    x_at_build_.assign(p_.x.begin(), p_.x.begin() + long(p_.n_real));
    iface_x_at_build_ = iface_.x;
  }
  times_.neighbours +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - neighbours_start).count();
}

template <int dim>
template <class Smoothing>
void ParticleSystem<dim>::sum_density(const Smoothing& smoothing) {
  const long n = long(p_.n_real);
  std::vector<double> rho(p_.n_real);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    Vec<dim> grad;
    double hij, w = 0;
    smoothing.pair(int(i), int(i), Vec<dim>::Zero(), 0.0, grad, hij, &w, false);
    double sum = p_.m[i] * w;
    for (const int j : search_.neighbours(i)) {
      const Vec<dim> xij = p_.x[i] - p_.x[j];
      if (smoothing.pair(int(i), j, xij, xij.squaredNorm(), grad, hij, &w, false))
        sum += p_.m[j] * w;
    }
    rho[i] = sum;
  }
  for (long i = 0; i < n; ++i) p_.rho[i] = rho[i];
}

template <int dim>
void ParticleSystem<dim>::compute_rates() {
  if (opt_.summation_density) {
    // the density follows from the positions: neighbours first, then density, then the EOS
    update_neighbours();
    if (opt_.asph) {
      update_inverse_tensors();
      sum_density(TensorSmoothing<dim>{G_.data(), det_g_.data(), G2_.data()});
    } else {
      sum_density(ScalarSmoothing<dim>{p_.h.data()});
    }
    evaluate_eos();
    make_ghosts(false, search_radius_); // the ghosts take their sources' new density and pressure
  } else {
    evaluate_eos();
    update_neighbours();
  }
  const std::size_t n_all = p_.size();

  // ghosts: their stress factors from their (mirrored) state
  sig_.resize(n_all);
  vol_.resize(n_all);
  for (std::size_t i = p_.n_real; i < n_all; ++i) {
    sig_[i] = stress_over_rho2<dim>(p_.p[i], p_.s[i], p_.rho[i]);
    vol_[i] = p_.m[i] / p_.rho[i];
  }

  ScopedTimer timer(times_.pairs);
  std::optional<ScopedTimer> smoothing_timer; // the same scope, on the steps that smooth G
  if (smooth_due_) {
    smoothing_timer.emplace(times_.pairs_on_smoothing_steps);
    ++times_.smoothing_steps;
  }
  const bool art = opt_.artificial_stress > 0;
  if (art) {
    art_.resize(n_all);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < long(n_all); ++i) art_[i] = artificial_stress_of(std::size_t(i));
  }
  if (opt_.asph) {
    update_inverse_tensors();
    const TensorSmoothing<dim> sm{G_.data(), det_g_.data(), G2_.data()};
    art ? pair_loop<TensorSmoothing<dim>, true>(sm) : pair_loop<TensorSmoothing<dim>, false>(sm);
  } else {
    const ScalarSmoothing<dim> sm{p_.h.data()};
    art ? pair_loop<ScalarSmoothing<dim>, true>(sm) : pair_loop<ScalarSmoothing<dim>, false>(sm);
  }
  interface_reactions();
}

template <int dim>
void ParticleSystem<dim>::interface_reactions() {
  const std::size_t first = interface_begin(), k_n = iface_.size();
  iface_force_.assign(k_n, Vec<dim>::Zero());
  iface_power_.assign(k_n, 0.0);
  iface_pairs_.clear();
  if (k_n == 0) return;
  // each entry's force and power in parallel, then the sums serially, in list order: the same
  // for any number of threads
  const bool art = opt_.artificial_stress > 0;
  const long n_e = long(iface_entries_.size());
  iface_terms_.resize(iface_entries_.size());
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n_e; ++k) {
    const auto [i, e] = iface_entries_[std::size_t(k)];
    const PairTerms& t = pair_[e];
    auto& out = iface_terms_[std::size_t(k)];
    out.point = -1;
    if (t.grad.isZero(0.0)) continue; // outside both supports (or at the same point): no force
    const std::size_t j = std::size_t(search_.neighbours(i)[e - list_offset_[i]]);
    const double mm = p_.m[i] * p_.m[j];
    const Vec<dim> sig_j_grad = sig_[j] * t.grad;
    // the force on i from j, as in pair_loop, and its reaction on j
    out.force = mm * (sig_[i] * t.grad + sig_j_grad - t.pi * t.grad);
    const Vec<dim> vij = p_.v[i] - p_.v[j];
    out.power = mm * (-vij.dot(sig_j_grad) + 0.5 * t.pi * vij.dot(t.grad));
    if (art) {
      const Vec<dim> a_grad = pair_fn_[e] * ((art_[i] + art_[j]) * t.grad);
      out.force += mm * a_grad;
      out.power -= 0.5 * mm * vij.dot(a_grad);
    }
    out.point = long(j - first);
  }
  for (std::size_t k = 0; k < iface_entries_.size(); ++k) {
    const auto& [force, power, point] = iface_terms_[k];
    if (point < 0) continue;
    iface_force_[std::size_t(point)] -= force;
    iface_power_[std::size_t(point)] += power;
    iface_pairs_.push_back({std::size_t(point), iface_entries_[k].first, -force});
  }
}

template <int dim>
MatD<dim> ParticleSystem<dim>::artificial_stress_of(std::size_t i) const {
  // principal total stresses of the in-plane block; only tension (sigma_a > 0) is opposed
  MatD<dim> sigma = p_.s[i].template topLeftCorner<dim, dim>();
  sigma.diagonal().array() -= p_.p[i];
  if constexpr (dim <= 2) { // no tension: nothing to oppose (every principal stress clearly < 0)
    const auto [lo, hi] = eigenvalue_range<dim>(sigma);
    if (hi < -1e-12 * (std::abs(lo) + std::abs(hi)) || sigma.isZero(0.0)) return MatD<dim>::Zero();
  }
  Eigen::SelfAdjointEigenSolver<MatD<dim>> es;
  es.computeDirect(sigma);
  MatD<dim> r = MatD<dim>::Zero();
  const double scale = -opt_.artificial_stress / (p_.rho[i] * p_.rho[i]);
  for (int a = 0; a < dim; ++a) {
    const double s = es.eigenvalues()[a];
    if (s > 0) r += (scale * s) * es.eigenvectors().col(a) * es.eigenvectors().col(a).transpose();
  }
  return r;
}

template <int dim>
void ParticleSystem<dim>::build_pair_index() {
  const std::size_t n = p_.n_real;
  list_offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) list_offset_[i + 1] = list_offset_[i] + search_.neighbours(i).size();
  mirror_.assign(list_offset_[n], -1);
  pair_.resize(list_offset_[n]);
  iface_entries_.clear();
  owned_.clear();
  owned_offset_.assign(n + 1, 0);
  for (std::size_t i = 0, first = interface_begin(); i < n; ++i) {
    const auto& list = search_.neighbours(i);
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (std::size_t(list[k]) >= first) iface_entries_.push_back({i, list_offset_[i] + k});
      if (std::size_t(list[k]) >= i) owned_.push_back(std::uint32_t(k));
    }
    owned_offset_[i + 1] = owned_.size();
  }
  // lists are symmetric among real particles (|x_ij| < max(R_i, R_j)), so j -> i exists
  auto asymmetric = [](std::size_t i, int j) {
    return std::logic_error("neighbour lists are not symmetric at particles " + std::to_string(i) +
                            ", " + std::to_string(j));
  };
  const auto& rank = search_.ranks();
  if (!rank.empty()) {
    // After a build every list is sorted by the search's cell order (rank). Visiting the particles
    // in that order, the entries of lower rank of each list come up in the list's own order: a
    // cursor per list finds every reverse entry, with no search.
    std::vector<int> by_rank(rank.size(), -1);
    for (std::size_t i = 0; i < n; ++i) by_rank[rank[i]] = int(i);
    std::vector<std::size_t> cursor(n, 0);
    for (const int a : by_rank) {
      if (a < 0) continue;
      const auto& list = search_.neighbours(std::size_t(a));
      for (std::size_t k = 0; k < list.size(); ++k) {
        const int j = list[k];
        if (j >= int(n) || rank[std::size_t(j)] < rank[std::size_t(a)]) continue;
        const auto& back = search_.neighbours(std::size_t(j));
        std::size_t& c = cursor[std::size_t(j)];
        while (c < back.size() && back[c] >= int(n)) ++c; // ghosts and interface points
        if (c == back.size() || back[c] != a) throw asymmetric(std::size_t(a), j);
        const std::size_t e = list_offset_[std::size_t(a)] + k, f = list_offset_[std::size_t(j)] + c;
        mirror_[e] = long(f);
        mirror_[f] = long(e);
        ++c;
      }
    }
    return;
  }
  // lists set from a checkpoint: searched (an exception may not leave the parallel loop: the first
  // pair without its reverse is kept and reported after it)
  long bad_i = -1, bad_j = -1;
#pragma omp parallel for schedule(static)
  for (long li = 0; li < long(n); ++li) {
    const auto& list = search_.neighbours(std::size_t(li));
    for (std::size_t k = 0; k < list.size(); ++k) {
      const int j = list[k];
      if (j >= int(n)) continue;
      const auto& back = search_.neighbours(std::size_t(j));
      const auto at = std::find(back.begin(), back.end(), int(li));
      if (at == back.end()) {
#pragma omp critical(asymmetric_lists)
        if (bad_i < 0 || li < bad_i) bad_i = li, bad_j = j;
        continue;
      }
      mirror_[list_offset_[li] + k] = long(list_offset_[j] + std::size_t(at - back.begin()));
    }
  }
  if (bad_i >= 0) throw asymmetric(std::size_t(bad_i), int(bad_j));
}

template <int dim>
template <class Smoothing, bool artificial_stress>
void ParticleSystem<dim>::pair_terms(const Smoothing& smoothing) {
  constexpr bool tensor = std::is_same_v<Smoothing, TensorSmoothing<dim>>;
  const bool need_w = artificial_stress || (tensor && smooth_due_);
  const long n = long(p_.n_real);
  if (need_w) pair_w_.resize(pair_.size());
  if (artificial_stress) pair_fn_.resize(pair_.size());
  std::size_t pairs = 0;
  // Each unordered pair is evaluated by its lower index (a ghost only by its real partner) and
  // written to both entries; every entry has one writer. The terms are exactly symmetric (or
  // antisymmetric) in i, j, so the sums below do not depend on which side evaluated them.
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (long i = 0; i < n; ++i) {
    const auto& list = search_.neighbours(std::size_t(i));
    const Vec<dim> xi = p_.x[i], vi = p_.v[i];
    const double rhoi = p_.rho[i], ci = p_.c[i];
    for (std::size_t o = owned_offset_[i]; o < owned_offset_[i + 1]; ++o) {
      const std::size_t k = owned_[o];
      const int j = list[k];
      const std::size_t e = list_offset_[i] + k;
      const long back = mirror_[e];
      PairTerms t{Vec<dim>::Zero(), 0.0, 0.0};
      double w = 0, fn = 0;
      const Vec<dim> xij = xi - p_.x[j];
      const double r2 = xij.squaredNorm();
      double hij = 0;
      // Monaghan (1992) viscosity, active in approach only: the pair's h only then
      const double v_dot_x = (vi - p_.v[j]).dot(xij);
      if (smoothing.pair(int(i), j, xij, r2, t.grad, hij, need_w ? &w : nullptr, v_dot_x < 0)) {
        pairs += back >= 0 ? 2 : 1;
        if (v_dot_x < 0) {
          // mu = a / b, pi = (-alpha c mu + beta mu^2) / rho: over one division
          const double a = hij * v_dot_x, b = r2 + opt_.eta2 * hij * hij;
          const double c_bar = 0.5 * (ci + p_.c[j]);
          const double rho_bar = 0.5 * (rhoi + p_.rho[j]);
          const double inv = 1.0 / (b * b * rho_bar);
          t.pi = a * (opt_.beta * a - opt_.alpha * c_bar * b) * inv;
          t.mu = -a * b * rho_bar * inv;
        }
        if constexpr (artificial_stress) {
          const double f = w / smoothing.at_spacing(int(i), j, opt_.h_over_dx);
          fn = opt_.artificial_stress_n == 4.0 ? (f * f) * (f * f) : std::pow(f, opt_.artificial_stress_n);
        }
      }
      pair_[e] = t;
      if (need_w) pair_w_[e] = w;
      if constexpr (artificial_stress) pair_fn_[e] = fn;
      if (back >= 0) {
        t.grad = -t.grad;
        pair_[std::size_t(back)] = t;
        if (need_w) pair_w_[std::size_t(back)] = w;
        if constexpr (artificial_stress) pair_fn_[std::size_t(back)] = fn;
      }
    }
  }
  pair_interactions_ = pairs;
}

template <int dim>
template <class Smoothing, bool artificial_stress>
void ParticleSystem<dim>::pair_loop(const Smoothing& smoothing) {
  pair_terms<Smoothing, artificial_stress>(smoothing);
  const long n = long(p_.n_real);
  const auto& sig = sig_;
  // the interface points' isotropic G (their h from the nodes' spacing) is not part of the field
  [[maybe_unused]] const std::size_t iface_first = interface_begin();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const Vec<dim> vi = p_.v[i];
    const double rhoi = p_.rho[i];
    double drho = 0, de = 0, max_mu = 0;
    Vec<dim> dv = Vec<dim>::Zero();
    MatD<dim> L = MatD<dim>::Zero();
    // ASPH, on the steps that smooth the G field: its Shepard average over the particles and
    // their ghosts, sum_j V_j G_j W_ij / sum_j V_j W_ij (not over the interface points: the
    // mesh nodes' isotropic G has the elements' spacing, not the particles')
    constexpr bool tensor = std::is_same_v<Smoothing, TensorSmoothing<dim>>;
    [[maybe_unused]] MatD<dim> g_sum = MatD<dim>::Zero();
    [[maybe_unused]] double w_sum = 0;
    if constexpr (tensor)
      if (smooth_due_) {
        w_sum = vol_[i] * smoothing.value(int(i), int(i), Vec<dim>::Zero());
        g_sum = w_sum * G_[i];
      }
    const auto& list = search_.neighbours(std::size_t(i));
    const PairTerms* terms = pair_.data() + list_offset_[i];
    // (an entry outside both supports has all its terms zero: it adds nothing, with no branch)
    for (std::size_t k = 0; k < list.size(); ++k) {
      const PairTerms& t = terms[k];
      const int j = list[k];
      const Vec<dim>& gradW = t.grad;
      if constexpr (tensor)
        if (smooth_due_ && std::size_t(j) < iface_first) {
          const double vw = vol_[j] * pair_w_[list_offset_[i] + k];
          g_sum += vw * G_[j];
          w_sum += vw;
        }
      const Vec<dim> vij = vi - p_.v[j];
      const double mj = p_.m[j];
      const double v_dot_grad = vij.dot(gradW);
      max_mu = std::max(max_mu, t.mu);

      drho += (opt_.normalised_continuity ? rhoi * vol_[j] : mj) * v_dot_grad;
      materials::add_outer(L, ((-vol_[j]) * vij).eval(), gradW); // L -= V_j v_ij (x) gradW
      const Vec<dim> sig_i_grad = sig[i] * gradW;
      dv += mj * (sig_i_grad + sig[j] * gradW - t.pi * gradW);
      de += -mj * vij.dot(sig_i_grad) + 0.5 * mj * t.pi * v_dot_grad;
      if constexpr (artificial_stress) {
        // symmetric in i, j like the viscosity: momentum exact, its work paired in the energy
        const Vec<dim> a_grad = pair_fn_[list_offset_[i] + k] * ((art_[i] + art_[j]) * gradW);
        dv += mj * a_grad;
        de -= 0.5 * mj * vij.dot(a_grad);
      }
    }
    r_.drho[i] = drho;
    r_.dv[i] = dv;
    r_.de[i] = de;
    r_.max_mu[i] = max_mu;
    const Mat3 L3 = embed<dim>(L);
    r_.grad_v[i] = L3;
    r_.eq_rate[i] = materials::equivalent_rate(materials::sym(L3));
    const auto& mat = materials_[p_.material[i]];
    r_.ds[i] = mat.has_strength() ? materials::jaumann_rate(p_.s[i], L3, mat.strength->shear_modulus())
                                  : Mat3::Zero();
    if constexpr (tensor)
      if (smooth_due_) g_smoothed_[i] = g_sum / w_sum;
    if (opt_.asph) {
      r_.dH[i] = smoothing_tensor_rate<dim>(p_.H[i], L);
      r_.dh[i] = 0.0; // h keeps the initial smoothing length, the reference of H's limits
    } else {
      r_.dh[i] = opt_.variable_h ? -p_.h[i] / (dim * rhoi) * drho : 0.0;
    }
  }
}

template <int dim>
void ParticleSystem<dim>::return_to_yield(std::size_t i, bool record) {
  const auto& mat = materials_[p_.material[i]];
  if (!mat.has_strength()) return;
  if (record && mat.temperature_from_energy) p_.T[i] = mat.temperature_of_energy(p_.e[i]);
  const double y = mat.flow_stress({p_.eps_p[i], r_.eq_rate[i], p_.T[i]}, p_.rho[i]);
  const double d_eps = materials::radial_return(p_.s[i], y, mat.strength->shear_modulus());
  if (record && d_eps > 0) {
    p_.eps_p[i] += d_eps;
    if (!mat.temperature_from_energy) p_.T[i] += mat.plastic_heating(y, d_eps, p_.rho[i]);
  }
}

template <int dim>
void ParticleSystem<dim>::advance(double dt) {
  begin_step(dt);
  end_step(dt);
}

template <int dim>
void ParticleSystem<dim>::reflect_at_walls(std::size_t i) {
  bool reflected = false;
  // again until no wall is behind it (one pass when the walls are at right angles; a corner of
  // walls at another angle can send it behind a wall it had passed; a few passes at most)
  for (int pass = 0; pass < 8; ++pass) {
    bool behind = false;
    for (const auto& wall : walls_) {
      const double d = (p_.x[i] - wall.point).dot(wall.normal);
      if (d >= 0) continue;
      behind = true;
      p_.x[i] -= 2.0 * d * wall.normal;
      const double vn = p_.v[i].dot(wall.normal);
      if (vn < 0) p_.v[i] -= 2.0 * vn * wall.normal;
    }
    if (!behind) break;
    reflected = true;
  }
  if (!reflected) return;
  v_half_[i] = p_.v[i];
#pragma omp atomic
  ++wall_reflections_;
}

template <int dim>
void ParticleSystem<dim>::begin_step(double dt) {
  const std::size_t n = p_.n_real;
  p_.resize(n); // drop the ghosts: they are rebuilt from the new state
  v_half_.resize(n);
  rho_half_.resize(n);
  e_half_.resize(n);
  h_half_.resize(n);
  s_half_.resize(n);
  if (opt_.asph) H_half_.resize(n);
  const double hdt = 0.5 * dt;
  const bool asph = opt_.asph;
  auto integrate_start = std::chrono::steady_clock::now();

  // Per particle, in one pass (one thread fork per stage keeps small runs fast):
  // first kick to the half step, radial return, drift, and the predicted end-of-step state
  // (half step + the old rates) at which the new rates are evaluated.
  auto half_kick = [&](std::size_t i) { // with the old rates
    p_.v[i] += hdt * r_.dv[i];
    p_.rho[i] += hdt * r_.drho[i];
    p_.e[i] += hdt * r_.de[i];
    p_.h[i] += hdt * r_.dh[i];
    p_.s[i] += hdt * r_.ds[i];
    bound_scalar_h(i);
  };
#pragma omp parallel for schedule(static)
  for (long li = 0; li < long(n); ++li) {
    const std::size_t i = std::size_t(li);
    half_kick(i);
    return_to_yield(i, true);
    if (asph) { // limited at the predicted and the final state, whose G the kernels use
      H_half_[i] = p_.H[i] + hdt * r_.dH[i];
      p_.H[i] = H_half_[i] + hdt * r_.dH[i];
      limit_tensor(i);
    }
    v_half_[i] = p_.v[i];
    rho_half_[i] = p_.rho[i];
    e_half_[i] = p_.e[i];
    h_half_[i] = p_.h[i];
    s_half_[i] = p_.s[i];
    p_.x[i] += dt * p_.v[i];
    reflect_at_walls(i);
    half_kick(i);
    floor_asph_density(i);
    return_to_yield(i, false);
  }
  times_.integrate +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - integrate_start).count();
}

template <int dim>
void ParticleSystem<dim>::end_step(double dt) {
  const std::size_t n = p_.n_real;
  const double hdt = 0.5 * dt;
  const bool asph = opt_.asph;
  smooth_due_ = asph && opt_.g_smoothing_interval > 0 && (steps_ + 1) % opt_.g_smoothing_interval == 0;
  if (smooth_due_) g_smoothed_.resize(n);
  compute_rates();
  auto integrate_start = std::chrono::steady_clock::now();

  // second kick with the new rates, radial return, and p, c of the end-of-step state (the wall
  // ghosts and interface points stay appended until the ideal-H update has read their positions)
#pragma omp parallel for schedule(static)
  for (long li = 0; li < long(n); ++li) {
    const std::size_t i = std::size_t(li);
    p_.v[i] = v_half_[i] + hdt * r_.dv[i];
    if (!opt_.summation_density) p_.rho[i] = rho_half_[i] + hdt * r_.drho[i];
    p_.e[i] = e_half_[i] + hdt * r_.de[i];
    p_.h[i] = h_half_[i] + hdt * r_.dh[i];
    p_.s[i] = s_half_[i] + hdt * r_.ds[i];
    bound_scalar_h(i);
    return_to_yield(i, true);
    if (asph) {
      p_.H[i] = H_half_[i] + hdt * r_.dH[i];
      limit_tensor(i);
      floor_asph_density(i);
    }
  }
  times_.integrate +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - integrate_start).count();
  ++steps_;
  if (smooth_due_) smooth_tensor_field();
  smooth_due_ = false;
  if (asph && opt_.ideal_h) ideal_h_update();
  p_.resize(n);
  evaluate_eos();
}

template <int dim>
TimeStepVote ParticleSystem<dim>::stable_time_step() const {
  // Each particle's limit in parallel, then the first particle with the smallest (as a serial scan
  // over the particles and, within one, CFL, acceleration, density rate would name it).
  static constexpr const char* reasons[] = {"CFL", "acceleration", "density rate"};
  const long n = long(p_.n_real);
  std::vector<double> dt(p_.n_real);
  std::vector<char> why(p_.n_real);
  const double inf = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto& mat = materials_[p_.material[i]];
    const double g = mat.strength->shear_modulus();
    const double c_l = std::sqrt(p_.c[i] * p_.c[i] + 4.0 * g / (3.0 * p_.rho[i]));
    const double signal = c_l + 0.6 * (opt_.alpha * p_.c[i] + opt_.beta * r_.max_mu[i]);
    const double h = step_length(std::size_t(i));
    double best = inf;
    char kind = -1;
    const double dt_cfl = signal > 0 ? opt_.cfl * h / signal : inf;
    if (dt_cfl < best) best = dt_cfl, kind = 0;
    const double a = r_.dv[i].norm();
    const double dt_acc = a > 0 ? opt_.cfl * std::sqrt(h / a) : inf;
    if (dt_acc < best) best = dt_acc, kind = 1;
    // in expansion the density may fall by at most a fraction cfl of itself in a step: there c and
    // the viscous signal vanish, and nothing else keeps an expansion into vacuum from driving rho
    // through zero (in compression the CFL limit with the viscous signal holds)
    const double rate = std::max(-r_.drho[i], 0.0);
    const double dt_rho = rate > 0 ? opt_.cfl * p_.rho[i] / rate : inf;
    if (dt_rho < best) best = dt_rho, kind = 2;
    dt[std::size_t(i)] = best;
    why[std::size_t(i)] = kind;
  }
  // A particle with an empty list (nothing within its reach, or it within another's, inflated by
  // the skin) interacts with nothing until the lists are rebuilt: it moves ballistically, exactly
  // at any step, and its own CFL (say a fragment thrown off compressed, with its flat ellipse)
  // would only hold the others back. It votes only if every particle is alone.
  const auto& lists = search_.lists();
  const bool listed = lists.size() >= p_.n_real;
  TimeStepVote vote{inf, "none", -1}, alone_vote = vote;
  for (std::size_t i = 0; i < p_.n_real; ++i) {
    auto& v = listed && lists[i].empty() ? alone_vote : vote;
    if (dt[i] < v.dt) v = {dt[i], reasons[int(why[i])], long(i)};
  }
  return vote.index >= 0 ? vote : alone_vote;
}

template <int dim>
void ParticleSystem<dim>::check_finite() const {
  const long n = long(p_.n_real);
  long first_bad = n;
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (long i = 0; i < n; ++i)
    if (i < first_bad && bad_quantity(std::size_t(i))) first_bad = i;
  if (first_bad == n) return;
  const std::size_t i = std::size_t(first_bad);
  std::ostringstream msg;
  msg << "non-finite or non-physical " << bad_quantity(i) << " at particle " << i << " (x = "
      << p_.x[i].transpose() << ", rho = " << p_.rho[i] << ", e = " << p_.e[i]
      << ", h = " << p_.h[i] << ")";
  throw StateError(msg.str(), long(i));
}

template <int dim>
const char* ParticleSystem<dim>::bad_quantity(std::size_t i) const {
  if (!p_.x[i].allFinite()) return "position";
  if (!p_.v[i].allFinite()) return "velocity";
  if (!std::isfinite(p_.rho[i]) || !(p_.rho[i] > 0)) return "density";
  if (!std::isfinite(p_.e[i])) return "internal energy";
  if (!std::isfinite(p_.h[i]) || !(p_.h[i] > 0)) return "smoothing length";
  if (!p_.s[i].allFinite()) return "deviatoric stress";
  if (opt_.asph && !p_.H[i].allFinite()) return "smoothing tensor";
  if (!std::isfinite(p_.p[i])) return "pressure";
  if (!std::isfinite(p_.c[i])) return "sound speed";
  return nullptr;
}

template <int dim>
Totals<dim> ParticleSystem<dim>::totals() const {
  Totals<dim> t;
  for (std::size_t i = 0; i < p_.n_real; ++i) {
    const double m = p_.m[i];
    t.mass += m;
    t.momentum += m * p_.v[i];
    t.momentum_scale += m * p_.v[i].norm();
    t.kinetic += 0.5 * m * p_.v[i].squaredNorm();
    t.internal += m * p_.e[i];
  }
  return t;
}

template <int dim>
Snapshot<dim> ParticleSystem<dim>::snapshot() const {
  Snapshot<dim> s;
  s.particles = p_;
  s.particles.resize(p_.n_real);
  s.rates = r_;
  s.steps = steps_;
  s.x_at_build = x_at_build_;
  s.list_radius = list_radius_;
  s.search_radius = search_radius_;
  s.ghost_source = ghost_source_;
  s.lists = search_.lists();
  s.h_lo = h_lo_;
  s.H_at_build = H_at_build_;
  s.h_hi = h_hi_;
  s.interface_x_at_build = iface_x_at_build_;
  return s;
}

template <int dim>
void ParticleSystem<dim>::restore(const Snapshot<dim>& s, bool any_count) {
  if (s.particles.size() != s.particles.n_real || (!any_count && s.particles.n_real != p_.n_real))
    throw std::invalid_argument("restart: the checkpoint has " + std::to_string(s.particles.size()) +
                                " particles, the scene " + std::to_string(p_.n_real));
  if (s.particles.n_real > 0 && opt_.asph != !s.particles.H.empty())
    throw std::invalid_argument("restart: the checkpoint and the scene differ in SPH / ASPH (Method, or Coupling/Particle "
        "method in a hybrid scene)");
  const auto& q = s.particles;
  for (std::size_t i = 0; i < q.n_real; ++i) {
    auto fail = [&](const std::string& what) {
      throw std::invalid_argument("restart: particle " + std::to_string(i) + " " + what);
    };
    if (q.material[i] < 0 || q.material[i] >= int(materials_.size()))
      fail("has material " + std::to_string(q.material[i] + 1) + " in the checkpoint, but the "
           "scene has " + std::to_string(materials_.size()) + " (Number of materials)");
    if (!(q.m[i] > 0)) fail("has mass " + std::to_string(q.m[i]) + " in the checkpoint");
    // the scene's own particles (a hybrid run appends those its conversions made) come first
    if (i < p_.n_real && (q.material[i] != p_.material[i] ||
                          !(std::abs(q.m[i] - p_.m[i]) <= 1e-9 * p_.m[i])))
      fail("has mass " + std::to_string(q.m[i]) + " kg of material " +
           std::to_string(q.material[i] + 1) + " in the checkpoint, " + std::to_string(p_.m[i]) +
           " kg of material " + std::to_string(p_.material[i] + 1) +
           " in the scene: the checkpoint's bodies are not the scene's");
  }
  for (const auto& [i, code] : s.ghost_source) {
    const long nw = long(walls_.size()), set = -long(code);
    if (i < 0 || std::size_t(i) >= s.particles.n_real || code >= nw ||
        (code < 0 && (set >= (1l << nw) || (set & (set - 1)) == 0)))
      throw std::invalid_argument("restart: a wall ghost of particle " + std::to_string(i) +
                                  " mirrors across a wall the scene does not have");
  }
  p_ = s.particles;
  r_ = s.rates;
  set_h_range(0);
  steps_ = s.steps;
  x_at_build_ = s.x_at_build;
  list_radius_ = s.list_radius;
  search_radius_ = s.search_radius;
  ghost_source_ = s.ghost_source;
  iface_x_at_build_ = s.interface_x_at_build;
  search_.set_lists(s.lists);
  build_pair_index();
  if (opt_.asph) {
    if (s.h_lo.size() != p_.n_real || s.h_hi.size() != p_.n_real ||
        (prune_to_ellipses() && s.H_at_build.size() != p_.n_real &&
         s.H_at_build.size() != p_.n_real + s.interface_x_at_build.size()))
      throw std::invalid_argument("restart: the checkpoint lacks the ASPH eigenvalue ranges or list tensors");
    h_lo_ = s.h_lo;
    H_at_build_ = s.H_at_build;
    invert_build_tensors();
    h_hi_ = s.h_hi;
  }
}

template class ParticleSystem<1>;
template class ParticleSystem<2>;
template class ParticleSystem<3>;

} // namespace sph
