/**
 * @file apps/hybrid_simulation.cc
 * @brief The hybrid run (see hybrid_simulation.h).
 */
#include "apps/hybrid_simulation.h"

#include "apps/fem_simulation.h"
#include "apps/run_loop.h"
#include "io/checkpoint.h"
#include "io/output.h"
#include "io/progress.h"
#include "problems/builders.h"
#include "problems/observables.h"

#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace app {

namespace fs = std::filesystem;

namespace {

/// Throws std::invalid_argument if a particle of a particle body starts inside the mesh (bodies
/// that overlap; touching is fine: the particle centres lie half a spacing inside their body).
template <int dim>
void expect_outside_mesh(const problems::Scene& scene, const dealii::Triangulation<dim>& tria,
                         const sph::Particles<dim>& p) {
  if (p.size() == 0) return;
  const dealii::MappingQ1<dim> mapping;
  const dealii::GridTools::Cache<dim> cache(tria, mapping);
  const auto box = dealii::GridTools::compute_bounding_box(tria);
  for (std::size_t i = 0; i < p.size(); ++i) {
    dealii::Point<dim> x;
    for (int d = 0; d < dim; ++d) x[d] = p.x[i][d];
    if (!box.point_inside(x)) continue; // (the cell search is slow for a point outside the mesh)
    const auto found = dealii::GridTools::find_active_cell_around_point(cache, x);
    if (found.first == tria.end()) continue;
    std::ostringstream msg;
    msg << scene.file << ": a particle body overlaps the meshed body: the particle at ("
        << p.x[i].transpose() << ") lies inside element " << found.first->active_cell_index();
    throw std::invalid_argument(msg.str());
  }
}

} // namespace

template <int dim>
HybridSimulation<dim>::HybridSimulation(const problems::Scene& scene, std::string effective_prm)
    : scene_(scene), effective_prm_(std::move(effective_prm)) {
  fem::FemOptions fe = scene_.fem;
  fe.keep_failed = true; // inverted elements convert
  solid_ = build_solid<dim>(scene_, fe);
  sph::SphOptions sph = scene_.sph;
  sph.asph = scene_.coupling.asph;
  auto particles = problems::build_particles<dim>(scene_);
  expect_outside_mesh(scene_, solid_->triangulation(), particles);
  particles_ = std::make_unique<sph::ParticleSystem<dim>>(
      scene_.materials, sph, problems::build_walls<dim>(scene_), std::move(particles));
  coupling::HybridOptions opt;
  opt.criteria = {scene_.coupling.plastic_strain, scene_.coupling.jacobian_ratio,
                  scene_.coupling.time_step_ratio};
  opt.convert = {scene_.smoothing_factor, scene_.coupling.asph, scene_.coupling.per_element, 0.0};
  opt.cfl = scene_.sph.cfl;
  opt.interface = scene_.coupling.sub_cell_interface ? coupling::InterfacePoints::sub_cells
                                                     : coupling::InterfacePoints::nodes;
  hybrid_ = std::make_unique<coupling::Hybrid<dim>>(*solid_, *particles_, opt);
}

template <int dim>
void HybridSimulation<dim>::initialise() {
  hybrid_->initialise();
  if (scene_.coupling.convert_at_start) {
    std::vector<std::size_t> all(solid_->n_cells());
    for (std::size_t c = 0; c < all.size(); ++c)
      all[c] = c;
    hybrid_->convert_elements(all, 0.0, 0, "at start");
  }
}

template <int dim>
Preview HybridSimulation<dim>::preview() {
  initialise();
  const auto v = hybrid_->stable_time_step();
  return {particles_->n_real(), solid_->n_alive(), solid_->n_nodes(), v.dt, v.reason, v.where};
}

template <int dim>
problems::Observables measure_hybrid(const problems::Scene& scene, const fem::Solid<dim>& solid,
                                     const sph::ParticleSystem<dim>& particles) {
  const auto& p = particles.particles();
  const auto& mats = particles.materials();
  if (scene.name == "plate_penetration") {
    // the live nodes as points of their material, beside the particles
    sph::Particles<dim> all = p;
    all.resize(p.n_real);
    for (std::size_t k = 0; k < solid.n_nodes(); ++k) {
      if (!(solid.nodal_masses()[k] > 0)) continue;
      const std::size_t i = all.size();
      all.resize(i + 1);
      all.x[i] = solid.positions()[k];
      all.v[i] = solid.velocities()[k];
      all.m[i] = solid.nodal_masses()[k];
      all.material[i] = solid.node_state(k).material;
    }
    all.n_real = all.size();
    return problems::measure<dim>(scene, all);
  }
  if (scene.name != "taylor_plate" && scene.name != "taylor_bar_3d") return {};
  // extents along the wall normal n from the wall, and across it
  const auto walls = problems::build_walls<dim>(scene);
  if (walls.empty()) return {};
  const sph::Vec<dim> n = walls[0].normal.normalized();
  // (3D, as the FE bar's: the width along x, and the diameter about the wall point's normal line)
  double top = -std::numeric_limits<double>::infinity(), lo = -top, hi = top, r_max = 0;
  auto add = [&](const sph::Vec<dim>& x, double half) {
    top = std::max(top, (x - walls[0].point).dot(n) + half);
    const double across = dim == 2 ? x[0] * -n[1] + x[1] * n[0] : x[0];
    lo = std::min(lo, across - half);
    hi = std::max(hi, across + half);
    if constexpr (dim == 3) {
      const sph::Vec<dim> d = x - walls[0].point;
      r_max = std::max(r_max, (d - d.dot(n) * n).norm() + half);
    }
  };
  for (std::size_t k = 0; k < solid.n_nodes(); ++k)
    if (solid.nodal_masses()[k] > 0) add(solid.positions()[k], 0.0);
  for (std::size_t i = 0; i < p.n_real; ++i)
    add(p.x[i], 0.5 * std::pow(p.m[i] / mats[std::size_t(p.material[i])].density, 1.0 / dim));
  problems::Observables out{{"final_height_m", top}, {"final_width_m", hi - lo}};
  if constexpr (dim == 3) out.emplace_back("final_diameter_m", 2 * r_max);
  return out;
}

template <int dim>
void HybridSimulation<dim>::fill_summary(long steps, double t, double wall_s, double pairs,
                                         double element_updates) {
  const auto now = hybrid_->totals();
  auto& s = summary_;
  fill_run(s, scene_, dim, steps, t, wall_s);
  s.particles = particles_->n_real();
  s.pair_interactions_per_s = wall_s > 0 ? pairs / wall_s : 0.0;
  s.list_builds = particles_->list_builds();
  s.wall_reflections = particles_->wall_reflections();
  s.elements = solid_->n_cells();
  s.nodes = solid_->n_nodes();
  s.element_updates_per_s = wall_s > 0 ? element_updates / wall_s : 0.0;
  fill_conservation(s, initial_, now);
  s.walls_energy_rel = (now.walls - initial_.walls) / std::abs(initial_.total());
  s.hybrid = true;
  const auto& log = hybrid_->log();
  s.conversions = long(log.size());
  std::map<std::string, double> by;
  s.conversion_mass_rel = s.conversion_momentum_rel = s.conversion_energy_rel = 0;
  for (const auto& ev : log) {
    by[ev.criterion] += 1;
    s.conversion_mass_rel =
        std::max(s.conversion_mass_rel, std::abs(ev.mass_after - ev.mass_before) / ev.mass_before);
    double dp = 0;
    for (int d = 0; d < 3; ++d)
      dp += std::pow(ev.momentum_after[d] - ev.momentum_before[d], 2);
    if (ev.momentum_scale > 0)
      s.conversion_momentum_rel =
          std::max(s.conversion_momentum_rel, std::sqrt(dp) / ev.momentum_scale);
    if (ev.energy_before != 0)
      s.conversion_energy_rel =
          std::max(s.conversion_energy_rel,
                   std::abs(ev.energy_after - ev.energy_before) / std::abs(ev.energy_before));
  }
  s.conversions_by_criterion.assign(by.begin(), by.end());
  s.elements_alive = solid_->n_alive();
  s.interface_work_J = hybrid_->interface_work();
  s.interface_heat_J = hybrid_->interface_heat();
  const auto side = hybrid_->energy_books().errors_since(initial_books_);
  const double scale = std::abs(initial_.total());
  s.energy_mesh_rel = side.mesh / scale;
  s.energy_particles_rel = side.particles / scale;
  s.observables = measure_hybrid<dim>(scene_, *solid_, *particles_);
  s.observables.emplace_back("conversions", double(log.size()));
}

namespace {

/// DIR/conversions.csv: one line per conversion event.
template <class Log>
std::string conversion_table(const Log& log) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "element,t_s,step,criterion,particles,mass_before_kg,mass_after_kg,"
         "px_before,py_before,pz_before,px_after,py_after,pz_after,energy_before_J,energy_after_J\n";
  for (const auto& ev : log) {
    out << ev.element << "," << ev.time << "," << ev.step << "," << ev.criterion << ","
        << ev.particles << "," << ev.mass_before << "," << ev.mass_after;
    for (double v : ev.momentum_before)
      out << "," << v;
    for (double v : ev.momentum_after)
      out << "," << v;
    out << "," << ev.energy_before << "," << ev.energy_after << "\n";
  }
  return out.str();
}

} // namespace

template <int dim>
void HybridSimulation<dim>::run() {
  if (scene_.threads > 0) omp_set_num_threads(scene_.threads);
  const fs::path dir(scene_.output_dir);
  io::make_run_directory(scene_.output_dir);
  const std::string summary_path = (dir / "summary.json").string();
  std::string base = scene_.name + (scene_.variant.empty() ? "" : "_" + scene_.variant);
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  io::Progress progress(scene_.quiet, scene_.end_time);

  double t = 0, pairs = 0,
         element_updates = 0; // (the live elements' updates, summed over the steps)
  long step = 0, last_frame = -1;
  std::size_t logged = 0;
  std::ostringstream history;
  history << "t_s,particles,elements_alive,conversions,kinetic_J,internal_J,walls_J,"
             "interface_work_J,dt_s,dt_limit,dt_where\n";
  std::string history_name = "history.csv", prefix = "particles", mesh_prefix = "mesh";

  initialise();
  if (!scene_.restart_file.empty()) {
    const auto c = io::read_hybrid_checkpoint<dim>(scene_.restart_file);
    io::expect_checkpoint_of(c, scene_.restart_file, scene_.name,
                             problems::to_string(scene_.method), scene_.end_time);
    restore_from(scene_.restart_file, [&] {
      // the scene's particles (with any it converted at the start), then the checkpoint's
      // conversions' own
      auto made = [](const std::vector<coupling::ConversionEvent>& log) {
        std::size_t n = 0;
        for (const auto& e : log) n += std::size_t(e.particles);
        return n;
      };
      const std::size_t expected =
          particles_->n_real() - made(hybrid_->log()) + made(c.coupling.log);
      if (c.particles.particles.n_real != expected)
        throw std::invalid_argument(
            "restart: the checkpoint has " + std::to_string(c.particles.particles.n_real) +
            " particles, the scene's bodies and the checkpoint's conversions " +
            std::to_string(expected));
      solid_->restore(c.mesh);
      particles_->restore(c.particles, true);
      hybrid_->restore(c.coupling);
    });
    t = c.time;
    step = c.step;
    logged = hybrid_->log().size();
    // a restarted run writes its own series beside the first one
    const std::string r = "_restart_" + std::to_string(step);
    base += r;
    history_name = "history" + r + ".csv";
    prefix = "particles_r" + std::to_string(step);
    mesh_prefix = "mesh_r" + std::to_string(step);
  }
  // set up and checked: a fresh run's first write, so the directory is cleared of an earlier one
  if (scene_.restart_file.empty()) io::clear_earlier_run(scene_.output_dir);
  io::write_parameters(scene_.output_dir, effective_prm_, step);
  io::FrameWriter writer(scene_.output_dir, base, prefix);
  initial_ = hybrid_->totals(); // conservation is measured from the start of this run
  initial_books_ = hybrid_->energy_books();

  struct Model {
    HybridSimulation& sim;
    double& t;
    long& step;
    double& pairs;
    double& element_updates;
    long& last_frame;
    std::size_t& logged;
    std::ostringstream& history;
    io::FrameWriter& writer;
    const std::string& summary_path;
    const std::string& history_name;
    const std::string& mesh_prefix;
    std::function<double()> wall;
    io::HybridCheckpoint<dim> held{};

    StepLimit limit() const {
      const auto v = sim.hybrid_->stable_time_step();
      return {v.dt, v.reason, v.where};
    }
    void advance(double dt, double t_new, long step_new) {
      sim.hybrid_->advance(dt, t_new, step_new);
      pairs += double(sim.particles_->pair_interactions());
      element_updates += double(sim.solid_->n_alive());
    }
    void check() const {
      sim.solid_->check_finite();
      sim.particles_->check_finite();
    }
    void frame() {
      if (last_frame == step) return;
      last_frame = step;
      const auto tot = sim.hybrid_->totals();
      history << t << "," << sim.particles_->n_real() << "," << sim.solid_->n_alive() << ","
              << sim.hybrid_->log().size() << "," << tot.kinetic << "," << tot.internal << ","
              << tot.walls << "," << sim.hybrid_->interface_work();
      const auto vote = sim.hybrid_->stable_time_step(); // the next step's, and what sets it
      history << "," << vote.dt << "," << vote.reason << "," << vote.where << "\n";
      const fs::path dir(sim.scene_.output_dir);
      io::write_atomically((dir / history_name).string(), history.str());
      if (sim.hybrid_->log().size() != logged) {
        io::write_atomically((dir / "conversions.csv").string(),
                             conversion_table(sim.hybrid_->log()));
        logged = sim.hybrid_->log().size();
      }
      if (!sim.scene_.write_frames) return;
      writer.write(*sim.particles_, t, step);
      std::ostringstream name;
      name << "frames/" << mesh_prefix << "_" << std::setw(6) << std::setfill('0') << writer.frames() - 1 << ".vtu";
      std::ostringstream vtu;
      sim.solid_->write_vtu(vtu, t, step);
      io::write_atomically((dir / name.str()).string(), vtu.str());
      writer.add_part(t, name.str(), 1);
    }
    io::HybridCheckpoint<dim> state() const {
      return {sim.scene_.name, problems::to_string(sim.scene_.method), t,
              step, sim.particles_->snapshot(), sim.solid_->snapshot(),
              sim.hybrid_->snapshot()};
    }
    void write(const io::HybridCheckpoint<dim>& c) const {
      const fs::path dir(sim.scene_.output_dir);
      io::write_hybrid_checkpoint<dim>((dir / "checkpoint.h5").string(), c);
    }
    void checkpoint() const { write(state()); }
    void hold() { held = state(); }
    std::string alive() const {
      return "particles " + std::to_string(sim.particles_->n_real()) + ", elements " +
             std::to_string(sim.solid_->n_alive());
    }
    void summary(const std::string& why) {
      sim.fill_summary(step, t, wall(), pairs, element_updates);
      sim.summary_.status = "error: " + why;
      io::write_summary(summary_path, sim.summary_);
    }
    void stopped(const std::string& why) {
      try_to([&] { frame(); }); // the bad state, for inspection; the last good one's checkpoint
      try_to([&] { write(held); });
      try_to([&] { summary(why); });
    }
    void output_failed(const std::string& why) {
      try_to([&] { checkpoint(); });
      try_to([&] { summary(why); });
    }
  } model{*this,   t,      step,         pairs,        element_updates, last_frame, logged,
          history, writer, summary_path, history_name, mesh_prefix,     wall};

  model.frame();
  step_to_end(scene_, model, t, step, progress, summary_.step_limits);
  io::write_atomically((dir / "conversions.csv").string(), conversion_table(hybrid_->log()));
  fill_summary(step, t, wall(), pairs, element_updates);
  io::write_summary(summary_path, summary_);
}

template class HybridSimulation<2>;
template class HybridSimulation<3>;
template problems::Observables measure_hybrid<2>(const problems::Scene&, const fem::Solid<2>&,
                                                 const sph::ParticleSystem<2>&);
template problems::Observables measure_hybrid<3>(const problems::Scene&, const fem::Solid<3>&,
                                                 const sph::ParticleSystem<3>&);

} // namespace app
