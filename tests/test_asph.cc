/**
 * @file tests/test_asph.cc
 * @brief ASPH: the tensor kernel's normalisation and first moment, its SPH limit, the evolution of
 *        H under compression and rotation, and momentum conservation.
 */
#include "problems/builders.h"
#include "sph/particle_system.h"
#include "sph/smoothing.h"
#include "armco_iron.h"
#include "two_blocks.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace {

template <int dim>
sph::MatD<dim> random_spd(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1), l(0.5, 2.0);
  sph::MatD<dim> a; // random, orthogonalised below
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) a(i, j) = u(rng);
  Eigen::HouseholderQR<sph::MatD<dim>> qr(a);
  const sph::MatD<dim> q = qr.householderQ();
  sph::Vec<dim> lambda;
  for (int d = 0; d < dim; ++d) lambda[d] = scale * l(rng);
  return q * lambda.asDiagonal() * q.transpose();
}

/// Midpoint-rule integrals of W_i (one particle's own kernel, G = H^-1) and of grad W (x) x.
template <int dim>
std::pair<double, sph::MatD<dim>> kernel_moments(const sph::MatD<dim>& H, int n) {
  const sph::MatD<dim> G = H.inverse();
  const double det = std::abs(G.determinant());
  Eigen::SelfAdjointEigenSolver<sph::MatD<dim>> es(H);
  const double a = 2.0 * es.eigenvalues().maxCoeff(), dx = 2 * a / n;
  double m0 = 0;
  sph::MatD<dim> m1 = sph::MatD<dim>::Zero();
  long total = 1;
  for (int d = 0; d < dim; ++d) total *= n;
  for (long k = 0; k < total; ++k) {
    sph::Vec<dim> x;
    long rest = k;
    for (int d = 0; d < dim; ++d) {
      x[d] = -a + (double(rest % n) + 0.5) * dx;
      rest /= n;
    }
    const sph::Vec<dim> eta = G * x;
    const double q = eta.norm(), vol = std::pow(dx, dim);
    m0 += det * sph::CubicSpline<dim>::sigma() * sph::CubicSpline<dim>::f(q) * vol;
    m1 += sph::TensorSmoothing<dim>::own_gradient(G, det, eta, q) * x.transpose() * vol;
  }
  return {m0, m1};
}

} // namespace

/// For random SPD H: the kernel integrates to 1 and, by parts, int grad W (x) x dV = -I.
template <int dim>
void check_moments(unsigned seed, int trials, int cells, double tol0, double tol1) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const auto H = random_spd<dim>(rng, 0.3);
    const auto [m0, m1] = kernel_moments<dim>(H, cells);
    EXPECT_NEAR(m0, 1.0, tol0) << H;
    EXPECT_LT((m1 + sph::MatD<dim>::Identity()).norm(), tol1) << m1;
  }
}

TEST(AsphKernel, IntegratesToOneWithMinusIdentityFirstMoment2D) { check_moments<2>(7, 4, 800, 1e-4, 1e-3); }
TEST(AsphKernel, IntegratesToOneWithMinusIdentityFirstMoment3D) { check_moments<3>(11, 2, 120, 2e-3, 1e-2); }

TEST(AsphKernel, IsotropicTensorEqualsScalarKernel) {
  const double h = 0.37;
  std::vector<double> hs = {h, h};
  std::vector<sph::MatD<2>> G = {sph::MatD<2>::Identity() / h, sph::MatD<2>::Identity() / h};
  std::vector<double> det = {1 / (h * h), 1 / (h * h)};
  std::vector<sph::MatD<2>> G2 = {G[0] * G[0], G[1] * G[1]};
  const sph::ScalarSmoothing<2> scalar{hs.data()};
  const sph::TensorSmoothing<2> tensor{G.data(), det.data(), G2.data()};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int k = 0; k < 200; ++k) {
    const sph::Vec<2> x(u(rng), u(rng));
    sph::Vec<2> g1 = sph::Vec<2>::Zero(), g2 = sph::Vec<2>::Zero();
    double h1 = 0, h2 = 0;
    const bool in1 = scalar.pair(0, 1, x, x.squaredNorm(), g1, h1);
    const bool in2 = tensor.pair(0, 1, x, x.squaredNorm(), g2, h2);
    ASSERT_EQ(in1, in2);
    if (!in1) continue;
    EXPECT_LT((g1 - g2).norm(), 1e-13 * (1 + g1.norm()));
    EXPECT_NEAR(h1, h2, 1e-14);
    EXPECT_NEAR(tensor.value(0, 1, x), sph::CubicSpline<2>::value(x.norm(), h), 1e-13);
  }
}

TEST(AsphKernel, PairGradientIsAntisymmetric) {
  std::mt19937 rng(5);
  std::vector<sph::MatD<2>> H = {random_spd<2>(rng, 0.3), random_spd<2>(rng, 0.3)};
  std::vector<sph::MatD<2>> G = {H[0].inverse(), H[1].inverse()};
  std::vector<double> det = {G[0].determinant(), G[1].determinant()};
  std::vector<sph::MatD<2>> G2 = {G[0] * G[0], G[1] * G[1]};
  const sph::TensorSmoothing<2> tensor{G.data(), det.data(), G2.data()};
  const sph::Vec<2> x(0.21, -0.13);
  sph::Vec<2> gij, gji;
  double h;
  ASSERT_TRUE(tensor.pair(0, 1, x, x.squaredNorm(), gij, h));
  ASSERT_TRUE(tensor.pair(1, 0, -x, x.squaredNorm(), gji, h));
  EXPECT_LT((gij + gji).norm(), 1e-15 * gij.norm());
}

TEST(AsphEvolution, RigidRotationTurnsAxesAndKeepsEigenvalues) {
  sph::MatD<2> H0;
  H0 << 0.5, 0.0, 0.0, 0.2; // axes along x and y
  const double omega = 3.0;
  sph::MatD<2> L;
  L << 0, -omega, omega, 0;
  const double t_end = 0.4;
  const int steps = 4000;
  const double dt = t_end / steps;
  sph::MatD<2> H = H0;
  for (int k = 0; k < steps; ++k) { // RK4
    const auto k1 = sph::smoothing_tensor_rate<2>(H, L);
    const auto k2 = sph::smoothing_tensor_rate<2>(H + 0.5 * dt * k1, L);
    const auto k3 = sph::smoothing_tensor_rate<2>(H + 0.5 * dt * k2, L);
    const auto k4 = sph::smoothing_tensor_rate<2>(H + dt * k3, L);
    H += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Eigen::Rotation2Dd q(omega * t_end);
  const sph::MatD<2> expected = q.toRotationMatrix() * H0 * q.toRotationMatrix().transpose();
  EXPECT_LT((H - expected).norm(), 1e-10);
  Eigen::SelfAdjointEigenSolver<sph::MatD<2>> es(H);
  EXPECT_NEAR(es.eigenvalues()[0], 0.2, 1e-10);
  EXPECT_NEAR(es.eigenvalues()[1], 0.5, 1e-10);
}

/// A 2D ASPH scene with h = 1.2 dx, Monaghan viscosity alpha = beta = `viscosity`, and H evolved
/// by the flow alone (no G smoothing); the caller adds materials, bodies and walls.
static problems::Scene asph_2d_unsmoothed(double viscosity) {
  problems::Scene sc;
  sc.dim = 2;
  sc.smoothing_factor = 1.2;
  sc.sph.alpha = sc.sph.beta = viscosity;
  sc.sph.asph = true;
  sc.sph.g_smoothing_interval = 0;
  return sc;
}

/// The scene's one material and body: a linear-EOS fluid (1000 kg/m^3, sound speed c0, no
/// strength) as an n x n lattice of spacing dx at rest, its lower corner at (corner, corner).
static void set_linear_lattice(problems::Scene& sc, double c0, int n, double dx, double corner) {
  materials::Material m;
  m.density = 1000;
  m.eos = std::make_shared<materials::LinearEos>(1000, c0);
  m.strength = std::make_shared<materials::NoStrength>();
  sc.materials = {m};
  problems::BodySpec b;
  b.lower_corner = {corner, corner};
  b.size = {n * dx, n * dx};
  b.counts = {n, n};
  b.velocity = {0, 0};
  sc.bodies = {b};
}

TEST(AsphEvolution, LatticeUnderUniformCompressionFollowsTheCompressionRatio) {
  // A 30 x 30 lattice with no forces at all (zero pressure, no strength, no viscosity) moving
  // ballistically with v = (-a x, 0): x(t) = x0 (1 - a t), a uniform compression along x.
  problems::Scene sc = asph_2d_unsmoothed(0);
  const double dx = 1e-3, a = 1000.0; // 1/s
  set_linear_lattice(sc, 0.0, 30, dx, -15 * dx);
  auto particles = problems::build_particles<2>(sc);
  for (std::size_t i = 0; i < particles.size(); ++i) particles.v[i] = {-a * particles.x[i][0], 0.0};
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, particles);
  sys.initialise();
  const double t_end = 3e-4, dt = 1e-6; // compression ratio 1 - a t = 0.7
  for (double t = 0; t < t_end - 1e-12; t += dt) sys.advance(dt);
  const auto& p = sys.particles();
  int checked = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    // interior particles: at least 3 spacings from every edge of the compressed lattice
    if (std::abs(p.x[i][0]) > 0.7 * 12 * dx || std::abs(p.x[i][1]) > 12 * dx) continue;
    ++checked;
    const auto& H = p.H[i];
    EXPECT_NEAR(H(0, 0), 0.7 * 1.2 * dx, 0.01 * 1.2 * dx) << "particle " << i;
    EXPECT_NEAR(H(1, 1), 1.2 * dx, 0.01 * 1.2 * dx) << "particle " << i;
    EXPECT_LT(std::abs(H(0, 1)), 1e-3 * 1.2 * dx) << "axes stay aligned, particle " << i;
  }
  EXPECT_GT(checked, 100);
}

TEST(AsphEvolution, FollowsTheLatticeAtTheFootOfATaylorPlate) {
  // The Taylor plate of problems/taylor_plate/asph.prm (67 x 20 Armco iron particles, 200 m/s onto
  // a ghost wall) to 20 us with no G smoothing: H is evolved from the particles' own velocity
  // gradient alone. At the foot the first row spreads to ~2x its spacing across and closes to
  // ~0.5x its gap to the second row; H's axes there must follow both, as h = 1.2 x the spacing.
  problems::Scene sc = asph_2d_unsmoothed(1);
  sc.materials = {test_scenes::armco_iron()};
  const double dx = 0.00038;
  problems::BodySpec b;
  b.lower_corner = {-0.0038, 0};
  b.size = {0.0076, 0.02546};
  b.counts = {20, 67};
  b.velocity = {0, -200};
  sc.bodies = {b};
  sc.walls = {problems::WallSpec{{0, 0}, {0, 1}}};
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, problems::build_walls<2>(sc),
                             problems::build_particles<2>(sc));
  const auto& p = sys.particles();
  constexpr int row = 20;
  for (int i = 0; i < 2 * row; ++i) // the block is built row by row from the wall
    ASSERT_NEAR(p.x[std::size_t(i)][1], (i < row ? 0.5 : 1.5) * dx, 1e-12) << "particle " << i;
  sys.initialise();
  for (double t = 0; t < 2e-5;) {
    const double dt = std::min(sys.stable_time_step().dt, 2e-5 - t);
    sys.advance(dt);
    t += dt;
  }
  // the rows' central halves: their gap and the first row's spacing across
  double y0 = 0, y1 = 0, lo = 0, hi = 0, x_min = 1, x_max = -1;
  for (int i = 0; i < row; ++i) {
    x_min = std::min(x_min, p.x[std::size_t(i)][0]);
    x_max = std::max(x_max, p.x[std::size_t(i)][0]);
  }
  constexpr int first = row / 4, last = row - row / 4;
  for (int i = first; i < last; ++i) {
    y0 += p.x[std::size_t(i)][1] / (last - first);
    y1 += p.x[std::size_t(row + i)][1] / (last - first);
    const auto [l, h] = sph::eigenvalue_range<2>(p.H[std::size_t(i)]);
    lo += l / (last - first);
    hi += h / (last - first);
  }
  const double gap = y1 - y0, across = (x_max - x_min) / (row - 1);
  std::printf("gap %.3f dx, across %.3f dx; H axes %.3f, %.3f x 1.2 dx\n", gap / dx, across / dx,
              lo / (1.2 * dx), hi / (1.2 * dx));
  ASSERT_LT(gap, 0.6 * dx) << "the foot is compressed along the impact";
  ASSERT_GT(across, 1.8 * dx) << "and spread across it";
  EXPECT_NEAR(lo / (1.2 * gap), 1.0, 0.1);
  EXPECT_NEAR(hi / (1.2 * across), 1.0, 0.1);
}

TEST(AsphTimeStep, FromTheSmallestOrTheMeanAxisOfH) {
  // A lattice at rest, every H = 1.2 dx diag(0.5, 2): the CFL step follows H's smallest axis,
  // 0.6 dx, or with Time step length = mean axis its geometric mean, 1.2 dx: exactly twice as long.
  problems::Scene sc = asph_2d_unsmoothed(1);
  const double dx = 1e-3;
  set_linear_lattice(sc, 1500, 10, dx, 0);
  auto particles = problems::build_particles<2>(sc);
  particles.H.assign(particles.size(), sph::MatD<2>(1.2 * dx * Eigen::Vector2d(0.5, 2).asDiagonal()));
  double dt[2];
  for (const bool mean : {false, true}) {
    sc.sph.step_from_mean_axis = mean;
    sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, particles);
    sys.initialise();
    const auto vote = sys.stable_time_step();
    EXPECT_EQ(vote.reason, "CFL");
    dt[mean] = vote.dt;
  }
  EXPECT_NEAR(dt[1] / dt[0], 2.0, 1e-12);
}

TEST(AsphTimeStep, ALoneParticleDoesNotSetTheStep) {
  // A fragment thrown clear with a flat ellipse (axes 0.25 and 2 x 1.2 dx, ten lattice spacings
  // away, nothing in its list): it moves ballistically and must not hold the lattice's step back;
  // alone in a system of its own, it sets the step.
  problems::Scene sc = asph_2d_unsmoothed(1);
  const double dx = 1e-3;
  set_linear_lattice(sc, 1500, 10, dx, 0);
  const auto lattice = problems::build_particles<2>(sc);
  auto particles = lattice;
  const std::size_t lone = particles.size();
  particles.resize(lone + 1);
  particles.assign(lone, particles, 0);
  particles.n_real = lone + 1;
  particles.x[lone] = {-10 * dx, 0};
  particles.H.assign(lone + 1, sph::MatD<2>(1.2 * dx * sph::MatD<2>::Identity()));
  particles.H[lone] = 1.2 * dx * Eigen::Vector2d(0.25, 2).asDiagonal();
  auto vote = [&](const sph::Particles<2>& p) {
    sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, p);
    sys.initialise();
    return sys.stable_time_step();
  };
  const auto without = vote(lattice), with = vote(particles);
  EXPECT_NE(with.index, long(lone));
  EXPECT_EQ(with.dt, without.dt);
  sph::Particles<2> alone;
  alone.resize(1);
  alone.H.resize(1);
  alone.assign(0, particles, lone);
  alone.n_real = 1;
  alone.x[0] = {0, 0};
  const auto own = vote(alone);
  EXPECT_EQ(own.index, 0);
  EXPECT_NEAR(own.dt / without.dt, 0.25, 1e-12) << "its step follows its own smallest axis";
}

TEST(AsphConservation, MomentumToRoundOffInACollision) {
  const auto out = test_scenes::collide(test_scenes::two_blocks(0.3, 0.0, true), 4e-6);
  EXPECT_LT(out.momentum_rel, 1e-12);
  EXPECT_LT(out.energy_rel, 1e-3);
  // and the kernels did become anisotropic
  double ratio = 1;
  for (std::size_t i = 0; i < out.final_state.n_real; ++i) {
    Eigen::SelfAdjointEigenSolver<sph::MatD<2>> es(out.final_state.H[i]);
    ratio = std::max(ratio, es.eigenvalues()[1] / es.eigenvalues()[0]);
  }
  EXPECT_GT(ratio, 1.2);
}

/// A 2D ASPH scene with h = 1.2 dx whose H follows the ideal-H update alone (blend 0.5), with no
/// viscosity and no G smoothing: for lattices at rest.
static problems::Scene asph_2d_ideal_h() {
  problems::Scene sc = asph_2d_unsmoothed(0);
  sc.sph.ideal_h = true;
  sc.sph.ideal_h_blend = 0.5;
  return sc;
}

TEST(AsphIdealH, FindsTheSpacingOfAnAnisotropicLattice) {
  // A lattice with spacing 0.7 dx along x and dx along y, at rest, starting from an isotropic H
  // of the wrong area (1.2 dx I, 1.43x the lattice's): the ideal-H update alone (no flow, no G
  // smoothing) must find H ~ 1.2 diag(0.7 dx, dx), its shape and its size.
  problems::Scene sc = asph_2d_ideal_h();
  const double dx = 1e-3;
  set_linear_lattice(sc, 0.0, 20, dx, -10 * dx);
  sc.bodies[0].lower_corner = {-14 * dx, -10 * dx};
  sc.bodies[0].size = {0.7 * 40 * dx, 20 * dx};
  sc.bodies[0].counts = {40, 20};
  auto particles = problems::build_particles<2>(sc);
  for (auto& h : particles.h) h = 1.2 * dx; // isotropic, of the wrong area
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, particles);
  sys.initialise();
  for (int k = 0; k < 40; ++k) sys.advance(1e-9);
  const auto& p = sys.particles();
  int checked = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (std::abs(p.x[i][0]) > 0.7 * 14 * dx || std::abs(p.x[i][1]) > 6 * dx) continue;
    ++checked;
    const double ratio = p.H[i](0, 0) / p.H[i](1, 1);
    EXPECT_NEAR(ratio, 0.7, 0.07) << "particle " << i << "\n" << p.H[i];
    EXPECT_LT(std::abs(p.H[i](0, 1)), 0.02 * p.H[i](1, 1));
    EXPECT_NEAR(p.H[i].determinant(), 1.44 * 0.7 * dx * dx, 0.02 * 1.44 * 0.7 * dx * dx);
  }
  EXPECT_GT(checked, 100);
}

TEST(AsphIdealH, CountsTheWallGhostsAsNeighbours) {
  // A square lattice at rest on a ghost wall, H starting at 1.2 dx I: the ideal-H update must see
  // the wall's mirrored rows, so that the rows next to the wall keep their round H. (Without the
  // ghosts the first row's second moment lacks the rows below it, and H stretches towards the
  // wall.)
  problems::Scene sc = asph_2d_ideal_h();
  const double dx = 1e-3;
  set_linear_lattice(sc, 0.0, 20, dx, 0.0);
  sc.bodies[0].lower_corner = {-10 * dx, 0};
  sc.walls = {problems::WallSpec{{0, 0}, {0, 1}}};
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, problems::build_walls<2>(sc),
                             problems::build_particles<2>(sc));
  sys.initialise();
  for (int k = 0; k < 40; ++k)
    sys.advance(1e-9);
  const auto& p = sys.particles();
  int checked = 0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (std::abs(p.x[i][0]) > 6 * dx || p.x[i][1] > 3 * dx) continue; // the three rows at the wall
    ++checked;
    EXPECT_NEAR(p.H[i](1, 1) / p.H[i](0, 0), 1.0, 0.02) << "particle " << i << "\n" << p.H[i];
    EXPECT_NEAR(p.H[i](0, 0), 1.2 * dx, 0.03 * 1.2 * dx) << "particle " << i;
    EXPECT_LT(std::abs(p.H[i](0, 1)), 0.01 * p.H[i](1, 1)) << "particle " << i;
  }
  EXPECT_EQ(checked, 36);
}
