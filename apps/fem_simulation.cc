/**
 * @file apps/fem_simulation.cc
 * @brief The FE run loop (see fem_simulation.h).
 */
#include "apps/fem_simulation.h"

#include "apps/run_loop.h"
#include "apps/simulation.h"
#include "io/checkpoint.h"
#include "io/output.h"
#include "io/parameters.h"
#include "io/progress.h"
#include "problems/builders.h"
#include "problems/observables.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <omp.h>

#include <chrono>
#include <functional>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace app {

namespace fs = std::filesystem;

namespace {

/// The body's mesh: a subdivided block, or (3D) a cylinder along y, refined `refinements` times.
template <int dim>
void make_mesh(const problems::BodySpec& b, dealii::Triangulation<dim>& tria) {
  using problems::BodySpec;
  switch (b.shape) { // no default: a new shape left out is a compiler warning (-Wswitch)
  case BodySpec::Shape::block: {
    dealii::Point<dim> lo, hi;
    std::vector<unsigned> n(dim);
    for (int d = 0; d < dim; ++d) {
      lo[d] = b.lower_corner[d];
      hi[d] = b.lower_corner[d] + b.size[d];
      n[d] = unsigned(b.elements[d]);
    }
    dealii::GridGenerator::subdivided_hyper_rectangle(tria, n, lo, hi);
    tria.refine_global(unsigned(b.refinements));
    break;
  }
  case BodySpec::Shape::cylinder:
    if constexpr (dim == 3) {
      // deal.II's cylinder lies along x: refine on its manifold, then turn it onto y
      dealii::GridGenerator::subdivided_cylinder(tria, unsigned(b.elements[0]), b.radius,
                                                 0.5 * b.length);
      tria.refine_global(unsigned(b.refinements));
      tria.set_all_manifold_ids(dealii::numbers::flat_manifold_id);
      tria.reset_all_manifolds();
      dealii::GridTools::rotate(dealii::Tensor<1, 3>({0.0, 0.0, 1.0}), 0.5 * M_PI, tria);
      dealii::GridTools::shift(
          dealii::Tensor<1, 3>({b.centre[0], b.centre[1] + 0.5 * b.length, b.centre[2]}), tria);
    } else {
      throw std::invalid_argument("cylinder bodies are 3D only");
    }
    break;
  case BodySpec::Shape::mesh_file: {
    dealii::GridIn<dim> in;
    in.attach_triangulation(tria);
    std::ifstream file(b.mesh_file);
    try {
      in.read_msh(file);
    } catch (const dealii::ExceptionBase& e) {
      throw std::invalid_argument(b.mesh_file + ": not a Gmsh mesh deal.II can read (" +
                                  io::message_of(e).substr(0, 300) + ")");
    }
    if (tria.n_active_cells() == 0) throw std::invalid_argument(b.mesh_file + ": no cells");
    if (!tria.all_reference_cells_are_hyper_cube())
      throw std::invalid_argument(b.mesh_file + ": the FE solid takes " +
                                  (dim == 2 ? "quadrilaterals" : "hexahedra") +
                                  " only (the mesh has triangles, tetrahedra, prisms or pyramids)");
    dealii::GridTools::scale(b.mesh_scale, tria);
    tria.refine_global(unsigned(b.refinements));
    break;
  }
  case BodySpec::Shape::disc_rings:
    throw std::invalid_argument(
        "an FE body must be a block, a cylinder or a mesh file, not disc_rings");
  }
}

} // namespace

template <int dim>
std::unique_ptr<fem::Solid<dim>> build_solid(const problems::Scene& scene,
                                             const fem::FemOptions& options) {
  std::vector<fem::Wall<dim>> walls;
  for (const auto& w : scene.walls) {
    fem::Wall<dim> wall;
    for (int d = 0; d < dim; ++d) {
      wall.point[d] = w.point[d];
      wall.normal[d] = w.normal[d];
    }
    wall.friction = w.friction;
    wall.symmetry = w.symmetry;
    walls.push_back(wall);
  }
  std::vector<const problems::BodySpec*> meshed;
  for (const auto& b : scene.bodies)
    if (b.meshed) meshed.push_back(&b);
  if (meshed.size() != 1)
    throw std::invalid_argument(
        scene.file + ": a scene has one meshed body for now (" + std::to_string(meshed.size()) +
        " given; see Number of bodies and Body k/Discretisation): meshes of several bodies are "
        "not merged yet");
  auto solid = std::make_unique<fem::Solid<dim>>(scene.materials, options, walls);
  const auto& b = *meshed[0];
  const std::size_t body = std::size_t(&b - scene.bodies.data());
  try {
    make_mesh<dim>(b, solid->triangulation());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(scene.file + ": Body " + std::to_string(body + 1) + "/" +
                                (b.shape == problems::BodySpec::Shape::mesh_file ? "Mesh file: "
                                                                                  : "Shape: ") +
                                e.what());
  }
  std::vector<std::array<double, 3>> nodes;
  const auto& tria = solid->triangulation();
  for (std::size_t k = 0; k < tria.n_vertices(); ++k)
    if (tria.get_used_vertices()[k]) {
      nodes.push_back({0.0, 0.0, 0.0});
      for (int d = 0; d < dim; ++d) nodes.back()[std::size_t(d)] = tria.get_vertices()[k][d];
    }
  problems::check_in_front_of_walls(scene, body, nodes, "node");
  for (const auto& cell : solid->triangulation().active_cell_iterators())
    cell->set_material_id(0);
  fem::Part<dim> part;
  part.material = b.material;
  for (int d = 0; d < dim; ++d)
    part.velocity[d] = b.velocity[d];
  part.internal_energy = b.internal_energy;
  solid->setup({part});
  return solid;
}

template <int dim>
FemSimulation<dim>::FemSimulation(const problems::Scene& scene, std::string effective_prm)
    : scene_(scene), effective_prm_(std::move(effective_prm)),
      solid_(build_solid<dim>(scene_, scene_.fem)) {}

template <int dim>
problems::Observables measure_fem(const problems::Scene& scene, const fem::Solid<dim>& solid) {
  if (scene.name == "piston") { // the element centres against the two-wave solution
    std::vector<problems::PistonPoint> points;
    for (std::size_t c = 0; c < solid.n_cells(); ++c) {
      if (!solid.alive(c)) continue;
      double x = 0, u = 0;
      for (const int k : solid.cell_nodes(c)) {
        x += solid.positions()[std::size_t(k)][0] / fem::Solid<dim>::nodes_per_cell;
        u += solid.velocities()[std::size_t(k)][0] / fem::Solid<dim>::nodes_per_cell;
      }
      points.push_back({x, u, solid.mean_deviatoric_stress(c)(0, 0) - solid.pressure(c),
                        solid.cell_mass(c) / solid.density(c)});
    }
    return problems::piston(scene, points);
  }
  // over the nodes that still carry mass (the nodes of converted elements only have none)
  using V = Eigen::Matrix<double, dim, 1>;
  V lo = V::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  double r = 0;
  std::vector<double> centre(3, 0.0);
  for (const auto& b : scene.bodies)
    if (b.meshed && !b.centre.empty()) centre = b.centre;
  for (std::size_t k = 0; k < solid.n_nodes(); ++k) {
    if (!(solid.nodal_masses()[k] > 0)) continue;
    const V& x = solid.positions()[k];
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
    if constexpr (dim == 3)
      r = std::max(r, std::hypot(x[0] - centre[0], x[2] - centre[2]));
  }
  problems::Observables obs{{"final_height_m", hi[1] - lo[1]}, {"final_width_m", hi[0] - lo[0]}};
  if constexpr (dim == 3) obs.emplace_back("final_diameter_m", 2 * r);
  return obs;
}

template <int dim>
Preview FemSimulation<dim>::preview() {
  solid_->initialise();
  const auto v = solid_->stable_time_step();
  return {0,    solid_->n_cells(), solid_->n_nodes(),
          v.dt, v.reason,          "element " + std::to_string(v.index)};
}

template <int dim>
void FemSimulation<dim>::fill_summary(long steps, double t, double wall_s) {
  const auto now = solid_->totals();
  fill_run(summary_, scene_, dim, steps, t, wall_s);
  summary_.elements = solid_->n_cells();
  summary_.nodes = solid_->n_nodes();
  summary_.element_updates_per_s =
      wall_s > 0 ? double(steps) * double(solid_->n_cells()) / wall_s : 0.0;
  fill_conservation(summary_, initial_, now); // (the walls take momentum)
  summary_.walls_energy_rel = (now.walls - initial_.walls) / std::abs(initial_.total());
  summary_.observables = measure_fem<dim>(scene_, *solid_);
}

template <int dim>
void FemSimulation<dim>::run() {
  if (scene_.threads > 0) omp_set_num_threads(scene_.threads);
  io::make_run_directory(scene_.output_dir);
  const std::string summary_path = (fs::path(scene_.output_dir) / "summary.json").string();
  std::string base = scene_.name + (scene_.variant.empty() ? "" : "_" + scene_.variant);
  std::string history_name = "history.csv", frame_prefix = "mesh";
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  io::Progress progress(scene_.quiet, scene_.end_time);

  double t = 0;
  long step = 0, last_frame = -1;
  std::vector<std::pair<double, std::string>> records;
  std::ostringstream history;
  history << "t_s";
  for (int d = 0; d < dim; ++d)
    history << ",v"
            << "xyz"[d] << "_m_per_s";
  history << ",kinetic_J,internal_J,walls_J\n";
  auto frame = [&] {
    if (last_frame == step) return;
    last_frame = step;
    const auto tot = solid_->totals();
    Eigen::Matrix<double, dim, 1> v = tot.momentum / tot.mass;
    history << t;
    for (int d = 0; d < dim; ++d)
      history << "," << v[d];
    history << "," << tot.kinetic << "," << tot.internal << "," << tot.walls << "\n";
    io::write_atomically((fs::path(scene_.output_dir) / history_name).string(), history.str());
    if (!scene_.write_frames) return;
    std::ostringstream name;
    name << "frames/" << frame_prefix << "_" << std::setw(6) << std::setfill('0') << records.size()
         << ".vtu";
    std::ostringstream vtu;
    solid_->write_vtu(vtu, t, step);
    io::write_atomically((fs::path(scene_.output_dir) / name.str()).string(), vtu.str());
    records.emplace_back(t, name.str());
    std::ostringstream pvd;
    dealii::DataOutBase::write_pvd_record(pvd, records);
    io::write_atomically((fs::path(scene_.output_dir) / (base + ".pvd")).string(), pvd.str());
  };

  const std::string checkpoint_path = (fs::path(scene_.output_dir) / "checkpoint.h5").string();
  auto state = [&] {
    return io::FemCheckpoint<dim>{scene_.name, problems::to_string(scene_.method), t, step,
                                  solid_->snapshot()};
  };
  auto checkpoint = [&] { io::write_fem_checkpoint<dim>(checkpoint_path, state()); };
  io::FemCheckpoint<dim> held;
  solid_->initialise();
  if (!scene_.restart_file.empty()) {
    const auto c = io::read_fem_checkpoint<dim>(scene_.restart_file);
    io::expect_checkpoint_of(c, scene_.restart_file, scene_.name,
                             problems::to_string(scene_.method), scene_.end_time);
    restore_from(scene_.restart_file, [&] { solid_->restore(c.state); });
    t = c.time;
    step = c.step;
    base += "_restart_" + std::to_string(step);
    history_name = "history_restart_" + std::to_string(step) + ".csv";
    frame_prefix = "mesh_r" + std::to_string(step);
  }
  // set up and checked: a fresh run's first write, so the directory is cleared of an earlier one
  if (scene_.restart_file.empty()) io::clear_earlier_run(scene_.output_dir);
  io::write_parameters(scene_.output_dir, effective_prm_, step);
  initial_ = solid_->totals(); // conservation is measured from the start of this run
  frame();
  struct Loop : Writers {
    FemSimulation& sim;
    StepLimit limit() const {
      const auto v = sim.solid_->stable_time_step();
      return {v.dt, v.reason, "element " + std::to_string(v.index)};
    }
    void advance(double dt, double, long) { sim.solid_->advance(dt); }
    void check() const { sim.solid_->check_finite(); }
    std::string alive() const { return "elements " + std::to_string(sim.solid_->n_alive()); }
  } loop{{frame, checkpoint, [&] { held = state(); },
          [&] { io::write_fem_checkpoint<dim>(checkpoint_path, held); },
          [&](const std::string& why) {
            fill_summary(step, t, wall());
            summary_.status = "error: " + why;
            io::write_summary(summary_path, summary_);
          }},
         *this};
  step_to_end(scene_, loop, t, step, progress, summary_.step_limits);
  fill_summary(step, t, wall());
  io::write_summary(summary_path, summary_);
}

template class FemSimulation<2>;
template class FemSimulation<3>;
template std::unique_ptr<fem::Solid<2>> build_solid<2>(const problems::Scene&, const fem::FemOptions&);
template std::unique_ptr<fem::Solid<3>> build_solid<3>(const problems::Scene&, const fem::FemOptions&);
template problems::Observables measure_fem<2>(const problems::Scene&, const fem::Solid<2>&);
template problems::Observables measure_fem<3>(const problems::Scene&, const fem::Solid<3>&);

} // namespace app
