/**
 * @file tests/test_walls.cc
 * @brief Mirrored-ghost walls: a lattice under uniform stress, at rest in the corner of two walls
 *        (2D) or three (3D), along the axes or tilted, is in balance up to the walls, corner
 *        included, with SPH and ASPH; walls at another angle get no corner ghosts; a particle that
 *        drifts behind a wall is reflected back.
 */
#include "problems/builders.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <random>

namespace {

/// A rotation for the corner test: 30 degrees in 2D; in 3D 30 degrees about (1, 2, 3).
template <int dim>
sph::MatD<dim> tilt() {
  if constexpr (dim == 2) {
    const double a = M_PI / 6;
    sph::MatD<2> Q;
    Q << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    return Q;
  } else {
    return Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  }
}

/// One n^dim lattice of spacings `spacing` with its lower corner at the origin, at rest, of a
/// linear-EOS solid (1000 kg/m^3, sound speed 1000 m/s) that stays elastic (G 1e10 Pa, yield
/// 1e12 Pa); h = 1.2 x the spacing, no G smoothing; no walls.
template <int dim>
problems::Scene lattice_scene(bool asph, int n, const sph::Vec<dim>& spacing) {
  problems::Scene sc;
  sc.dim = dim;
  sc.smoothing_factor = 1.2;
  sc.sph.asph = asph;
  sc.sph.g_smoothing_interval = 0;
  materials::Material m;
  m.density = 1000;
  m.eos = std::make_shared<materials::LinearEos>(1000, 1000);
  m.strength = std::make_shared<materials::ElasticPerfectlyPlastic>(1e10, 1e12);
  sc.materials = {m};
  problems::BodySpec b;
  b.lower_corner.assign(dim, 0.0);
  b.size.resize(dim);
  for (int k = 0; k < dim; ++k)
    b.size[std::size_t(k)] = n * spacing[k];
  b.counts.assign(dim, n);
  b.velocity.assign(dim, 0.0);
  sc.bodies = {b};
  return sc;
}

/// A lattice n^dim filling the corner y_k >= 0 of the walls y_k = 0 (y = Q^T x the walls' frame,
/// Q = tilt() or I; each wall a mirror), its spacing dx, 0.8 dx (, 0.9 dx) along the walls'
/// axes, at rest, at 1.1 x the reference density of a linear EOS (p = 1e8 Pa) and with a deviatoric
/// stress diag(2, -1 (, -1)) x 1e7 Pa in the walls' frame; ASPH's H = 1.2 x the spacing along
/// each axis. Each particle's mirror images are its lattice's neighbours, so every particle at
/// least 4 spacings from the free faces is in balance: their largest acceleration over
/// p / (rho dx). `walls` of the dim planes are present (the first ones).
template <int dim>
double corner_imbalance(bool asph, int walls, bool tilted) {
  const double dx = 1e-3, c0 = 1000, rho0 = 1000; // as lattice_scene's
  const int n = 12;
  const sph::Vec<dim> spacing = sph::Vec<3>(dx, 0.8 * dx, 0.9 * dx).head<dim>();
  const sph::MatD<dim> Q = tilted ? tilt<dim>() : sph::MatD<dim>::Identity();
  problems::Scene sc = lattice_scene<dim>(asph, n, spacing);
  for (int k = 0; k < walls; ++k) {
    problems::WallSpec w;
    w.point.assign(dim, 0.0);
    w.normal.resize(dim);
    for (int d = 0; d < dim; ++d)
      w.normal[std::size_t(d)] = Q(d, k);
    sc.walls.push_back(w);
  }
  problems::Scene axes = sc; // the lattice along the axes, tilted below
  axes.walls.clear();
  auto particles = problems::build_particles<dim>(axes);
  sph::Mat3 Q3 = sph::Mat3::Identity();
  Q3.topLeftCorner<dim, dim>() = Q;
  const sph::Mat3 s = 1e7 * Eigen::Vector3d(2, -1, -1).asDiagonal().toDenseMatrix();
  if (asph) particles.H.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.x[i] = Q * particles.x[i];
    particles.rho[i] = 1.1 * rho0;
    particles.s[i] = Q3 * s * Q3.transpose();
    if (asph) particles.H[i] = Q * (1.2 * spacing).asDiagonal() * Q.transpose();
  }
  sph::ParticleSystem<dim> sys(sc.materials, sc.sph, problems::build_walls<dim>(sc), particles);
  sys.initialise();
  const auto& p = sys.particles();
  const double scale = c0 * c0 * 0.1 * rho0 / (1.1 * rho0 * dx);
  double worst = 0;
  int checked = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const sph::Vec<dim> y = Q.transpose() * p.x[i];
    if ((y.array() > (n - 4) * spacing.array()).any()) continue;
    ++checked;
    worst = std::max(worst, sys.rates().dv[i].norm() / scale);
  }
  EXPECT_EQ(checked, int(std::pow(n - 4, dim)));
  return worst;
}

} // namespace

TEST(Walls, ALatticeUnderStressIsInBalanceInTheCornerOfTwoWalls) {
  for (bool asph : {false, true})
    for (bool tilted : {false, true}) {
      const char* what =
          asph ? (tilted ? "ASPH, tilted" : "ASPH") : (tilted ? "SPH, tilted" : "SPH");
      EXPECT_LT(corner_imbalance<2>(asph, 2, tilted), 1e-11) << what;
      // with one wall, the particles at the other face (no mirror) are pushed out
      EXPECT_GT(corner_imbalance<2>(asph, 1, tilted), 1e-2) << what;
    }
}

TEST(Walls, ALatticeUnderStressIsInBalanceInTheCornerOfThreeWalls) {
  for (bool asph : {false, true})
    for (bool tilted : {false, true})
      EXPECT_LT(corner_imbalance<3>(asph, 3, tilted), 1e-11)
          << (asph ? "ASPH" : "SPH") << (tilted ? ", tilted" : "");
}

/// Tilted walls y_k = 0 (k < dim), a lattice in their corner with a random velocity, deviatoric
/// stress and (ASPH) H on every particle: every ghost must be the image of a real particle across
/// a set of the walls (one wall, or a corner's two or three), its velocity P v, its stress
/// P s P^T and its H P H P^T (P the product of the set's reflections). Returns the ghosts checked.
template <int dim>
std::size_t check_ghost_images(bool asph) {
  const double dx = 1e-3;
  const int n = 6;
  const sph::MatD<dim> Q = tilt<dim>();
  const problems::Scene sc = lattice_scene<dim>(asph, n, sph::Vec<dim>::Constant(dx));
  auto particles = problems::build_particles<dim>(sc);
  std::vector<sph::Wall<dim>> walls(dim);
  for (int k = 0; k < dim; ++k)
    walls[std::size_t(k)] = {sph::Vec<dim>::Zero(), Q.col(k)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (asph) particles.H.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.x[i] = Q * particles.x[i];
    for (int d = 0; d < dim; ++d)
      particles.v[i][d] = 100 * u(rng);
    sph::Mat3 a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        a(r, c) = u(rng);
    particles.s[i] = 1e7 * (a + a.transpose());
    particles.s[i] -= particles.s[i].trace() / 3 * sph::Mat3::Identity();
    if (asph) {
      sph::MatD<dim> g = sph::MatD<dim>::Identity();
      for (int r = 0; r < dim; ++r)
        for (int c = 0; c < dim; ++c)
          g(r, c) += 0.2 * u(rng);
      particles.H[i] = 1.2 * dx * g * g.transpose();
    }
  }
  sph::ParticleSystem<dim> sys(sc.materials, sc.sph, walls, particles);
  sys.initialise();
  const auto& p = sys.particles();
  std::size_t checked = 0, corners = 0;
  for (std::size_t g = p.n_real; g < p.size(); ++g) {
    bool found = false;
    for (unsigned set = 1; set < (1u << dim) && !found; ++set) {
      sph::MatD<dim> P = sph::MatD<dim>::Identity();
      for (int k = 0; k < dim; ++k)
        if (set & (1u << k))
          P = (sph::MatD<dim>::Identity() - 2 * Q.col(k) * Q.col(k).transpose()) * P;
      sph::Mat3 P3 = sph::Mat3::Identity();
      P3.topLeftCorner<dim, dim>() = P;
      for (std::size_t i = 0; i < p.n_real && !found; ++i) {
        if ((P * p.x[i] - p.x[g]).norm() > 1e-12 * dx) continue;
        found = true;
        corners += (set & (set - 1)) != 0;
        EXPECT_LT((P * p.v[i] - p.v[g]).norm(), 1e-12 * p.v[i].norm()) << "ghost " << g;
        EXPECT_LT((P3 * p.s[i] * P3.transpose() - p.s[g]).norm(), 1e-12 * p.s[i].norm())
            << "ghost " << g;
        if (asph) {
          EXPECT_LT((P * p.H[i] * P.transpose() - p.H[g]).norm(), 1e-12 * p.H[i].norm())
              << "ghost " << g;
        }
      }
    }
    EXPECT_TRUE(found) << "ghost " << g << " at " << p.x[g].transpose() << " is no image";
    checked += found;
  }
  EXPECT_GT(corners, 0u);
  return checked;
}

TEST(Walls, GhostsAreTheMirrorImagesOfTheirParticles) {
  for (bool asph : {false, true}) {
    EXPECT_GT(check_ghost_images<2>(asph), 20u) << (asph ? "ASPH" : "SPH");
    EXPECT_GT(check_ghost_images<3>(asph), 200u) << (asph ? "ASPH" : "SPH");
  }
}

TEST(Walls, WallsAtAnotherAngleGetNoCornerGhosts) {
  // A wedge of 135 degrees (normals (0, 1) and (1, 1) / sqrt 2): the two reflections in turn would
  // rotate a particle near the corner into the material. Only the walls' own ghosts are made.
  problems::Scene sc = lattice_scene<2>(false, 10, sph::Vec<2>::Constant(1e-3));
  sc.walls = {problems::WallSpec{{0, 0}, {0, 1}}, problems::WallSpec{{0, 0}, {1, 1}}};
  auto walls = problems::build_walls<2>(sc);
  sph::ParticleSystem<2> first(sc.materials, sc.sph, {walls[0]}, problems::build_particles<2>(sc));
  sph::ParticleSystem<2> both(sc.materials, sc.sph, walls, problems::build_particles<2>(sc));
  sph::ParticleSystem<2> other(sc.materials, sc.sph, {walls[1]}, problems::build_particles<2>(sc));
  first.initialise();
  both.initialise();
  other.initialise();
  EXPECT_GT(first.n_ghost(), 0u);
  EXPECT_GT(other.n_ghost(), 0u);
  EXPECT_EQ(both.n_ghost(), first.n_ghost() + other.n_ghost());
}

namespace {

/// One particle of a pressure-free fluid (c0 = 0, no viscosity: its ghosts exert no force), alone
/// in a block of `size` at `corner` (so at its centre), moving at `v`, before `walls`.
sph::ParticleSystem<2> lone_particle(bool asph, std::vector<double> corner, double size,
                                     std::vector<double> v, std::vector<problems::WallSpec> walls) {
  problems::Scene sc;
  sc.dim = 2;
  sc.smoothing_factor = 1.2;
  sc.sph.asph = asph;
  sc.sph.alpha = sc.sph.beta = 0;
  materials::Material m;
  m.density = 1000;
  m.eos = std::make_shared<materials::LinearEos>(1000, 0.0);
  m.strength = std::make_shared<materials::NoStrength>();
  sc.materials = {m};
  problems::BodySpec b;
  b.lower_corner = corner;
  b.size = {size, size};
  b.counts = {1, 1};
  b.velocity = v;
  sc.bodies = {b};
  sc.walls = walls;
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, problems::build_walls<2>(sc),
                             problems::build_particles<2>(sc));
  sys.initialise();
  return sys;
}

} // namespace

TEST(Walls, AParticleThatDriftsBehindAWallIsReflectedBack) {
  // At 1000 m/s onto the wall y = 0 from y = 0.5 mm: 20 steps of 0.1 us take it 2 mm, through the
  // wall unless the wall reflects it. Reflected, it is back at y = 1.5 mm at +1000 m/s, x
  // untouched.
  for (bool asph : {false, true}) {
    auto sys =
        lone_particle(asph, {0, 0}, 1e-3, {300, -1000}, {problems::WallSpec{{0, 0}, {0, 1}}});
    const auto& p = sys.particles();
    for (int k = 0; k < 20; ++k) {
      sys.advance(1e-7);
      EXPECT_GE(p.x[0][1], 0.0) << "step " << k;
    }
    EXPECT_NEAR(p.x[0][1], 1.5e-3, 1e-15);
    EXPECT_NEAR(p.x[0][0], 0.5e-3 + 20 * 1e-7 * 300, 1e-15);
    EXPECT_EQ(p.v[0][1], 1000.0);
    EXPECT_EQ(p.v[0][0], 300.0);
    EXPECT_EQ(sys.wall_reflections(), 1);
  }
}

TEST(Walls, AParticleThatDriftsBehindTheCornerOfAWedgeIsPutBackInside) {
  // The 45-degree wedge y >= 0, x >= y: one step takes the particle from (0.3, 0.1) mm to
  // (-0.05, -0.1) mm, behind both walls. Reflected across y = 0 it is behind x = y again; put back
  // inside, it has its speed, and it counts once.
  const std::vector<problems::WallSpec> wedge = {problems::WallSpec{{0, 0}, {0, 1}},
                                                 problems::WallSpec{{0, 0}, {1, -1}}};
  auto sys = lone_particle(false, {0.25e-3, 0.05e-3}, 0.1e-3, {-3500, -2000}, wedge);
  sys.advance(1e-7);
  const auto& p = sys.particles();
  EXPECT_GE(p.x[0][1], 0.0);
  EXPECT_GE(p.x[0][0] - p.x[0][1], 0.0);
  EXPECT_NEAR(p.x[0].norm(), std::hypot(0.05e-3, 0.1e-3), 1e-15);
  EXPECT_NEAR(p.v[0].norm(), std::hypot(3500, 2000), 1e-9);
  EXPECT_EQ(sys.wall_reflections(), 1);
}
