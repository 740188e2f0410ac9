#pragma once
// Contact-free random insertion (random sequential addition) of a given set of radii into the
// paper's box: base x by y, height chosen so that the initial porosity is exact,
//   H = V_solid / ((1 - porosity) x y),  V_solid = sum 4/3 pi r^3,
// hence porosity = 1 - V_solid / (x y H) by construction (to rounding).
//
// Gaps and placement: place_spheres (setup/placement.hpp) with gap fraction f =
// `min_gap_fraction` (default 1 %): two particles keep a centre distance >= r_i + r_j + g_ij with
// g_ij = f 2 min(r_i, r_j), a particle keeps a gap f 2 r_i from each wall, so nothing touches at
// t = 0 (no contact starts with an overlap, and the vdW force, which acts across gaps, starts
// small). Largest radius first (ties in draw order), each at a uniformly random point of the region
// its centre may occupy, redrawn while it would come within the gap of a placed particle; expected
// cost O(N) below the jamming density of random sequential addition (~0.38 for equal spheres; the
// paper's start is 0.25). A particle that finds no place in `max_attempts` tries stops the
// insertion with an InputError naming its radius and the solid fraction reached.
//
// Output ids: particle k of the result (id k) has radius radii[k], in the order the radii were
// drawn, not the order they were placed. All start at rest with material index 0.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/core/material.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/core/vec3.hpp>
#include <dempack/setup/placement.hpp>
#include <dempack/setup/random.hpp>
#include <dempack/walls/box.hpp>

namespace dempack {

/// The Rng stream that places particles.
inline constexpr std::uint64_t insertion_stream = 2;
/// The most random tries per particle a scenario may ask for (about 5 s of tries for one sphere).
inline constexpr std::uint64_t max_placement_attempts = 100000000;

struct BoxSpec {
  double x = 6e-3;                       ///< box length along x, m
  double y = 6e-3;                       ///< box length along y, m
  double initial_porosity = 0.75;        ///< void fraction of the box at t = 0
  double min_gap_fraction = 0.01;        ///< gap / smaller diameter (pairs), gap / diameter (walls)
  std::uint64_t max_attempts = 200000;   ///< random tries per particle before giving up

  void validate(const std::string& prefix = "box") const {
    require(x > 0 && std::isfinite(x), prefix + ".x", x, "must be > 0");
    require(y > 0 && std::isfinite(y), prefix + ".y", y, "must be > 0");
    require(initial_porosity > 0 && initial_porosity < 1, prefix + ".initial_porosity", initial_porosity,
            "must be in (0, 1)");
    require(min_gap_fraction >= 0 && min_gap_fraction <= 1, prefix + ".min_gap_fraction", min_gap_fraction,
            "must be in [0, 1]");
    // Bounded so that a placement that cannot succeed is refused in seconds, not after hours.
    require(max_attempts >= 1 && max_attempts <= max_placement_attempts, prefix + ".max_attempts",
            static_cast<double>(max_attempts), "must be in [1, 1e8]");
  }

  /// Throws InputError unless a sphere of radius r_max with its wall gaps fits across x and y.
  void require_fits(double r_max, const std::string& prefix = "box") const {
    const double need = 2.0 * r_max * (1.0 + 2.0 * min_gap_fraction);
    require(x >= need, prefix + ".x", x,
            "too small for the largest particle (needs >= 2 r_max (1 + 2 min_gap_fraction) = " + format_value(need) +
                " m)");
    require(y >= need, prefix + ".y", y,
            "too small for the largest particle (needs >= 2 r_max (1 + 2 min_gap_fraction) = " + format_value(need) +
                " m)");
  }
};

/// Solid volume of the spheres, m^3 (summed in the given order).
inline double solid_volume(std::span<const double> radii) {
  double v = 0;
  for (double r : radii) v += 4.0 / 3.0 * pi * r * r * r;
  return v;
}

/// Box height giving `spec.initial_porosity` for these radii, m.
inline double box_height(std::span<const double> radii, const BoxSpec& spec) {
  return solid_volume(radii) / ((1.0 - spec.initial_porosity) * spec.x * spec.y);
}

struct Insertion {
  ParticleSystem particles;    ///< id k has radius radii[k]
  Box box;                     ///< [0, x] x [0, y] x [0, H]
  double solid_volume = 0;     ///< m^3
  double porosity = 0;         ///< 1 - solid_volume / box volume
  std::uint64_t attempts = 0;  ///< random tries in all (>= particle count)
};

/// Places every radius (m) of `radii` in the box of `spec` without contact; see the file comment.
/// Throws InputError before placing anything when the box cannot hold the largest particle, and
/// when a particle finds no place (naming its radius and the solid fraction reached).
inline Insertion insert_particles(std::span<const double> radii, const BoxSpec& spec, const Material& material,
                                  std::uint64_t seed) {
  spec.validate();
  require(!radii.empty(), "particles.count", 0, "must be >= 1");
  for (double r : radii) require(r > 0 && std::isfinite(r), "radius", r, "must be > 0");
  const double r_max = *std::max_element(radii.begin(), radii.end());
  spec.require_fits(r_max);

  const double f = spec.min_gap_fraction;
  Insertion out;
  out.solid_volume = solid_volume(radii);
  const double height = box_height(radii, spec);
  out.box.lo = Vec3::Zero();
  out.box.hi = Vec3(spec.x, spec.y, height);
  out.porosity = 1.0 - out.solid_volume / (spec.x * spec.y * height);
  const double need = 2.0 * r_max * (1.0 + 2.0 * f);
  if (height < need)
    throw InputError("box.initial_porosity", format_value(spec.initial_porosity),
                     "gives a box height H = V_solid / ((1 - porosity) x y) = " + format_value(height) +
                         " m, less than the largest particle with its wall gaps (" + format_value(need) +
                         " m); use more particles, a smaller box.x / box.y or a higher porosity");
  // A porosity very close to 1 gives a box of absurd height, whose placement grid (cells about a
  // particle across) would not fit in memory: refused before it is allocated.
  const auto across = [&](double extent) { return std::max(1.0, std::floor(extent / need)); };
  const double cells = across(spec.x) * across(spec.y) * across(height);
  const double most_cells = std::max(1e7, 64.0 * static_cast<double>(radii.size()));
  if (!(cells <= most_cells))
    throw InputError("box.initial_porosity", format_value(spec.initial_porosity),
                     "gives a box height H = " + format_value(height) + " m, " + format_value(height / (2 * r_max)) +
                         " particle diameters for " + std::to_string(radii.size()) +
                         " particles: a start that dilute is not a packing; lower box.initial_porosity");

  PlacementSpec placement;
  placement.gap_fraction = f;
  placement.max_attempts = spec.max_attempts;
  placement.order = PlacementOrder::largest_first;   // the stable sort keeps draw order among equal radii
  Rng rng(seed, insertion_stream);
  const Placement placed = place_spheres(radii, out.box, rng, placement);
  out.attempts = placed.attempts;
  if (!placed.complete())
    throw InputError("radius", format_value(radii[placed.failed]),
                     "particle " + std::to_string(placed.failed_rank + 1) + " of " + std::to_string(radii.size()) +
                         " (largest first) found no contact-free place in " + std::to_string(spec.max_attempts) +
                         " random tries; solid fraction reached " +
                         format_value(placed.placed_volume / out.box.volume()) + " of the target " +
                         format_value(1.0 - spec.initial_porosity) +
                         " (raise box.initial_porosity, lower box.min_gap_fraction or raise box.max_attempts)");

  for (std::size_t k = 0; k < radii.size(); ++k) out.particles.add(placed.position[k], radii[k], material);
  return out;
}

}  // namespace dempack
