#pragma once
// Sorted cell grid (neighbour search, step 1). The particles' bounding box is cut into cells whose
// edges are at least the largest interaction cut-off, so that every pair within the cut-off lies
// in the same or in adjacent cells. A stable counting sort orders the particles by cell (ties keep
// their current order): the order is a pure function of the positions, never of threads or
// atomics, and neighbours end up near each other in memory.
//
// Cells are numbered with the axis of fewest cells fastest and that of most cells slowest (x, y, z
// on ties): c = (i_slow * n_mid + i_mid) * n_fast + i_fast. Cells adjacent along the slow axis are
// then as close in memory as they can be; in a flat bed (a few cells high) vertical neighbours
// are next to each other, and the force loop's accesses stay within a small window.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <dempack/core/vec3.hpp>

namespace dempack {

class CellGrid {
 public:
  /// Bins `x` into cells of edge >= `min_cell` (m, > 0) over the bounding box of the points. At
  /// most about `max_cells` cells are made (the edge grows when needed), so a few particles far
  /// apart cost no memory. Throws std::runtime_error if a position is not finite (a diverged run).
  void build(const std::vector<Vec3>& x, double min_cell, std::size_t max_cells) {
    if (!(min_cell > 0) || !std::isfinite(min_cell))
      throw std::invalid_argument("CellGrid: cell size must be finite and > 0, got " + std::to_string(min_cell));
    const std::size_t n = x.size();
    Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
    if (n > 0) lo = hi = x[0];
    for (std::size_t k = 0; k < n; ++k) {
      if (!x[k].allFinite())
        throw std::runtime_error("neighbour grid: particle at index " + std::to_string(k) +
                                 " has a non-finite position (the run diverged; try a smaller dt)");
      lo = lo.cwiseMin(x[k]);
      hi = hi.cwiseMax(x[k]);
    }
    origin_ = lo;
    const Vec3 extent = hi - lo;
    double edge = min_cell;
    max_cells = std::max<std::size_t>(max_cells, 1);
    for (;;) {
      double total = 1;
      for (int a = 0; a < 3; ++a) {
        // floor(extent / edge) cells of edge extent / n >= edge each; at least one cell.
        const double cells = std::floor(extent[a] / edge);
        dims_[a] = cells >= 1 ? static_cast<std::int64_t>(std::min(cells, 1e6)) : 1;
        total *= static_cast<double>(dims_[a]);
      }
      if (total <= static_cast<double>(max_cells)) break;
      edge *= std::max(1.01, std::cbrt(total / static_cast<double>(max_cells)));
    }
    for (int a = 0; a < 3; ++a) {
      const double e = extent[a] > 0 ? extent[a] / static_cast<double>(dims_[a]) : edge;
      inv_edge_[a] = 1.0 / std::max(e, edge);
    }
    axis_ = {0, 1, 2};
    std::stable_sort(axis_.begin(), axis_.end(), [&](int a, int b) { return dims_[static_cast<std::size_t>(a)] < dims_[static_cast<std::size_t>(b)]; });
    const std::size_t cells = cell_count();

    // Stable counting sort by cell.
    cell_of_.resize(n);
    cell_begin_.assign(cells + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      cell_of_[k] = cell_index(x[k]);
      ++cell_begin_[cell_of_[k] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_begin_[c + 1] += cell_begin_[c];
    order_.resize(n);
    std::vector<std::uint32_t> fill(cell_begin_.begin(), cell_begin_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order_[fill[cell_of_[k]]++] = static_cast<std::uint32_t>(k);
    // After the permutation, particle k sits in cell sorted_cell(k).
    std::vector<std::uint32_t> sorted(n);
    for (std::size_t k = 0; k < n; ++k) sorted[k] = cell_of_[order_[k]];
    cell_of_.swap(sorted);
  }

  /// order()[k] = the current index of the particle that goes to place k.
  const std::vector<std::uint32_t>& order() const noexcept { return order_; }
  /// After the particles are permuted by order(): the particles of cell c are
  /// [cell_begin(c), cell_begin(c + 1)).
  std::uint32_t cell_begin(std::size_t c) const noexcept { return cell_begin_[c]; }
  /// Cell of the particle at (sorted) place k.
  std::uint32_t cell_of(std::size_t k) const noexcept { return cell_of_[k]; }
  std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  }
  const std::array<std::int64_t, 3>& dims() const noexcept { return dims_; }

  /// Cell coordinates (x, y, z) of cell c.
  std::array<std::int64_t, 3> coords(std::size_t c) const noexcept {
    const auto ci = static_cast<std::int64_t>(c);
    const auto f = static_cast<std::size_t>(axis_[0]), m = static_cast<std::size_t>(axis_[1]),
               s = static_cast<std::size_t>(axis_[2]);
    std::array<std::int64_t, 3> out{};
    out[f] = ci % dims_[f];
    out[m] = (ci / dims_[f]) % dims_[m];
    out[s] = ci / (dims_[f] * dims_[m]);
    return out;
  }
  /// Index of the cell at coordinates (x, y, z).
  std::size_t index(std::int64_t ix, std::int64_t iy, std::int64_t iz) const noexcept {
    const std::int64_t c[3] = {ix, iy, iz};
    const auto f = static_cast<std::size_t>(axis_[0]), m = static_cast<std::size_t>(axis_[1]),
               s = static_cast<std::size_t>(axis_[2]);
    return static_cast<std::size_t>((c[s] * dims_[m] + c[m]) * dims_[f] + c[f]);
  }
  /// The axes from fastest to slowest varying in the cell index.
  const std::array<int, 3>& axis_order() const noexcept { return axis_; }

 private:
  std::uint32_t cell_index(const Vec3& p) const noexcept {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - origin_[a]) * inv_edge_[a]);
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::max(f, 0.0)), 0, dims_[a] - 1);
    }
    return static_cast<std::uint32_t>(index(c[0], c[1], c[2]));
  }

  Vec3 origin_ = Vec3::Zero();
  Vec3 inv_edge_ = Vec3::Ones();
  std::array<std::int64_t, 3> dims_{1, 1, 1};
  std::array<int, 3> axis_{0, 1, 2};
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> cell_begin_;
  std::vector<std::uint32_t> order_;
};

}  // namespace dempack
