/**
 * @file io/checkpoint.cc
 * @brief HDF5 checkpoints (see checkpoint.h), with HDF5's C API.
 */
#include "io/checkpoint.h"
#include "io/output.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <type_traits>
#include <vector>

namespace io {

namespace {

// -3: a ghost's source code may be negative (an image across a corner of walls, minus the walls'
// bit mask), which a reader of -2 would take for a wall index; -2 files still read (all of them
// with single-wall codes but those written by the few builds that had corner images before the
// format said so, which read the same way)
constexpr const char* format_name = "impact-checkpoint-3";
constexpr const char* format_name_before = "impact-checkpoint-2";

/// Closes an HDF5 handle at the end of its scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

template <class T>
hid_t native() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, int>)
    return H5T_NATIVE_INT;
  else
    return H5T_NATIVE_LONG;
}

/// The scalar type and the number of scalars in one element of a std::vector<E>.
template <class E>
struct Layout {
  using Scalar = typename E::Scalar;
  static constexpr hsize_t width = sizeof(E) / sizeof(Scalar);
};
template <>
struct Layout<double> {
  using Scalar = double;
  static constexpr hsize_t width = 1;
};
template <>
struct Layout<int> {
  using Scalar = int;
  static constexpr hsize_t width = 1;
};
template <>
struct Layout<long> {
  using Scalar = long;
  static constexpr hsize_t width = 1;
};
template <>
struct Layout<std::array<int, 2>> {
  using Scalar = int;
  static constexpr hsize_t width = 2;
};

class Writer {
 public:
  explicit Writer(hid_t file) : file_(file) {}

  template <class E>
  void data(const std::string& name, const std::vector<E>& v) {
    using L = Layout<E>;
    const hsize_t dims[2] = {hsize_t(v.size()), L::width};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    Handle plist(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(plist, 1);
    Handle set(H5Dcreate2(file_, name.c_str(), native<typename L::Scalar>(), space, plist,
                          H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
    if (!set.valid() || (!v.empty() && H5Dwrite(set, native<typename L::Scalar>(), H5S_ALL, H5S_ALL,
                                                H5P_DEFAULT, v.data()) < 0))
      throw OutputError("cannot write dataset " + name);
  }

  void attribute(const std::string& name, const std::string& value) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.size() + 1);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(file_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(attr, type, value.c_str());
  }

  template <class T>
  void attribute(const std::string& name, T value) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(file_, name.c_str(), native<T>(), space, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
    H5Awrite(attr, native<T>(), &value);
  }

 private:
  hid_t file_;
};

class Reader {
 public:
  Reader(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError(path_ + ": " + what);
  }

  /// Whether the file has dataset `name` (a group/dataset path).
  bool has(const std::string& name) const {
    return H5Lexists(file_, name.substr(0, name.find('/')).c_str(), H5P_DEFAULT) > 0 &&
           H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
  }

  template <class E>
  std::vector<E> data(const std::string& name, long expected_rows = -1) {
    using L = Layout<E>;
    if (!has(name)) fail("no dataset " + name);
    Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(space) != 2) fail("dataset " + name + " is not a table");
    H5Sget_simple_extent_dims(space, dims, nullptr);
    if (dims[1] != L::width) fail("dataset " + name + " has the wrong number of components");
    if (expected_rows >= 0 && dims[0] != hsize_t(expected_rows))
      fail("dataset " + name + " has " + std::to_string(dims[0]) + " rows, expected " +
           std::to_string(expected_rows));
    std::vector<E> v(dims[0]);
    if (!v.empty() &&
        H5Dread(set, native<typename L::Scalar>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail("cannot read dataset " + name + " (truncated file?)");
    // a run saves no NaN (its guards stop it first): one here is a damaged or hand-made file
    if constexpr (std::is_floating_point_v<typename L::Scalar>) {
      const auto* x = reinterpret_cast<const typename L::Scalar*>(v.data());
      for (std::size_t k = 0; k < v.size() * L::width; ++k)
        if (std::isnan(x[k]))
          fail("dataset " + name + " holds NaN in row " + std::to_string(k / L::width));
    }
    return v;
  }

  std::string text(const std::string& name) {
    if (H5Aexists(file_, name.c_str()) <= 0) fail("no attribute " + name);
    Handle attr(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attr), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING) fail("attribute " + name + " is not text");
    std::string value(H5Tget_size(type), '\0');
    H5Aread(attr, type, value.data());
    return value.c_str();
  }

  template <class T>
  T number(const std::string& name) {
    if (H5Aexists(file_, name.c_str()) <= 0) fail("no attribute " + name);
    Handle attr(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
    T value{};
    if (H5Aread(attr, native<T>(), &value) < 0) fail("cannot read attribute " + name);
    return value;
  }

 private:
  hid_t file_;
  std::string path_;
};

/// The header every checkpoint kind shares.
struct Header {
  std::string scene, method;
  double time = 0;
  long step = 0;
};

/// A checkpoint of any kind takes the header it was read with.
template <class C>
void take_header(C& c, const Header& h) {
  c.scene = h.scene;
  c.method = h.method;
  c.time = h.time;
  c.step = h.step;
}

/// Write a checkpoint of format `format` through a temporary file and a rename: the header, then
/// whatever `body(Writer&)` adds.
template <int dim, class Body>
void write_file(const std::string& path, const char* format, const Header& h, Body&& body) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string tmp = path + ".tmp";
  try {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw OutputError("cannot create " + tmp);
    Writer w(file);
    w.attribute("format", std::string(format));
    w.attribute("scene", h.scene);
    w.attribute("method", h.method);
    w.attribute("dim", dim);
    w.attribute("time_s", h.time);
    w.attribute("step", h.step);
    body(w);
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw OutputError("cannot flush " + tmp);
  } catch (const OutputError&) { // (the file closed): no half-written .tmp left behind
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  commit_file(tmp, path);
}

/// Open `path`, check it is a checkpoint of `format` or of the `older` one that still reads
/// (`what` names the kind in the error) and of this dimension, read its header, then hand the
/// reader to `body(Reader&)`.
template <int dim, class Body>
Header read_file(const std::string& path, const char* format, const char* older, const char* what,
                 Body&& body) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::is_regular_file(path))
    throw CheckpointError(path + ": no such checkpoint file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw CheckpointError(path + ": not an HDF5 file (or truncated)");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid())
    throw CheckpointError(path + ": cannot open (truncated or damaged HDF5 file?)");
  Reader rd(file, path);
  const std::string found = rd.text("format");
  if (found != format && !(older && found == older))
    rd.fail(std::string("not ") + what + " of this version (format " + found +
            ", this build reads " + format +
            (older ? std::string(" and ") + older : std::string()) + ")");
  if (rd.number<int>("dim") != dim)
    rd.fail("a " + std::to_string(rd.number<int>("dim")) + "D checkpoint, the scene is " +
            std::to_string(dim) + "D");
  Header h{rd.text("scene"), rd.text("method"), rd.number<double>("time_s"),
           rd.number<long>("step")};
  body(rd);
  return h;
}

} // namespace

namespace {

/// The datasets of a particle snapshot (groups particles/, rates/, lists/ and two attributes).
template <int dim>
void put_particles(Writer& w, const sph::Snapshot<dim>& s) {
  const auto& p = s.particles;
  w.data("particles/x", p.x);
  w.data("particles/v", p.v);
  w.data("particles/rho", p.rho);
  w.data("particles/e", p.e);
  w.data("particles/h", p.h);
  w.data("particles/s", p.s);
  w.data("particles/m", p.m);
  w.data("particles/eps_p", p.eps_p);
  w.data("particles/T", p.T);
  w.data("particles/material", p.material);
  w.data("particles/origin", p.origin);
  w.data("particles/born", p.born);
  w.data("particles/p", p.p);
  w.data("particles/c", p.c);
  w.data("particles/H", p.H);
  const auto& r = s.rates;
  w.data("rates/dv", r.dv);
  w.data("rates/drho", r.drho);
  w.data("rates/de", r.de);
  w.data("rates/dh", r.dh);
  w.data("rates/ds", r.ds);
  w.data("rates/dH", r.dH);
  w.data("rates/grad_v", r.grad_v);
  w.data("rates/max_mu", r.max_mu);
  w.data("rates/eq_rate", r.eq_rate);
  std::vector<long> offsets{0};
  std::vector<int> indices;
  for (const auto& l : s.lists) {
    indices.insert(indices.end(), l.begin(), l.end());
    offsets.push_back(long(indices.size()));
  }
  w.data("lists/offsets", offsets);
  w.data("lists/indices", indices);
  w.data("lists/x_at_build", s.x_at_build);
  w.data("lists/list_radius", s.list_radius);
  w.data("lists/ghost_source", s.ghost_source);
  w.data("lists/h_lo", s.h_lo);
  w.data("lists/h_hi", s.h_hi);
  w.data("lists/H_at_build", s.H_at_build);
  w.data("lists/interface_x_at_build", s.interface_x_at_build);
  w.attribute("search_radius", s.search_radius);
  w.attribute("internal_steps", s.steps);
}

/// Read what put_particles() wrote.
template <int dim>
void get_particles(Reader& rd, sph::Snapshot<dim>& s) {
  auto& p = s.particles;
  p.x = rd.data<sph::Vec<dim>>("particles/x");
  const long n = long(p.x.size());
  p.v = rd.data<sph::Vec<dim>>("particles/v", n);
  p.rho = rd.data<double>("particles/rho", n);
  p.e = rd.data<double>("particles/e", n);
  p.h = rd.data<double>("particles/h", n);
  p.s = rd.data<sph::Mat3>("particles/s", n);
  p.m = rd.data<double>("particles/m", n);
  p.eps_p = rd.data<double>("particles/eps_p", n);
  p.T = rd.data<double>("particles/T", n);
  p.material = rd.data<int>("particles/material", n);
  p.origin = rd.data<int>("particles/origin", n);
  p.born = rd.data<double>("particles/born", n);
  p.p = rd.data<double>("particles/p", n);
  p.c = rd.data<double>("particles/c", n);
  p.H = rd.data<sph::MatD<dim>>("particles/H");
  if (!p.H.empty() && long(p.H.size()) != n) rd.fail("particles/H has the wrong length");
  p.n_real = std::size_t(n);
  auto& r = s.rates;
  r.dv = rd.data<sph::Vec<dim>>("rates/dv", n);
  r.drho = rd.data<double>("rates/drho", n);
  r.de = rd.data<double>("rates/de", n);
  r.dh = rd.data<double>("rates/dh", n);
  r.ds = rd.data<sph::Mat3>("rates/ds", n);
  r.dH = rd.data<sph::MatD<dim>>("rates/dH", p.H.empty() ? 0 : n);
  r.grad_v = rd.data<sph::Mat3>("rates/grad_v", n);
  r.max_mu = rd.data<double>("rates/max_mu", n);
  r.eq_rate = rd.data<double>("rates/eq_rate", n);
  const auto offsets = rd.data<long>("lists/offsets");
  const auto indices = rd.data<int>("lists/indices");
  if (offsets.empty() || offsets.back() != long(indices.size()))
    rd.fail("inconsistent neighbour lists");
  s.lists.resize(offsets.size() - 1);
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
    if (offsets[i] > offsets[i + 1] || offsets[i] < 0) rd.fail("inconsistent neighbour lists");
    s.lists[i].assign(indices.begin() + offsets[i], indices.begin() + offsets[i + 1]);
  }
  s.x_at_build = rd.data<sph::Vec<dim>>("lists/x_at_build");
  s.list_radius = rd.data<double>("lists/list_radius");
  s.ghost_source = rd.data<std::array<int, 2>>("lists/ghost_source");
  s.h_lo = rd.data<double>("lists/h_lo");
  s.h_hi = rd.data<double>("lists/h_hi");
  s.H_at_build = rd.data<sph::MatD<dim>>("lists/H_at_build");
  s.interface_x_at_build = rd.data<sph::Vec<dim>>("lists/interface_x_at_build");
  s.search_radius = rd.number<double>("search_radius");
  s.steps = rd.number<long>("internal_steps");
  // indices must point at real particles, ghosts or interface points
  const long n_all = n + long(s.ghost_source.size()) + long(s.interface_x_at_build.size());
  for (int j : indices)
    if (j < 0 || j >= n_all) rd.fail("a neighbour index out of range");
  for (const auto& g : s.ghost_source)
    if (g[0] < 0 || g[0] >= n) rd.fail("a ghost source out of range");
}

} // namespace

template <int dim>
void write_checkpoint(const std::string& path, const Checkpoint<dim>& c) {
  write_file<dim>(path, format_name, {c.scene, c.method, c.time, c.step},
                  [&](Writer& w) { put_particles<dim>(w, c.state); });
}

template <int dim>
Checkpoint<dim> read_checkpoint(const std::string& path) {
  Checkpoint<dim> c;
  const Header h = read_file<dim>(path, format_name, format_name_before, "an impact checkpoint",
                                  [&](Reader& rd) { get_particles<dim>(rd, c.state); });
  take_header(c, h);
  return c;
}

namespace {
// -6: each element's forces as they went into the accelerations (-5 files still read: their
// forces are rebuilt from the state)
constexpr const char* fem_format_name = "impact-fem-checkpoint-6";
constexpr const char* fem_format_name_before = "impact-fem-checkpoint-5";

/// The datasets of an FE snapshot, by name, for writing and reading alike.
template <int dim, class Visit>
void fem_fields(fem::FemSnapshot<dim>& s, Visit&& visit) {
  visit("nodes/x", s.x);
  visit("nodes/v", s.v);
  visit("nodes/a", s.a);
  visit("nodes/v_mid", s.v_mid);
  visit("elements/volume", s.volume);
  visit("elements/rho", s.rho);
  visit("elements/e", s.e);
  visit("elements/p", s.p);
  visit("elements/c", s.c);
  visit("elements/q", s.q);
  visit("elements/jacobian_ratio", s.jac_ratio);
  visit("elements/dt", s.dt_cell);
  visit("elements/dt0", s.dt_cell0);
  visit("gauss_points/s", s.qp_s);
  visit("gauss_points/eps_p", s.qp_eps_p);
  visit("gauss_points/T", s.qp_T);
  visit("nodes/m", s.node_mass);
  visit("elements/alive", s.alive);
  visit("nodes/f_ext", s.f_ext);
  visit("nodes/on_wall", s.on_wall);
  visit("elements/nodes", s.cell_nodes);
}

/// The datasets of an FE snapshot under `prefix` (and its step counter as an attribute).
template <int dim>
void put_fem(Writer& w, const fem::FemSnapshot<dim>& snap, const std::string& prefix) {
  w.attribute(prefix.empty() ? "internal_steps" : prefix + "internal_steps", snap.steps);
  w.attribute(prefix + "wall_energy_J", snap.wall_energy);
  auto state = snap;
  fem_fields<dim>(state, [&](const std::string& name, const auto& v) { w.data(prefix + name, v); });
  w.data(prefix + "elements/forces", snap.cell_force);
}

template <int dim>
void get_fem(Reader& rd, fem::FemSnapshot<dim>& s, const std::string& prefix) {
  s.steps = rd.number<long>(prefix.empty() ? "internal_steps" : prefix + "internal_steps");
  s.wall_energy = rd.number<double>(prefix + "wall_energy_J");
  fem_fields<dim>(s, [&](const std::string& name, auto& v) {
    v = rd.template data<typename std::decay_t<decltype(v)>::value_type>(prefix + name);
  });
  // (not in impact-fem-checkpoint-5 and impact-hybrid-checkpoint-6: restore rebuilds them)
  if (rd.has(prefix + "elements/forces"))
    s.cell_force = rd.template data<fem::Vec<dim>>(prefix + "elements/forces");
}
} // namespace

template <int dim>
void write_fem_checkpoint(const std::string& path, const FemCheckpoint<dim>& c) {
  write_file<dim>(path, fem_format_name, {c.scene, c.method, c.time, c.step},
                  [&](Writer& w) { put_fem<dim>(w, c.state, ""); });
}

template <int dim>
FemCheckpoint<dim> read_fem_checkpoint(const std::string& path) {
  FemCheckpoint<dim> c;
  const Header h = read_file<dim>(path, fem_format_name, fem_format_name_before, "an FE checkpoint",
                                  [&](Reader& rd) { get_fem<dim>(rd, c.state, ""); });
  take_header(c, h);
  return c;
}

namespace {

// -7: the particles' ghost codes as in impact-checkpoint-3, the mesh's element forces as in
// impact-fem-checkpoint-6 (-6 files still read)
constexpr const char* hybrid_format_name = "impact-hybrid-checkpoint-7";
constexpr const char* hybrid_format_name_before = "impact-hybrid-checkpoint-6";
// (a criterion's code is its place here: new ones go at the end, so older checkpoints still read)
const std::vector<std::string> criteria{"inverted",  "plastic strain", "jacobian ratio",
                                        "time step", "at start",       "equation of state"};
using EventRow = Eigen::Matrix<double, 17, 1>;
} // namespace

template <int dim>
void write_hybrid_checkpoint(const std::string& path, const HybridCheckpoint<dim>& c) {
  write_file<dim>(path, hybrid_format_name, {c.scene, c.method, c.time, c.step}, [&](Writer& w) {
    put_particles<dim>(w, c.particles);
    put_fem<dim>(w, c.mesh, "mesh_");
    const auto& k = c.coupling;
    w.data("coupling/iface_nodes", k.iface_nodes);
    w.data("coupling/near_nodes", k.near_nodes);
    w.data("coupling/forces", k.forces);
    w.data("coupling/power", k.power);
    w.data("coupling/node_h", k.node_h);
    w.data("coupling/node_x_sel", k.node_x_sel);
    w.data("coupling/particle_x_sel", k.particle_x_sel);
    w.data("coupling/scalars",
           std::vector<double>{k.support_sel, k.margin, k.node_support, k.work, k.heat});
    w.data("coupling/interface_points",
           std::vector<int>{k.interface == coupling::InterfacePoints::nodes ? 0 : 1});
    std::vector<EventRow> log;
    for (const auto& e : k.log) {
      const auto at = std::find(criteria.begin(), criteria.end(), e.criterion);
      EventRow r;
      r << double(e.element), e.time, double(e.step), double(at - criteria.begin()),
          double(e.particles), e.mass_before, e.mass_after, e.momentum_before[0],
          e.momentum_before[1], e.momentum_before[2], e.momentum_after[0], e.momentum_after[1],
          e.momentum_after[2], e.energy_before, e.energy_after, e.momentum_scale, 0.0;
      log.push_back(r);
    }
    w.data("coupling/log", log);
  });
}

template <int dim>
HybridCheckpoint<dim> read_hybrid_checkpoint(const std::string& path) {
  HybridCheckpoint<dim> c;
  const Header h = read_file<dim>(
      path, hybrid_format_name, hybrid_format_name_before, "a hybrid checkpoint", [&](Reader& rd) {
        get_particles<dim>(rd, c.particles);
        get_fem<dim>(rd, c.mesh, "mesh_");
        auto& k = c.coupling;
        using V = Eigen::Matrix<double, dim, 1>;
        k.iface_nodes = rd.data<int>("coupling/iface_nodes");
        k.near_nodes = rd.data<int>("coupling/near_nodes");
        k.forces = rd.data<V>("coupling/forces", long(k.iface_nodes.size()));
        k.power = rd.data<double>("coupling/power");
        k.node_h = rd.data<double>("coupling/node_h", long(k.iface_nodes.size()));
        k.node_x_sel = rd.data<V>("coupling/node_x_sel");
        k.particle_x_sel = rd.data<V>("coupling/particle_x_sel");
        const auto scalars = rd.data<double>("coupling/scalars", 5);
        k.support_sel = scalars[0];
        k.margin = scalars[1];
        k.node_support = scalars[2];
        k.work = scalars[3];
        k.heat = scalars[4];
        const int kind = rd.data<int>("coupling/interface_points", 1)[0];
        if (kind != 0 && kind != 1) rd.fail("coupling/interface_points is neither 0 nor 1");
        k.interface =
            kind == 0 ? coupling::InterfacePoints::nodes : coupling::InterfacePoints::sub_cells;
        for (const auto& r : rd.data<EventRow>("coupling/log")) {
          coupling::ConversionEvent e;
          const int code = int(r[3]);
          if (code < 0 || code >= int(criteria.size()))
            rd.fail("coupling/log has an unknown criterion");
          e.element = long(r[0]);
          e.time = r[1];
          e.step = long(r[2]);
          e.criterion = criteria[std::size_t(code)];
          e.particles = int(r[4]);
          e.mass_before = r[5];
          e.mass_after = r[6];
          e.momentum_before = {r[7], r[8], r[9]};
          e.momentum_after = {r[10], r[11], r[12]};
          e.energy_before = r[13];
          e.energy_after = r[14];
          e.momentum_scale = r[15];
          k.log.push_back(e);
        }
      });
  take_header(c, h);
  return c;
}

template void write_hybrid_checkpoint<2>(const std::string&, const HybridCheckpoint<2>&);
template void write_hybrid_checkpoint<3>(const std::string&, const HybridCheckpoint<3>&);
template HybridCheckpoint<2> read_hybrid_checkpoint<2>(const std::string&);
template HybridCheckpoint<3> read_hybrid_checkpoint<3>(const std::string&);

template void write_fem_checkpoint<2>(const std::string&, const FemCheckpoint<2>&);
template void write_fem_checkpoint<3>(const std::string&, const FemCheckpoint<3>&);
template FemCheckpoint<2> read_fem_checkpoint<2>(const std::string&);
template FemCheckpoint<3> read_fem_checkpoint<3>(const std::string&);

template void write_checkpoint<1>(const std::string&, const Checkpoint<1>&);
template void write_checkpoint<2>(const std::string&, const Checkpoint<2>&);
template void write_checkpoint<3>(const std::string&, const Checkpoint<3>&);
template Checkpoint<1> read_checkpoint<1>(const std::string&);
template Checkpoint<2> read_checkpoint<2>(const std::string&);
template Checkpoint<3> read_checkpoint<3>(const std::string&);

} // namespace io
