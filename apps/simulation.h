/**
 * @file apps/simulation.h
 * @brief A run: owns only what the scene enables (today the particle system), steps it to the end
 *        time, writes frames, the effective parameters and summary.json.
 */
#pragma once

#include "apps/preview.h"
#include "io/summary.h"
#include "problems/scene.h"
#include "sph/particle_system.h"

#include <csignal>
#include <memory>
#include <stdexcept>
#include <string>

namespace app {

/// Set (to the signal's number) by the executable's SIGINT / SIGTERM handler: the run stops after
/// the step it is in and writes a frame, a checkpoint and the summary of that state, from which a
/// restart continues it.
inline volatile std::sig_atomic_t stop_signal = 0;

/// A run that stopped on a bad state; its last frame and summary are written. Exit code 3.
class RunError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

template <int dim>
class Simulation {
public:
  /// `effective_prm` is written to the run directory as parameters.prm (if not empty).
  explicit Simulation(const problems::Scene& scene, std::string effective_prm = "");

  /// Step to the end time; throws RunError after writing a last frame if the state goes bad.
  void run();

  /// Set up the initial state (as run() does, writing nothing) and report it.
  Preview preview();

  const sph::ParticleSystem<dim>& system() const { return *system_; }
  const io::RunSummary& summary() const { return summary_; }

private:
  void fill_summary(long steps, double t, double wall_s, double pairs);

  problems::Scene scene_;
  std::string effective_prm_;
  std::unique_ptr<sph::ParticleSystem<dim>> system_;
  sph::Totals<dim> initial_;
  io::RunSummary summary_;
};

/// Run a scene of any dimension; returns its summary.
io::RunSummary run_scene(const problems::Scene& scene, const std::string& effective_prm = "");

/// Set a scene up as run_scene would, without stepping or writing anything; what it built.
Preview check_scene(const problems::Scene& scene);

} // namespace app
