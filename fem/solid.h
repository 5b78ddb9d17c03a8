/**
 * @file fem/solid.h
 * @brief Explicit updated-Lagrangian finite-element solid on a deal.II mesh: FE_Q(1)^dim, lumped
 *        mass, leapfrog (central-difference) steps, stress from the same materials/ code as the
 *        particles.
 *
 * The element is the mean-dilatation ("selective-reduced") Q1: the deviatoric stress lives at the
 * 2^dim Gauss points; pressure, density and internal energy are one per element, from the element's
 * volume (rho = m_e / V_e) and its mean dilatation rate. Full integration of the deviatoric part
 * has no hourglass modes; the constant pressure removes the volumetric locking of plastic
 * (isochoric) flow. A linear + quadratic bulk viscosity q spreads shocks over a few elements.
 *
 * Per step (kick–drift–kick, as the particles): v += dt/2 a; walls; x += dt v; then per element,
 * with L = sum_a v_a (x) grad N_a at each Gauss point of the moved mesh: the Jaumann increment with
 * radial return at each Gauss point, the element's volume, density, energy (trapezoidal in p) and
 * EOS pressure, and the internal forces f_a = -int sigma grad N_a dV; a = f / m; v += dt/2 a.
 */
#pragma once

#include "fem/options.h"
#include "materials/material.h"
#include "materials/tensor.h"

#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/tria.h>

#include <Eigen/Core>

#include <array>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fem {

template <int dim>
using Vec = Eigen::Matrix<double, dim, 1>;
using materials::Mat3;

/// A rigid wall: the half-space (x - point) . normal < 0 is solid. A node that reaches it slides
/// on it (frictionless, or with Coulomb friction) and may leave it again, as from an anvil; or, on
/// a symmetry plane, it stays on it once there, free to slide, as the particles' mirrored ghost
/// rows make every wall for particles (a particle in tension is pulled towards its image).
template <int dim>
struct Wall {
  Vec<dim> point;
  Vec<dim> normal;
  double friction = 0; ///< Coulomb coefficient: tangential impulse <= friction x normal impulse
  bool symmetry = false; ///< a node on the wall stays on it (no friction then)
};

/// What the cells of one material id are made of, and how they start.
template <int dim>
struct Part {
  int material = 0;
  Vec<dim> velocity = Vec<dim>::Zero();
  double internal_energy = 0;
};

/// History of a Gauss point (deal.II CellDataStorage).
struct QuadraturePointHistory {
  Mat3 s = Mat3::Zero(); ///< deviatoric Cauchy stress [Pa]
  double eps_p = 0;      ///< equivalent plastic strain
  double T = 0;          ///< temperature [K]
};

/// An element that turned inside out (or a non-finite state), with the element's index.
class ElementError : public std::runtime_error {
 public:
  ElementError(const std::string& what, long element)
      : std::runtime_error(what), element_(element) {}
  long element() const { return element_; }

 private:
  long element_;
};

/// The step a part allows, why, and the element that limits it.
struct StepVote {
  double dt;
  std::string reason;
  long index;
};

template <int dim>
struct FemTotals {
  double mass = 0, kinetic = 0, internal = 0;
  double walls = 0; ///< the kinetic energy the rigid walls have taken (inelastic stops, friction)
  Vec<dim> momentum = Vec<dim>::Zero();
  double momentum_scale = 0;
  double total() const { return kinetic + internal + walls; }
};

/// Everything a step depends on beyond the mesh and the masses of setup(): for checkpoints.
template <int dim>
struct FemSnapshot {
  std::vector<Vec<dim>> x, v, a, v_mid;
  std::vector<double> volume, rho, e, p, c, jac_ratio, dt_cell, dt_cell0;
  std::vector<Mat3> qp_s;
  std::vector<double> qp_eps_p, qp_T;
  std::vector<double> node_mass; ///< lumped masses (elements may have been removed)
  std::vector<int> alive;
  std::vector<Vec<dim>> f_ext; ///< external nodal forces (empty: none)
  long steps = 0;
  double wall_energy = 0; ///< FemTotals::walls
  std::vector<int> on_wall; ///< per wall, per node: held on that symmetry plane (1) or not (0)
  std::vector<int> cell_nodes; ///< each element's nodes in turn: a restart's mesh must be this one
  std::vector<double> q;       ///< each element's bulk viscosity in the present forces [Pa]
  /// each element's forces on its nodes in turn (element c, node a at c 2^dim + a), as they went
  /// into the accelerations (the hybrid step heats the elements after); empty: restore() rebuilds
  /// them from the state (checkpoints of older formats)
  std::vector<Vec<dim>> cell_force;
};

template <int dim>
class Solid {
 public:
  static constexpr int nodes_per_cell = 1 << dim;
  static constexpr int qpoints_per_cell = 1 << dim;

  Solid(std::vector<materials::Material> materials, FemOptions options,
        std::vector<Wall<dim>> walls);

  /// The mesh to fill (GridGenerator, GridIn) before setup(); cell material ids index `parts`.
  dealii::Triangulation<dim>& triangulation() { return tria_; }

  /// Nodes, lumped masses, element state and Gauss-point history for the mesh as it is now.
  void setup(const std::vector<Part<dim>>& parts);

  /// Forces and stable step of the initial state (call once before the first advance()).
  void initialise();

  StepVote stable_time_step() const;
  /// One kick–drift–kick step: begin_step(dt), update_elements(dt), end_step(dt).
  void advance(double dt);
  /// First kick (with the accelerations of the last evaluation), walls, drift.
  void begin_step(double dt);
  /// Element update on the moved mesh and the nodal accelerations (internal + external forces).
  void update_elements(double dt);
  /// Second kick.
  void end_step(double dt);
  /// Forces from outside the mesh on each node (the particles across the coupling interface),
  /// added to the internal forces until set again; the accelerations are updated now.
  void set_external_forces(std::vector<Vec<dim>> forces);
  const std::vector<Vec<dim>>& external_forces() const { return f_ext_; }
  /// Energy from outside into the elements at each node [J], shared among the node's live
  /// elements by their lumped mass there (the interface's side of the pair work).
  void add_nodal_energy(const std::vector<double>& energy);
  /// Energy from outside into each element [J] (one value per element; removed ones take none).
  void add_cell_energy(const std::vector<double>& energy);
  /// With FemOptions::keep_failed: the elements of the last update that inverted or reached a
  /// non-physical state (their forces are left out of this step).
  const std::vector<long>& failed_elements() const { return failed_; }
  /// Why each of failed_elements() failed: "inverted" (a non-positive Jacobian) or
  /// "equation of state" (the EOS refused its density and energy).
  const std::vector<const char*>& failure_reasons() const { return failed_why_; }
  /// Prescribed motion over dt with these nodal velocities (no kicks, no walls), then the element
  /// update and forces as in advance(): for tests and driven boundaries.
  void move_nodes(const std::vector<Vec<dim>>& velocity, double dt);

  FemTotals<dim> totals() const;

  FemSnapshot<dim> snapshot() const;
  /// Continue from a snapshot of a solid set up from the same scene (sizes are checked).
  void restore(const FemSnapshot<dim>& snap);
  /// Throws ElementError for the first element with a non-finite state.
  void check_finite() const;

  std::size_t n_nodes() const { return x_.size(); }
  std::size_t n_cells() const { return cell_nodes_.size(); }
  long steps() const { return steps_; }
  const std::vector<Vec<dim>>& positions() const { return x_; }
  const std::vector<Vec<dim>>& velocities() const { return v_; }
  const std::vector<Vec<dim>>& accelerations() const { return a_; }
  /// Each node's velocity dt on, v + dt a, as the walls leave it: without its normal component on
  /// a symmetry plane that holds it, without the component into a wall it lies on. (Between the
  /// kicks, v + dt/2 a is the end-of-step velocity the leapfrog predicts; on a wall the next step
  /// takes that normal component away again, so the node never moves with it.)
  std::vector<Vec<dim>> predicted_velocities(double dt) const;
  const std::vector<double>& nodal_masses() const { return m_; }
  const std::array<int, nodes_per_cell>& cell_nodes(std::size_t c) const { return cell_nodes_[c]; }
  const QuadraturePointHistory& qp_history(std::size_t c, int q) const { return history(c, q); }
  QuadraturePointHistory& qp_history(std::size_t c, int q) { return history(c, q); }
  const std::vector<materials::Material>& materials() const { return materials_; }

  // per element, for output and for the coupling
  int cell_material(std::size_t c) const { return parts_[part_[c]].material; }
  double cell_mass(std::size_t c) const { return mass_[c]; }
  double density(std::size_t c) const { return rho_[c]; }
  double pressure(std::size_t c) const { return p_[c]; }
  double sound_speed(std::size_t c) const { return c_[c]; }
  double internal_energy(std::size_t c) const { return e_[c]; }
  /// Element averages of the Gauss-point history.
  Mat3 mean_deviatoric_stress(std::size_t c) const;
  double mean_plastic_strain(std::size_t c) const;
  double mean_temperature(std::size_t c) const;
  /// Distortion measures: min / max det J over the Gauss points, and dt_e / dt_e(t = 0).
  double jacobian_ratio(std::size_t c) const { return jac_ratio_[c]; }
  double time_step_ratio(std::size_t c) const { return dt_cell_[c] / dt_cell0_[c]; }

  // element removal (the coupling converts distorted elements into particles)
  bool alive(std::size_t c) const { return alive_[c] != 0; }
  std::size_t n_alive() const;
  /// What a Gauss point of element c carries: position, velocity (interpolated from the nodes), its
  /// share of the element's mass (rho0 dV0 of the point: sum_q m_q N_a(q) is the element's lumped
  /// mass at node a, so momentum is kept exactly), and the Jacobian of the reference map there.
  struct GaussPoint {
    Vec<dim> x, v;
    double mass;
    Eigen::Matrix<double, dim, dim> J;
  };
  std::array<GaussPoint, qpoints_per_cell> gauss_points(std::size_t c) const;
  /// What the element's 2^dim sub-cells (its halves along each reference axis: a quad's quarters)
  /// hold at their centres, in the Gauss points' order (sub-cell q holds Gauss point q): position,
  /// velocity interpolated from the nodes, the Jacobian of the reference map, and the sub-cell's
  /// present volume (exact: 2^dim Gauss points in each). On a regular mesh the centres make a
  /// uniform lattice of spacing half an element, across elements too; the Gauss points do not.
  struct SubCell {
    Vec<dim> x, v;
    double volume;
    Eigen::Matrix<double, dim, dim> J;
  };
  std::array<SubCell, qpoints_per_cell> sub_cells(std::size_t c) const;
  /// Element c's share of the nodes' kinetic energy (in the form totals() counts).
  double kinetic_share(std::size_t c) const;
  /// Element c's share of the nodes' momentum (its lumped masses there times their velocities).
  Vec<dim> momentum_share(std::size_t c) const;
  /// What node k's live elements carry, averaged with their lumped masses at the node: the state
  /// a node shows as a particle at the coupling interface.
  struct NodeState {
    double rho = 0, p = 0, c = 0;
    Mat3 s = Mat3::Zero();
    int material = 0; ///< of the element with the largest share
  };
  NodeState node_state(std::size_t k) const;
  /// Take element c out: it no longer adds mass, force or a time step; its nodes lose its lumped
  /// mass, and a node left without live elements has none.
  void remove_element(std::size_t c);

  /// Write the mesh as it is now to `out` (VTU, deal.II DataOut); the caller commits the file.
  void write_vtu(std::ostream& out, double time, long step);

 private:
  /// Per element: kinematics, stress update, EOS, element forces; then nodal sums. `dt` is the
  /// step just taken (0 for the initial state: no increments, forces of the present stress).
  void compute_forces(double dt);
  using CellGradients = std::array<std::array<Vec<dim>, nodes_per_cell>, qpoints_per_cell>;
  /// The shape gradients grad N_a and det J at each Gauss point of an element with nodes at X.
  void cell_geometry(const std::array<Vec<dim>, nodes_per_cell>& X, CellGradients& grad,
                     std::array<double, qpoints_per_cell>& det) const;
  /// Element c's forces on its nodes (cell_force_) from its Gauss points' stress, p and q.
  void assemble_cell_force(std::size_t c, const CellGradients& grad,
                           const std::array<double, qpoints_per_cell>& dV);
  void apply_walls(double dt);
  /// Pressure and sound speed of element c from its density and energy (after energy came in).
  void update_eos(std::size_t c);
  /// The mean of one history field over cell c's Gauss points.
  template <class T>
  T qp_mean(std::size_t c, T QuadraturePointHistory::*field) const;
  /// The Gauss-point history of cell c (CellDataStorage).
  QuadraturePointHistory& history(std::size_t c, int q) const {
    return *qp_[c * qpoints_per_cell + q];
  }

  std::vector<materials::Material> materials_;
  FemOptions opt_;
  std::vector<Wall<dim>> walls_;
  std::vector<Part<dim>> parts_;

  dealii::Triangulation<dim> tria_;
  dealii::FESystem<dim> fe_;
  dealii::DoFHandler<dim> dof_handler_;
  dealii::CellDataStorage<typename dealii::Triangulation<dim>::cell_iterator,
                          QuadraturePointHistory>
      qp_data_;

  // reference element: shape gradients and values at the Gauss points, weights
  std::array<std::array<Vec<dim>, nodes_per_cell>, qpoints_per_cell> ref_grad_;
  std::array<std::array<double, nodes_per_cell>, qpoints_per_cell> ref_value_;
  std::array<double, qpoints_per_cell> ref_weight_;
  // the same at the sub-cells' centres, and the gradients at the Gauss points of each sub-cell
  std::array<std::array<Vec<dim>, nodes_per_cell>, qpoints_per_cell> sub_grad_;
  std::array<std::array<double, nodes_per_cell>, qpoints_per_cell> sub_value_;
  std::array<std::array<std::array<Vec<dim>, nodes_per_cell>, qpoints_per_cell>, qpoints_per_cell>
      sub_quad_grad_;

  // nodes (the mesh's vertices)
  std::vector<Vec<dim>> x_, v_, a_;
  std::vector<Vec<dim>> v_mid_; ///< v^{n-1/2} of the last step (after the walls), for the energy
  std::vector<double> m_;
  std::vector<std::vector<std::pair<int, int>>> node_cells_; ///< (cell, local node) touching a node

  // elements
  std::vector<std::array<int, nodes_per_cell>> cell_nodes_;
  std::vector<int> part_;
  std::vector<double> mass_, volume_, rho_, e_, p_, c_, jac_ratio_;
  std::vector<double> q_; ///< each element's bulk viscosity in the present forces [Pa]
  std::vector<double> dt_cell_, dt_cell0_;
  /// sqrt(smallest lumped mass share / the mean share) of each element: its stable step shrinks
  /// by this where the initial shape gives its nodes unequal masses
  std::vector<double> step_mass_factor_;
  std::vector<QuadraturePointHistory*> qp_;
  std::vector<int> alive_; ///< 1 while the element counts
  /// the alive elements in index order: the element loops share these, not all elements, between
  /// threads (removed elements gather at the impact end, and would leave one thread idle)
  std::vector<long> live_;
  void update_live();
  std::vector<std::array<double, nodes_per_cell>>
      node_mass_share_;                                       ///< its lumped mass at each node
  std::vector<std::array<double, qpoints_per_cell>> qp_mass_; ///< rho0 dV0 of each Gauss point
  std::vector<std::array<Vec<dim>, nodes_per_cell>> cell_force_;
  std::vector<Vec<dim>> f_int_; ///< internal force on each node (sum of its elements')
  std::vector<Vec<dim>> f_ext_; ///< external force on each node (empty: none)
  std::vector<long> failed_;    ///< see failed_elements()
  std::vector<const char*> failed_why_; ///< see failure_reasons()
  /// a_k = (f_int + f_ext) / m_k (0 for a massless node).
  void update_acceleration(std::size_t k);
  long steps_ = 0;
  double wall_energy_ = 0; ///< FemTotals::walls, summed in apply_walls
  std::vector<int> on_wall_; ///< per wall, per node: reached that symmetry plane, held on it
  double wall_tolerance_ = 0; ///< a node this close to a wall's plane lies on it (1e-9 of the mesh)
};

} // namespace fem
