/**
 * @file tests/test_hybrid_scenes.cc
 * @brief Hybrid scenes through the scene reader and the run loop: the Taylor plate's mesh
 *        converted whole at t = 0 behaves like the same plate built as particles.
 */
#include "apps/simulation.h"
#include "io/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace {

const fs::path dir = fs::temp_directory_path() / "impact_test_hybrid_scenes";

io::RunSummary run(const std::string& variant, const std::vector<std::string>& overrides,
                   const std::string& out) {
  auto scene = io::read_scene(std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/" +
                                  variant + ".prm",
                              overrides);
  scene.output_dir = (dir / out).string();
  scene.quiet = true;
  return app::run_scene(scene);
}

double observable(const io::RunSummary& s, const std::string& name) {
  for (const auto& [k, v] : s.observables)
    if (k == name) return v;
  ADD_FAILURE() << "no observable " << name;
  return 0;
}

} // namespace

TEST(HybridScenes, MeshConvertedAtStartBehavesLikeParticles) {
  // 20 us of the impact: the plate of 20 x 67 elements converted at t = 0 into 4 ASPH particles
  // per element (on the Gauss points), against the ASPH plate of 40 x 134 particles; and into one
  // particle per element (on the centroids), against the ASPH scene's own 20 x 67 lattice
  const std::vector<std::string> common{"Time/End time=2e-5", "Output/Write frames=false"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.end(), common.begin(), common.end());
    return more;
  };
  const auto fine = run("asph", with({"Body 1/Particles=40, 134"}), "asph_fine");
  const auto gauss = run("hybrid", with({"Coupling/Convert at start=true"}), "hybrid_gauss");
  const auto coarse = run("asph", with({}), "asph");
  const auto centroid = run(
      "hybrid", with({"Coupling/Convert at start=true", "Coupling/Particles per element=1"}),
      "hybrid_centroid");
  for (const auto* s : {&fine, &gauss, &coarse, &centroid})
    ASSERT_EQ(s->status, "completed");
  EXPECT_EQ(gauss.particles, 4 * 1340u);
  EXPECT_EQ(centroid.particles, 1340u);
  for (const char* q : {"final_height_m", "final_width_m"}) {
    std::printf("%s: particles %.5f cm, converted %.5f cm; particles %.5f cm, converted %.5f cm\n",
                q, 100 * observable(fine, q), 100 * observable(gauss, q),
                100 * observable(coarse, q), 100 * observable(centroid, q));
    EXPECT_NEAR(observable(gauss, q), observable(fine, q), 0.01 * observable(fine, q)) << q;
    EXPECT_NEAR(observable(centroid, q), observable(coarse, q), 0.01 * observable(coarse, q)) << q;
  }
}
