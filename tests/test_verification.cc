/**
 * @file tests/test_verification.cc
 * @brief Verification against exact solutions: the Sod shock tube with SPH at four resolutions;
 *        the L1 errors must fall with resolution at an observed order above 0.7 for density.
 */
#include "apps/simulation.h"
#include "io/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

namespace {

double observable(const io::RunSummary& s, const std::string& name) {
  for (const auto& [k, v] : s.observables)
    if (k == name) return v;
  ADD_FAILURE() << "no observable " << name;
  return NAN;
}

/// Least-squares slope of log error against log N, as a positive order.
double observed_order(const std::vector<double>& n, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = double(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double x = std::log(n[k]), y = std::log(e[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return -(m * sxy - sx * sy) / (m * sxx - sx * sx);
}

struct Study {
  std::vector<double> n, rho, u, p;
};

/// L1 errors of density, velocity and pressure of problems/verification/SCENE.prm run with
/// `method` at the resolutions n (particles per unit length, or 1 / spacing), each set by
/// overrides(n); every run must complete and keep its energy within `energy_bound`.
Study gas_study(const std::string& scene_name, const std::string& method, const std::vector<double>& n,
                const std::function<std::vector<std::string>(double)>& overrides, double energy_bound = 1e-3) {
  const std::string file = std::string(IMPACT_SOURCE_DIR) + "/problems/verification/" + scene_name + ".prm";
  Study st{n, {}, {}, {}};
  for (double k : n) {
    auto set = overrides(k);
    set.push_back("Method=" + method);
    auto scene = io::read_scene(file, set);
    scene.quiet = true;
    scene.write_frames = false;
    scene.output_dir = (std::filesystem::temp_directory_path() /
                        ("impact_" + scene_name + "_" + method + "_" + std::to_string(k)))
                           .string();
    const auto s = app::run_scene(scene);
    EXPECT_EQ(s.status, "completed");
    EXPECT_LT(s.energy_rel, energy_bound);
    st.rho.push_back(observable(s, "l1_density"));
    st.u.push_back(observable(s, "l1_velocity"));
    st.p.push_back(observable(s, "l1_pressure"));
    std::printf("%s %s n = %6.1f: L1 density %.5f, velocity %.5f, pressure %.5f\n", scene_name.c_str(),
                method.c_str(), k, st.rho.back(), st.u.back(), st.p.back());
  }
  std::printf("%s %s: observed L1 orders density %.2f, velocity %.2f, pressure %.2f\n", scene_name.c_str(),
              method.c_str(), observed_order(n, st.rho), observed_order(n, st.u), observed_order(n, st.p));
  return st;
}

/// A 1D two-stream scene: n particles on body 1's unit length, `right_fraction` of them on body 2.
Study run_study(const std::string& scene_name, std::vector<double> n, double right_fraction,
                const std::string& method, double energy_bound = 1e-3) {
  return gas_study(
      scene_name, method, n,
      [&](double k) {
        return std::vector<std::string>{"Body 1/Particles=" + std::to_string(int(k)),
                                        "Body 2/Particles=" + std::to_string(int(k * right_fraction))};
      },
      energy_bound);
}

void expect_falling(const std::vector<double>& e, const char* what) {
  for (std::size_t k = 1; k < e.size(); ++k) EXPECT_LT(e[k], e[k - 1]) << what << " at resolution " << k;
}

} // namespace

TEST(Noh, SphAndAsphErrorsFallWithResolution) {
  for (const std::string method : {"sph", "asph"}) {
    // the energy error falls as 1/N here (3.9e-3 at N = 100, 2.0e-3 at 200, 1.0e-3 at 400)
    const auto st = run_study("noh_sph", {100, 200, 400, 800}, 1.0, method, 5e-3);
    expect_falling(st.rho, "density");
    expect_falling(st.p, "pressure");
    // the wall heating at the centre limits SPH's Noh below first order; asserted: clearly
    // converging, and to the exact solution: measured L1 density 0.098 ... 0.027 (SPH), 0.108 ...
    // 0.027 (ASPH), asserted under 0.035 at N = 800 (the pressure's error levels off in ASPH,
    // 0.0084 -> 0.0078 from 400 to 800: only its fall is asserted)
    EXPECT_GT(observed_order(st.n, st.rho), 0.4) << method;
    EXPECT_LT(st.rho.back(), 0.035) << method;
  }
}

TEST(Sod, SphAndAsphConvergeAtFirstOrder) {
  // equal-mass particles: the right gas (density 0.125) gets an eighth of the left's count. In 1D
  // ASPH's H is a 1x1 tensor evolved from dv/dx (SPH's h from the density rate): the same
  // continuum rate, another discretisation of it. Measured L1 density: SPH 0.0367 ... 0.0068
  // (order 0.82), ASPH 0.0456 ... 0.0084 (0.81; without G smoothing, as the scene sets it).
  for (const std::string method : {"sph", "asph"}) {
    const auto st = run_study("sod_sph", {100, 200, 400, 800}, 1.0 / 8.0, method);
    expect_falling(st.rho, "density");
    expect_falling(st.u, "velocity");
    expect_falling(st.p, "pressure");
    EXPECT_GT(observed_order(st.n, st.rho), 0.7) << method; // about 1 is the best a shock allows
  }
}

namespace {

/// The piston's relative L1 errors of stress and velocity at several resolutions; `method` sph or
/// asph (1D particles) or fem (a strip of N x 1 elements between walls).
std::pair<std::vector<double>, std::vector<double>> piston_study(const std::string& method,
                                                                 const std::vector<double>& n) {
  const std::string file = std::string(IMPACT_SOURCE_DIR) + "/problems/verification/piston_" +
                           (method == "fem" ? "fem" : "sph") + ".prm";
  std::vector<double> es, eu;
  for (double k : n) {
    const int m = int(k);
    const std::string dy = std::to_string(0.06 / m);
    std::vector<std::string> set = method == "fem"
                                       ? std::vector<std::string>{"Body 1/Elements=" + std::to_string(m) + ", 1",
                                                                  "Body 1/Size=0.06, " + dy,
                                                                  "Wall 3/Point=0, " + dy}
                                       : std::vector<std::string>{"Body 1/Particles=" + std::to_string(m),
                                                                  "Method=" + method};
    auto scene = io::read_scene(file, set);
    scene.quiet = true;
    scene.write_frames = false;
    scene.output_dir = (std::filesystem::temp_directory_path() /
                        ("impact_piston_" + method + "_" + std::to_string(m)))
                           .string();
    const auto s = app::run_scene(scene);
    EXPECT_EQ(s.status, "completed");
    es.push_back(observable(s, "l1_stress_rel"));
    eu.push_back(observable(s, "l1_velocity_rel"));
    std::printf("piston %s N = %4d: L1 stress %.5f, velocity %.5f (relative)\n", method.c_str(), m,
                es.back(), eu.back());
  }
  std::printf("piston %s: observed orders stress %.2f, velocity %.2f\n", method.c_str(),
              observed_order(n, es), observed_order(n, eu));
  return {es, eu};
}

} // namespace

TEST(Piston, ParticlesAndElementsConvergeToTheTwoWaveSolution) {
  // REFERENCES' copper piston at 20 m/s, 10 us; exact: precursor 4721.8 m/s to 199.1 MPa, plastic
  // shock 3977 m/s to 741.6 MPa (the material's own Mie-Gruneisen EOS; 4716 m/s and 198.6 MPa with
  // the linear one). Measured orders: SPH and ASPH 0.37 (1D: H is h), FE 0.67; the artificial
  // viscosity spreads the plastic shock over a few h, and the precursor's ramp is not sharp, so
  // the particles stay below first order; asserted: falling, and orders above 0.3 / 0.5.
  const std::vector<double> n{150, 300, 600, 1200};
  for (const std::string method : {"sph", "asph", "fem"}) {
    const auto [es, eu] = piston_study(method, n);
    expect_falling(es, "stress");
    expect_falling(eu, "velocity");
    EXPECT_GT(observed_order(n, es), method == "fem" ? 0.5 : 0.3) << method;
    EXPECT_LT(es.back(), method == "fem" ? 0.01 : 0.03) << method;
  }
}

TEST(Noh2d, SphAndAsphErrorsFallWithResolution) {
  // the cylindrical Noh problem to t = 0.3 (shock at r = 0.1, rho 16 behind it), ring spacings
  // 0.04 ... 0.014 (700 ... 5800 particles). Measured (SPH, L1 density): 4.68, ..., 0.44 at 0.01
  // (11300 particles; 0.19 at 0.005); ASPH 4.84, 1.19, 0.40 at 0.04, 0.02, 0.01. The observed
  // orders (1.8 SPH, 2.0 ASPH here) are above 1 because the coarse runs resolve the shocked disc
  // (r < 0.1) with only 2.5-7 spacings: not yet the asymptotic range; asserted > 0.7 and falling.
  std::vector<double> n;
  for (double d : {0.04, 0.028, 0.02, 0.014}) n.push_back(1 / d);
  for (const std::string method : {"sph", "asph"}) {
    const auto st = gas_study("noh2d_sph", method, n, [](double k) {
      return std::vector<std::string>{"Body 1/Spacing=" + std::to_string(1 / k)};
    });
    expect_falling(st.rho, "density");
    expect_falling(st.u, "velocity");
    expect_falling(st.p, "pressure");
    EXPECT_GT(observed_order(n, st.rho), 0.7) << method;
  }
}

TEST(Sedov2d, SphAndAsphErrorsFallWithResolution) {
  // the cylindrical Sedov blast (E = 1, rho0 = 1, gamma 1.4) to t = 0.2 (shock at r = 0.449,
  // rho 6 behind it); the energy within 2 spacings of the centre; errors over 0.3 R <= r < 1.25 R.
  // Measured L1 density: SPH 0.737, 0.680, 0.542, 0.408 at spacings 0.028 ... 0.01 (2600 ...
  // 20000 particles; orders: density 0.58, velocity 1.00, pressure 0.91); ASPH (ideal H) 0.499,
  // 0.431, 0.418, 0.410 at 0.028 ... 0.014 (orders 0.29 / 0.69 / 0.50). Asserted: every error
  // falls; density orders above 0.5 (SPH) and 0.2 (ASPH), velocity orders above 0.8 and 0.5 (ASPH's
  // density error levels off: its velocity's still falls at 0.69); the finest density error
  // under 0.45 (an ASPH that levelled off at the coarsest's 0.5 would pass the orders alone).
  struct Case {
    std::string method;
    std::vector<double> dx;
    double order, order_u;
  };
  for (const Case& c : {Case{"sph", {0.028, 0.02, 0.014, 0.01}, 0.5, 0.8},
                        Case{"asph", {0.028, 0.02, 0.017, 0.014}, 0.2, 0.5}}) {
    std::vector<double> n;
    for (double d : c.dx) n.push_back(1 / d);
    const auto st = gas_study("sedov2d_sph", c.method, n, [&](double k) {
      return std::vector<std::string>{"Body 1/Spacing=" + std::to_string(1 / k),
                                      "Body 1/Blast radius=" + std::to_string(2 / k),
                                      std::string("SPH/H update=") + (c.method == "asph" ? "ideal" : "evolve")};
    });
    expect_falling(st.rho, "density");
    expect_falling(st.u, "velocity");
    expect_falling(st.p, "pressure");
    EXPECT_GT(observed_order(n, st.rho), c.order) << c.method;
    EXPECT_GT(observed_order(n, st.u), c.order_u) << c.method;
    EXPECT_LT(st.rho.back(), 0.45) << c.method;
  }
}
