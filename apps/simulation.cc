/**
 * @file apps/simulation.cc
 * @brief The run loop (see simulation.h).
 */
#include "apps/simulation.h"

#include "apps/fem_simulation.h"
#include "apps/hybrid_simulation.h"
#include "apps/run_loop.h"

#include "io/checkpoint.h"
#include "io/output.h"
#include "io/parameters.h"
#include "io/progress.h"
#include "problems/builders.h"
#include "problems/observables.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <type_traits>
#include <utility>

namespace app {

namespace fs = std::filesystem;

template <int dim>
Simulation<dim>::Simulation(const problems::Scene& scene, std::string effective_prm)
    : scene_(scene), effective_prm_(std::move(effective_prm)) {
  system_ = std::make_unique<sph::ParticleSystem<dim>>(
      scene_.materials, scene_.sph, problems::build_walls<dim>(scene_),
      problems::build_particles<dim>(scene_));
}

template <int dim>
Preview Simulation<dim>::preview() {
  system_->initialise();
  const auto v = system_->stable_time_step();
  return {system_->n_real(), 0, 0, v.dt, v.reason, "particle " + std::to_string(v.index)};
}

template <int dim>
void Simulation<dim>::fill_summary(long steps, double t, double wall_s, double pairs) {
  const auto now = system_->totals();
  fill_run(summary_, scene_, dim, steps, t, wall_s);
  summary_.particles = system_->n_real();
  summary_.pair_interactions_per_s = wall_s > 0 ? pairs / wall_s : 0.0;
  summary_.list_builds = system_->list_builds();
  summary_.wall_reflections = system_->wall_reflections();
  fill_conservation(summary_, initial_, now);
  summary_.observables = problems::measure<dim>(scene_, system_->particles());
}

template <int dim>
void Simulation<dim>::run() {
  if (scene_.threads > 0) omp_set_num_threads(scene_.threads);
  io::make_run_directory(scene_.output_dir);
  const std::string summary_path = (fs::path(scene_.output_dir) / "summary.json").string();

  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const std::string base = scene_.name + (scene_.variant.empty() ? "" : "_" + scene_.variant);
  const std::string checkpoint_path = (fs::path(scene_.output_dir) / "checkpoint.h5").string();
  io::Progress progress(scene_.quiet, scene_.end_time);

  double t = 0;
  long step = 0;
  double pairs = 0;
  long last_frame = -1;
  // history.csv: per material, the mass-averaged velocity, at every frame (e.g. the projectile's
  // residual velocity in the penetration scenes), and the stable step there with what sets it
  std::ostringstream history;
  history << "t_s";
  for (const auto& m : scene_.materials)
    for (int d = 0; d < dim; ++d) history << ",v" << "xyz"[d] << "_" << m.name << "_m_per_s";
  history << ",dt_s,dt_limit,dt_particle\n";
  std::string history_name = "history.csv";
  auto record = [&] {
    const auto& p = system_->particles();
    std::vector<double> mass(scene_.materials.size(), 0.0);
    std::vector<sph::Vec<dim>> mom(scene_.materials.size(), sph::Vec<dim>::Zero());
    for (std::size_t i = 0; i < p.n_real; ++i) {
      mass[p.material[i]] += p.m[i];
      mom[p.material[i]] += p.m[i] * p.v[i];
    }
    history << t;
    for (std::size_t k = 0; k < mass.size(); ++k)
      for (int d = 0; d < dim; ++d) history << "," << (mass[k] > 0 ? mom[k][d] / mass[k] : 0.0);
    const auto vote = system_->stable_time_step();
    history << "," << vote.dt << "," << vote.reason << "," << vote.index << "\n";
    io::write_atomically((fs::path(scene_.output_dir) / history_name).string(), history.str());
  };
  std::function<void()> frame;

  system_->initialise();
  if (!scene_.restart_file.empty()) {
    const auto c = io::read_checkpoint<dim>(scene_.restart_file);
    io::expect_checkpoint_of(c, scene_.restart_file, scene_.name,
                             problems::to_string(scene_.method), scene_.end_time);
    restore_from(scene_.restart_file, [&] { system_->restore(c.state); });
    t = c.time;
    step = c.step;
    history_name = "history_restart_" + std::to_string(step) + ".csv";
  }
  // set up and checked: a fresh run's first write, so the directory is cleared of an earlier one
  if (scene_.restart_file.empty()) io::clear_earlier_run(scene_.output_dir);
  io::write_parameters(scene_.output_dir, effective_prm_, step);
  // a restarted run writes its own series beside the first one
  io::FrameWriter writer(scene_.output_dir,
                         step == 0 ? base : base + "_restart_" + std::to_string(step),
                         step == 0 ? "particles" : "particles_r" + std::to_string(step));
  auto state = [&] {
    return io::Checkpoint<dim>{scene_.name, problems::to_string(scene_.method), t, step,
                               system_->snapshot()};
  };
  auto checkpoint = [&] { io::write_checkpoint<dim>(checkpoint_path, state()); };
  io::Checkpoint<dim> held;
  initial_ = system_->totals(); // conservation is measured from the start of this run
  frame = [&] {
    if (last_frame == step) return;
    if (scene_.write_frames) writer.write(*system_, t, step);
    record();
    last_frame = step;
  };
  frame();
  struct Loop : Writers {
    Simulation& sim;
    double& pairs;
    StepLimit limit() const {
      const auto v = sim.system_->stable_time_step();
      return {v.dt, v.reason, "particle " + std::to_string(v.index)};
    }
    void advance(double dt, double, long) {
      sim.system_->advance(dt);
      pairs += double(sim.system_->pair_interactions());
    }
    void check() const { sim.system_->check_finite(); }
    std::string alive() const { return "particles " + std::to_string(sim.system_->n_real()); }
  } loop{{frame, checkpoint, [&] { held = state(); },
          [&] { io::write_checkpoint<dim>(checkpoint_path, held); },
          [&](const std::string& why) {
            fill_summary(step, t, wall(), pairs);
            summary_.status = "error: " + why;
            io::write_summary(summary_path, summary_);
          }},
         *this,
         pairs};
  step_to_end(scene_, loop, t, step, progress, summary_.step_limits);
  fill_summary(step, t, wall(), pairs);
  io::write_summary(summary_path, summary_);
}

namespace {

/// `use(sim)` on a `Sim<dim>` made for the scene; `Sim` exists in the dimensions of `dims`.
template <template <int> class Sim, int... dims, class Use>
auto in_dim(const problems::Scene& scene, const std::string& prm, const char* method, Use use) {
  decltype(use(std::declval<Sim<2>&>())) out{};
  bool made = false;
  auto one = [&](auto d) {
    if (scene.dim != decltype(d)::value) return;
    Sim<decltype(d)::value> sim(scene, prm);
    out = use(sim);
    made = true;
  };
  (one(std::integral_constant<int, dims>{}), ...);
  if (!made)
    throw std::invalid_argument(scene.file + ": Method = " + method + " needs Dimension = 2 or 3");
  return out;
}

/// `use(sim)` on the scene's simulation (particles, FE or hybrid). A state error that escapes
/// (the run loop turns its own into RunError) is the initial state's: bad input, named as such.
template <class Use>
auto with_simulation(const problems::Scene& scene, const std::string& prm, Use use) {
  auto initial = [&](const char* what) {
    return io::ParameterError(
        scene.file + ": the initial state: " + what +
        " (see the bodies' Material, Velocity and Specific internal energy, and the materials' "
        "Density and equation of state)");
  };
  try {
    switch (scene.method) {
    case problems::Method::fem:
      return in_dim<FemSimulation, 2, 3>(scene, prm, "fem", use);
    case problems::Method::hybrid:
      return in_dim<HybridSimulation, 2, 3>(scene, prm, "hybrid", use);
    default:
      return in_dim<Simulation, 1, 2, 3>(scene, prm, "sph", use);
    }
  } catch (const materials::NonPhysicalState& e) {
    throw initial(e.what());
  } catch (const sph::StateError& e) {
    throw initial(e.what());
  } catch (const fem::ElementError& e) {
    throw initial(e.what());
  }
}

} // namespace

io::RunSummary run_scene(const problems::Scene& scene, const std::string& effective_prm) {
  return with_simulation(scene, effective_prm, [](auto& sim) {
    sim.run();
    return sim.summary();
  });
}

Preview check_scene(const problems::Scene& scene) {
  if (scene.threads > 0) omp_set_num_threads(scene.threads);
  return with_simulation(scene, "", [](auto& sim) { return sim.preview(); });
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

} // namespace app
