#pragma once
// Small particle beds for the neighbour and solver tests: seeded, portable (dempack's Rng, no std::
// distributions), contact-free by construction (the library's placement, setup/placement.hpp).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <dempack/core/material.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/setup/placement.hpp>
#include <dempack/setup/random.hpp>
#include <dempack/walls/box.hpp>

namespace dempack::test {

/// SplitMix64: a tiny portable generator (for tests that draw their own numbers).
struct TestRng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

struct BedSpec {
  int count = 300;
  double r_min = 30e-6;        ///< m
  double r_max = 90e-6;        ///< m (ratio 3, as the paper's Gaussian spans)
  double speed = 0.0;          ///< each velocity component uniform in [-speed, speed], m/s
  double spin = 0.0;           ///< each angular velocity component uniform in [-spin, spin], rad/s
  double gap = 0.01;           ///< minimum surface gap, fraction of the smaller diameter (walls: of the diameter)
  std::uint64_t seed = 1;
};

/// The library's placement (place_spheres, setup/placement.hpp, largest first as insertion does)
/// of `count` radii uniform in [r_min, r_max] in `box`; ids 0..N-1 in draw order; then velocities
/// and spins. Radii, positions and velocities come from three streams of Rng(seed). The box must be
/// roomy (solid fraction below about 0.3).
inline ParticleSystem random_bed(const BedSpec& s, const Box& box, const Material& m) {
  Rng radius_rng(s.seed, 1), place_rng(s.seed, 2), motion_rng(s.seed, 3);
  std::vector<double> radii(static_cast<std::size_t>(s.count));
  for (double& r : radii) r = radius_rng.uniform(s.r_min, s.r_max);
  PlacementSpec spec;
  spec.gap_fraction = s.gap;
  spec.max_attempts = 100000;
  spec.order = PlacementOrder::largest_first;
  const Placement placed = place_spheres(radii, box, place_rng, spec);
  if (!placed.complete()) throw std::runtime_error("random_bed: the box is too small for the spheres");
  ParticleSystem p;
  for (std::size_t k = 0; k < radii.size(); ++k) {
    Vec3 v, w;
    for (int a = 0; a < 3; ++a) v[a] = motion_rng.uniform(-s.speed, s.speed);
    for (int a = 0; a < 3; ++a) w[a] = motion_rng.uniform(-s.spin, s.spin);
    p.add(placed.position[k], radii[k], m, 0, v, w);
  }
  return p;
}

/// A soft iron-like material: collisions last long enough for dt ~ 1e-7 s, so that short tests
/// see many contacts form.
inline Material soft_material() {
  Material m;
  m.young_modulus = 1e7;
  m.restitution = 0.5;
  return m;
}

/// Runs `steps` steps in chunks of `chunk` and returns the touching pairs summed over the chunk
/// ends: a measure of how many contacts a test saw (they may also break before the end).
template <class Sim>
std::uint64_t run_counting_contacts(Sim& sim, std::uint64_t steps, std::uint64_t chunk = 50) {
  std::uint64_t seen = 0;
  for (std::uint64_t done = 0; done < steps;) {
    const std::uint64_t n = std::min(chunk, steps - done);
    sim.run(n);
    done += n;
    seen += sim.diagnostics().contacts.pairs;
  }
  return seen;
}

/// Index of each id in `p` (ids 0..N-1).
inline std::vector<std::size_t> index_by_id(const ParticleSystem& p) {
  std::vector<std::size_t> idx(p.size());
  for (std::size_t q = 0; q < p.size(); ++q) idx[p.id[q]] = q;
  return idx;
}

/// True when every position, velocity and angular velocity of a and b (matched by id) has the
/// same bits.
inline bool bitwise_equal_states(const ParticleSystem& a, const ParticleSystem& b) {
  if (a.size() != b.size()) return false;
  const auto ib = index_by_id(b);
  for (std::size_t q = 0; q < a.size(); ++q) {
    const std::size_t k = ib[a.id[q]];
    for (int c = 0; c < 3; ++c) {
      if (std::memcmp(&a.position[q][c], &b.position[k][c], sizeof(double)) != 0) return false;
      if (std::memcmp(&a.velocity[q][c], &b.velocity[k][c], sizeof(double)) != 0) return false;
      if (std::memcmp(&a.omega[q][c], &b.omega[k][c], sizeof(double)) != 0) return false;
    }
  }
  return true;
}

}  // namespace dempack::test
