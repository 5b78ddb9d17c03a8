/**
 * @file io/summary.h
 * @brief DIR/summary.json: what a run measured (nlohmann-json), in the shape every scene keeps.
 */
#pragma once

#include "problems/observables.h"

#include <map>
#include <string>

namespace io {

/// What set each step of a run: how many steps each limit (CFL, acceleration, ...) and each
/// particle or element set, as the stable-step vote named them.
struct StepTally {
  std::map<std::string, long> by_reason, by_where;
  void add(const std::string& reason, const std::string& where) {
    ++by_reason[reason];
    if (!where.empty()) ++by_where[where];
  }
};

struct RunSummary {
  std::string scene, variant, method;
  int dim = 2;
  long steps = 0;
  double end_time = 0, wall_s = 0;
  int threads = 1;
  std::size_t particles = 0;
  double pair_interactions_per_s = 0;
  long list_builds = 0; ///< particle scenes: neighbour-list builds (Verlet lists kept between)
  long wall_reflections = 0;           ///< particle scenes: particles put back in front of a wall
  std::size_t elements = 0, nodes = 0; ///< FE scenes
  double element_updates_per_s = 0;
  double mass_rel = 0, momentum_rel = 0, energy_rel = 0;
  /// FE and hybrid scenes: the kinetic energy the rigid walls took from the mesh's nodes over the
  /// run, relative to the start's total energy; energy_rel counts it on the balance's books.
  double walls_energy_rel = 0;
  /// Hybrid scenes: conversions in all and per criterion, elements left, the interface's work on
  /// the mesh and the energy it moved into the elements [J], the largest relative mismatch of
  /// mass, momentum and energy over the conversions (the log is DIR/conversions.csv).
  bool hybrid = false;
  long conversions = 0;
  problems::Observables conversions_by_criterion;
  std::size_t elements_alive = 0;
  double interface_work_J = 0, interface_heat_J = 0;
  /// Each side's energy error, relative to the start's total: the mesh's (or the particles')
  /// change less what the interface gave it and the conversions brought it (signed; the two add
  /// up to the run's energy error, less the conversions' own mismatch).
  double energy_mesh_rel = 0, energy_particles_rel = 0;
  double conversion_mass_rel = 0, conversion_momentum_rel = 0, conversion_energy_rel = 0;
  /// The steps of this run (since its start or restart) by what set them; summary.json keeps the
  /// counts by limit and the five particles or elements that set the most steps.
  StepTally step_limits;
  std::string status = "completed"; ///< or the error that stopped the run
  problems::Observables observables;
};

std::string to_json(const RunSummary& s);
void write_summary(const std::string& path, const RunSummary& s);

} // namespace io
