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

namespace {

double observable(const io::RunSummary& s, const std::string& name) {
  for (const auto& [k, v] : s.observables)
    if (k == name) return v;
  ADD_FAILURE() << "no observable " << name;
  return NAN;
}

} // namespace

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

TEST(Noh, SphErrorsFallWithResolution) {
  const std::string file = std::string(IMPACT_SOURCE_DIR) + "/problems/verification/noh_sph.prm";
  std::vector<double> n = {100, 200, 400, 800}, rho, u, p;
  for (double k : n) {
    const std::string count = std::to_string(int(k));
    auto scene = io::read_scene(file, {"Body 1/Particles=" + count, "Body 2/Particles=" + count});
    scene.quiet = true;
    scene.write_frames = false;
    scene.output_dir = (std::filesystem::temp_directory_path() / ("impact_noh_" + count)).string();
    const auto s = app::run_scene(scene);
    ASSERT_EQ(s.status, "completed");
    rho.push_back(observable(s, "l1_density"));
    u.push_back(observable(s, "l1_velocity"));
    p.push_back(observable(s, "l1_pressure"));
    std::printf("N = %4.0f: L1 density %.5f, velocity %.5f, pressure %.5f\n", k, rho.back(), u.back(), p.back());
  }
  for (std::size_t k = 1; k < n.size(); ++k) {
    EXPECT_LT(rho[k], rho[k - 1]);
    EXPECT_LT(p[k], p[k - 1]);
  }
  std::printf("observed L1 orders: density %.2f, velocity %.2f, pressure %.2f\n", observed_order(n, rho),
              observed_order(n, u), observed_order(n, p));
  // the wall heating at the centre limits SPH's Noh below first order; asserted: clearly converging
  EXPECT_GT(observed_order(n, rho), 0.4);
}

TEST(Sod, SphConvergesAtFirstOrder) {
  const std::string file = std::string(IMPACT_SOURCE_DIR) + "/problems/verification/sod_sph.prm";
  std::vector<double> n_left = {100, 200, 400, 800}, rho, u, p;
  for (double n : n_left) {
    auto scene = io::read_scene(file, {"Body 1/Particles=" + std::to_string(int(n)),
                                       "Body 2/Particles=" + std::to_string(int(n) / 8)});
    scene.quiet = true;
    scene.write_frames = false;
    scene.output_dir = (std::filesystem::temp_directory_path() / ("impact_sod_" + std::to_string(int(n)))).string();
    const auto s = app::run_scene(scene);
    ASSERT_EQ(s.status, "completed");
    rho.push_back(observable(s, "l1_density"));
    u.push_back(observable(s, "l1_velocity"));
    p.push_back(observable(s, "l1_pressure"));
    std::printf("N = %4.0f: L1 density %.5f, velocity %.5f, pressure %.5f\n", n, rho.back(), u.back(), p.back());
  }
  for (std::size_t k = 1; k < n_left.size(); ++k) {
    EXPECT_LT(rho[k], rho[k - 1]);
    EXPECT_LT(u[k], u[k - 1]);
    EXPECT_LT(p[k], p[k - 1]);
  }
  auto order = [&](const std::vector<double>& e) { return observed_order(n_left, e); };
  std::printf("observed L1 orders: density %.2f, velocity %.2f, pressure %.2f\n", order(rho), order(u),
              order(p));
  EXPECT_GT(order(rho), 0.7); // about 1 is the best a shock allows
}
