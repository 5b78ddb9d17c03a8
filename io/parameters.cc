/**
 * @file io/parameters.cc
 * @brief Declaring, reading and validating scene files (see parameters.h).
 *
 * The number of materials, bodies and walls is itself a parameter, so the file is read twice: once
 * leniently for the counts, then strictly with every section declared.
 */
#include "io/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace io {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

namespace {

const char* method_names = "sph|asph|fem|hybrid";
const char* eos_names = "mie_gruneisen|tillotson|ideal_gas|stiffened_gas|linear";
const char* strength_names = "none|elastic_perfectly_plastic|johnson_cook";

Patterns::List doubles(unsigned min_len = 1, unsigned max_len = 3) {
  return Patterns::List(Patterns::Double(), min_len, max_len, ",");
}

void declare_counts(ParameterHandler& ph) {
  ph.declare_entry("Scene", "unnamed", Patterns::Anything(), "scene name (taylor_plate, ...)");
  ph.declare_entry("Variant", "", Patterns::Anything(), "variant of the scene (sph, asph, fem, ...)");
  ph.declare_entry("Dimension", "2", Patterns::Integer(1, 3), "spatial dimension; 2D is planar");
  ph.declare_entry("Method", "sph", Patterns::Selection(method_names), "solver of the scene");
  ph.declare_entry("Number of materials", "1", Patterns::Integer(1, 16));
  ph.declare_entry("Number of bodies", "1", Patterns::Integer(0, 64));
  ph.declare_entry("Number of walls", "0", Patterns::Integer(0, 6));
}

void declare_material(ParameterHandler& ph) {
  ph.declare_entry("Name", "material", Patterns::Anything());
  ph.declare_entry("Density", "1000", Patterns::Double(1e-12), "initial density [kg/m^3]");
  ph.declare_entry("Equation of state", "mie_gruneisen", Patterns::Selection(eos_names));
  ph.enter_subsection("Mie-Gruneisen");
  ph.declare_entry("Reference density", "0", Patterns::Double(0),
                   "rho0 [kg/m^3]; 0 takes the material's Density");
  ph.declare_entry("c0", "3630", Patterns::Double(1e-12), "bulk sound speed [m/s]");
  ph.declare_entry("s", "1.8", Patterns::Double(0, 10), "slope of the us-up Hugoniot");
  ph.declare_entry("Gamma0", "1.81", Patterns::Double(0, 10), "Grueneisen coefficient");
  ph.declare_entry("Tension limit", "0", Patterns::Double(0),
                   "largest tension (spall) [Pa]; 0: no limit");
  ph.leave_subsection();
  ph.enter_subsection("Tillotson");
  ph.declare_entry("Reference density", "0", Patterns::Double(0),
                   "rho0 [kg/m^3]; 0 takes the material's Density");
  ph.declare_entry("a", "0.5", Patterns::Double(0, 10));
  ph.declare_entry("b", "1.63", Patterns::Double(0, 10));
  ph.declare_entry("A", "75.2e9", Patterns::Double(0), "[Pa]");
  ph.declare_entry("B", "65.0e9", Patterns::Double(), "[Pa]");
  ph.declare_entry("alpha", "5", Patterns::Double(0, 100));
  ph.declare_entry("beta", "5", Patterns::Double(0, 100));
  ph.declare_entry("E0", "5.0e6", Patterns::Double(1e-12), "[J/kg]");
  ph.declare_entry("E_iv", "2.7e6", Patterns::Double(0), "incipient vaporisation energy [J/kg]");
  ph.declare_entry("E_cv", "14.1e6", Patterns::Double(0), "complete vaporisation energy [J/kg]");
  ph.declare_entry("Cut-off density ratio", "0", Patterns::Double(0, 1),
                   "below this rho/rho0 the material carries no tension (0: off)");
  ph.declare_entry("Tension limit", "0", Patterns::Double(0),
                   "largest tension (spall) [Pa]; 0: no limit");
  ph.leave_subsection();
  ph.enter_subsection("Ideal gas");
  ph.declare_entry("gamma", "1.4", Patterns::Double(1.0 + 1e-12, 10));
  ph.leave_subsection();
  ph.enter_subsection("Stiffened gas");
  ph.declare_entry("gamma", "4.4", Patterns::Double(1.0 + 1e-12, 100));
  ph.declare_entry("p_inf", "6e8", Patterns::Double(0), "[Pa]");
  ph.leave_subsection();
  ph.enter_subsection("Linear");
  ph.declare_entry("c0", "1500", Patterns::Double(0), "[m/s]");
  ph.leave_subsection();
  ph.declare_entry("Strength", "none", Patterns::Selection(strength_names));
  ph.declare_entry("Shear modulus", "0", Patterns::Double(0), "[Pa]");
  ph.declare_entry("Yield stress", "0", Patterns::Double(0), "elastic-perfectly plastic [Pa]");
  ph.enter_subsection("Johnson-Cook");
  ph.declare_entry("A", "175e6", Patterns::Double(0), "[Pa]");
  ph.declare_entry("B", "380e6", Patterns::Double(0), "[Pa]");
  ph.declare_entry("n", "0.32", Patterns::Double(0, 10));
  ph.declare_entry("C", "0.06", Patterns::Double(0, 10));
  ph.declare_entry("m", "0.55", Patterns::Double(0, 10));
  ph.declare_entry("Reference temperature", "294", Patterns::Double(0), "[K]");
  ph.declare_entry("Melting temperature", "1811", Patterns::Double(0), "[K]");
  ph.declare_entry("Reference strain rate", "1", Patterns::Double(1e-300), "[1/s]");
  ph.leave_subsection();
  ph.declare_entry("Specific heat", "0", Patterns::Double(0), "c_p [J/(kg K)]; 0: no heating");
  ph.declare_entry("Taylor-Quinney coefficient", "0.9", Patterns::Double(0, 1));
  ph.declare_entry("Temperature", "plastic_work", Patterns::Selection("plastic_work|internal_energy"),
                   "plastic_work: T = T0 + sum chi Y d_eps_p / (rho c_p); internal_energy: T = T0 + e / c_p");
  ph.declare_entry("Initial temperature", "294", Patterns::Double(0), "[K]");
  ph.declare_entry("Failure density ratio", "0", Patterns::Double(0, 1),
                   "below this rho/rho0 the material is fragmented: no deviatoric stress (0: never)");
}

void declare_body(ParameterHandler& ph) {
  ph.declare_entry("Shape", "block", Patterns::Selection("block|disc_rings|cylinder|mesh_file"),
                   "cylinder: 3D, axis along y (a mesh, or particles on a lattice of Spacing); "
                   "mesh_file: FE only, a Gmsh file");
  ph.declare_entry("Material", "1", Patterns::Integer(1, 16), "1-based material number");
  ph.declare_entry("Discretisation", "auto", Patterns::Selection("auto|mesh|particles"),
                   "auto: a mesh with Method = fem or hybrid, particles otherwise; hybrid scenes "
                   "may have particle bodies beside the one mesh");
  ph.declare_entry("Lower corner", "0, 0", doubles(), "block: corner [m]");
  ph.declare_entry("Size", "1, 1", doubles(), "block: edge lengths [m]");
  ph.declare_entry("Particles", "10, 10", Patterns::List(Patterns::Integer(1, 100000), 1, 3, ","),
                   "block of particles: particles along each axis (a meshed block uses Elements)");
  ph.declare_entry("Centre", "0, 0", doubles(),
                   "disc: centre; cylinder: centre of its lower end [m]");
  ph.declare_entry("Radius", "0", Patterns::Double(0), "disc, cylinder: radius [m]");
  ph.declare_entry("Spacing", "0", Patterns::Double(0),
                   "disc: ring spacing; cylinder of particles: lattice spacing [m]");
  ph.declare_entry("Length", "0", Patterns::Double(0), "cylinder: length along y [m]; Centre is its lower end");
  ph.declare_entry("Elements", "10, 10", Patterns::List(Patterns::Integer(1, 100000), 1, 3, ","),
                   "FE: block: elements along each axis; cylinder: axial subdivisions");
  ph.declare_entry("Refinements", "0", Patterns::Integer(0, 6), "FE: global refinements of the mesh");
  ph.declare_entry("Mesh file", "", Patterns::Anything(),
                   "mesh_file: a Gmsh .msh of quads (2D) or hexahedra (3D), relative to the scene file");
  ph.declare_entry("Mesh scale", "1", Patterns::Double(1e-300), "mesh_file: metres per mesh unit");
  ph.declare_entry("Velocity", "0, 0", doubles(), "initial velocity [m/s]");
  ph.declare_entry("Radial velocity", "0", Patterns::Double(),
                   "disc: plus this speed away from the Centre (negative: towards it) [m/s]");
  ph.declare_entry("Specific internal energy", "0", Patterns::Double(), "[J/kg]");
  ph.declare_entry("Blast energy", "0", Patterns::Double(0),
                   "a point blast: this energy [J; J/m in 2D] added as internal energy, the same per "
                   "kilogram, to the particles within Blast radius of the Centre");
  ph.declare_entry("Blast radius", "0", Patterns::Double(0), "[m]; with Blast energy");
}

void declare_wall(ParameterHandler& ph) {
  ph.declare_entry("Point", "0, 0", doubles(), "a point of the wall plane [m]");
  ph.declare_entry("Normal", "0, 1", doubles(), "normal pointing into the material");
  ph.declare_entry("Friction coefficient", "0", Patterns::Double(0, 10),
                   "Coulomb friction on the wall, for FE nodes (Method = fem); 0: frictionless");
  ph.declare_entry("Symmetry plane", "false", Patterns::Bool(),
                   "for FE nodes (Method = fem, hybrid): true, a node that reaches the wall stays on "
                   "it, free to slide, as on a plane of mirror symmetry (what the particles' mirrored "
                   "ghost rows make of every wall); false, it may leave it again (a rigid anvil)");
}

struct Counts {
  int materials = 1, bodies = 1, walls = 0;
};

void declare_all(ParameterHandler& ph, const Counts& n) {
  declare_counts(ph);
  ph.enter_subsection("Time");
  ph.declare_entry("End time", "1e-4", Patterns::Double(0), "[s], > 0");
  ph.declare_entry("CFL", "0.3", Patterns::Double(1e-3, 1.0), "Courant number");
  ph.declare_entry("Maximum steps", "10000000", Patterns::Integer(1));
  ph.declare_entry("Minimum time step", "0", Patterns::Double(0),
                   "stop (exit 3) if the stable step falls below this [s]; 0: off");
  ph.declare_entry("Minimum time step fraction", "1e-3", Patterns::Double(0, 1),
                   "stop (exit 3) if the stable step falls below this fraction of the first; 0: off");
  ph.declare_entry("Maximum particles", "50000000", Patterns::Integer(1),
                   "refuse a scene whose bodies make more particles than this (memory guard)");
  ph.leave_subsection();
  ph.enter_subsection("Coupling");
  ph.declare_entry("Particle method", "asph", Patterns::Selection("sph|asph"),
                   "hybrid: what converted elements become");
  ph.declare_entry("Plastic strain limit", "0", Patterns::Double(0),
                   "hybrid: convert an element above this mean equivalent plastic strain; 0: off");
  ph.declare_entry("Jacobian ratio limit", "0", Patterns::Double(0, 1),
                   "hybrid: convert an element below this min/max det J over its Gauss points; 0: off");
  ph.declare_entry("Time step ratio limit", "0", Patterns::Double(0, 1),
                   "hybrid: convert an element whose stable step falls below this fraction of its "
                   "initial one; 0: off (inverted elements always convert)");
  ph.declare_entry("Particles per element", "0", Patterns::Integer(0, 8),
                   "hybrid: 1, or 2^dim (one per sub-cell: the element's halves along each axis); "
                   "0: 2^dim");
  ph.declare_entry("Convert at start", "false", Patterns::Bool(),
                   "hybrid: convert the whole mesh at t = 0 (to compare with a particle run)");
  ph.declare_entry("Interface points", "nodes", Patterns::Selection("nodes|sub-cells"),
                   "hybrid: what stands for the mesh in the particles' sums: its nodes, or its "
                   "elements' sub-cell centres (each pair's reaction on the element face it "
                   "crosses)");
  ph.leave_subsection();
  ph.enter_subsection("FEM");
  ph.declare_entry("Linear viscosity", "0.06", Patterns::Double(0, 10),
                   "bulk viscosity q = rho l (C_q^2 l tr(D)^2 - C_l c tr(D)) in compression: C_l");
  ph.declare_entry("Quadratic viscosity", "1.5", Patterns::Double(0, 10), "the same: C_q");
  ph.leave_subsection();
  ph.enter_subsection("Output");
  ph.declare_entry("Directory", "", Patterns::Anything(),
                   "run directory; empty: output/<Scene>_<Variant>");
  ph.declare_entry("Frame interval", "100", Patterns::Integer(0),
                   "steps between frames; 0 writes the first and the last only");
  ph.declare_entry("Write frames", "true", Patterns::Bool());
  ph.declare_entry("Checkpoint interval", "0", Patterns::Integer(0),
                   "steps between HDF5 checkpoints; 0: only at the end and when a run stops");
  ph.leave_subsection();
  ph.enter_subsection("SPH");
  ph.declare_entry("Smoothing length factor", "1.2", Patterns::Double(0.5, 4.0),
                   "h = factor x initial particle spacing");
  ph.declare_entry("Viscosity alpha", "1", Patterns::Double(0, 10));
  ph.declare_entry("Viscosity beta", "1", Patterns::Double(0, 10));
  ph.declare_entry("Variable smoothing length", "true", Patterns::Bool(), "SPH: evolve h by Eq. (11)");
  ph.declare_entry("Density", "continuity", Patterns::Selection("continuity|summation"),
                   "continuity: integrate drho/dt; summation: rho_i = sum_j m_j W_ij (gases)");
  ph.declare_entry("Continuity", "standard", Patterns::Selection("standard|normalised"),
                   "standard: drho_i/dt = sum_j m_j v_ij.gradW (Eq. 19); normalised: rho_i sum_j V_j v_ij.gradW");
  ph.declare_entry("G smoothing interval", "2", Patterns::Integer(0),
                   "ASPH: smooth the G = H^-1 field every this many steps (0: never)");
  ph.declare_entry("Time step length", "smallest axis", Patterns::Selection("smallest axis|mean axis"),
                   "ASPH: the length in the time step's CFL and acceleration limits, H's smallest axis "
                   "or its geometric-mean axis det(H)^(1/dim)");
  ph.declare_entry("Artificial stress", "0", Patterns::Double(0, 2),
                   "Monaghan (2000) artificial stress epsilon against the tensile instability (0: off; 0.3 typical)");
  ph.declare_entry("Artificial stress exponent", "4", Patterns::Double(1, 12), "n in (W_ij / W(dx))^n");
  ph.declare_entry("H update", "evolve", Patterns::Selection("evolve|ideal"),
                   "ASPH: evolve H with the flow only, or also blend it towards the neighbours' ideal H");
  ph.declare_entry("Ideal H blend", "0.2", Patterns::Double(0, 1),
                   "ASPH, H update = ideal: weight of the ideal H in each step's blend");
  ph.declare_entry("Minimum smoothing length factor", "0.1", Patterns::Double(1e-3, 1),
                   "smallest eigenvalue of H (ASPH) or smallest variable h (SPH), in units of the initial h "
                   "(SPH: of h/dx (m/rho0)^(1/dim), rho0 the material's density)");
  ph.declare_entry("Maximum smoothing length factor", "10", Patterns::Double(1, 1e3),
                   "largest eigenvalue of H (ASPH) or largest variable h (SPH; there the continuity "
                   "density stops at the particle's own kernel share m W(0, h)), in units as above");
  ph.declare_entry("Maximum anisotropy", "10", Patterns::Double(1, 1e3),
                   "ASPH: largest / smallest eigenvalue of H");
  ph.declare_entry("Neighbour skin", "0.1", Patterns::Double(0, 2),
                   "Verlet skin of the neighbour lists, a fraction of the kernel support: the lists are "
                   "kept until a pair could have crossed it (0: rebuilt every step)");
  ph.leave_subsection();
  for (int k = 1; k <= n.materials; ++k) {
    ph.enter_subsection("Material " + std::to_string(k));
    declare_material(ph);
    ph.leave_subsection();
  }
  for (int k = 1; k <= n.bodies; ++k) {
    ph.enter_subsection("Body " + std::to_string(k));
    declare_body(ph);
    ph.leave_subsection();
  }
  for (int k = 1; k <= n.walls; ++k) {
    ph.enter_subsection("Wall " + std::to_string(k));
    declare_wall(ph);
    ph.leave_subsection();
  }
}

/**
 * What ParameterHandler does not check in a scene file: a file that includes itself (directly or
 * not), and a key set twice in one subsection of one file (deal.II keeps the last silently; in a
 * scene file it is a slip; a file that sets a key its include set overrides it, as deal.II
 * intends). Returns every subsection path that appears ("Body 1", "Material 1/Mie-Gruneisen"),
 * so that a body, material or wall the counts ask for but the file never writes is an error, not a
 * default. Follows deal.II's grammar: '#' starts a comment, a trailing '\' continues the line,
 * keywords in either case, includes relative to the working directory.
 */
struct FileScan {
  std::set<std::string> sections;
  /// "Section/Key" -> the file and line that last set it
  std::map<std::string, std::pair<std::string, int>> set_at;
};

void scan_file(const std::string& file, FileScan& scan, std::vector<std::string>& including,
               std::vector<std::string>& path) {
  std::error_code ec;
  const std::string id = std::filesystem::weakly_canonical(file, ec).string();
  for (const auto& f : including)
    if (f == id)
      throw ParameterError(including.back() + ": includes " + file +
                           ", which is already being read (an include cycle)");
  std::ifstream in(file);
  if (!in) throw ParameterError(including.back() + ": cannot open the included file " + file);
  including.push_back(id);
  const auto under_path = [&](const std::string& name) {
    std::string out;
    for (const auto& p : path) out += p + "/";
    return out + name;
  };
  int number = 0;
  for (std::string line, raw; std::getline(in, raw);) {
    ++number;
    line += raw;
    if (!line.empty() && line.back() == '\\') {
      line.pop_back();
      continue;
    }
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string word;
    words >> word;
    for (auto& ch : word) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    std::string rest;
    std::getline(words, rest);
    const auto trim = [](std::string t) {
      const auto a = t.find_first_not_of(" \t\r"), b = t.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    rest = trim(rest);
    if (word == "subsection") {
      scan.sections.insert(under_path(rest));
      path.push_back(rest);
    } else if (word == "end") {
      if (!path.empty()) path.pop_back(); // an unbalanced end is deal.II's to report
    } else if (word == "set") {
      const std::string key = under_path(trim(rest.substr(0, rest.find('='))));
      const auto [at, fresh] = scan.set_at.try_emplace(key, file, number);
      if (!fresh && at->second.first == file)
        throw ParameterError(file + ":" + std::to_string(number) + ": " + key +
                             " is set a second time (first at line " +
                             std::to_string(at->second.second) + ")");
      at->second = {file, number};
    } else if (word == "include") {
      scan_file(rest, scan, including, path);
    }
    line.clear();
  }
  including.pop_back();
}

FileScan scan_scene_file(const std::string& file) {
  FileScan scan;
  std::vector<std::string> including, path;
  scan_file(file, scan, including, path);
  return scan;
}


/// Apply one "A/B/Key=value" override; throws ParameterError naming it.
void apply_override(ParameterHandler& ph, const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos)
    throw ParameterError("--set " + item + ": expected Section/Key=value");
  const std::string path = item.substr(0, eq), value = item.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '/');) parts.push_back(part);
  if (parts.empty()) throw ParameterError("--set " + item + ": empty key");
  try {
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) ph.enter_subsection(parts[k]);
    ph.set(parts.back(), value);
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) ph.leave_subsection();
  } catch (const dealii::ExceptionBase& e) {
    throw ParameterError("--set " + item + ": " + message_of(e));
  }
}

void parse(ParameterHandler& ph, const std::string& file, bool lenient) {
  try {
    ph.parse_input(file, "", lenient, false);
  } catch (const dealii::ExceptionBase& e) {
    throw ParameterError(file + ": " + message_of(e));
  }
}

/// A number its entry's pattern accepted. (deal.II's string_to_double refuses what strtod flags as
/// out of range, and that includes the subnormal numbers, 1e-320 say, which the pattern lets pass.)
double to_real(const std::string& s) {
  return std::strtod(s.c_str(), nullptr);
}

double get_real(const ParameterHandler& ph, const std::string& key) {
  return to_real(ph.get(key));
}

std::vector<double> get_doubles(ParameterHandler& ph, const std::string& key) {
  std::vector<double> out;
  for (const auto& s : dealii::Utilities::split_string_list(ph.get(key), ','))
    out.push_back(to_real(s));
  return out;
}

std::vector<int> get_ints(ParameterHandler& ph, const std::string& key) {
  std::vector<int> out;
  for (const auto& s : dealii::Utilities::split_string_list(ph.get(key), ','))
    out.push_back(dealii::Utilities::string_to_int(s));
  return out;
}

class Reader {
public:
  Reader(ParameterHandler& ph, std::string file, problems::Method method)
      : ph_(ph), file_(std::move(file)), method_(method) {}

  void require_length(const std::string& section, const std::string& key, std::size_t got,
                      int dim) const {
    if (got != std::size_t(dim))
      throw ParameterError(file_ + ": " + section + "/" + key + " has " + std::to_string(got) +
                           " components, but Dimension = " + std::to_string(dim));
  }

  materials::Material material(int k) {
    materials::Material m;
    const std::string sec = "Material " + std::to_string(k);
    ph_.enter_subsection(sec);
    m.name = ph_.get("Name");
    m.density = get_real(ph_, "Density");
    const std::string eos = ph_.get("Equation of state");
    if (eos == "mie_gruneisen") {
      ph_.enter_subsection("Mie-Gruneisen");
      const double rho0 = get_real(ph_, "Reference density");
      const double limit = get_real(ph_, "Tension limit");
      m.eos = std::make_shared<materials::MieGruneisen>(
          rho0 > 0 ? rho0 : m.density, get_real(ph_, "c0"), get_real(ph_, "s"),
          get_real(ph_, "Gamma0"), limit > 0 ? limit : std::numeric_limits<double>::infinity());
      ph_.leave_subsection();
    } else if (eos == "tillotson") {
      ph_.enter_subsection("Tillotson");
      materials::Tillotson::Parameters q;
      const double rho0 = get_real(ph_, "Reference density");
      q.rho0 = rho0 > 0 ? rho0 : m.density;
      q.a = get_real(ph_, "a");
      q.b = get_real(ph_, "b");
      q.A = get_real(ph_, "A");
      q.B = get_real(ph_, "B");
      q.alpha = get_real(ph_, "alpha");
      q.beta = get_real(ph_, "beta");
      q.E0 = get_real(ph_, "E0");
      q.E_iv = get_real(ph_, "E_iv");
      q.E_cv = get_real(ph_, "E_cv");
      q.cut_ratio = get_real(ph_, "Cut-off density ratio");
      const double limit = get_real(ph_, "Tension limit");
      if (limit > 0) q.tension_limit = limit;
      ph_.leave_subsection();
      if (!(q.E_cv > q.E_iv))
        throw ParameterError(file_ + ": " + sec + "/Tillotson/E_cv must exceed E_iv");
      m.eos = std::make_shared<materials::Tillotson>(q);
    } else if (eos == "ideal_gas") {
      ph_.enter_subsection("Ideal gas");
      m.eos = std::make_shared<materials::IdealGas>(get_real(ph_, "gamma"), m.density);
      ph_.leave_subsection();
    } else if (eos == "stiffened_gas") {
      ph_.enter_subsection("Stiffened gas");
      m.eos = std::make_shared<materials::StiffenedGas>(get_real(ph_, "gamma"),
                                                        get_real(ph_, "p_inf"), m.density);
      ph_.leave_subsection();
    } else if (eos == "linear") {
      ph_.enter_subsection("Linear");
      m.eos = std::make_shared<materials::LinearEos>(m.density, get_real(ph_, "c0"));
      ph_.leave_subsection();
    } else { // a name in eos_names with no builder here: the code's fault, not the scene's
      throw std::logic_error(sec + "/Equation of state = " + eos +
                             " has no builder in io/parameters.cc");
    }
    const std::string strength = ph_.get("Strength");
    const double g = get_real(ph_, "Shear modulus");
    if (strength != "none" && !(g > 0))
      throw ParameterError(file_ + ": " + sec + "/Shear modulus must be > 0 with Strength = " +
                           strength);
    if (strength == "none") {
      m.strength = std::make_shared<materials::NoStrength>();
    } else if (strength == "elastic_perfectly_plastic") {
      m.strength =
          std::make_shared<materials::ElasticPerfectlyPlastic>(g, get_real(ph_, "Yield stress"));
    } else if (strength == "johnson_cook") {
      ph_.enter_subsection("Johnson-Cook");
      materials::JohnsonCook::Parameters jc{g,
                                            get_real(ph_, "A"),
                                            get_real(ph_, "B"),
                                            get_real(ph_, "n"),
                                            get_real(ph_, "C"),
                                            get_real(ph_, "m"),
                                            get_real(ph_, "Reference temperature"),
                                            get_real(ph_, "Melting temperature"),
                                            get_real(ph_, "Reference strain rate")};
      ph_.leave_subsection();
      if (!(jc.T_melt > jc.T_ref))
        throw ParameterError(file_ + ": " + sec +
                             "/Johnson-Cook/Melting temperature must exceed Reference temperature");
      // (1 - T*^m) with m = 0 is 0 at every temperature, T* = 0 too (0^0 = 1): no strength at all
      if (!(jc.m > 0))
        throw ParameterError(
            file_ + ": " + sec +
            "/Johnson-Cook/m must be positive: with m = 0 the thermal factor "
            "1 - T*^m is 0 at every temperature (for no thermal softening, keep m "
            "and set Specific heat = 0, so that T stays at the Initial temperature)");
      m.strength = std::make_shared<materials::JohnsonCook>(jc);
    } else { // a name in strength_names with no builder here
      throw std::logic_error(sec + "/Strength = " + strength +
                             " has no builder in io/parameters.cc");
    }
    m.specific_heat = get_real(ph_, "Specific heat");
    m.taylor_quinney = get_real(ph_, "Taylor-Quinney coefficient");
    m.temperature_from_energy = ph_.get("Temperature") == "internal_energy";
    m.initial_temperature = get_real(ph_, "Initial temperature");
    m.failure_density_ratio = get_real(ph_, "Failure density ratio");
    ph_.leave_subsection();
    return m;
  }

  problems::BodySpec body(int k, int dim, int n_materials) {
    problems::BodySpec b;
    const std::string sec = "Body " + std::to_string(k);
    ph_.enter_subsection(sec);
    const std::string shape = ph_.get("Shape");
    if (shape == "block")
      b.shape = problems::BodySpec::Shape::block;
    else if (shape == "disc_rings")
      b.shape = problems::BodySpec::Shape::disc_rings;
    else if (shape == "cylinder")
      b.shape = problems::BodySpec::Shape::cylinder;
    else if (shape == "mesh_file")
      b.shape = problems::BodySpec::Shape::mesh_file;
    else // a name in declare_body's selection with no BodySpec::Shape here
      throw std::logic_error(sec + "/Shape = " + shape +
                             " has no BodySpec::Shape in io/parameters.cc");
    const std::string disc = ph_.get("Discretisation");
    const bool mesh_method = method_ == problems::Method::fem || method_ == problems::Method::hybrid;
    b.meshed = disc == "auto" ? mesh_method : disc == "mesh";
    if (b.meshed && !mesh_method)
      throw ParameterError(file_ + ": " + sec + "/Discretisation = mesh needs Method = fem or hybrid");
    if (!b.meshed && method_ == problems::Method::fem)
      throw ParameterError(file_ + ": " + sec + "/Discretisation = particles needs a particle or hybrid Method");
    b.elements = get_ints(ph_, "Elements");
    b.refinements = int(ph_.get_integer("Refinements"));
    b.material = ph_.get_integer("Material") - 1;
    if (b.material >= n_materials)
      throw ParameterError(file_ + ": " + sec + "/Material = " + std::to_string(b.material + 1) +
                           ", but Number of materials = " + std::to_string(n_materials));
    b.velocity = get_doubles(ph_, "Velocity");
    require_length(sec, "Velocity", b.velocity.size(), dim);
    b.internal_energy = get_real(ph_, "Specific internal energy");
    b.radial_velocity = get_real(ph_, "Radial velocity");
    b.blast_energy = get_real(ph_, "Blast energy");
    b.blast_radius = get_real(ph_, "Blast radius");
    if (b.blast_energy > 0) {
      if (!(b.blast_radius > 0))
        throw ParameterError(file_ + ": " + sec + "/Blast radius must be positive with a Blast energy");
      if (b.meshed) throw ParameterError(file_ + ": " + sec + "/Blast energy needs a particle body");
      b.centre = get_doubles(ph_, "Centre");
      require_length(sec, "Centre", b.centre.size(), dim);
    }
    // no default: a new BodySpec::Shape left out here is a compiler warning (-Wswitch)
    switch (b.shape) {
    case problems::BodySpec::Shape::block: {
      b.lower_corner = get_doubles(ph_, "Lower corner");
      b.size = get_doubles(ph_, "Size");
      // a meshed block is divided by its Elements (its spacing is theirs); Particles is for lattices
      b.counts = b.meshed ? b.elements : get_ints(ph_, "Particles");
      require_length(sec, "Lower corner", b.lower_corner.size(), dim);
      require_length(sec, "Size", b.size.size(), dim);
      require_length(sec, b.meshed ? "Elements" : "Particles", b.counts.size(), dim);
      for (double s : b.size)
        if (!(s > 0)) throw ParameterError(file_ + ": " + sec + "/Size must be positive");
      break;
    }
    case problems::BodySpec::Shape::mesh_file: {
      if (!b.meshed)
        throw ParameterError(file_ + ": " + sec + "/Shape = mesh_file needs a meshed body (Method = fem or hybrid)");
      std::filesystem::path mesh = ph_.get("Mesh file");
      if (mesh.empty()) throw ParameterError(file_ + ": " + sec + "/Mesh file is empty");
      if (mesh.is_relative()) mesh = std::filesystem::path(file_).parent_path() / mesh;
      if (!std::filesystem::is_regular_file(mesh))
        throw ParameterError(file_ + ": " + sec + "/Mesh file: no such file " + mesh.string());
      b.mesh_file = mesh.string();
      b.mesh_scale = get_real(ph_, "Mesh scale");
      break;
    }
    case problems::BodySpec::Shape::cylinder:
      if (dim != 3)
        throw ParameterError(file_ + ": " + sec + "/Shape = cylinder needs Dimension = 3");
      b.centre = get_doubles(ph_, "Centre");
      require_length(sec, "Centre", b.centre.size(), dim);
      b.radius = get_real(ph_, "Radius");
      b.length = get_real(ph_, "Length");
      if (!(b.radius > 0) || !(b.length > 0))
        throw ParameterError(file_ + ": " + sec + "/Radius and Length must be positive");
      if (b.meshed) {
        if (b.elements.size() != 1)
          throw ParameterError(file_ + ": " + sec +
                               "/Elements of a cylinder is one number (axial subdivisions)");
      } else {
        b.spacing = get_real(ph_, "Spacing");
        if (!(b.spacing > 0) || b.spacing > b.radius || b.spacing > b.length)
          throw ParameterError(file_ + ": " + sec +
                               "/Spacing of a cylinder of particles must be positive, "
                               "at most its Radius and its Length");
      }
      break;
    case problems::BodySpec::Shape::disc_rings:
      if (dim != 2) throw ParameterError(file_ + ": " + sec + "/Shape = disc_rings needs Dimension = 2");
      b.centre = get_doubles(ph_, "Centre");
      require_length(sec, "Centre", b.centre.size(), dim);
      b.radius = get_real(ph_, "Radius");
      b.spacing = get_real(ph_, "Spacing");
      if (!(b.radius > 0) || !(b.spacing > 0) || b.spacing > b.radius)
        throw ParameterError(file_ + ": " + sec +
                             "/Radius and Spacing must be positive, with Spacing <= Radius");
      break;
    }
    ph_.leave_subsection();
    return b;
  }

  problems::WallSpec wall(int k, int dim) {
    problems::WallSpec w;
    const std::string sec = "Wall " + std::to_string(k);
    ph_.enter_subsection(sec);
    w.point = get_doubles(ph_, "Point");
    w.normal = get_doubles(ph_, "Normal");
    require_length(sec, "Point", w.point.size(), dim);
    require_length(sec, "Normal", w.normal.size(), dim);
    double norm2 = 0;
    for (double c : w.normal) norm2 += c * c;
    if (!(norm2 > 0)) throw ParameterError(file_ + ": " + sec + "/Normal must not be zero");
    w.friction = get_real(ph_, "Friction coefficient");
    if (w.friction > 0 && method_ != problems::Method::fem)
      throw ParameterError(file_ + ": " + sec +
                           "/Friction coefficient acts on FE nodes only (Method = fem); particle walls are "
                           "frictionless");
    w.symmetry = ph_.get_bool("Symmetry plane");
    if (w.symmetry && method_ != problems::Method::fem && method_ != problems::Method::hybrid)
      throw ParameterError(file_ + ": " + sec +
                           "/Symmetry plane acts on FE nodes only (Method = fem or hybrid); particle "
                           "walls are mirrored ghost rows, a symmetry plane already");
    if (w.symmetry && w.friction > 0)
      throw ParameterError(file_ + ": " + sec +
                           "/Friction coefficient: a symmetry plane has no friction (Symmetry plane = "
                           "true)");
    ph_.leave_subsection();
    return w;
  }

private:
  ParameterHandler& ph_;
  std::string file_;
  problems::Method method_;
};

} // namespace

std::string message_of(const dealii::ExceptionBase& e) {
  std::ostringstream out;
  e.print_info(out);
  std::string s = out.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

problems::Scene read_scene(const std::string& file, const std::vector<std::string>& overrides,
                           std::string* effective) {
  if (!std::filesystem::is_regular_file(file))
    throw ParameterError(file + ": no such scene file");

  const FileScan scan = scan_scene_file(file);
  // pass 1: the counts, ignoring everything else
  Counts n;
  {
    ParameterHandler ph;
    declare_counts(ph);
    parse(ph, file, true);
    for (const auto& o : overrides)
      if (o.find('/') == std::string::npos) apply_override(ph, o);
    n.materials = int(ph.get_integer("Number of materials"));
    n.bodies = int(ph.get_integer("Number of bodies"));
    n.walls = int(ph.get_integer("Number of walls"));
  }
  if (n.bodies == 0) throw ParameterError(file + ": Number of bodies = 0: a scene needs a body");
  // every body, material and wall the counts ask for is written in the file or set by --set
  const std::tuple<const char*, const char*, int> counted[] = {
      {"Material", "materials", n.materials},
      {"Body", "bodies", n.bodies},
      {"Wall", "walls", n.walls}};
  for (const auto& [what, plural, count] : counted)
    for (int k = 1; k <= count; ++k) {
      const std::string section = what + (" " + std::to_string(k));
      const bool overridden = std::any_of(overrides.begin(), overrides.end(), [&](const auto& o) {
        return o.rfind(section + "/", 0) == 0;
      });
      if (!scan.sections.count(section) && !overridden)
        throw ParameterError(file + ": Number of " + plural + " = " + std::to_string(count) +
                             ", but the file has no subsection " + section +
                             " (nor does any --set)");
    }

  // pass 2: everything, strictly
  ParameterHandler ph;
  declare_all(ph, n);
  parse(ph, file, false);
  for (const auto& o : overrides) apply_override(ph, o);

  problems::Scene sc;
  sc.file = file;
  sc.name = ph.get("Scene");
  sc.variant = ph.get("Variant");
  sc.dim = int(ph.get_integer("Dimension"));
  const std::string method = ph.get("Method");
  if (method == "sph")
    sc.method = problems::Method::sph;
  else if (method == "asph")
    sc.method = problems::Method::asph;
  else if (method == "fem")
    sc.method = problems::Method::fem;
  else if (method == "hybrid")
    sc.method = problems::Method::hybrid;
  else // a name in method_names with no problems::Method here
    throw std::logic_error("Method = " + method + " has no problems::Method in io/parameters.cc");
  sc.sph.asph = sc.method == problems::Method::asph;
  if (sc.method == problems::Method::hybrid) {
    ph.enter_subsection("Coupling");
    auto& k = sc.coupling;
    k.asph = ph.get("Particle method") == "asph";
    k.plastic_strain = get_real(ph, "Plastic strain limit");
    k.jacobian_ratio = get_real(ph, "Jacobian ratio limit");
    k.time_step_ratio = get_real(ph, "Time step ratio limit");
    k.per_element = int(ph.get_integer("Particles per element"));
    k.convert_at_start = ph.get_bool("Convert at start");
    k.sub_cell_interface = ph.get("Interface points") == "sub-cells";
    ph.leave_subsection();
    const int full = 1 << sc.dim;
    if (k.per_element != 0 && k.per_element != 1 && k.per_element != full)
      throw ParameterError(file + ": Coupling/Particles per element = " + std::to_string(k.per_element) +
                           ": 1 or " + std::to_string(full) + " in " + std::to_string(sc.dim) + "D");
    if (sc.dim == 1) throw ParameterError(file + ": Method = hybrid needs Dimension = 2 or 3");
    sc.sph.asph = k.asph;
  }

  ph.enter_subsection("Time");
  sc.end_time = get_real(ph, "End time");
  if (!(sc.end_time > 0)) throw ParameterError(file + ": Time/End time = 0: nothing to run");
  sc.sph.cfl = get_real(ph, "CFL");
  sc.max_steps = ph.get_integer("Maximum steps");
  sc.min_dt = get_real(ph, "Minimum time step");
  sc.min_dt_fraction = get_real(ph, "Minimum time step fraction");
  sc.max_particles = ph.get_integer("Maximum particles");
  ph.leave_subsection();

  ph.enter_subsection("Output");
  sc.output_dir = ph.get("Directory");
  if (sc.output_dir.empty())
    sc.output_dir = "output/" + sc.name + (sc.variant.empty() ? "" : "_" + sc.variant);
  sc.frame_interval = ph.get_integer("Frame interval");
  sc.write_frames = ph.get_bool("Write frames");
  sc.checkpoint_interval = ph.get_integer("Checkpoint interval");
  ph.leave_subsection();

  ph.enter_subsection("SPH");
  sc.smoothing_factor = get_real(ph, "Smoothing length factor");
  sc.sph.alpha = get_real(ph, "Viscosity alpha");
  sc.sph.beta = get_real(ph, "Viscosity beta");
  sc.sph.variable_h = ph.get_bool("Variable smoothing length");
  sc.sph.normalised_continuity = ph.get("Continuity") == "normalised";
  sc.sph.summation_density = ph.get("Density") == "summation";
  sc.sph.g_smoothing_interval = int(ph.get_integer("G smoothing interval"));
  sc.sph.step_from_mean_axis = ph.get("Time step length") == "mean axis";
  sc.sph.ideal_h = ph.get("H update") == "ideal";
  sc.sph.artificial_stress = get_real(ph, "Artificial stress");
  sc.sph.artificial_stress_n = get_real(ph, "Artificial stress exponent");
  sc.sph.ideal_h_blend = get_real(ph, "Ideal H blend");
  sc.sph.h_over_dx = sc.smoothing_factor;
  sc.sph.limits.min_factor = get_real(ph, "Minimum smoothing length factor");
  sc.sph.limits.max_factor = get_real(ph, "Maximum smoothing length factor");
  sc.sph.limits.max_anisotropy = get_real(ph, "Maximum anisotropy");
  sc.sph.neighbour_skin = get_real(ph, "Neighbour skin");
  ph.leave_subsection();

  ph.enter_subsection("FEM");
  sc.fem.cfl = sc.sph.cfl;
  sc.fem.q_linear = get_real(ph, "Linear viscosity");
  sc.fem.q_quadratic = get_real(ph, "Quadratic viscosity");
  ph.leave_subsection();

  Reader reader(ph, file, sc.method);
  for (int k = 1; k <= n.materials; ++k) sc.materials.push_back(reader.material(k));
  for (int k = 1; k <= n.bodies; ++k) sc.bodies.push_back(reader.body(k, sc.dim, n.materials));
  for (int k = 1; k <= n.walls; ++k) sc.walls.push_back(reader.wall(k, sc.dim));
  if (sc.method != problems::Method::fem) // particle walls: corner images at right angles only
    for (std::size_t a = 0; a < sc.walls.size(); ++a)
      for (std::size_t b = a + 1; b < sc.walls.size(); ++b) {
        double na = 0, nb = 0, ab = 0;
        for (int d = 0; d < sc.dim; ++d) {
          const double x = sc.walls[a].normal[std::size_t(d)],
                       y = sc.walls[b].normal[std::size_t(d)];
          na += x * x, nb += y * y, ab += x * y;
        }
        const double cosine = ab / std::sqrt(na * nb);
        if (!sph::walls_at_right_angles(cosine) && std::abs(cosine) < 1 - 1e-12) { // not parallel
          std::ostringstream note;
          note << file << ": Wall " << a + 1 << " and Wall " << b + 1 << " meet at "
               << std::acos(-cosine) * 180 / M_PI
               << " degrees: particles near where they meet get each wall's ghosts but no corner "
                  "images (walls at right angles get them)";
          sc.notes.push_back(note.str());
        }
      }
  double particles = 0;
  for (const auto& b : sc.bodies) {
    double count = 1;
    if (b.meshed) {
      for (int c : b.elements) count *= c;
      count *= std::pow(2.0, sc.dim * b.refinements) *
               (b.shape == problems::BodySpec::Shape::cylinder ? 5 : 1);
    } else {
      switch (b.shape) {
      case problems::BodySpec::Shape::block:
        for (int c : b.counts)
          count *= c;
        break;
      case problems::BodySpec::Shape::cylinder:
        count = b.length / b.spacing; // layers, each a disc's worth
        [[fallthrough]];
      case problems::BodySpec::Shape::disc_rings:
        count *= M_PI * (b.radius / b.spacing) * (b.radius / b.spacing);
        break;
      case problems::BodySpec::Shape::mesh_file:
        break; // always meshed (body() refuses particles)
      }
    }
    particles += count;
  }
  if (particles > double(sc.max_particles))
    throw ParameterError(file + ": the bodies make about " + std::to_string(long(particles)) +
                         " particles, more than Time/Maximum particles = " +
                         std::to_string(sc.max_particles));

  // keys set (in the file or by --set) that this method does not read: a slip, or a scene
  // switched to another method, said but not refused
  {
    std::set<std::string> keys;
    for (const auto& [key, at] : scan.set_at) keys.insert(key);
    for (const auto& o : overrides) keys.insert(o.substr(0, o.find('=')));
    const bool particles = sc.method != problems::Method::fem;
    const bool asph = particles && sc.sph.asph;
    const std::set<std::string> asph_only{"SPH/G smoothing interval", "SPH/Time step length",
                                          "SPH/H update",
                                          "SPH/Ideal H blend", "SPH/Maximum anisotropy"};
    const std::string method = ph.get("Method");
    // a material's key its equation of state or strength model does not read: "Material 2/Strength
    // = none" for its Shear modulus, say
    const std::map<std::string, std::string> eos_of{{"Mie-Gruneisen", "mie_gruneisen"},
                                                    {"Tillotson", "tillotson"},
                                                    {"Ideal gas", "ideal_gas"},
                                                    {"Stiffened gas", "stiffened_gas"},
                                                    {"Linear", "linear"}};
    auto material_user = [&](const std::string& key) -> std::string {
      const auto parts = dealii::Utilities::split_string_list(key, '/');
      if (parts.size() < 2) return "";
      const std::string& name = parts[1];
      ph.enter_subsection(parts[0]);
      const std::string eos = ph.get("Equation of state"), strength = ph.get("Strength");
      // (a modulus or yield stress of 0 says "no strength" too)
      const bool zero = parts.size() == 2 && to_real(ph.get(name)) == 0;
      ph.leave_subsection();
      if (parts.size() > 2 && eos_of.count(name) && eos_of.at(name) != eos)
        return parts[0] + "/Equation of state = " + eos;
      const bool unread =
          (parts.size() > 2 && name == "Johnson-Cook" && strength != "johnson_cook") ||
          (name == "Yield stress" && !zero && strength != "elastic_perfectly_plastic") ||
          (name == "Shear modulus" && !zero && strength == "none");
      return unread ? parts[0] + "/Strength = " + strength : "";
    };
    for (const auto& key : keys) {
      const std::string section = key.substr(0, key.find('/'));
      std::string who;
      if (section.rfind("Material ", 0) == 0)
        who = material_user(key);
      else if (section == "Coupling" && sc.method != problems::Method::hybrid)
        who = "Method = " + method;
      else if (section == "FEM" && sc.method != problems::Method::fem &&
               sc.method != problems::Method::hybrid)
        who = "Method = " + method;
      else if (section == "SPH" && !particles)
        who = "Method = fem";
      else if (asph_only.count(key) && !asph)
        who = sc.method == problems::Method::hybrid ? "Coupling/Particle method = sph"
                                                   : "Method = " + method;
      if (!who.empty())
        sc.notes.push_back(file + ": " + key + " is set, but " + who + " does not use it");
    }
  }

  if (effective) {
    std::ostringstream out;
    ph.print_parameters(out, ParameterHandler::PRM);
    *effective = out.str();
  }
  return sc;
}

std::string describe_parameters(bool patterns) {
  ParameterHandler ph;
  declare_all(ph, Counts{1, 1, 1});
  std::ostringstream out;
  ph.print_parameters(out, patterns ? ParameterHandler::Description : ParameterHandler::PRM);
  return out.str();
}

} // namespace io
