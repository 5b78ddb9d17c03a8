/**
 * @file io/checkpoint.h
 * @brief HDF5 checkpoints of a particle run: the full state a step depends on (particles, rates,
 *        neighbour lists, ghost set, counters), the time and the step, so that a restart continues
 *        bitwise. Written atomically (temporary name, fsync, then rename).
 *
 * Layout: attributes `format` ("impact-checkpoint-2"), `scene`, `method`, `dim`, `time_s`, `step`;
 * groups `particles/`, `rates/`, `lists/` of plain datasets (n x components, row-major).
 */
#pragma once

#include "coupling/hybrid.h"
#include "fem/solid.h"
#include "sph/particle_system.h"

#include <sstream>
#include <stdexcept>
#include <string>

namespace io {

/// A checkpoint that is missing, truncated, of another format, scene or dimension.
class CheckpointError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Throws CheckpointError unless checkpoint `c`, read from `path`, is of this scene and method
/// and lies before the scene's end time.
template <class C>
void expect_checkpoint_of(const C& c, const std::string& path, const std::string& scene,
                          const std::string& method, double end_time) {
  if (c.scene != scene || c.method != method)
    throw CheckpointError(path + ": a checkpoint of " + c.scene + " (" + c.method + "), not of " +
                          scene + " (" + method + ")");
  if (!(c.time >= 0) || c.step < 0) {
    std::ostringstream msg;
    msg << path << ": the checkpoint is at t = " << c.time << " s, step " << c.step
        << ": neither may be negative";
    throw CheckpointError(msg.str());
  }
  if (!(c.time < end_time * (1 - 1e-12))) {
    std::ostringstream msg;
    msg << path << ": the checkpoint is at t = " << c.time << " s, not before Time/End time = "
        << end_time << " s: nothing to run";
    throw CheckpointError(msg.str());
  }
}

template <int dim>
struct Checkpoint {
  std::string scene, method;
  double time = 0;
  long step = 0;
  sph::Snapshot<dim> state;
};

template <int dim>
void write_checkpoint(const std::string& path, const Checkpoint<dim>& c);

/// Reads `path`; throws CheckpointError naming the file and what is wrong.
template <int dim>
Checkpoint<dim> read_checkpoint(const std::string& path);

/// The same for an FE run: groups `nodes/` (with `on_wall`, which nodes each symmetry-plane wall
/// holds), `elements/`, `gauss_points/`, the energy the walls took as attribute `wall_energy_J`
/// (format "impact-fem-checkpoint-5").
template <int dim>
struct FemCheckpoint {
  std::string scene, method;
  double time = 0;
  long step = 0;
  fem::FemSnapshot<dim> state;
};

template <int dim>
void write_fem_checkpoint(const std::string& path, const FemCheckpoint<dim>& c);

template <int dim>
FemCheckpoint<dim> read_fem_checkpoint(const std::string& path);

/// A hybrid run: the particle groups as in a particle checkpoint, the mesh's as in an FE one
/// with "mesh_" before each name, and `coupling/`, with the interface points' kind (format
/// "impact-hybrid-checkpoint-6").
template <int dim>
struct HybridCheckpoint {
  std::string scene, method;
  double time = 0;
  long step = 0;
  sph::Snapshot<dim> particles;
  fem::FemSnapshot<dim> mesh;
  coupling::HybridSnapshot<dim> coupling;
};

template <int dim>
void write_hybrid_checkpoint(const std::string& path, const HybridCheckpoint<dim>& c);

template <int dim>
HybridCheckpoint<dim> read_hybrid_checkpoint(const std::string& path);

} // namespace io
