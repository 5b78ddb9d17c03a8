/**
 * @file coupling/hybrid.h
 * @brief The hybrid FE–particle solid: a deal.II mesh that hands its distorted elements to the
 *        particle solver, the interface forces between the two, and one step for both.
 *
 * Interface: the live mesh's nodes take part in the particles' sums as particles (De Vuyst,
 * Vignjevic & Campbell 2005; Johnson's "nodes as particles"): node k has its lumped mass, and the
 * density, pressure, sound speed and deviatoric stress of its live elements (averaged with their
 * lumped masses at k), h = (h/dx) (m_k / rho_k)^(1/dim). A particle i near the mesh feels
 * m_k (sigma_i / rho_i^2 + sigma_k / rho_k^2 - Pi_ik) grad W_ik, and node k the opposite force, so
 * momentum is exact pair by pair; node k's side of the pair work (the SPH energy equation written
 * for it) goes into its elements' internal energy, so the total energy is that of the two solids.
 * Pairs of nodes are left to the mesh. Unlike a penalty contact this carries pressure, shear and
 * tension across the interface with no stiffness to choose and no gap to open, and it reduces
 * to the pure FE run while there are no particles.
 *
 * Or (InterfacePoints::sub_cells) the mesh shows the particles its elements' sub-cell centres,
 * each with the mass, density, stress and interpolated velocity a conversion would give its
 * particle: a continuation of the particles' lattice, on which their sums hold a uniform stress
 * to round-off. Each pair's reaction acts where the line from the point to the particle leaves
 * the mesh through the point's element's boundary face, on that face's nodes (shape functions
 * there), so the mesh receives the face load its elements' forces balance; the element takes
 * f . (v_point - v_there) with the point's side of the pair work, so the total energy is kept.
 *
 * One step (kick–drift–kick for nodes and particles alike, dt the smaller of the two limits):
 *   the interface's energy for the first half step; particles: first kick, drift; mesh: first
 *   kick, walls, drift, element update; the nodes as interface points at the predicted end-of-step
 *   state; particle rates and the interface reactions; mesh: accelerations with the reactions,
 *   the interface's energy for the second half step, second kick; particles: second kick.
 * After the step, elements that meet a criterion (or inverted) are converted (coupling/convert.h).
 */
#pragma once

#include "coupling/convert.h"
#include "fem/solid.h"
#include "sph/particle_system.h"

#include <string>
#include <vector>

namespace coupling {

/// When an element converts; each criterion is off at 0. Elements that inverted, or whose state
/// their EOS refused, always convert.
struct Criteria {
  double plastic_strain = 0;  ///< the element's mean equivalent plastic strain above this
  double jacobian_ratio = 0;  ///< min / max det J over its Gauss points below this
  double time_step_ratio = 0; ///< its stable step over its initial one below this
};

/// What stands for the mesh in the particles' sums: its nodes (each with its lumped mass), or its
/// elements' sub-cell centres (each with its share of the element's mass, as a converted element's
/// particles would; the reaction goes to the element's nodes with the shape functions there).
enum class InterfacePoints { nodes, sub_cells };

struct HybridOptions {
  Criteria criteria;
  InterfacePoints interface = InterfacePoints::nodes;
  ConvertOptions convert; ///< h/dx, SPH or ASPH, particles per element
  double cfl = 0.3;       ///< Courant number of the interface nodes' acceleration limit
};

/// One conversion, for the log: the element, when and why, and what moved: "before" is what the
/// element had on the mesh (its mass, its lumped shares of the nodes' momentum and kinetic energy,
/// its internal energy), "after" what the new particles carry.
struct ConversionEvent {
  long element = 0;
  double time = 0;
  long step = 0;
  std::string criterion;
  int particles = 0;
  double mass_before = 0, mass_after = 0;
  std::array<double, 3> momentum_before{0, 0, 0}, momentum_after{0, 0, 0};
  double momentum_scale = 0; ///< sum of m |v| over the new particles
  double energy_before = 0, energy_after = 0; ///< kinetic + internal [J]
};

/// A part's limit on the step, why, and which element or particle.
struct HybridVote {
  double dt;
  std::string reason;
  std::string where; ///< "element N" or "particle N"
};

/// Each side's energy books at one moment [J]: the mesh's total (kinetic, internal and the walls'
/// share), the particles' total, what the interface has given the mesh (its work on the nodes and
/// the energy it moved into the elements), and what the conversions took from the mesh and gave
/// the particles, all since the start. Between two moments, a side's change less what it was given
/// is that side's own energy error (errors_since; the two add up to the run's error, less the
/// conversions' own mismatch).
struct EnergyBooks {
  double mesh = 0, particles = 0, to_mesh = 0, converted_out = 0, converted_in = 0;

  struct SideErrors {
    double mesh, particles; ///< [J], signed
  };
  /// Each side's energy error from `start` to these books.
  SideErrors errors_since(const EnergyBooks& start) const {
    const double given = to_mesh - start.to_mesh;
    return {(mesh - start.mesh) - given + (converted_out - start.converted_out),
            (particles - start.particles) + given - (converted_in - start.converted_in)};
  }
};

template <int dim>
struct HybridTotals {
  double mass = 0, kinetic = 0, internal = 0;
  double walls = 0; ///< the energy the rigid walls took from the mesh's nodes (FemTotals::walls)
  Eigen::Matrix<double, dim, 1> momentum = Eigen::Matrix<double, dim, 1>::Zero();
  double momentum_scale = 0;
  double total() const { return kinetic + internal + walls; }
};

/// What the coupling itself carries between steps, for checkpoints (the two parts have their own).
template <int dim>
struct HybridSnapshot {
  std::vector<int> iface_nodes, near_nodes;
  std::vector<Eigen::Matrix<double, dim, 1>> forces; ///< on each interface point
  std::vector<double> power, node_h;
  std::vector<Eigen::Matrix<double, dim, 1>> node_x_sel, particle_x_sel;
  double support_sel = 0, margin = 0, node_support = 0, work = 0, heat = 0;
  std::vector<ConversionEvent> log;
  InterfacePoints interface = InterfacePoints::nodes; ///< what iface_nodes and power refer to
};

template <int dim>
class Hybrid {
 public:
  /// Both parts are set up (the mesh with FemOptions::keep_failed, the particles possibly
  /// empty); neither is initialised yet.
  Hybrid(fem::Solid<dim>& solid, sph::ParticleSystem<dim>& particles, HybridOptions options);

  /// Rates and forces of the initial state, then the conversions it calls for (at t = 0).
  void initialise();
  HybridVote stable_time_step() const;
  /// One step for both parts, then the conversions at the new state (time t, step index step).
  void advance(double dt, double t_end, long step);
  /// Convert every live element that meets a criterion now; returns how many converted.
  std::size_t convert(double t, long step);
  /// Convert these elements now, whatever their state (e.g. a whole block at t = 0).
  void convert_elements(const std::vector<std::size_t>& cells, double t, long step,
                        const std::string& criterion);

  HybridTotals<dim> totals() const;
  HybridSnapshot<dim> snapshot() const;
  /// Continue from a snapshot (after both parts were restored from theirs).
  void restore(const HybridSnapshot<dim>& s);
  const std::vector<ConversionEvent>& log() const { return log_; }
  /// Work the particles did on the mesh nodes [J], and the energy the interface moved into the
  /// elements [J], since the start.
  double interface_work() const { return work_; }
  double interface_heat() const { return heat_; }
  EnergyBooks energy_books() const;

 private:
  /// The nodes near particles as interface points, at velocity v + dt_predict a (the predicted
  /// end-of-step velocity inside a step; 0 between steps).
  void update_interface(double dt_predict);
  /// Choose the live nodes that can come within a kernel support of a particle (or of a particle
  /// in `born`, about to be added) before the next choice: those within the largest support (of
  /// particles and nodes) plus a margin of half that.
  void select_nodes(const sph::Particles<dim>* born = nullptr);
  /// True while no node outside the choice can have closed the margin: the largest displacement
  /// of a node plus that of a particle plus the growth of the largest support (the nodes' as of
  /// the last evaluation) stays below it.
  bool selection_valid() const;
  /// Node k's smoothing length as an interface point.
  double node_h(std::size_t k) const;
  /// The nodes that carry interface point j, and their weights (a node: itself, with weight 1).
  int point_nodes(std::size_t j, std::array<int, fem::Solid<dim>::nodes_per_cell>& nodes,
                  std::array<double, fem::Solid<dim>::nodes_per_cell>& weights) const;
  /// The mesh's velocity (or acceleration) at interface point j, from these nodal values.
  fem::Vec<dim> at_point(std::size_t j, const std::vector<fem::Vec<dim>>& nodal) const;
  /// Each element's live neighbour across each face (2 d + side; side 1: reference coordinate
  /// d = 1), or -1 on the live mesh's boundary; found again after conversions.
  void update_neighbours();
  /// The interface reactions as nodal forces on the mesh.
  void apply_reactions();
  /// Half a step's interface energy into the elements.
  void deposit(double hdt);
  /// Why element c should convert now ("" if it should not).
  std::string criterion(std::size_t c, const std::vector<const char*>& failed) const;
  /// Convert cells[n] for reason why[n], log each, hand the particles over.
  void convert_now(const std::vector<std::size_t>& cells, const std::vector<std::string>& why,
                   double t, long step);

  fem::Solid<dim>& solid_;
  sph::ParticleSystem<dim>& particles_;
  HybridOptions opt_;
  /// Each interface point's origin: its node, or (sub-cells) element c's sub-cell q as
  /// c point_stride + q (q = 2^dim: the element's centre, for one particle per element).
  std::vector<int> iface_nodes_;
  static constexpr int point_stride = fem::Solid<dim>::qpoints_per_cell + 1;
  std::vector<int> near_nodes_;    ///< the nodes chosen by select_nodes()
  std::vector<fem::Vec<dim>> node_x_sel_;     ///< all nodes at the choice
  std::vector<sph::Vec<dim>> particle_x_sel_; ///< the particles at the choice
  double support_sel_ = 0, margin_ = 0;
  double node_support_ = 0; ///< the largest support of an interface point at the last evaluation
  std::vector<double> node_h_; ///< h of each interface point at the last evaluation
  /// Per node (or per element, with sub-cells): the interface power of the last evaluation [W]
  std::vector<double> power_;
  std::vector<fem::Vec<dim>> forces_; ///< on each interface point, from the last evaluation [N]
  /// Sub-cells: each point's inverse Jacobian of its element's reference map and its velocity as
  /// the particles saw it.
  std::vector<fem::Vec<dim>> point_v_;
  std::vector<Eigen::Matrix<double, dim, dim>> point_jinv_;
  /// The nodes' velocities the last interface update predicted (Solid::predicted_velocities).
  std::vector<fem::Vec<dim>> node_v_;
  std::vector<std::array<int, 2 * dim>> neighbours_;
  std::size_t neighbours_at_ = 0; ///< the conversion count they were found for
  std::vector<ConversionEvent> log_;
  double work_ = 0, heat_ = 0;
};

} // namespace coupling
