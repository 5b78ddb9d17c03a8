/**
 * @file tests/test_neighbours.cc
 * @brief The cell-list search finds exactly the brute-force neighbour sets on random clouds, and a
 *        rebuild after the particles moved finds what a fresh search does.
 */
#include "sph/neighbour_search.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

template <int dim>
void check_random_cloud(std::size_t n, double radius_max, unsigned seed, double wide = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sph::Vec<dim>> x(n);
  for (auto& p : x)
    for (int d = 0; d < dim; ++d) p[d] = u(rng);
  x[n / 2] = x[n / 3]; // a coincident pair
  std::uniform_real_distribution<double> ur(0.3 * radius_max, radius_max);
  std::vector<double> radius(n);
  for (auto& r : radius) r = ur(rng); // each point its own reach, as ASPH particles have
  for (std::size_t i = 0; i < n; i += 97) radius[i] *= wide; // a few far-reaching (rarefied) ones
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
  // the order of each list does not depend on the number of threads (sums over it are bitwise)
  const auto lists = search.lists();
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  search.build(x, n_query, radius);
  omp_set_num_threads(threads);
  EXPECT_EQ(search.lists(), lists);
}

} // namespace

TEST(NeighbourSearch, MatchesBruteForce1D) { check_random_cloud<1>(500, 0.03, 1); }
TEST(NeighbourSearch, MatchesBruteForce2D) { check_random_cloud<2>(2000, 0.08, 2); }
TEST(NeighbourSearch, MatchesBruteForce3D) { check_random_cloud<3>(3000, 0.2, 3); }

TEST(NeighbourSearch, MatchesBruteForceWithAFewWideParticles) {
  // radii 12x the rest on every 97th point: searched from cells of the median radius, found from
  // the wide side and scattered to the narrow one
  check_random_cloud<2>(3000, 0.03, 4, 12.0);
  check_random_cloud<3>(3000, 0.08, 5, 12.0);
}

TEST(NeighbourSearch, FarAwayParticleIsReported) {
  std::vector<sph::Vec<2>> x = {{0, 0}, {0.1, 0}, {1e9, 0}};
  sph::NeighbourSearch<2> search;
  EXPECT_THROW(search.build(x, 3, 1e-3), std::runtime_error);
}

TEST(NeighbourSearch, RebuildAfterMovesEqualsAFreshSearch) {
  // a rebuild starts from the last build's cell order (an insertion sort when the particles moved
  // little, a full sort when they moved much): its lists must be a fresh search's, in the same order
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t n = 2000, n_query = 1800;
  std::vector<sph::Vec<2>> x(n);
  for (auto& p : x) p = {u(rng), u(rng)};
  const std::vector<double> radius(n, 0.08);
  sph::NeighbourSearch<2> warm;
  warm.build(x, n_query, radius);
  for (const double step : {0.01, 0.01, 1.0}) { // small moves twice, then a scramble
    for (auto& p : x) p += step * sph::Vec<2>(u(rng), u(rng));
    warm.build(x, n_query, radius);
    sph::NeighbourSearch<2> fresh;
    fresh.build(x, n_query, radius);
    ASSERT_EQ(warm.lists(), fresh.lists()) << "after moves of up to " << step;
    EXPECT_EQ(warm.ranks(), fresh.ranks());
    const auto truth = sph::brute_force_neighbours<2>(x, n_query, radius);
    for (std::size_t i = 0; i < n_query; ++i) {
      auto got = warm.neighbours(i);
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, truth[i]) << "particle " << i << " after moves of up to " << step;
    }
  }
}

TEST(NeighbourSearch, EllipseSearchKeepsThePairsInsideEitherEllipse) {
  // ASPH: the pairs within the radii and inside either point's ellipse |G x| < reach, found in
  // one pass, equal the brute-force set so filtered; their order is the circular lists' order
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), axis(0.01, 0.04), angle(0.0, 3.14159);
  const std::size_t n = 2000, n_query = 1700;
  std::vector<sph::Vec<2>> x(n);
  std::vector<sph::MatD<2>> G(n);
  std::vector<double> radius(n);
  const double reach = 2.2;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = {u(rng), u(rng)};
    const double a = axis(rng), b = axis(rng), t = angle(rng);
    sph::MatD<2> R;
    R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
    const sph::MatD<2> H = R * sph::Vec<2>(a, b).asDiagonal() * R.transpose();
    G[i] = H.inverse();
    radius[i] = reach * std::max(a, b); // the ellipse's longest reach
  }
  sph::NeighbourSearch<2> circles, ellipses;
  circles.build(x, n_query, radius);
  ellipses.build(x, n_query, radius, G, reach * reach);
  const auto truth = sph::brute_force_neighbours<2>(x, n_query, radius);
  std::size_t kept = 0, dropped = 0;
  for (std::size_t i = 0; i < n_query; ++i) {
    std::vector<int> want, in_order;
    auto inside = [&](int j) {
      const sph::Vec<2> xij = x[i] - x[std::size_t(j)];
      return (G[i] * xij).norm() < reach || (G[std::size_t(j)] * xij).norm() < reach;
    };
    for (const int j : truth[i]) (inside(j) ? want : in_order).push_back(j);
    dropped += in_order.size();
    in_order.clear();
    for (const int j : circles.neighbours(i))
      if (inside(j)) in_order.push_back(j);
    ASSERT_EQ(ellipses.neighbours(i), in_order) << "particle " << i;
    auto got = ellipses.neighbours(i);
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want) << "particle " << i;
    kept += got.size();
  }
  EXPECT_GT(kept, n_query);  // there are pairs inside the ellipses
  EXPECT_GT(dropped, kept / 4); // and the circles held many outside them
}
