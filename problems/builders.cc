/**
 * @file problems/builders.cc
 * @brief Geometry builders (see builders.h).
 */
#include "problems/builders.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace problems {

std::string to_string(Method m) {
  switch (m) {
  case Method::sph:
    return "sph";
  case Method::asph:
    return "asph";
  case Method::fem:
    return "fem";
  case Method::hybrid:
    return "hybrid";
  }
  return "unknown";
}

void check_in_front_of_walls(const Scene& scene, std::size_t body,
                             const std::vector<std::array<double, 3>>& points, const char* what) {
  if (points.empty()) return;
  std::array<double, 3> lo = points[0], hi = points[0];
  for (const auto& x : points)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], x[d]), hi[d] = std::max(hi[d], x[d]);
  double extent = 0;
  for (int d = 0; d < 3; ++d) extent = std::max(extent, hi[d] - lo[d]);
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const auto& wall = scene.walls[w];
    double norm = 0;
    for (int d = 0; d < scene.dim; ++d) norm += wall.normal[d] * wall.normal[d];
    norm = std::sqrt(norm);
    for (std::size_t k = 0; k < points.size(); ++k) {
      double dist = 0;
      for (int d = 0; d < scene.dim; ++d)
        dist += (points[k][d] - wall.point[d]) * wall.normal[d] / norm;
      if (dist < -1e-9 * extent) {
        std::ostringstream msg;
        msg << scene.file << ": Body " << body + 1 << ": its " << what << " " << k << " at (";
        for (int d = 0; d < scene.dim; ++d) msg << (d ? ", " : "") << points[k][d];
        msg << ") lies " << -dist << " m behind Wall " << w + 1
            << " (a body starts on the side its Normal points to)";
        throw std::invalid_argument(msg.str());
      }
    }
  }
}

double body_spacing(const BodySpec& body) {
  switch (body.shape) { // no default: a new shape left out is a compiler warning (-Wswitch)
  case BodySpec::Shape::block: {
    double dx = std::numeric_limits<double>::infinity();
    for (std::size_t d = 0; d < body.size.size(); ++d)
      dx = std::min(dx, body.size[d] / body.counts[d]);
    return dx;
  }
  case BodySpec::Shape::disc_rings:
  case BodySpec::Shape::cylinder:
    return body.spacing;
  case BodySpec::Shape::mesh_file:
    break;
  }
  throw std::invalid_argument("a body read from a mesh file has no lattice spacing");
}

namespace {

template <int dim>
void push(sph::Particles<dim>& out, const sph::Vec<dim>& x, double volume, double dx,
          const Scene& scene, const BodySpec& body) {
  const auto& mat = scene.materials[body.material];
  const std::size_t i = out.size();
  out.resize(i + 1);
  out.x[i] = x;
  for (int d = 0; d < dim; ++d) out.v[i][d] = body.velocity[d];
  if (body.radial_velocity != 0) {
    sph::Vec<dim> r = x;
    for (int d = 0; d < dim; ++d) r[d] -= body.centre[d];
    if (r.norm() > 0) out.v[i] += body.radial_velocity * r.normalized();
  }
  out.rho[i] = mat.density;
  out.m[i] = mat.density * volume;
  out.e[i] = body.internal_energy;
  out.h[i] = scene.smoothing_factor * dx;
  out.s[i].setZero();
  out.eps_p[i] = 0;
  out.T[i] = mat.initial_temperature;
  out.material[i] = body.material;
  out.origin[i] = -1;
  out.born[i] = 0;
}

/// A block: counts[d] cells of size[d] / counts[d] along each axis, a particle at each cell's
/// centre with the cell's volume.
template <int dim>
void add_block(const Scene& scene, const BodySpec& body, sph::Particles<dim>& out) {
  sph::Vec<dim> dx;
  long total = 1;
  for (int d = 0; d < dim; ++d) {
    dx[d] = body.size[d] / body.counts[d];
    total *= body.counts[d];
  }
  const double volume = dx.prod();
  const double h_dx = body_spacing(body);
  std::array<int, 3> idx{0, 0, 0};
  for (long k = 0; k < total; ++k) {
    long rest = k;
    for (int d = 0; d < dim; ++d) {
      idx[d] = int(rest % body.counts[d]);
      rest /= body.counts[d];
    }
    sph::Vec<dim> x;
    for (int d = 0; d < dim; ++d)
      x[d] = body.lower_corner[d] + (idx[d] + 0.5) * dx[d];
    push<dim>(out, x, volume, h_dx, scene, body);
  }
}

/// A cylinder (3D, axis along y from the Centre of its lower end): the cubic lattice of spacing dx
/// across the axis, clipped to the radius, in round(Length / dx) layers along it (the layers'
/// spacing Length / layers, so that the ends lie where they are given); each particle has its
/// cell's volume, as a block's do
template <int dim>
void add_cylinder(const Scene& scene, const BodySpec& body, sph::Particles<dim>& out) {
  if constexpr (dim == 3) {
    const double dx = body.spacing;
    const int layers = std::max(1, int(std::lround(body.length / dx)));
    const double dy = body.length / layers;
    const int across = int(std::ceil(body.radius / dx));
    for (int l = 0; l < layers; ++l)
      for (int a = -across; a < across; ++a)
        for (int c = -across; c < across; ++c) {
          const double x = (a + 0.5) * dx, z = (c + 0.5) * dx;
          if (x * x + z * z >= body.radius * body.radius) continue;
          const sph::Vec<dim> at(body.centre[0] + x, body.centre[1] + (l + 0.5) * dy,
                                 body.centre[2] + z);
          push<dim>(out, at, dx * dx * dy, dx, scene, body);
        }
  } else {
    throw std::invalid_argument("cylinder bodies are 3D only");
  }
}

/// A disc (2D) on concentric rings of spacing dx: ring k at radius (k + 1/2) dx carries
/// round(2 pi r / dx) particles of equal share of the ring's area, so the total mass is exact.
template <int dim>
void add_disc(const Scene& scene, const BodySpec& body, sph::Particles<dim>& out) {
  if constexpr (dim == 2) {
    const double dx = body.spacing;
    const int rings = int(std::lround(body.radius / dx));
    for (int k = 0; k < rings; ++k) {
      const double r_in = k * dx, r_out = (k + 1) * dx, r = 0.5 * (r_in + r_out);
      const int n = std::max(1, int(std::lround(2.0 * M_PI * r / dx)));
      const double area = M_PI * (r_out * r_out - r_in * r_in) / n;
      for (int q = 0; q < n; ++q) {
        const double phi = 2.0 * M_PI * (q + 0.5 * (k % 2)) / n;
        sph::Vec<dim> x;
        x[0] = body.centre[0] + r * std::cos(phi);
        x[1] = body.centre[1] + r * std::sin(phi);
        push<dim>(out, x, area, dx, scene, body);
      }
    }
  } else {
    throw std::invalid_argument("disc_rings bodies are 2D only");
  }
}

template <int dim>
void add_points(const Scene& scene, const BodySpec& body, sph::Particles<dim>& out) {
  switch (body.shape) { // no default: a new shape left out is a compiler warning (-Wswitch)
  case BodySpec::Shape::block:
    return add_block<dim>(scene, body, out);
  case BodySpec::Shape::cylinder:
    return add_cylinder<dim>(scene, body, out);
  case BodySpec::Shape::disc_rings:
    return add_disc<dim>(scene, body, out);
  case BodySpec::Shape::mesh_file:
    throw std::invalid_argument("Shape = mesh_file is a meshed body, not one of particles");
  }
}

/// A point blast: body.blast_energy shared per kilogram by the particles from `first` on within
/// body.blast_radius of body.centre.
template <int dim>
void add_blast(const BodySpec& body, std::size_t first, sph::Particles<dim>& out) {
  auto inside = [&](std::size_t i) {
    double r2 = 0;
    for (int d = 0; d < dim; ++d) r2 += std::pow(out.x[i][d] - body.centre[d], 2);
    return r2 <= body.blast_radius * body.blast_radius;
  };
  double mass = 0;
  for (std::size_t i = first; i < out.size(); ++i)
    if (inside(i)) mass += out.m[i];
  if (!(mass > 0)) {
    std::ostringstream msg;
    msg << "Blast radius " << body.blast_radius
        << " m holds no particle of the body: make it larger than the spacing";
    throw std::invalid_argument(msg.str());
  }
  for (std::size_t i = first; i < out.size(); ++i)
    if (inside(i)) out.e[i] += body.blast_energy / mass;
}

/// Throws std::invalid_argument if two particles of different bodies lie closer than `closest`
/// (half the finer spacing): overlapping bodies. Cells of that size, each particle against its own
/// and the neighbouring cells.
template <int dim>
void check_apart(const Scene& scene, const sph::Particles<dim>& p,
                 const std::vector<std::size_t>& body_of, double closest) {
  if (p.size() == 0 || body_of.back() == body_of.front() || !(closest > 0)) return;
  using Key = std::array<long long, dim>;
  auto key_of = [&](const sph::Vec<dim>& x) {
    Key k;
    for (int d = 0; d < dim; ++d) k[std::size_t(d)] = (long long)std::floor(x[d] / closest);
    return k;
  };
  std::map<Key, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < p.size(); ++i) cells[key_of(p.x[i])].push_back(i);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Key k = key_of(p.x[i]);
    constexpr int around = dim == 1 ? 3 : dim == 2 ? 9 : 27; // the cell and its neighbours
    for (int n = 0; n < around; ++n) {
      Key q = k;
      for (int d = 0, m = n; d < dim; ++d, m /= 3) q[std::size_t(d)] += m % 3 - 1;
      const auto at = cells.find(q);
      if (at == cells.end()) continue;
      for (const std::size_t j : at->second)
        if (body_of[j] > body_of[i] && (p.x[i] - p.x[j]).norm() < closest) {
          std::ostringstream msg;
          msg << scene.file << ": Body " << body_of[i] + 1 << " and Body " << body_of[j] + 1
              << " overlap: particles at (" << p.x[i].transpose() << ") and ("
              << p.x[j].transpose() << ") lie " << (p.x[i] - p.x[j]).norm()
              << " m apart, under half the finer spacing";
          throw std::invalid_argument(msg.str());
        }
    }
  }
}

} // namespace

template <int dim>
void add_body(const Scene& scene, const BodySpec& body, sph::Particles<dim>& out) {
  const std::size_t first = out.size();
  add_points<dim>(scene, body, out);
  if (body.blast_energy > 0) add_blast<dim>(body, first, out);
}

template <int dim>
sph::Particles<dim> build_particles(const Scene& scene) {
  sph::Particles<dim> out;
  std::vector<std::size_t> body_of;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    if (scene.bodies[k].meshed) continue;
    const std::size_t first = out.size();
    try {
      add_body<dim>(scene, scene.bodies[k], out);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(scene.file + ": Body " + std::to_string(k + 1) + "/" + e.what());
    }
    std::vector<std::array<double, 3>> points(out.size() - first, {0.0, 0.0, 0.0});
    for (std::size_t i = first; i < out.size(); ++i)
      for (int d = 0; d < dim; ++d) points[i - first][std::size_t(d)] = out.x[i][d];
    check_in_front_of_walls(scene, k, points, "particle");
    body_of.resize(out.size(), k);
    closest = std::min(closest, 0.5 * body_spacing(scene.bodies[k]));
  }
  out.n_real = out.size();
  check_apart(scene, out, body_of, closest);
  return out;
}

template <int dim>
std::vector<sph::Wall<dim>> build_walls(const Scene& scene) {
  std::vector<sph::Wall<dim>> walls;
  for (const auto& w : scene.walls) {
    sph::Wall<dim> wall;
    for (int d = 0; d < dim; ++d) {
      wall.point[d] = w.point[d];
      wall.normal[d] = w.normal[d];
    }
    walls.push_back(wall);
  }
  return walls;
}

#define IMPACT_INSTANTIATE(dim)                                                                    \
  template void add_body<dim>(const Scene&, const BodySpec&, sph::Particles<dim>&);               \
  template sph::Particles<dim> build_particles<dim>(const Scene&);                                 \
  template std::vector<sph::Wall<dim>> build_walls<dim>(const Scene&);
IMPACT_INSTANTIATE(1)
IMPACT_INSTANTIATE(2)
IMPACT_INSTANTIATE(3)
#undef IMPACT_INSTANTIATE

} // namespace problems
