/**
 * @file tests/test_regression.cc
 * @brief Regression against Table 1 of Liu, Liu & Lam (2006): reads summary.json of the run made
 *        by the CTest fixture (the real `impact` executable on problems/taylor_plate/sph.prm).
 */
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>

namespace {

nlohmann::json summary(const std::string& run) {
  const char* root = std::getenv("IMPACT_TEST_OUTPUT");
  const std::string path = std::string(root ? root : "test-output") + "/" + run + "/summary.json";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "no " << path << " (run the fixture first)";
  return nlohmann::json::parse(in);
}

} // namespace

TEST(TaylorPlate, SphShapeWithinTheSpreadOfTable1) {
  const auto s = summary("taylor_plate_sph");
  // the run reached the end: every step passed the non-finite guard
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["run"]["end_time_s"].get<double>(), 1e-4, 1e-12);
  const double height = s["observables"]["final_height_m"];
  const double width = s["observables"]["final_width_m"];
  std::printf("final height %.4f cm, width %.4f cm\n", 100 * height, 100 * width);
  // Table 1 spread: heights 2.09-2.18 cm, widths 1.52-1.93 cm
  EXPECT_GE(height, 0.0200);
  EXPECT_LE(height, 0.0225);
  EXPECT_GE(width, 0.0145);
  EXPECT_LE(width, 0.0200);
  // mass is exact; energy: the rigid ghost wall and the leapfrog, measured 3.8e-5, bound 1e-3
  EXPECT_EQ(s["conservation"]["mass_rel"].get<double>(), 0.0);
  EXPECT_LT(s["conservation"]["energy_rel"].get<double>(), 1e-3);
}

TEST(TaylorPlate, AsphShapeWithinTheSpreadOfTable1) {
  const auto s = summary("taylor_plate_asph");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["run"]["end_time_s"].get<double>(), 1e-4, 1e-12);
  const double height = s["observables"]["final_height_m"];
  const double width = s["observables"]["final_width_m"];
  std::printf("final height %.4f cm, width %.4f cm, void %.2f dx\n", 100 * height, 100 * width,
              s["observables"]["impact_end_void_over_spacing"].get<double>());
  // Table 1: ASPH 2.14 x 1.62, EPIC-2 2.11 x 1.70, Libersky & Petschek 2.18 x 1.52
  EXPECT_GE(height, 0.0200);
  EXPECT_LE(height, 0.0225);
  EXPECT_GE(width, 0.0145);
  EXPECT_LE(width, 0.0185);
  EXPECT_EQ(s["conservation"]["mass_rel"].get<double>(), 0.0);
  EXPECT_LT(s["conservation"]["energy_rel"].get<double>(), 1e-3);
}
