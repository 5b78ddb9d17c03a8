/**
 * @file sph/neighbour_search.h
 * @brief Cell-list neighbour search: particles sorted by the key of their cell, neighbours found in
 *        the 3^dim surrounding cells by binary search in the sorted keys.
 *
 * Sorting (rather than a dense grid) keeps memory proportional to the particle count even when
 * debris flies far from the target. The list of each particle is in a fixed order (cell, then
 * index), so sums over it do not depend on the number of threads.
 */
#pragma once

#include "sph/particles.h"

#include <cstdint>
#include <vector>

namespace sph {

template <int dim>
class NeighbourSearch {
public:
  /**
   * Rebuild the lists: for each of the first n_query points, every point j != i of all n points with
   * |x_i - x_j| < max(radius_i, radius_j). The radii must bound every pair's kernel support.
   */
  void build(const std::vector<Vec<dim>>& x, std::size_t n_query, const std::vector<double>& radius);

  /**
   * The same, keeping of those pairs only the ones inside either point's ellipse,
   * |G_i x_ij|^2 < reach2 or |G_j x_ij|^2 < reach2 (ASPH: G = H^-1 of all n points), tested
   * during the search; each list is build()'s with the other entries left out, in the same order.
   */
  void build(const std::vector<Vec<dim>>& x, std::size_t n_query, const std::vector<double>& radius,
             const std::vector<MatD<dim>>& G, double reach2);

  /// The same with one radius for all.
  void build(const std::vector<Vec<dim>>& x, std::size_t n_query, double radius) {
    build(x, n_query, std::vector<double>(x.size(), radius));
  }

  const std::vector<int>& neighbours(std::size_t i) const { return lists_[i]; }

  /// All lists, and setting them (a restart takes them from a checkpoint, for bitwise continuation).
  const std::vector<std::vector<int>>& lists() const { return lists_; }
  void set_lists(std::vector<std::vector<int>> lists) {
    lists_ = std::move(lists);
    rank_.clear(); // their order is the checkpoint's
  }

  /// Where point j stands in the last build's cell order: every list is sorted by it, so the
  /// reverse entries of all pairs come out of one pass (ParticleSystem::build_pair_index). Empty
  /// when the lists were set rather than built.
  const std::vector<std::size_t>& ranks() const { return rank_; }

  /// Total number of (ordered) pairs found in the last build.
  std::size_t pair_count() const;

private:
  void search(const std::vector<Vec<dim>>& x, std::size_t n_query, const std::vector<double>& radius,
              const MatD<dim>* G, double reach2);

  std::vector<std::pair<std::uint64_t, int>> sorted_; ///< (cell key, particle), by key
  std::vector<Vec<dim>> sorted_x_;                     ///< positions in that order
  std::vector<double> sorted_r_;                       ///< radii in that order
  std::vector<std::size_t> cell_begin_;                ///< first entry of each occupied cell
  /// the queried points alone, in the same order: whom the others (ghosts, interface points) seek
  std::vector<std::pair<std::uint64_t, int>> query_sorted_;
  std::vector<Vec<dim>> query_x_;
  std::vector<double> query_r_;
  std::vector<std::size_t> rank_;                      ///< position of each point in sorted_
  std::vector<std::vector<int>> lists_;
};

/// All pairs by brute force, for tests.
template <int dim>
std::vector<std::vector<int>> brute_force_neighbours(const std::vector<Vec<dim>>& x,
                                                     std::size_t n_query,
                                                     const std::vector<double>& radius);

} // namespace sph
