/**
 * @file sph/particle_system.h
 * @brief The SPH solid: rate equations of Eq. (19)–(21) of Liu, Liu & Lam 2006 with Monaghan
 *        viscosity, variable h (Eq. 11), mirrored-ghost rigid walls, and a leapfrog step.
 *
 * The discrete equations, with sigma = -p I + s and grad_i W_ij the gradient of the kernel of the
 * mean smoothing length h_ij = (h_i + h_j) / 2 (antisymmetric in i, j):
 *   drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij
 *   dv_i/dt   = sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2 - Pi_ij I) grad_i W_ij
 *   de_i/dt   = - sum_j m_j (v_i - v_j) . (sigma_i / rho_i^2) grad_i W_ij
 *               + 1/2 sum_j m_j Pi_ij (v_i - v_j) . grad_i W_ij
 *   L_i       = sum_j (m_j / rho_j) (v_j - v_i) (x) grad_i W_ij              (Eq. 20–21)
 *   ds_i/dt   = Jaumann rate of L_i, then radial return
 * For pressure alone the energy equation is the paper's Eq. (19); written with the full stress it
 * pairs exactly with the momentum equation, so the semi-discrete total energy is conserved, and
 * the momentum equation is antisymmetric in i, j, so total momentum is conserved to round-off.
 */
#pragma once

#include "materials/material.h"
#include "sph/neighbour_search.h"
#include "sph/particles.h"
#include "sph/smoothing.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

/// Numerical options of the particle solver.
struct SphOptions {
  double alpha = 1.0;      ///< Monaghan viscosity, linear term
  double beta = 1.0;       ///< Monaghan viscosity, quadratic term
  double eta2 = 0.01;      ///< the 0.01 h^2 that keeps mu_ij finite at small r
  bool variable_h = true;  ///< evolve h by Eq. (11)
  double cfl = 0.3;        ///< Courant number of the time step
  double neighbour_skin = 0.1; ///< Verlet skin of the neighbour lists, fraction of the support
  /// Continuity as drho_i/dt = rho_i sum_j (m_j / rho_j) v_ij . grad W_ij instead of
  /// sum_j m_j v_ij . grad W_ij: the same for uniform density, better across density jumps.
  bool normalised_continuity = false;
  /// Density by summation, rho_i = sum_j m_j W_ij (self included), instead of the continuity
  /// equation: ties the density to the particle positions (gas shocks); free surfaces lose density.
  bool summation_density = false;
  bool asph = false;          ///< tensor smoothing H (ASPH) instead of scalar h
  int g_smoothing_interval = 2; ///< ASPH: smooth the G field every this many steps (0: never)
  /// ASPH: the time step's length from H's geometric-mean axis, det(H)^(1/dim), instead of its
  /// smallest axis (the default: the shortest kernel extent sets the step)
  bool step_from_mean_axis = false;
  bool ideal_h = false;       ///< ASPH: blend H towards the neighbours' "ideal H" every step
  double ideal_h_blend = 0.2; ///< ASPH: weight of the ideal H in that blend
  double h_over_dx = 1.2;     ///< smoothing length over particle spacing (ideal H, artificial stress)
  /// Monaghan (2000) / Gray, Monaghan & Swift (2001) artificial stress against the tensile
  /// instability: epsilon (0: off, 0.3 typical) and the exponent n of (W_ij / W(dx))^n.
  double artificial_stress = 0.0;
  double artificial_stress_n = 4.0;
  SmoothingLimits limits;     ///< ASPH: eigenvalue and anisotropy limits of H
};

/// A rigid, frictionless wall: the half-space (x - point) . normal < 0 is solid; normal points
/// into the material.
template <int dim>
struct Wall {
  Vec<dim> point;
  Vec<dim> normal;
};

/// Whether two walls whose unit normals have this cosine meet at a right angle (to round-off):
/// only then does their corner get the images across both (make_ghosts).
inline bool walls_at_right_angles(double cosine) {
  return std::abs(cosine) < 1e-12;
}

/// A part's vote for the time step, with its reason and the particle that limits it.
struct TimeStepVote {
  double dt;
  std::string reason;
  long index;
};

/// Totals over the real particles.
template <int dim>
struct Totals {
  double mass = 0, kinetic = 0, internal = 0;
  Vec<dim> momentum = Vec<dim>::Zero();
  double momentum_scale = 0; ///< sum_i m_i |v_i|, the scale against which momentum error is relative
  double total() const { return kinetic + internal; }
};

/// Wall time spent in each stage of the particle solver [s], for the benchmarks.
struct StageTimes {
  double integrate = 0;  ///< kicks, drift, radial return (and ASPH: H update and limits)
  double eos = 0;        ///< pressure and sound speed
  double neighbours = 0; ///< ghosts and neighbour lists
  double pairs = 0;      ///< the pair loop (rates)
  double g_smoothing = 0; ///< ASPH: smoothing of the G field
  /// ASPH: the part of `pairs` spent on the steps that smooth G (the pair loop then also gathers
  /// the Shepard sums of G), and how many steps those were
  double pairs_on_smoothing_steps = 0;
  long smoothing_steps = 0;
  double total() const { return integrate + eos + neighbours + pairs + g_smoothing; }
};

/// Everything a step depends on, so that a restart continues bitwise (see io/checkpoint.h).
template <int dim>
struct Snapshot {
  Particles<dim> particles; ///< the real particles
  Rates<dim> rates;         ///< rates of the current state (the leapfrog's first kick uses them)
  long steps = 0;
  std::vector<Vec<dim>> x_at_build;
  std::vector<double> list_radius;
  double search_radius = 0;
  std::vector<std::array<int, 2>> ghost_source;
  std::vector<std::vector<int>> lists;
  std::vector<double> h_lo, h_hi; ///< ASPH: eigenvalue range of H, as the limits last left it
  std::vector<MatD<dim>> H_at_build; ///< ASPH: H of the real particles when the lists were built
  std::vector<Vec<dim>> interface_x_at_build; ///< interface points when the lists were built
};

template <int dim>
class ParticleSystem {
public:
  ParticleSystem(std::vector<materials::Material> materials, SphOptions options,
                 std::vector<Wall<dim>> walls, Particles<dim> initial);

  /// Evaluate the rates of the initial state (call once before the first advance()).
  void initialise();

  /// Add real particles between steps (the coupling's converted elements): they join the state as
  /// given (ASPH: their H, or h I if they carry none), the lists are rebuilt, and the rates of the
  /// whole set are evaluated again at the present state. The system may have started empty.
  void add_particles(const Particles<dim>& more);

  /// Interface points: another solid's points (the FE mesh's nodes, as particles with their
  /// elements' density and stress) that take part in the real particles' sums with the state
  /// given here, and receive the reactions; nothing else about them changes here. Set before each
  /// evaluation of the rates (between begin_step() and end_step(), or before add_particles() or
  /// refresh_rates()). Pairs among interface points are not summed: their own solid has them.
  void set_interface(const Particles<dim>& points);
  /// The real particles' force on each interface point [N], from the last evaluation; with the
  /// forces on the particles it sums to zero pair by pair.
  const std::vector<Vec<dim>>& interface_forces() const { return iface_force_; }
  /// The rate of work into each interface point's internal energy [W]: its side of the SPH energy
  /// equation, so that interface forces and both sides' energies conserve the total.
  const std::vector<double>& interface_power() const { return iface_power_; }
  /// One pair of a real particle and an interface point, and the force on the point [N].
  struct InterfacePair {
    std::size_t point, particle;
    Vec<dim> force;
  };
  /// The pairs behind interface_forces(), in the order summed there.
  const std::vector<InterfacePair>& interface_pairs() const { return iface_pairs_; }
  /// The interface points as last set.
  const Particles<dim>& interface_points() const { return iface_; }
  /// Their shortest and longest kernel axes (h, h; ASPH: H's smallest and largest eigenvalue).
  const std::vector<std::array<double, 2>>& interface_axes() const { return iface_axes_; }

  /// The largest stable step: CFL on h / (c_L + viscous signal), sqrt(h / |a|), and, in
  /// expansion, rho / |drho/dt| (each times the Courant number), over the particles with a
  /// neighbour in their lists (those alone move ballistically; they vote only if all are alone).
  TimeStepVote stable_time_step() const;

  /// One leapfrog (kick–drift–kick) step; rates at the end of the step are evaluated once.
  /// The same as begin_step(dt) followed by end_step(dt).
  void advance(double dt);
  /// The first half of a step: first kick, drift, and the predicted end-of-step state.
  void begin_step(double dt);
  /// The second half: rates at the predicted state (with the interface as set), second kick.
  void end_step(double dt);
  /// Evaluate the rates again at the present state (the interface changed between steps).
  void refresh_rates() { compute_rates(); }

  /// Throws StateError naming the first particle with a non-finite quantity.
  void check_finite() const;

  Totals<dim> totals() const;

  Snapshot<dim> snapshot() const;
  /// Continue from a snapshot of a system built from the same scene; with `any_count` the
  /// snapshot may hold more particles than the scene made (a hybrid run's converted elements).
  void restore(const Snapshot<dim>& snap, bool any_count = false);

  const Particles<dim>& particles() const { return p_; }
  const Rates<dim>& rates() const { return r_; }
  const std::vector<materials::Material>& materials() const { return materials_; }
  /// The smoothing length that sets particle i's time step (ASPH: the smallest axis of H, or with
  /// step_from_mean_axis its geometric-mean axis).
  double step_length(std::size_t i) const {
    if (!opt_.asph) return p_.h[i];
    if (!opt_.step_from_mean_axis) return h_lo_[i];
    return std::pow(std::abs(p_.H[i].determinant()), 1.0 / dim);
  }
  /// The largest kernel support of a real particle (ASPH: along the largest axis of H) [m].
  double largest_support() const;
  std::size_t n_real() const { return p_.n_real; }
  std::size_t n_ghost() const { return p_.size() - p_.n_real; }
  /// Pair interactions (ordered pairs inside the kernel support) of the last evaluation.
  std::size_t pair_interactions() const { return pair_interactions_; }
  /// Neighbour-list builds since the start (or the restart) of this run (Verlet lists are kept
  /// between builds).
  long list_builds() const { return list_builds_; }
  /// Particles put back in front of a wall they had drifted behind, since the start (or the
  /// restart) of this run (see reflect_at_walls).
  long wall_reflections() const { return wall_reflections_; }
  const StageTimes& stage_times() const { return times_; }

private:
  void evaluate_eos();
  /// The first of particle i's quantities that is non-finite (or a non-positive density or
  /// smoothing length), or nullptr.
  const char* bad_quantity(std::size_t i) const;
  /// Ghosts mirror the real particles within `reach` of a wall (and, within reach of two or three
  /// walls, across each set of them in turn: the corner's images); the set is chosen on a rebuild
  /// and refreshed from its sources otherwise.
  void make_ghosts(bool rebuild, double reach);
  /// A rigid wall is not crossed: real particle i, drifted behind a wall (its ghosts let it
  /// through when it moves faster than they push), is put back at its mirror image and its
  /// half-step velocity into the wall reversed (an elastic bounce; its stress and H are kept).
  void reflect_at_walls(std::size_t i);
  /// True while no pair can have come within the kernel support without being in the lists.
  bool lists_valid() const;
  void compute_rates();
  /// Neighbour lists and ghosts for the current positions (rebuilt only when the skin is used up).
  void update_neighbours();
  template <class Smoothing>
  void sum_density(const Smoothing& smoothing);
  /// The list's entries (offset of each particle's list, and the entry of the reverse pair j -> i
  /// for a real neighbour j), rebuilt with the lists.
  void build_pair_index();
  /// First pass over the pairs: the symmetric terms (kernel gradient, value, viscosity) once per
  /// unordered pair, written to both of its entries.
  template <class Smoothing, bool artificial_stress>
  void pair_terms(const Smoothing& smoothing);
  /// Second pass: the rates of each particle, summed over its list in list order.
  template <class Smoothing, bool artificial_stress>
  void pair_loop(const Smoothing& smoothing);
  /// Artificial stress R = -eps sum_{sigma_a > 0} sigma_a / rho^2 n_a n_a^T of particle i.
  MatD<dim> artificial_stress_of(std::size_t i) const;
  /// ASPH: G = H^-1 and |det G| of every particle (real and ghost).
  void update_inverse_tensors();
  /// ASPH: H of real particle i within its limits; records its smallest and largest eigenvalue.
  void limit_tensor(std::size_t i);
  /// ASPH: replace G by its kernel-weighted (Shepard) average over the neighbours, as summed in
  /// the pair loop of this step (the G the kernels used, at the step's final positions).
  void smooth_tensor_field();
  /// ASPH: H <- (1 - blend) H + blend H_ideal (see ideal_smoothing_tensor), then the limits.
  void ideal_h_update();
  /// Scalar variable h of real particle i within the limits of H's eigenvalues (opt_.limits, in
  /// units of h_over_dx (m / rho0)^(1/dim)); at the largest, a continuity density floor.
  void bound_scalar_h(std::size_t i);
  /// ASPH with a continuity density: rho_i at least its own kernel share m_i |det G_i| W(0)
  /// (bound_scalar_h's floor for H); with the ideal-H blend only once H is at its largest
  /// eigenvalue limit in every direction.
  void floor_asph_density(std::size_t i);
  /// The bounds bound_scalar_h holds h in, for the real particles from `first` on (they follow
  /// from the mass and the material alone: set when particles are made or restored).
  void set_h_range(std::size_t first);
  /// Particle i's kernel reaches support x this (ASPH: the largest axis of H).
  double reach_length(std::size_t i) const;
  /// Radial return of particle i's s; with `record`, the plastic strain and heating are kept.
  void return_to_yield(std::size_t i, bool record);

  std::vector<materials::Material> materials_;
  SphOptions opt_;
  std::vector<Wall<dim>> walls_;
  Particles<dim> p_;
  Rates<dim> r_;
  NeighbourSearch<dim> search_;
  std::size_t pair_interactions_ = 0;
  /// (real particle, wall) of each ghost; a corner ghost's wall is minus its walls' bit mask
  std::vector<std::array<int, 2>> ghost_source_;
  Particles<dim> iface_;                       ///< interface points, behind the ghosts in p_
  /// each interface point's shortest and longest axis: h, h, or H's extreme eigenvalues
  std::vector<std::array<double, 2>> iface_axes_;
  std::vector<Vec<dim>> iface_x_at_build_;     ///< their positions when the lists were built
  std::vector<Vec<dim>> iface_force_;
  std::vector<double> iface_power_;
  std::vector<InterfacePair> iface_pairs_;
  /// The list entries whose neighbour is an interface point, in list order: (particle, entry).
  std::vector<std::pair<std::size_t, std::size_t>> iface_entries_;
  /// Each such entry's force on its particle, power, and interface point (-1: no force).
  struct InterfaceTerm {
    Vec<dim> force;
    double power;
    long point;
  };
  std::vector<InterfaceTerm> iface_terms_;
  /// First interface point in p_ (after the real particles and the wall ghosts).
  std::size_t interface_begin() const { return p_.n_real + ghost_source_.size(); }
  /// The reactions on the interface points from this evaluation's pair terms.
  void interface_reactions();
  std::vector<Vec<dim>> x_at_build_;             ///< real positions when the lists were built
  double search_radius_ = 0;
  std::vector<double> list_radius_; ///< per particle (real, then ghost) at the last build
  std::vector<MatD<dim>> sig_; ///< (-p I + s) / rho^2 of every particle, for the pair loop
  std::vector<double> vol_;    ///< m / rho of every particle
  std::vector<MatD<dim>> art_; ///< artificial stress of every particle (when on)
  /// What a pair shares, stored per list entry (i -> j): grad_i W_ij, Monaghan's Pi_ij and -mu_ij
  /// (0 when receding); all zero outside both supports, where they add nothing to the sums. Kept
  /// small, as the pair loop streams them from memory: W_ij and the artificial-stress factor sit
  /// in pair_w_ and pair_fn_, written only on the steps that use them.
  struct PairTerms {
    Vec<dim> grad;
    double pi, mu;
  };
  std::vector<std::size_t> list_offset_; ///< first entry of particle i's list (real particles, + end)
  std::vector<long> mirror_;             ///< entry of j -> i for entry i -> j (-1: j is a ghost)
  /// The entries each particle evaluates (j >= i: the lower index of a pair, and every ghost and
  /// interface point), as positions in its list, from owned_offset_[i]: the pair terms' loop
  /// visits these alone, with no branch on the list's (cell-ordered, unpredictable) index order.
  std::vector<std::uint32_t> owned_;
  std::vector<std::size_t> owned_offset_;
  std::vector<PairTerms> pair_;
  std::vector<double> pair_w_;  ///< the pair's kernel value (G smoothing, artificial stress)
  std::vector<double> pair_fn_; ///< the artificial stress's factor (W / W(dx))^n
  long steps_ = 0;
  long list_builds_ = 0;
  long wall_reflections_ = 0;
  bool smooth_due_ = false;           ///< ASPH: this step smooths the G field
  std::vector<MatD<dim>> g_smoothed_; ///< ASPH: the smoothed G, summed in the pair loop
  StageTimes times_;
  std::vector<MatD<dim>> G_;      ///< ASPH: H^-1, real and ghost
  std::vector<double> det_g_;     ///< ASPH: |det G|
  std::vector<MatD<dim>> G2_;     ///< ASPH: G G
  std::vector<double> h_lo_, h_hi_; ///< ASPH: smallest and largest eigenvalue of H (real)
  std::vector<std::array<double, 2>> h_range_; ///< SPH, variable h: the bounds of h (real)
  std::vector<MatD<dim>> H_half_;
  // ASPH lists keep the pairs inside either particle's ellipse |G x| < support (1 + skin), with G
  // as it was at the build; they stay valid while H's change since then cannot have closed the skin.
  /// H of the real particles, then of the interface points, at the build
  std::vector<MatD<dim>> H_at_build_;
  std::vector<MatD<dim>> G_at_build_; ///< its inverse
  std::vector<double> g_norm_at_build_; ///< |G_at_build|_2 = 1 / smallest eigenvalue of H there
  /// ASPH: the inverses of H_at_build_ (after a build or a restore).
  void invert_build_tensors();
  bool prune_to_ellipses() const { return opt_.asph && !opt_.ideal_h; }

  // the half-step state of the leapfrog
  std::vector<Vec<dim>> v_half_;
  std::vector<double> rho_half_, e_half_, h_half_;
  std::vector<Mat3> s_half_;
};

} // namespace sph
