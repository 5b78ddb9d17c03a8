/**
 * @file apps/hybrid_simulation.h
 * @brief A run of a hybrid scene (`Method = hybrid`): the meshed body as a deal.II solid whose
 *        distorted elements convert into SPH/ASPH particles, particle bodies beside it, one step
 *        for both (coupling/hybrid.h). Writes mesh (VTU) and particles (VTP) as two parts of one
 *        .pvd series, history.csv, conversions.csv and summary.json.
 */
#pragma once

#include "apps/preview.h"
#include "coupling/hybrid.h"
#include "io/summary.h"
#include "problems/scene.h"

#include <memory>
#include <string>

namespace app {

template <int dim>
class HybridSimulation {
 public:
  explicit HybridSimulation(const problems::Scene& scene, std::string effective_prm = "");

  /// Step to the end time; throws RunError after writing a last frame if the state goes bad.
  void run();

  /// Set up the initial state (as run() does, writing nothing) and report it.
  Preview preview();

  const fem::Solid<dim>& solid() const { return *solid_; }
  const sph::ParticleSystem<dim>& particles() const { return *particles_; }
  const coupling::Hybrid<dim>& coupling() const { return *hybrid_; }
  const io::RunSummary& summary() const { return summary_; }

 private:
  /// The initial state: the coupling's set-up and the conversions at the start, if any.
  void initialise();
  void fill_summary(long steps, double t, double wall_s, double pairs, double element_updates);

  problems::Scene scene_;
  std::string effective_prm_;
  std::unique_ptr<fem::Solid<dim>> solid_;
  std::unique_ptr<sph::ParticleSystem<dim>> particles_;
  std::unique_ptr<coupling::Hybrid<dim>> hybrid_;
  coupling::HybridTotals<dim> initial_;
  coupling::EnergyBooks initial_books_; ///< at the start of this run, as initial_
  io::RunSummary summary_;
};

/// Observables of a hybrid run from the live mesh's nodes and the particles together: for the
/// Taylor scenes final_height_m and final_width_m (nodes on the surface; a particle reaches half
/// its initial spacing (m / rho0)^(1/dim) beyond its centre), and the conversion count.
template <int dim>
problems::Observables measure_hybrid(const problems::Scene& scene, const fem::Solid<dim>& solid,
                                     const sph::ParticleSystem<dim>& particles);

} // namespace app
