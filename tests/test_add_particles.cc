/**
 * @file tests/test_add_particles.cc
 * @brief Particles added between steps (what the coupling's conversion will do) join the system as
 *        if they had been there from the start: a system that starts with one block, or empty, and
 *        receives the rest at t = 0 runs bitwise like the one built whole.
 */
#include "two_blocks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace {

/// The particles [first, last) of p, as a set of their own.
sph::Particles<2> slice(const sph::Particles<2>& p, std::size_t first, std::size_t last) {
  sph::Particles<2> out;
  out.resize(last - first);
  for (std::size_t i = first; i < last; ++i)
    out.assign(i - first, p, i);
  out.n_real = last - first;
  return out;
}

sph::Particles<2> run(sph::ParticleSystem<2>& sys, int steps) {
  for (int n = 0; n < steps; ++n)
    sys.advance(sys.stable_time_step().dt);
  return sys.particles();
}

void expect_same(const sph::Particles<2>& a, const sph::Particles<2>& b) {
  ASSERT_EQ(a.n_real, b.n_real);
  const std::size_t n = a.n_real;
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), n * sizeof(a.x[0])), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), n * sizeof(a.v[0])), 0);
  EXPECT_EQ(std::memcmp(a.e.data(), b.e.data(), n * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.s.data(), b.s.data(), n * sizeof(a.s[0])), 0);
  ASSERT_EQ(a.H.size(), b.H.size());
  if (!a.H.empty()) {
    EXPECT_EQ(std::memcmp(a.H.data(), b.H.data(), n * sizeof(a.H[0])), 0);
  }
}

} // namespace

class AddParticles : public ::testing::TestWithParam<bool> {};

TEST_P(AddParticles, AddedAtTheStartRunsLikeBuiltWhole) {
  const auto sc = test_scenes::two_blocks(0.3, 0.0, GetParam());
  const auto all = problems::build_particles<2>(sc);
  const std::size_t first_block = 120; // 12 x 10
  sph::ParticleSystem<2> whole(sc.materials, sc.sph, {}, all);
  whole.initialise();
  const auto reference = run(whole, 200);

  sph::ParticleSystem<2> grown(sc.materials, sc.sph, {}, slice(all, 0, first_block));
  grown.initialise();
  grown.add_particles(slice(all, first_block, all.size()));
  expect_same(run(grown, 200), reference);

  sph::ParticleSystem<2> empty(sc.materials, sc.sph, {}, slice(all, 0, 0));
  empty.initialise();
  EXPECT_EQ(empty.n_real(), 0u);
  empty.add_particles(all);
  expect_same(run(empty, 200), reference);
}

INSTANTIATE_TEST_SUITE_P(SphAndAsph, AddParticles, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "asph" : "sph"; });

TEST(AddParticles, UnknownMaterialIsRefused) {
  const auto sc = test_scenes::two_blocks(0.3);
  auto all = problems::build_particles<2>(sc);
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, all);
  sys.initialise();
  auto bad = slice(all, 0, 3);
  bad.material[1] = 7;
  EXPECT_THROW(sys.add_particles(bad), std::invalid_argument);
  EXPECT_EQ(sys.n_real(), all.size()); // nothing was added
}

// A snapshot's lists must be symmetric: one whose list lost a reverse entry is refused, naming the
// pair; the intact snapshot restores and runs on bitwise like the system it came from.
TEST(Restore, ListsWithoutAReverseEntryAreRefusedByName) {
  const auto sc = test_scenes::two_blocks(0.3);
  sph::ParticleSystem<2> sys(sc.materials, sc.sph, {}, problems::build_particles<2>(sc));
  sys.initialise();
  run(sys, 20);
  auto snap = sys.snapshot();
  sph::ParticleSystem<2> same(sc.materials, sc.sph, {}, problems::build_particles<2>(sc));
  same.restore(snap);
  expect_same(run(same, 20), run(sys, 20));

  // drop particle 0 from the list of its first neighbour j: 0 still lists j
  auto& list0 = snap.lists.at(0);
  ASSERT_FALSE(list0.empty());
  const int j = list0.front();
  auto& back = snap.lists.at(std::size_t(j));
  back.erase(std::find(back.begin(), back.end(), 0));
  sph::ParticleSystem<2> broken(sc.materials, sc.sph, {}, problems::build_particles<2>(sc));
  try {
    broken.restore(snap);
    FAIL() << "asymmetric lists were accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("not symmetric at particles 0, " + std::to_string(j)),
              std::string::npos)
        << e.what();
  }
}
