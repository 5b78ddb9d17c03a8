/**
 * @file sph/neighbour_search.cc
 * @brief Cell-list neighbour search (see neighbour_search.h).
 */
#include "sph/neighbour_search.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sph {

namespace {
constexpr int bits = 21; // cells per axis up to 2^21: keys fit 63 bits in 3D
constexpr std::int64_t max_cells = (std::int64_t(1) << bits) - 2;

template <int dim>
std::uint64_t key_of(const std::array<std::int64_t, dim>& c) {
  std::uint64_t k = 0;
  for (int d = 0; d < dim; ++d) k = (k << bits) | static_cast<std::uint64_t>(c[d]);
  return k;
}

/// Sorts `v` by insertion, unless that takes more than `budget` moves: then returns false, with
/// `v` a permutation of what it was.
bool insertion_sort(std::vector<std::pair<std::uint64_t, int>>& v, std::size_t budget) {
  std::size_t moves = 0;
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (!(v[k] < v[k - 1])) continue;
    const auto item = v[k];
    std::size_t m = k;
    for (; m > 0 && item < v[m - 1]; --m) v[m] = v[m - 1];
    v[m] = item;
    moves += k - m;
    if (moves > budget) return false;
  }
  return true;
}
} // namespace

template <int dim>
void NeighbourSearch<dim>::build(const std::vector<Vec<dim>>& x, std::size_t n_query,
                                 const std::vector<double>& radii) {
  search(x, n_query, radii, nullptr, 0.0);
}

template <int dim>
void NeighbourSearch<dim>::build(const std::vector<Vec<dim>>& x, std::size_t n_query,
                                 const std::vector<double>& radii, const std::vector<MatD<dim>>& G,
                                 double reach2) {
  if (G.size() != x.size())
    throw std::invalid_argument("neighbour search: one G per point is needed for the ellipse test");
  search(x, n_query, radii, G.data(), reach2);
}

template <int dim>
void NeighbourSearch<dim>::search(const std::vector<Vec<dim>>& x, std::size_t n_query,
                                  const std::vector<double>& radii, const MatD<dim>* G, double reach2) {
  const std::size_t n = x.size();
  lists_.resize(n_query);
  rank_.assign(n, 0);
  if (n == 0) return;
  double radius = 0;
  for (double r : radii) radius = std::max(radius, r);
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("neighbour search: non-positive or non-finite search radius");
  // The cell edge is the largest radius, unless that is over twice the median: then the median
  // (no smaller than 1/16 of the largest), so that a few particles of large radius (a hot,
  // rarefied centre) search more cells instead of every particle searching cells of their size.
  std::vector<double> sorted_radii(radii);
  std::nth_element(sorted_radii.begin(), sorted_radii.begin() + long(n / 2), sorted_radii.end());
  const double median = sorted_radii[n / 2];
  const double edge = radius <= 2 * median ? radius : std::max(median, radius / 16);

  Vec<dim> lo = x[0];
  for (std::size_t i = 1; i < n; ++i) lo = lo.cwiseMin(x[i]);
  const double inv = 1.0 / edge;
  const std::int64_t reach_max = std::int64_t(std::ceil(radius * inv));

  std::vector<std::array<std::int64_t, dim>> cell(n);
  // The particles move little between builds: the last build's order, given the new keys, is
  // nearly sorted, and an insertion sort finishes it in a few passes' time; a full sort otherwise
  // (or when that takes too many moves). Either gives the one order by (key, index).
  const bool warm = sorted_.size() == n;
  if (!warm) {
    sorted_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sorted_[i].second = int(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) {
      const double c = std::floor((x[i][d] - lo[d]) * inv);
      if (!(c <= double(max_cells - 2 * reach_max))) {
        std::ostringstream msg;
        msg << "neighbour search: particle " << i << " lies " << (x[i][d] - lo[d])
            << " m from the others along axis " << d << ", beyond " << max_cells
            << " search cells (or at a non-finite position)";
        throw StateError(msg.str(), long(i));
      }
      cell[i][d] = static_cast<std::int64_t>(c) + reach_max; // the cells below stay >= 0
    }
  }
  for (auto& [key, i] : sorted_) key = key_of<dim>(cell[std::size_t(i)]);
  if (!warm || !insertion_sort(sorted_, 8 * n)) std::sort(sorted_.begin(), sorted_.end());

  // positions in sorted order, so a row of cells is read contiguously
  sorted_x_.resize(n);
  sorted_r_.resize(n);
  std::vector<std::size_t>& position = rank_;
  for (std::size_t k = 0; k < n; ++k) {
    sorted_x_[k] = x[sorted_[k].second];
    sorted_r_[k] = radii[sorted_[k].second];
    position[std::size_t(sorted_[k].second)] = k;
  }
  // the queried points alone, for the points that are not queried: they only add themselves to
  // the lists of queried points that do not reach them
  query_sorted_.clear();
  query_x_.clear();
  query_r_.clear();
  if (n_query < n)
    for (std::size_t k = 0; k < n; ++k)
      if (std::size_t(sorted_[k].second) < n_query) {
        query_sorted_.push_back(sorted_[k]);
        query_x_.push_back(sorted_x_[k]);
        query_r_.push_back(sorted_r_[k]);
      }
  // occupied cells: [cell_begin_[c], cell_begin_[c + 1]) in sorted_
  cell_begin_.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (k == 0 || sorted_[k].first != sorted_[k - 1].first) cell_begin_.push_back(k);
  const std::size_t n_cells = cell_begin_.size();
  cell_begin_.push_back(n);

  // Each particle a gathers the k with |x_a - x_k| < r_a from the cells within r_a; cells that
  // differ only in the last coordinate have consecutive keys, so those cells are rows of
  // contiguous runs of sorted_, visited in increasing key order: each list comes out sorted by
  // position in sorted_ (cell, then index), whatever the number of threads. A pair with
  // r_k <= |x_a - x_k| < r_a is found from a's side only, so k gets a as well ("scatter").
  auto less_key = [](const std::pair<std::uint64_t, int>& a, std::uint64_t k) { return a.first < k; };
  std::vector<std::vector<std::pair<int, int>>> scattered; // per thread: (list of, entry)
#pragma omp parallel
  {
#pragma omp single
    scattered.resize(std::size_t(omp_get_num_threads()));
    auto& mine = scattered[std::size_t(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 64)
    for (std::size_t c = 0; c < n_cells; ++c) {
      const std::size_t first = cell_begin_[c], last = cell_begin_[c + 1];
      const auto& home = cell[sorted_[first].second];
      double r_cell = 0;
      for (std::size_t a = first; a < last; ++a) r_cell = std::max(r_cell, sorted_r_[a]);
      const std::int64_t reach = std::int64_t(std::ceil(r_cell * inv));
      // the rows of cells within `reach` of home, in increasing key order, in `keys`
      auto rows = [&](const std::vector<std::pair<std::uint64_t, int>>& keys) {
        std::vector<std::pair<std::size_t, std::size_t>> runs;
        std::array<std::int64_t, dim> offset;
        offset.fill(-reach);
        while (true) {
          std::array<std::int64_t, dim> lo_c = home, hi_c = home;
          for (int d = 0; d + 1 < dim; ++d)
            lo_c[d] = hi_c[d] = home[d] + offset[d];
          lo_c[dim - 1] = home[dim - 1] - reach;
          hi_c[dim - 1] = home[dim - 1] + reach;
          const auto b = std::lower_bound(keys.begin(), keys.end(), key_of<dim>(lo_c), less_key);
          const auto e = std::lower_bound(b, keys.end(), key_of<dim>(hi_c) + 1, less_key);
          if (e > b)
            runs.emplace_back(std::size_t(b - keys.begin()), std::size_t(e - keys.begin()));
          int d = dim - 2;
          while (d >= 0 && offset[d] == reach)
            offset[d--] = -reach;
          if (d < 0) break;
          ++offset[d];
        }
        return runs;
      };
      std::vector<std::pair<std::size_t, std::size_t>> runs, query_runs;
      bool runs_made = false, query_runs_made = false;
      for (std::size_t a = first; a < last; ++a) {
        const std::size_t i = std::size_t(sorted_[a].second);
        const Vec<dim> xi = sorted_x_[a];
        const double ri = sorted_r_[a];
        if (i >= n_query) {
          // a point not queried: into the lists of the queried points it reaches and they do not
          if (!query_runs_made) query_runs = rows(query_sorted_), query_runs_made = true;
          for (const auto& [b, e] : query_runs)
            for (std::size_t k = b; k < e; ++k) {
              const Vec<dim> xij = xi - query_x_[k];
              const double d2 = xij.squaredNorm();
              if (!(d2 < ri * ri) || d2 < query_r_[k] * query_r_[k]) continue;
              const auto j = std::size_t(query_sorted_[k].second);
              if (G &&
                  !((G[i] * xij).squaredNorm() < reach2 || (G[j] * xij).squaredNorm() < reach2))
                continue;
              mine.emplace_back(int(j), int(i));
            }
          continue;
        }
        if (!runs_made) runs = rows(sorted_), runs_made = true;
        auto& list = lists_[i];
        list.clear();
        for (const auto& [b, e] : runs)
          for (std::size_t k = b; k < e; ++k) {
            const Vec<dim> xij = xi - sorted_x_[k];
            const double d2 = xij.squaredNorm();
            if (k == a || !(d2 < ri * ri)) continue;
            const auto j = std::size_t(sorted_[k].second);
            if (G && !((G[i] * xij).squaredNorm() < reach2 || (G[j] * xij).squaredNorm() < reach2))
              continue;
            list.push_back(int(j));
            if (j < n_query && !(d2 < sorted_r_[k] * sorted_r_[k])) mine.emplace_back(int(j), int(i));
          }
      }
    }
  }
  // merge the scattered entries into their lists, in the lists' order
  std::vector<std::pair<int, int>> extra;
  for (auto& v : scattered) extra.insert(extra.end(), v.begin(), v.end());
  if (extra.empty()) return;
  std::sort(extra.begin(), extra.end(), [&](const auto& p, const auto& q) {
    return p.first != q.first ? p.first < q.first
                              : position[std::size_t(p.second)] < position[std::size_t(q.second)];
  });
  auto by_position = [&](int p, int q) { return position[std::size_t(p)] < position[std::size_t(q)]; };
  for (std::size_t s = 0; s < extra.size();) {
    auto& list = lists_[std::size_t(extra[s].first)];
    const std::size_t old = list.size();
    for (; s < extra.size() && &lists_[std::size_t(extra[s].first)] == &list; ++s)
      list.push_back(extra[s].second);
    std::inplace_merge(list.begin(), list.begin() + long(old), list.end(), by_position);
  }
}

template <int dim>
std::size_t NeighbourSearch<dim>::pair_count() const {
  std::size_t n = 0;
  for (const auto& l : lists_) n += l.size();
  return n;
}

template <int dim>
std::vector<std::vector<int>> brute_force_neighbours(const std::vector<Vec<dim>>& x,
                                                     std::size_t n_query,
                                                     const std::vector<double>& radius) {
  std::vector<std::vector<int>> out(n_query);
  for (std::size_t i = 0; i < n_query; ++i)
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double r = std::max(radius[i], radius[j]);
      if (j != i && (x[i] - x[j]).squaredNorm() < r * r) out[i].push_back(int(j));
    }
  return out;
}

template class NeighbourSearch<1>;
template class NeighbourSearch<2>;
template class NeighbourSearch<3>;
template std::vector<std::vector<int>> brute_force_neighbours<1>(
    const std::vector<Vec<1>>&, std::size_t, const std::vector<double>&);
template std::vector<std::vector<int>> brute_force_neighbours<2>(
    const std::vector<Vec<2>>&, std::size_t, const std::vector<double>&);
template std::vector<std::vector<int>> brute_force_neighbours<3>(
    const std::vector<Vec<3>>&, std::size_t, const std::vector<double>&);

} // namespace sph
