/**
 * @file apps/fem_simulation.h
 * @brief A run of a pure-FE scene (`Method = fem`): meshes the bodies, steps the Solid to the end
 *        time, writes VTU frames in a .pvd series, history.csv and summary.json.
 */
#pragma once

#include "apps/preview.h"
#include "fem/solid.h"
#include "io/summary.h"
#include "problems/scene.h"

#include <memory>
#include <string>

namespace app {

template <int dim>
class FemSimulation {
 public:
  explicit FemSimulation(const problems::Scene& scene, std::string effective_prm = "");

  /// Step to the end time; throws RunError after writing a last frame if an element fails.
  void run();

  /// Set up the initial state (as run() does, writing nothing) and report it.
  Preview preview();

  const fem::Solid<dim>& solid() const { return *solid_; }
  const io::RunSummary& summary() const { return summary_; }

 private:
  void fill_summary(long steps, double t, double wall_s);

  problems::Scene scene_;
  std::string effective_prm_;
  std::unique_ptr<fem::Solid<dim>> solid_;
  fem::FemTotals<dim> initial_;
  io::RunSummary summary_;
};

/// The scene's one meshed body as a Solid, set up (not initialised).
template <int dim>
std::unique_ptr<fem::Solid<dim>> build_solid(const problems::Scene& scene,
                                             const fem::FemOptions& options);

/// Observables of an FE run, from the nodes: final_height_m (extent along y), final_width_m
/// (extent along x) and, in 3D, final_diameter_m (twice the largest distance from the y axis
/// through the body's centre).
template <int dim>
problems::Observables measure_fem(const problems::Scene& scene, const fem::Solid<dim>& solid);

} // namespace app
