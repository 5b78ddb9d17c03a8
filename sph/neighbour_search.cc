/**
 * @file sph/neighbour_search.cc
 * @brief Cell-list neighbour search (see neighbour_search.h).
 */
#include "sph/neighbour_search.h"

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
} // namespace

template <int dim>
void NeighbourSearch<dim>::build(const std::vector<Vec<dim>>& x, std::size_t n_query,
                                 const std::vector<double>& radii) {
  const std::size_t n = x.size();
  lists_.resize(n_query);
  if (n == 0) return;
  double radius = 0;
  for (double r : radii) radius = std::max(radius, r);
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("neighbour search: non-positive or non-finite search radius");

  Vec<dim> lo = x[0];
  for (std::size_t i = 1; i < n; ++i) lo = lo.cwiseMin(x[i]);
  const double inv = 1.0 / radius;

  std::vector<std::array<std::int64_t, dim>> cell(n);
  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) {
      const double c = std::floor((x[i][d] - lo[d]) * inv);
      if (!(c <= double(max_cells))) {
        std::ostringstream msg;
        msg << "neighbour search: particle " << i << " lies " << (x[i][d] - lo[d])
            << " m from the others along axis " << d << ", beyond " << max_cells
            << " search cells (or at a non-finite position)";
        throw std::runtime_error(msg.str());
      }
      cell[i][d] = static_cast<std::int64_t>(c) + 1; // +1: the cell below stays >= 0
    }
    sorted_[i] = {key_of<dim>(cell[i]), static_cast<int>(i)};
  }
  std::sort(sorted_.begin(), sorted_.end());

  // positions in sorted order, so a row of cells is read contiguously
  sorted_x_.resize(n);
  sorted_r_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sorted_x_[k] = x[sorted_[k].second];
    sorted_r_[k] = radii[sorted_[k].second];
  }
  // occupied cells: [cell_begin_[c], cell_begin_[c + 1]) in sorted_
  cell_begin_.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (k == 0 || sorted_[k].first != sorted_[k - 1].first) cell_begin_.push_back(k);
  const std::size_t n_cells = cell_begin_.size();
  cell_begin_.push_back(n);

  // Cells that differ only in the last coordinate by -1, 0, +1 have consecutive keys, so the
  // 3^dim neighbour cells are 3^(dim-1) contiguous runs of sorted_.
  constexpr int n_rows = dim == 1 ? 1 : (dim == 2 ? 3 : 9);
  auto less_key = [](const std::pair<std::uint64_t, int>& a, std::uint64_t k) { return a.first < k; };
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t c = 0; c < n_cells; ++c) {
    const std::size_t first = cell_begin_[c], last = cell_begin_[c + 1];
    const auto& home = cell[sorted_[first].second];
    std::array<std::size_t, n_rows> run_begin, run_end;
    for (int r = 0; r < n_rows; ++r) {
      std::array<std::int64_t, dim> lo = home, hi = home;
      int rest = r;
      for (int d = dim - 2; d >= 0; --d) {
        lo[d] = hi[d] = home[d] + (rest % 3) - 1;
        rest /= 3;
      }
      lo[dim - 1] = home[dim - 1] - 1;
      hi[dim - 1] = home[dim - 1] + 1;
      run_begin[r] = std::lower_bound(sorted_.begin(), sorted_.end(), key_of<dim>(lo), less_key) -
                     sorted_.begin();
      run_end[r] = std::lower_bound(sorted_.begin() + run_begin[r], sorted_.end(),
                                    key_of<dim>(hi) + 1, less_key) -
                   sorted_.begin();
    }
    for (std::size_t a = first; a < last; ++a) {
      const std::size_t i = std::size_t(sorted_[a].second);
      if (i >= n_query) continue;
      auto& list = lists_[i];
      list.clear();
      const Vec<dim> xi = sorted_x_[a];
      const double ri = sorted_r_[a];
      for (int r = 0; r < n_rows; ++r)
        for (std::size_t k = run_begin[r]; k < run_end[r]; ++k) {
          const double rk = std::max(ri, sorted_r_[k]);
          if (k != a && (xi - sorted_x_[k]).squaredNorm() < rk * rk) list.push_back(sorted_[k].second);
        }
    }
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
