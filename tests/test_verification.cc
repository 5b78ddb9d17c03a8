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

/// L1 errors of a 1D verification scene at several resolutions (particles of body 1 per unit
/// length; body 2 gets `right_fraction` of them).
struct Study {
  std::vector<double> n, rho, u, p;
};

Study run_study(const std::string& scene_name, std::vector<double> n, double right_fraction) {
  const std::string file = std::string(IMPACT_SOURCE_DIR) + "/problems/verification/" + scene_name + ".prm";
  Study st{n, {}, {}, {}};
  for (double k : n) {
    const int left = int(k), right = int(k * right_fraction);
    auto scene = io::read_scene(file, {"Body 1/Particles=" + std::to_string(left),
                                       "Body 2/Particles=" + std::to_string(right)});
    scene.quiet = true;
    scene.write_frames = false;
    scene.output_dir =
        (std::filesystem::temp_directory_path() / ("impact_" + scene_name + "_" + std::to_string(left))).string();
    const auto s = app::run_scene(scene);
    EXPECT_EQ(s.status, "completed");
    st.rho.push_back(observable(s, "l1_density"));
    st.u.push_back(observable(s, "l1_velocity"));
    st.p.push_back(observable(s, "l1_pressure"));
    std::printf("%s N = %4d: L1 density %.5f, velocity %.5f, pressure %.5f\n", scene_name.c_str(), left,
                st.rho.back(), st.u.back(), st.p.back());
  }
  std::printf("observed L1 orders: density %.2f, velocity %.2f, pressure %.2f\n", observed_order(n, st.rho),
              observed_order(n, st.u), observed_order(n, st.p));
  return st;
}

void expect_falling(const std::vector<double>& e, const char* what) {
  for (std::size_t k = 1; k < e.size(); ++k) EXPECT_LT(e[k], e[k - 1]) << what << " at resolution " << k;
}

} // namespace

TEST(Noh, SphErrorsFallWithResolution) {
  const auto st = run_study("noh_sph", {100, 200, 400, 800}, 1.0);
  expect_falling(st.rho, "density");
  expect_falling(st.p, "pressure");
  // the wall heating at the centre limits SPH's Noh below first order; asserted: clearly converging
  EXPECT_GT(observed_order(st.n, st.rho), 0.4);
}

TEST(Sod, SphConvergesAtFirstOrder) {
  // equal-mass particles: the right gas (density 0.125) gets an eighth of the left's count
  const auto st = run_study("sod_sph", {100, 200, 400, 800}, 1.0 / 8.0);
  expect_falling(st.rho, "density");
  expect_falling(st.u, "velocity");
  expect_falling(st.p, "pressure");
  EXPECT_GT(observed_order(st.n, st.rho), 0.7); // about 1 is the best a shock allows
}
