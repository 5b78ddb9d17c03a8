/**
 * @file tests/test_neighbours.cc
 * @brief The cell-list search finds exactly the brute-force neighbour sets on random clouds.
 */
#include "sph/neighbour_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace {

template <int dim>
void check_random_cloud(std::size_t n, double radius_max, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sph::Vec<dim>> x(n);
  for (auto& p : x)
    for (int d = 0; d < dim; ++d) p[d] = u(rng);
  x[n / 2] = x[n / 3]; // a coincident pair
  std::uniform_real_distribution<double> ur(0.3 * radius_max, radius_max);
  std::vector<double> radius(n);
  for (auto& r : radius) r = ur(rng); // each point its own reach, as ASPH particles have
  const std::size_t n_query = n - n / 5; // the rest play the ghosts: found, never queried
  sph::NeighbourSearch<dim> search;
  search.build(x, n_query, radius);
  const auto truth = sph::brute_force_neighbours<dim>(x, n_query, radius);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n_query; ++i) {
    auto got = search.neighbours(i);
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, truth[i]) << "particle " << i;
    pairs += got.size();
  }
  EXPECT_EQ(search.pair_count(), pairs);
  EXPECT_GT(pairs, n_query); // the test means something: there are neighbours
}

} // namespace

TEST(NeighbourSearch, MatchesBruteForce1D) { check_random_cloud<1>(500, 0.03, 1); }
TEST(NeighbourSearch, MatchesBruteForce2D) { check_random_cloud<2>(2000, 0.08, 2); }
TEST(NeighbourSearch, MatchesBruteForce3D) { check_random_cloud<3>(3000, 0.2, 3); }

TEST(NeighbourSearch, FarAwayParticleIsReported) {
  std::vector<sph::Vec<2>> x = {{0, 0}, {0.1, 0}, {1e9, 0}};
  sph::NeighbourSearch<2> search;
  EXPECT_THROW(search.build(x, 3, 1e-3), std::runtime_error);
}
