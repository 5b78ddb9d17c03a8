/**
 * @file problems/scene.h
 * @brief What a scene is, as plain data: materials, bodies, walls, numerical options, output.
 *
 * io/parameters.cc fills it from a .prm file; the builders in this folder turn its bodies into
 * particles. Plain C++ so that the particle engine and its tests never see deal.II.
 */
#pragma once

#include "fem/options.h"
#include "materials/material.h"
#include "sph/particle_system.h"

#include <string>
#include <vector>

namespace problems {

enum class Method { sph, asph, fem, hybrid };

/// A body of particles on a lattice.
struct BodySpec {
  enum class Shape { block, disc_rings, cylinder, mesh_file } shape = Shape::block;
  int material = 0;
  std::vector<double> lower_corner; ///< block: corner with the smallest coordinates [m]
  std::vector<double> size;         ///< block: edge lengths [m]
  std::vector<int> counts;          ///< block: particles per direction
  std::vector<double> centre;       ///< disc: centre; cylinder: centre of its lower end [m]
  double radius = 0;                ///< disc, cylinder: radius [m]
  double spacing = 0;               ///< disc: ring spacing; particle cylinder: lattice spacing [m]
  double length = 0;                ///< cylinder: length along y [m] (centre: of its lower end)
  std::vector<int> elements;        ///< FE: elements per axis (block), axial subdivisions (cylinder)
  int refinements = 0;              ///< FE: global refinements of that mesh
  std::string mesh_file;            ///< FE, mesh_file: a Gmsh .msh (absolute, or relative to the scene)
  double mesh_scale = 1;            ///< FE, mesh_file: its coordinates times this are metres
  std::vector<double> velocity;     ///< initial velocity [m/s]
  double radial_velocity = 0;       ///< disc: plus this along (x - centre) / |x - centre| [m/s]
  double internal_energy = 0;       ///< initial specific internal energy [J/kg]
  double blast_energy = 0;          ///< plus this energy [J; J/m in 2D] shared by mass within
  double blast_radius = 0;          ///< this distance of the Centre [m] (a point blast)
  bool meshed = false;              ///< FE mesh (fem, hybrid) or particles (sph, asph, hybrid)
};

/// The FE–particle coupling of a hybrid scene (see coupling/hybrid.h); criteria are off at 0.
struct CouplingSpec {
  bool asph = true;            ///< converted elements become ASPH (else SPH) particles
  double plastic_strain = 0;   ///< convert above this mean equivalent plastic strain
  double jacobian_ratio = 0;   ///< convert below this min/max det J
  double time_step_ratio = 0;  ///< convert below this fraction of the initial element step
  int per_element = 0;         ///< particles per converted element: 1 or 2^dim (0: 2^dim)
  bool convert_at_start = false; ///< the whole mesh converts at t = 0 (for comparisons)
  bool sub_cell_interface = false; ///< the mesh shows the particles its sub-cells (else its nodes)
};

struct WallSpec {
  std::vector<double> point;
  std::vector<double> normal;
  double friction = 0; ///< Coulomb coefficient on meshed bodies (particles: frictionless ghosts)
  bool symmetry = false; ///< FE nodes that reach the wall stay on it (particles: always so)
};

struct Scene {
  std::string name;    ///< e.g. taylor_plate
  std::string variant; ///< e.g. sph
  std::string file;    ///< the .prm it was read from
  int dim = 2;
  Method method = Method::sph;

  double end_time = 0;
  long max_steps = 0;
  double min_dt = 0;           ///< stop if the stable step falls below this [s]
  double min_dt_fraction = 0;  ///< ... or below this fraction of the first step
  long max_particles = 0;      ///< refuse scenes with more particles (memory guard)
  double smoothing_factor = 1.2; ///< h = factor x particle spacing
  sph::SphOptions sph;
  fem::FemOptions fem;
  CouplingSpec coupling;

  std::vector<materials::Material> materials;
  std::vector<BodySpec> bodies;
  std::vector<WallSpec> walls;

  std::string output_dir;
  long frame_interval = 0; ///< steps between frames; 0 writes the first and last only
  long checkpoint_interval = 0; ///< steps between checkpoints; 0: at the end (and on a stop) only
  std::string restart_file;     ///< continue from this checkpoint
  /// What the reader noticed and let pass: keys set that this scene's method does not use
  std::vector<std::string> notes;
  bool write_frames = true;
  int threads = 0; ///< 0: OpenMP's default
  bool quiet = false;
};

std::string to_string(Method m);

} // namespace problems
