#pragma once
// Half Verlet list (neighbour search, step 2): every pair closer than its cut-off, once, found
// from the sorted cell grid with a half stencil (the cell itself and those of its 26 neighbours
// whose index is higher: on average 13).
// The cut-off is per pair (R_i + R_j + the model's range + skin, polydisperse radii), so a pair of
// small spheres is not listed at the distance a pair of large ones needs.
//
// Pairs are oriented by a key, the rank of the particle id (key[i] < key[j]): the same pair gets
// the same orientation, so the same history sign, whatever order the cell sort gives. The pairs are
// stored in the order they are found (cell by cell), which keeps the force loop's memory access
// local; history/carry_over.hpp gives the order by key.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <dempack/core/vec3.hpp>
#include <dempack/neighbor/cell_grid.hpp>

namespace dempack {

class VerletList {
 public:
  /// Lists every pair (a, b) of the particles binned by `grid` (positions `x`, already permuted to
  /// the grid's order) with |x_a - x_b|^2 < cutoff(a, b)^2. cutoff(a, b) (m) must not exceed
  /// `max_cutoff`, nor the cell edge the grid was built with. `key` orients each pair.
  ///
  /// Row a lists a's partners b > a: those later in a's cell and those in the neighbour cells of
  /// higher index. So every pair of particle q is found by a row a <= q (the force loop relies on
  /// this to finish q's forces as soon as the rows up to q are done).
  template <class Cutoff>
  void build(const CellGrid& grid, const std::vector<Vec3>& x, const std::vector<std::uint32_t>& key,
             double max_cutoff, Cutoff&& cutoff) {
    max_cutoff_squared_ = max_cutoff * max_cutoff;
    i_.clear();
    j_.clear();
    row_begin_.assign(x.size() + 1, 0);
    const auto& d = grid.dims();
    const std::size_t cells = grid.cell_count();
    std::array<std::size_t, 26> neighbour{};
    for (std::size_t c = 0; c < cells; ++c) {
      const std::uint32_t begin = grid.cell_begin(c), end = grid.cell_begin(c + 1);
      if (begin == end) continue;
      const auto cc = grid.coords(c);
      std::size_t count = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::int64_t ix = cc[0] + dx, iy = cc[1] + dy, iz = cc[2] + dz;
            if (ix < 0 || iy < 0 || iz < 0 || ix >= d[0] || iy >= d[1] || iz >= d[2]) continue;
            const std::size_t nc = grid.index(ix, iy, iz);
            if (nc > c) neighbour[count++] = nc;   // each pair of cells once, from the lower
          }
      std::sort(neighbour.begin(), neighbour.begin() + static_cast<std::ptrdiff_t>(count));
      for (std::uint32_t a = begin; a < end; ++a) {
        row_begin_[a] = static_cast<std::uint32_t>(i_.size());
        for (std::uint32_t b = a + 1; b < end; ++b) consider(x, key, cutoff, a, b);
        for (std::size_t q = 0; q < count; ++q) {
          const std::uint32_t nb = grid.cell_begin(neighbour[q]), ne = grid.cell_begin(neighbour[q] + 1);
          for (std::uint32_t b = nb; b < ne; ++b) consider(x, key, cutoff, a, b);
        }
      }
    }
    close_rows(x.size());
  }

  std::size_t size() const noexcept { return i_.size(); }
  /// Pair k is (i()[k], j()[k]), particle indices with key[i] < key[j].
  const std::vector<std::uint32_t>& i() const noexcept { return i_; }
  const std::vector<std::uint32_t>& j() const noexcept { return j_; }
  /// Pairs of row a (found from particle a, the pair's lower index): [row_begin(a), row_begin(a + 1)).
  std::uint32_t row_begin(std::size_t a) const noexcept { return row_begin_[a]; }
  std::size_t rows() const noexcept { return row_begin_.empty() ? 0 : row_begin_.size() - 1; }

  /// Replaces the pairs (a saved state read back) for `particles` particles: they must be in row
  /// order (by the lower index of each pair), as build() makes them.
  void assign(std::vector<std::uint32_t> i, std::vector<std::uint32_t> j, std::size_t particles) {
    if (i.size() != j.size()) throw std::invalid_argument("VerletList::assign: i and j differ in length");
    row_begin_.assign(particles + 1, 0);
    std::uint32_t last = 0;
    for (std::size_t k = 0; k < i.size(); ++k) {
      const std::uint32_t a = std::min(i[k], j[k]);
      if (a < last || std::max(i[k], j[k]) >= particles || i[k] == j[k])
        throw std::invalid_argument("VerletList::assign: pairs not in row order");
      for (std::uint32_t r = last + 1; r <= a; ++r) row_begin_[r] = static_cast<std::uint32_t>(k);
      last = a;
    }
    i_ = std::move(i);
    j_ = std::move(j);
    for (std::size_t r = (i_.empty() ? 0 : last + 1); r <= particles; ++r) row_begin_[r] = static_cast<std::uint32_t>(i_.size());
  }

 private:
  template <class Cutoff>
  void consider(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& key, Cutoff& cutoff,
                std::uint32_t a, std::uint32_t b) {
    const double r2 = (x[a] - x[b]).squaredNorm();
    if (!(r2 < max_cutoff_squared_)) return;   // most candidates: no per-pair cut-off needed
    const double c = cutoff(a, b);
    if (!(r2 < c * c)) return;
    if (key[a] < key[b]) {
      i_.push_back(a);
      j_.push_back(b);
    } else {
      i_.push_back(b);
      j_.push_back(a);
    }
  }

  /// Empty particles (no cell visited them) get empty rows: rows are made monotone.
  void close_rows(std::size_t particles) {
    row_begin_[particles] = static_cast<std::uint32_t>(i_.size());
    for (std::size_t a = particles; a-- > 0;)
      if (row_begin_[a] > row_begin_[a + 1]) row_begin_[a] = row_begin_[a + 1];
  }

  std::vector<std::uint32_t> i_;
  std::vector<std::uint32_t> j_;
  std::vector<std::uint32_t> row_begin_;
  double max_cutoff_squared_ = 0;
};

}  // namespace dempack
