#pragma once
// When to rebuild the Verlet list (neighbour search, step 3): the list holds every pair within
// its interaction reach + skin, so it stays complete while no particle has moved more than half
// the skin since the build (two particles then closed their gap by at most one skin). The
// decision is taken from displacements alone, never on a fixed interval.
#include <algorithm>
#include <cstddef>
#include <vector>

#include <dempack/core/vec3.hpp>

namespace dempack {

/// max(m, d) that keeps a NaN, from either side: std::max(m, NaN) is m, which would let a particle
/// with a NaN position go unnoticed (it then drops out of every pair, r^2 < reach^2 being false).
inline double max_keeping_nan(double m, double d) noexcept { return (d > m || d != d) ? d : m; }

class RebuildTrigger {
 public:
  /// Records the positions of a fresh build and the skin it was built with (m).
  void reset(const std::vector<Vec3>& x, double skin) {
    reference_ = x;
    // A hair under skin/2, so that rounding in the distance tests can never let a pair through.
    const double half = 0.5 * skin * (1.0 - 1e-9);
    threshold_squared_ = half * half;
  }

  /// Largest squared displacement (m^2) since the build among particles [begin, end).
  double max_displacement_squared(const std::vector<Vec3>& x, std::size_t begin, std::size_t end) const noexcept {
    double m = 0;
    for (std::size_t k = begin; k < end; ++k) m = max_keeping_nan(m, (x[k] - reference_[k]).squaredNorm());
    return m;
  }

  /// True when a particle moved more than half the skin (given the largest squared displacement);
  /// also for a NaN displacement, so that a diverged run stops at the next rebuild.
  bool exceeded(double max_displacement_squared) const noexcept {
    return !(max_displacement_squared <= threshold_squared_);
  }
  /// (skin/2)^2 minus a rounding margin, m^2.
  double threshold_squared() const noexcept { return threshold_squared_; }

  /// Positions at the last build, in the particles' current order (m).
  const std::vector<Vec3>& reference() const noexcept { return reference_; }
  std::vector<Vec3>& reference() noexcept { return reference_; }

 private:
  std::vector<Vec3> reference_;
  double threshold_squared_ = 0;
};

}  // namespace dempack
