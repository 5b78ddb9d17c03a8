/**
 * @file apps/simulation.cc
 * @brief The run loop (see simulation.h).
 */
#include "apps/simulation.h"

#include "apps/fem_simulation.h"
#include "apps/hybrid_simulation.h"

#include "io/checkpoint.h"
#include "io/output.h"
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
void Simulation<dim>::fill_summary(long steps, double t, double wall_s, double pairs) {
  const auto now = system_->totals();
  summary_.scene = scene_.name;
  summary_.variant = scene_.variant;
  summary_.method = problems::to_string(scene_.method);
  summary_.dim = dim;
  summary_.steps = steps;
  summary_.end_time = t;
  summary_.wall_s = wall_s;
  summary_.threads = omp_get_max_threads();
  summary_.particles = system_->n_real();
  summary_.pair_interactions_per_s = wall_s > 0 ? pairs / wall_s : 0.0;
  summary_.mass_rel = std::abs(now.mass - initial_.mass) / initial_.mass;
  summary_.momentum_rel = initial_.momentum_scale > 0
                              ? (now.momentum - initial_.momentum).norm() / initial_.momentum_scale
                              : (now.momentum - initial_.momentum).norm();
  const double e0 = std::abs(initial_.total());
  summary_.energy_rel = e0 > 0 ? std::abs(now.total() - initial_.total()) / e0 : 0.0;
  summary_.observables = problems::measure<dim>(scene_, system_->particles());
}

template <int dim>
void Simulation<dim>::run() {
  if (scene_.threads > 0) omp_set_num_threads(scene_.threads);
  fs::create_directories(scene_.output_dir);
  if (!effective_prm_.empty())
    io::write_atomically((fs::path(scene_.output_dir) / "parameters.prm").string(), effective_prm_);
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
  // residual velocity in the penetration scenes)
  std::ostringstream history;
  history << "t_s";
  for (const auto& m : scene_.materials)
    for (int d = 0; d < dim; ++d) history << ",v" << "xyz"[d] << "_" << m.name << "_m_per_s";
  history << "\n";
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
    history << "\n";
    io::write_atomically((fs::path(scene_.output_dir) / history_name).string(), history.str());
  };
  std::function<void()> frame;

  system_->initialise();
  if (!scene_.restart_file.empty()) {
    const auto c = io::read_checkpoint<dim>(scene_.restart_file);
    if (c.scene != scene_.name || c.method != problems::to_string(scene_.method))
      throw io::CheckpointError(scene_.restart_file + ": a checkpoint of " + c.scene + " (" + c.method +
                                "), not of " + scene_.name + " (" + problems::to_string(scene_.method) + ")");
    system_->restore(c.state);
    t = c.time;
    step = c.step;
    history_name = "history_restart_" + std::to_string(step) + ".csv";
  }
  // a restarted run writes its own series beside the first one
  io::FrameWriter writer(scene_.output_dir,
                         step == 0 ? base : base + "_restart_" + std::to_string(step),
                         step == 0 ? "particles" : "particles_r" + std::to_string(step));
  auto checkpoint = [&] {
    io::write_checkpoint<dim>(checkpoint_path,
                              {scene_.name, problems::to_string(scene_.method), t, step, system_->snapshot()});
  };
  initial_ = system_->totals(); // conservation is measured from the start of this run
  frame = [&] {
    if (last_frame == step) return;
    if (scene_.write_frames) writer.write(*system_, t, step);
    record();
    last_frame = step;
  };
  frame();
  sph::TimeStepVote vote{0, "start", -1};
  double dt_first = 0;
  try {
    system_->check_finite();
    while (t < scene_.end_time * (1 - 1e-12) && step < scene_.max_steps) {
      vote = system_->stable_time_step();
      if (dt_first == 0) dt_first = vote.dt; // the first step of this run (also after a restart)
      const double floor = std::max(scene_.min_dt, scene_.min_dt_fraction * dt_first);
      if (!(vote.dt >= floor)) {
        std::ostringstream msg;
        msg << "the stable time step " << vote.dt << " s (" << vote.reason << " at particle "
            << vote.index << ") fell below the floor " << floor << " s";
        throw sph::StateError(msg.str(), vote.index);
      }
      const double dt = std::min(vote.dt, scene_.end_time - t);
      system_->advance(dt);
      t += dt;
      ++step;
      pairs += double(system_->pair_interactions());
      system_->check_finite();
      if (scene_.frame_interval > 0 && step % scene_.frame_interval == 0) frame();
      if (scene_.checkpoint_interval > 0 && step % scene_.checkpoint_interval == 0) checkpoint();
      progress.update(step, t, dt, vote.reason + " @" + std::to_string(vote.index),
                      system_->n_real());
    }
  } catch (const sph::StateError& e) {
    progress.finish();
    std::ostringstream msg;
    msg << "step " << step + 1 << ", t = " << t << " s: " << e.what();
    frame(); // the last state, for inspection, and a checkpoint of it
    checkpoint();
    fill_summary(step, t, wall(), pairs);
    summary_.status = "error: " + msg.str();
    io::write_summary(summary_path, summary_);
    throw RunError(msg.str());
  }
  progress.update(step, t, vote.dt, vote.reason, system_->n_real(), true);
  progress.finish();
  frame();
  checkpoint();
  fill_summary(step, t, wall(), pairs);
  io::write_summary(summary_path, summary_);
}

io::RunSummary run_scene(const problems::Scene& scene, const std::string& effective_prm) {
  if (scene.method == problems::Method::fem) {
    if (scene.dim == 2) {
      FemSimulation<2> sim(scene, effective_prm);
      sim.run();
      return sim.summary();
    }
    if (scene.dim == 3) {
      FemSimulation<3> sim(scene, effective_prm);
      sim.run();
      return sim.summary();
    }
    throw std::invalid_argument(scene.file + ": Method = fem needs Dimension = 2 or 3");
  }
  if (scene.method == problems::Method::hybrid) {
    if (scene.dim == 2) {
      HybridSimulation<2> sim(scene, effective_prm);
      sim.run();
      return sim.summary();
    }
    if (scene.dim == 3) {
      HybridSimulation<3> sim(scene, effective_prm);
      sim.run();
      return sim.summary();
    }
    throw std::invalid_argument(scene.file + ": Method = hybrid needs Dimension = 2 or 3");
  }
  switch (scene.dim) {
  case 1: {
    Simulation<1> sim(scene, effective_prm);
    sim.run();
    return sim.summary();
  }
  case 2: {
    Simulation<2> sim(scene, effective_prm);
    sim.run();
    return sim.summary();
  }
  default: {
    Simulation<3> sim(scene, effective_prm);
    sim.run();
    return sim.summary();
  }
  }
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

} // namespace app
