/**
 * @file apps/run_loop.h
 * @brief The time loop every run shares: the parts' step vote, the time-step floor, one step,
 *        the guards, frames and checkpoints at their intervals, and the error path (a last frame,
 *        a checkpoint and the summary before the run stops with RunError).
 */
#pragma once

#include "apps/simulation.h"
#include "fem/solid.h"
#include "io/checkpoint.h"
#include "io/output.h"
#include "io/progress.h"
#include "io/summary.h"
#include "problems/scene.h"
#include "sph/particle_system.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>

namespace app {

/// What every run's summary starts with: the scene, the method, the steps taken, the time reached,
/// the wall time and the threads.
inline void fill_run(io::RunSummary& s, const problems::Scene& scene, int dim, long steps,
                     double t, double wall_s) {
  s.scene = scene.name;
  s.variant = scene.variant;
  s.method = problems::to_string(scene.method);
  s.dim = dim;
  s.steps = steps;
  s.end_time = t;
  s.wall_s = wall_s;
  s.threads = omp_get_max_threads();
  if (t < scene.end_time * (1 - 1e-12) && steps >= scene.max_steps) {
    std::ostringstream why;
    why << "stopped at Time/Maximum steps = " << scene.max_steps << ", t = " << t
        << " s of End time " << scene.end_time << " s";
    s.status = why.str();
  } else if (t < scene.end_time * (1 - 1e-12) && stop_signal != 0) {
    std::ostringstream why;
    why << "interrupted by signal " << int(stop_signal) << " at step " << steps << ", t = " << t
        << " s of End time " << scene.end_time << " s (--restart from its checkpoint.h5 continues)";
    s.status = why.str();
  }
}

/// Run `write` and swallow what it throws: the error path's writes after a write already failed.
template <class F>
void try_to(F&& write) {
  try {
    write();
  } catch (const std::exception&) {
  }
}

/// A model's output side as callables, for a model whose writers live in the run's scope: the
/// frame, the checkpoint of the present state, holding one in memory and writing the held one,
/// and the summary of a run that stopped; with the two error paths of step_to_end on them.
struct Writers {
  std::function<void()> write_frame, write_checkpoint, keep_state, write_kept;
  std::function<void(const std::string&)> write_error;
  void frame() { write_frame(); }
  void checkpoint() { write_checkpoint(); }
  void hold() { keep_state(); }
  void stopped(const std::string& why) {
    try_to(write_frame); // the bad state, for inspection; the checkpoint of the last good one
    try_to(write_kept);
    try_to([&] { write_error(why); });
  }
  void output_failed(const std::string& why) {
    try_to(write_checkpoint);
    try_to([&] { write_error(why); });
  }
};

/// The relative conservation errors of a run into its summary: mass, momentum against the start's
/// sum of m |v| (absolute if that is 0), total energy against the start's.
template <class Totals>
void fill_conservation(io::RunSummary& s, const Totals& initial, const Totals& now) {
  s.mass_rel = initial.mass > 0 ? std::abs(now.mass - initial.mass) / initial.mass : 0.0;
  const double dp = (now.momentum - initial.momentum).norm();
  s.momentum_rel = initial.momentum_scale > 0 ? dp / initial.momentum_scale : dp;
  const double e0 = std::abs(initial.total());
  s.energy_rel = e0 > 0 ? std::abs(now.total() - initial.total()) / e0 : 0.0;
}

/// A part's limit on the step: dt, why, and where ("particle 12", "element 3").
struct StepLimit {
  double dt;
  std::string reason;
  std::string where;
};

/**
 * Step `model` from (t, step) to the scene's end time, counting in `tally` what set each step,
 * then write its frame and checkpoint. The model provides
 *   StepLimit limit();                       the stable step of the present state
 *   void advance(double dt, double t, long step);  one step, ending at time t as step `step`
 *   void check();                            throws sph::StateError / fem::ElementError (bad state)
 *   void frame(); void checkpoint();         at their intervals (the model knows t and step)
 *   void hold();                             keep (in memory) a checkpoint of the present state
 *   std::string alive();                     for the progress line: "particles N", "elements N"
 *   void stopped(const std::string& why);    the error path: a last frame of the bad state, the
 *                                            held checkpoint written, the summary
 *   void output_failed(const std::string& why);  a file could not be written: the present state's
 *                                            checkpoint and the summary, each if it can be
 * and sees t and step advance through the references it was given. The model holds the state at
 * the start, every `hold_interval` steps and at every periodic checkpoint, once a check has passed,
 * so a run that stops leaves a checkpoint of a good state at most that many steps back, and no
 * older than the last periodic one, from which a restart reproduces the failure (a restart
 * continues bitwise).
 */
constexpr long hold_interval = 100;

/// Restore a run from checkpoint `path` by `restore()`: a checkpoint the scene cannot take (its
/// counts, mesh, bodies or materials differ) is a CheckpointError naming the file.
template <class F>
void restore_from(const std::string& path, F&& restore) {
  try {
    restore();
  } catch (const std::invalid_argument& e) {
    throw io::CheckpointError(path + ": " + e.what());
  }
}

/// What limits the step, for the progress line: "CFL @particle 12".
inline std::string where(const StepLimit& limit) {
  return limit.where.empty() ? limit.reason : limit.reason + " @" + limit.where;
}

/// Say on stderr, before it runs, that a run will stop at `Time/Maximum steps` short of its end
/// time if its steps stay as small as its first (moduli or a density out by orders of magnitude
/// give a sound speed, and a step, that would take the run longer than anyone waits).
inline void warn_of_step_budget(const problems::Scene& scene, const StepLimit& first, double t,
                                long step) {
  if (!(first.dt > 0)) return; // (stopped just below)
  const double needed = double(step) + (scene.end_time - t) / first.dt;
  if (needed <= double(scene.max_steps)) return;
  std::ostringstream msg;
  msg.precision(3);
  msg << "note: the first step, " << first.dt << " s (" << first.reason << " at " << first.where
      << "), would take " << needed << " steps to reach End time " << scene.end_time
      << " s: the run stops at Time/Maximum steps = " << scene.max_steps
      << " before then unless its step grows\n";
  std::fputs(msg.str().c_str(), stderr);
}

template <class Model>
StepLimit step_to_end(const problems::Scene& scene, Model& model, double& t, long& step,
                      io::Progress& progress, io::StepTally& tally) {
  StepLimit limit{0, "start", ""};
  double dt_first = 0;
  try {
    model.hold(); // (the first state even if it fails its check: the input, reproduced)
    model.check();
    while (t < scene.end_time * (1 - 1e-12) && step < scene.max_steps && stop_signal == 0) {
      limit = model.limit();
      if (dt_first == 0) { // the first step of this run (also after a restart)
        dt_first = limit.dt;
        warn_of_step_budget(scene, limit, t, step);
      }
      const double floor = std::max(scene.min_dt, scene.min_dt_fraction * dt_first);
      // (a zero step is below any floor: a first step of 0 would set the floor itself to 0)
      if (std::isinf(limit.dt))
        throw sph::StateError("the stable time step is infinite: no particle or element limits it "
                              "(every wave speed is zero and nothing accelerates: a cold ideal "
                              "gas, or a zero sound speed c0, say)",
                              -1);
      if (!(limit.dt >= floor) || !(limit.dt > 0)) {
        std::ostringstream msg;
        msg << "the stable time step " << limit.dt << " s (" << limit.reason << " at "
            << limit.where << ") ";
        if (limit.dt > 0)
          msg << "fell below the floor " << floor << " s";
        else
          msg << "is not positive";
        throw sph::StateError(msg.str(), -1);
      }
      const double dt = std::min(limit.dt, scene.end_time - t);
      tally.add(limit.reason, limit.where); // (the last step may be cut to the end time)
      model.advance(dt, t + dt, step + 1);
      t += dt;
      ++step;
      model.check();
      const bool checkpoint_due =
          scene.checkpoint_interval > 0 && step % scene.checkpoint_interval == 0;
      // (held at each checkpoint too: the error path's checkpoint is never older than one on disk)
      if (step % hold_interval == 0 || checkpoint_due) model.hold();
      if (scene.frame_interval > 0 && step % scene.frame_interval == 0) model.frame();
      if (checkpoint_due) model.checkpoint();
      if (progress.due()) progress.update(step, t, dt, where(limit), model.alive());
    }
    model.frame(); // the end state's (or the interrupted run's) frame and checkpoint
    model.checkpoint();
  } catch (const io::OutputError& e) {
    // a frame or checkpoint that could not be written (a full disk, a folder in a file's place):
    // the state is good, so its checkpoint and the summary, as far as the disk lets them
    progress.finish();
    std::ostringstream msg;
    msg << "step " << step << ", t = " << t << " s: " << e.what();
    model.output_failed(msg.str());
    throw RunError(msg.str());
  } catch (const std::runtime_error& e) {
    const bool state = dynamic_cast<const sph::StateError*>(&e) != nullptr ||
                       dynamic_cast<const fem::ElementError*>(&e) != nullptr;
    if (!state) throw;
    progress.finish();
    std::ostringstream msg;
    msg << "step " << step + 1 << ", t = " << t << " s: " << e.what();
    model.stopped(msg.str());
    throw RunError(msg.str());
  }
  progress.update(step, t, limit.dt, where(limit), model.alive(), true);
  progress.finish();
  return limit;
}

} // namespace app
