#pragma once
// Contact-free random placement of spheres in a box (random sequential addition): the one sphere
// placement of dempack. insert_particles (setup/insertion.hpp) places a scenario's radii with it,
// `dempack bench` its dilute bed (examples/dempack/bench_beds.hpp), the tests their small beds
// (tests/solver/beds.hpp).
//
// Gaps, with f = PlacementSpec::gap_fraction >= 0: two spheres keep a centre distance
//   |x_i - x_j| >= r_i + r_j + g_ij,   g_ij = f 2 min(r_i, r_j)   (a fraction of the smaller diameter),
// and a sphere keeps a gap f 2 r_i from each wall (its centre at least r_i (1 + 2 f) from it).
//
// Placement: in the order PlacementSpec::order says (largest radius first, ties in the given order,
// or as given), each sphere goes to a uniformly random point of the region its centre may
// occupy, redrawn while it would come within the gap of a placed sphere. A uniform cell grid of
// cells at least 2 r_max (1 + f) wide, the largest conflict distance for any f (g_ij <= 2 f r_max),
// makes each test look at the 27 cells around the point, so the expected cost is O(N) below the
// jamming density of random sequential addition (~0.38 for equal spheres). A sphere that finds no
// place in PlacementSpec::max_attempts tries ends the placement: the result says which one
// (Placement::complete() is false) and the caller words the error.
//
// Draws: three uniform numbers (x, y, z) per try from the generator given, nothing else, so that
// the same generator state gives the same bits on every platform (setup/random.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/core/vec3.hpp>
#include <dempack/setup/random.hpp>
#include <dempack/walls/box.hpp>

namespace dempack {

enum class PlacementOrder {
  largest_first,   ///< decreasing radius, ties in the given order (a dense polydisperse start fills best)
  as_given,        ///< the order of the radii
};

struct PlacementSpec {
  double gap_fraction = 0.01;             ///< f: pair gap / smaller diameter, wall gap / diameter
  std::uint64_t max_attempts = 200000;    ///< random tries per sphere before giving up
  PlacementOrder order = PlacementOrder::largest_first;
};

struct Placement {
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

  std::vector<Vec3> position;       ///< centre of sphere k (radii[k]), m; empty unless complete()
  std::uint64_t attempts = 0;       ///< random tries in all (>= the spheres placed)
  std::size_t placed = 0;           ///< spheres placed
  double placed_volume = 0;         ///< their solid volume, m^3
  std::size_t failed = none;        ///< index (into radii) of the sphere that found no place, or none
  std::size_t failed_rank = none;   ///< its rank in the placement order (0: first placed), or none

  bool complete() const noexcept { return failed == none; }
};

namespace detail {

/// Uniform grid of placed spheres over [0, extent]: head-of-list per cell, next-in-cell per sphere.
class PlacementGrid {
 public:
  PlacementGrid(const Vec3& extent, double min_cell) {
    for (int a = 0; a < 3; ++a) {
      n_[a] = std::max(1L, static_cast<long>(std::floor(extent[a] / min_cell)));
      inv_cell_[a] = static_cast<double>(n_[a]) / extent[a];
    }
    head_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), -1);
  }

  std::array<long, 3> cell_of(const Vec3& x) const {
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<long>(x[a] * inv_cell_[a]), 0L, n_[a] - 1);
    return c;
  }

  void insert(long sphere, const Vec3& x) {
    const auto c = cell_of(x);
    const std::size_t k = flat(c[0], c[1], c[2]);
    if (next_.size() <= static_cast<std::size_t>(sphere)) next_.resize(static_cast<std::size_t>(sphere) + 1, -1);
    next_[static_cast<std::size_t>(sphere)] = head_[k];
    head_[k] = sphere;
  }

  /// True when `pred(j)` holds for some placed sphere j in the 27 cells around x.
  template <class Pred>
  bool any_near(const Vec3& x, Pred&& pred) const {
    const auto c = cell_of(x);
    for (long i = std::max(0L, c[0] - 1); i <= std::min(n_[0] - 1, c[0] + 1); ++i)
      for (long j = std::max(0L, c[1] - 1); j <= std::min(n_[1] - 1, c[1] + 1); ++j)
        for (long k = std::max(0L, c[2] - 1); k <= std::min(n_[2] - 1, c[2] + 1); ++k)
          for (long p = head_[flat(i, j, k)]; p >= 0; p = next_[static_cast<std::size_t>(p)])
            if (pred(static_cast<std::size_t>(p))) return true;
    return false;
  }

 private:
  std::size_t flat(long i, long j, long k) const { return static_cast<std::size_t>((k * n_[1] + j) * n_[0] + i); }
  std::array<long, 3> n_{};
  Vec3 inv_cell_ = Vec3::Zero();
  std::vector<long> head_;
  std::vector<long> next_;
};

}  // namespace detail

/// Places spheres of radii `radii` (m) in `box` without contact, drawing from `rng`; see the file
/// comment. Throws InputError (fields "placement.*", "radius") for a bad spec, a radius that is not
/// > 0, or a sphere that cannot fit the box with its wall gaps; a sphere that finds no place is
/// reported in the result, not thrown.
[[nodiscard]] inline Placement place_spheres(std::span<const double> radii, const Box& box, Rng& rng,
                                             const PlacementSpec& spec = {}) {
  const double f = spec.gap_fraction;
  require(f >= 0 && std::isfinite(f), "placement.gap_fraction", f, "must be >= 0");
  require(spec.max_attempts >= 1, "placement.max_attempts", static_cast<double>(spec.max_attempts), "must be >= 1");
  box.validate();
  Placement out;
  out.position.assign(radii.size(), Vec3::Zero());
  if (radii.empty()) return out;
  for (double r : radii) require(r > 0 && std::isfinite(r), "radius", r, "must be > 0");
  const double r_max = *std::max_element(radii.begin(), radii.end());
  const Vec3 extent = box.extent();
  for (int a = 0; a < 3; ++a)
    require(extent[a] >= 2.0 * r_max * (1.0 + 2.0 * f), "radius", r_max,
            "does not fit the box with its wall gaps along " + std::string(1, "xyz"[a]) + " (needs an extent >= 2 r (1 + 2 f) = " +
                format_value(2.0 * r_max * (1.0 + 2.0 * f)) + " m, has " + format_value(extent[a]) + " m)");

  std::vector<std::size_t> order(radii.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (spec.order == PlacementOrder::largest_first)
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return radii[a] > radii[b]; });

  // Positions relative to box.lo while placing (the grid spans [0, extent]).
  detail::PlacementGrid grid(extent, 2.0 * r_max * (1.0 + f));
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const std::size_t i = order[rank];
    const double ri = radii[i];
    const double margin = ri * (1.0 + 2.0 * f);   // centre-to-wall distance
    bool placed = false;
    for (std::uint64_t attempt = 0; attempt < spec.max_attempts && !placed; ++attempt) {
      ++out.attempts;
      Vec3 x;
      for (int a = 0; a < 3; ++a) x[a] = rng.uniform(margin, extent[a] - margin);
      const bool conflict = grid.any_near(x, [&](std::size_t j) {
        const double rj = radii[j];
        const double reach = ri + rj + 2.0 * f * std::min(ri, rj);
        return (x - out.position[j]).squaredNorm() < reach * reach;
      });
      if (conflict) continue;
      out.position[i] = x;
      grid.insert(static_cast<long>(i), x);
      out.placed_volume += 4.0 / 3.0 * pi * ri * ri * ri;
      ++out.placed;
      placed = true;
    }
    if (!placed) {
      out.failed = i;
      out.failed_rank = rank;
      break;
    }
  }
  if (!out.complete()) {
    out.position.clear();
    return out;
  }
  for (Vec3& x : out.position) x = box.lo + x;
  return out;
}

}  // namespace dempack
