/**
 * @file tests/test_fem_scenes.cc
 * @brief FE scenes through the scene reader and the run loop: a Gmsh mesh (deal.II GridIn) runs
 *        like the same block from GridGenerator; bad mesh input gets a clear error.
 */
#include "apps/simulation.h"
#include "io/checkpoint.h"
#include "io/parameters.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const fs::path dir = fs::temp_directory_path() / "impact_test_fem_scenes";

/// The FE Taylor plate, shortened to `end` seconds, with its body's lines replaced by `body`.
std::string scene_with_body(const std::string& name, const std::string& body, double end) {
  std::string text = read(std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/fem.prm");
  text = std::regex_replace(text, std::regex("set End time = [^\n]*"),
                            "set End time = " + std::to_string(end));
  text = std::regex_replace(text, std::regex("subsection Body 1[^]*?\nend\n"),
                            "subsection Body 1\n" + body + "end\n");
  text =
      std::regex_replace(text, std::regex("set Frame interval = [^\n]*"), "set Frame interval = 0");
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// A Gmsh 2.2 ASCII file of the rectangle [x0, x0 + lx] x [0, ly] in nx x ny quadrilaterals, in mm.
void write_msh(const std::string& path, double x0, double lx, double ly, int nx, int ny) {
  std::ostringstream out;
  out.precision(17);
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << (nx + 1) * (ny + 1) << "\n";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      out << j * (nx + 1) + i + 1 << " " << 1e3 * (x0 + lx * i / nx) << " " << 1e3 * (ly * j / ny)
          << " 0\n";
  out << "$EndNodes\n$Elements\n" << nx * ny << "\n";
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i + 1;
      out << j * nx + i + 1 << " 3 2 0 1 " << a << " " << a + 1 << " " << a + nx + 2 << " "
          << a + nx + 1 << "\n";
    }
  out << "$EndElements\n";
  std::ofstream(path) << out.str();
}

} // namespace

TEST(FemScenes, GmshMeshRunsLikeTheSameBlock) {
  const std::string common = "  set Material = 1\n  set Velocity = 0, -200\n";
  const auto block = scene_with_body("block.prm",
                                     "  set Shape = block\n  set Lower corner = -0.0038, 0\n"
                                     "  set Size = 0.0076, 0.02546\n  set Elements = 10, 30\n" +
                                         common,
                                     1e-5);
  write_msh((dir / "plate.msh").string(), -0.0038, 0.0076, 0.02546, 10, 30);
  const auto gmsh = scene_with_body("gmsh.prm",
                                    "  set Shape = mesh_file\n  set Mesh file = plate.msh\n"
                                    "  set Mesh scale = 1e-3\n" +
                                        common,
                                    1e-5);
  auto run = [](const std::string& file, const std::string& out) {
    auto scene = io::read_scene(file);
    scene.output_dir = (dir / out).string();
    scene.quiet = true;
    return app::run_scene(scene);
  };
  const auto a = run(block, "block"), b = run(gmsh, "gmsh");
  EXPECT_EQ(a.status, "completed");
  EXPECT_EQ(b.status, "completed");
  EXPECT_EQ(a.elements, 300u);
  EXPECT_EQ(b.elements, 300u);
  ASSERT_EQ(a.observables.size(), b.observables.size());
  for (std::size_t k = 0; k < a.observables.size(); ++k) {
    EXPECT_EQ(a.observables[k].first, b.observables[k].first);
    EXPECT_NEAR(a.observables[k].second, b.observables[k].second,
                1e-9 * std::abs(a.observables[k].second))
        << a.observables[k].first;
  }
  // it deformed: the plate is shorter than it started
  EXPECT_LT(a.observables[0].second, 0.02546 - 1e-4);
}

TEST(FemScenes, MissingOrBadMeshFileGetsAClearError) {
  const auto missing = scene_with_body(
      "missing.prm", "  set Shape = mesh_file\n  set Mesh file = nowhere.msh\n", 1e-6);
  try {
    io::read_scene(missing);
    FAIL() << "a missing mesh file was accepted";
  } catch (const io::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("Mesh file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.msh"), std::string::npos) << e.what();
  }
  std::ofstream((dir / "junk.msh").string()) << "this is not a mesh\n";
  const auto junk =
      scene_with_body("junk.prm", "  set Shape = mesh_file\n  set Mesh file = junk.msh\n", 1e-6);
  auto scene = io::read_scene(junk);
  scene.output_dir = (dir / "junk").string();
  scene.quiet = true;
  try {
    app::run_scene(scene);
    FAIL() << "a junk mesh file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("junk.msh"), std::string::npos) << e.what();
  }
}

TEST(FemScenes, RestartContinuesBitwise) {
  // 2N steps in one run equal N steps, a checkpoint, and N more from it
  const auto file = scene_with_body(
      "restart.prm",
      "  set Shape = block\n  set Lower corner = -0.0038, 0\n  set Size = 0.0076, 0.02546\n"
      "  set Elements = 10, 30\n  set Material = 1\n  set Velocity = 0, -200\n",
      1e-4);
  auto run = [&](long steps, const std::string& out, const std::string& restart) {
    auto scene = io::read_scene(file, {"Time/Maximum steps=" + std::to_string(steps)});
    scene.output_dir = (dir / out).string();
    scene.quiet = true;
    scene.restart_file = restart;
    app::run_scene(scene);
    return io::read_fem_checkpoint<2>((dir / out / "checkpoint.h5").string());
  };
  const auto whole = run(400, "whole", "");
  run(200, "first", "");
  const auto resumed = run(400, "resumed", (dir / "first" / "checkpoint.h5").string());
  EXPECT_EQ(whole.step, 400);
  EXPECT_EQ(resumed.step, 400);
  EXPECT_EQ(whole.time, resumed.time);
  const auto& a = whole.state;
  const auto& b = resumed.state;
  auto same = [](const auto& u, const auto& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
  };
  EXPECT_TRUE(same(a.x, b.x));
  EXPECT_TRUE(same(a.v, b.v));
  EXPECT_TRUE(same(a.e, b.e));
  EXPECT_TRUE(same(a.p, b.p));
  EXPECT_TRUE(same(a.qp_s, b.qp_s));
  EXPECT_TRUE(same(a.qp_eps_p, b.qp_eps_p));
  // a particle checkpoint is not an FE one
  EXPECT_THROW(io::read_checkpoint<2>((dir / "whole" / "checkpoint.h5").string()),
               io::CheckpointError);
}

// The 2D plane-strain element against the 3D one: the plate one hexahedron thick between two
// frictionless symmetry planes normal to z is in plane strain (problems/taylor_plate/fem_3d_slab.prm,
// coarse, to 20 us). Measured: heights 0.009 % apart, widths 0.022 % (with one-sided z walls, from
// which its nodes could lift, 0.07 % and 0.95 %; with its z faces free the width is 28 % smaller).
TEST(FemScenes, PlaneStrainSlabIn3DRunsLikeThe2DPlate) {
  const std::string src = std::string(IMPACT_SOURCE_DIR) + "/problems/taylor_plate/";
  auto run = [](const std::string& file, const std::string& out, const std::vector<std::string>& set) {
    auto scene = io::read_scene(file, set);
    scene.output_dir = (dir / out).string();
    scene.quiet = true;
    scene.write_frames = false;
    return app::run_scene(scene);
  };
  const auto plate = run(src + "fem.prm", "plate2d", {"Time/End time=2e-5", "Body 1/Elements=10, 30"});
  const auto slab = run(src + "fem_3d_slab.prm", "slab3d",
                        {"Time/End time=2e-5", "Body 1/Elements=10, 30, 1",
                         "Body 1/Size=0.0076, 0.02546, 0.00076", "Wall 3/Point=0, 0, 0.00076"});
  ASSERT_EQ(plate.status, "completed");
  ASSERT_EQ(slab.status, "completed");
  EXPECT_EQ(slab.elements, 300u);
  auto get = [](const io::RunSummary& s, const std::string& key) {
    for (const auto& [k, v] : s.observables)
      if (k == key) return v;
    ADD_FAILURE() << "no observable " << key;
    return 0.0;
  };
  const double h2 = get(plate, "final_height_m"), h3 = get(slab, "final_height_m");
  const double w2 = get(plate, "final_width_m"), w3 = get(slab, "final_width_m");
  std::printf("2D plate %.5f x %.5f cm, 3D slab %.5f x %.5f cm\n", 100 * h2, 100 * w2, 100 * h3,
              100 * w3);
  EXPECT_LT(h2, 0.02546 - 1e-3); // it deformed
  EXPECT_LT(w2, 0.0076 * 2.5);
  EXPECT_GT(w2, 0.0076 * 1.5);
  EXPECT_NEAR(h3, h2, 5e-4 * h2);
  EXPECT_NEAR(w3, w2, 1e-3 * w2);
}
