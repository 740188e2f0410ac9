#pragma once
// What the force loop reads and writes per pair and per wall contact (solver/force_loop.hpp).
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>

#include <dempack/core/vec3.hpp>

namespace dempack {

/// The step over which a contact's history moves: dt, or 0 for an evaluation that advances no
/// history (UpdateHistory false), so that the tangential spring is the stored one, with no
/// increment, as LIGGGHTS' set-up evaluation (shearupdate = 0, formulas.md 4.1) takes it.
template <bool UpdateHistory>
constexpr double history_step(double dt) noexcept {
  return UpdateHistory ? dt : 0.0;
}

/// Contacts seen by one force evaluation.
struct ContactTally {
  std::uint64_t pairs = 0;          ///< touching particle pairs
  std::uint64_t walls = 0;          ///< touching particle-wall contacts
  double max_overlap_ratio = 0;     ///< max overlap / radius (a pair: the smaller radius)

  void merge(const ContactTally& o) noexcept {
    pairs += o.pairs;
    walls += o.walls;
    max_overlap_ratio = std::max(max_overlap_ratio, o.max_overlap_ratio);
  }
};

/// What one side of a pair applies to its particle: the force and the torque on it. Pair k writes
/// two slots, (force, torque_i) for i and (-force, torque_j) for j, placed where the particles'
/// gathers read them in order (Incidence): the gather then streams through memory.
struct ForceSlot {
  Vec3 force;    ///< N
  Vec3 torque;   ///< N m
};

/// Where the pair loop records, per listed pair (list order), what a pair's two force slots do not
/// hold, so that the forces of the last evaluation can be reported without evaluating a law again
/// (Simulation::for_each_contact). Written beside the slots, zeroed where they are. Null pointers:
/// nothing is recorded (Simulation records only the last step of each run(), the one a report can read).
struct PairRecords {
  double* normal_force;     ///< signed normal force on i along n (repulsive > 0), N
  std::uint8_t* touching;   ///< 1 while the pair overlaps (0: only a cohesion law's range, e.g. vdW)
};

/// One particle-wall contact as the wall loop evaluated it: what it added to the particle.
struct WallRecord {
  Vec3 force = Vec3::Zero();    ///< on the particle, N
  Vec3 torque = Vec3::Zero();   ///< on the particle, N m
  double normal_force = 0;      ///< signed along the wall's inward normal (repulsive > 0), N
  std::uint8_t touching = 0;    ///< 1 while the particle overlaps the wall
};

/// Where the wall loop records the contacts it evaluates. Particle q's candidate walls
/// (WallInputs::candidates) own records [record_begin[q], record_begin[q + 1]) in wall order, so
/// only the few particles near a wall have any. Null pointers: nothing is recorded.
struct WallRecords {
  WallRecord* record;
  /// Per particle with candidate walls: bit w set = wall w was within reach at the last
  /// evaluation (its record holds that evaluation); not written for a particle without candidates.
  std::uint8_t* reached;
};

/// The listed pairs as the force loop reads them (list order; i has the lower id).
template <class Params>
struct PairInputs {
  const std::uint32_t* i;
  const std::uint32_t* j;
  const double* reach_squared;   ///< (R_i + R_j + model range)^2, m^2: beyond it the pair does nothing
  const Params* table;           ///< parameters per material pair
  const std::uint32_t* param;    ///< pair k uses table[param[k]]
  const double* radius_eff;      ///< R* of pair k, m (as pair_geometry computes it)
  const double* mass_eff;        ///< m* of pair k, kg
  const double* constant;        ///< the normal law's per-pair constant (Hooke k_n), or 0
  const std::uint32_t* slot_i;   ///< where pair k's contribution to i goes (ForceSlot index)
  const std::uint32_t* slot_j;   ///< where its contribution to j goes
  bool uniform;                  ///< every pair uses table[0] (one material)
};

/// The walls of each particle as the loop reads them (current particle order).
template <class Params>
struct WallInputs {
  const Params* table;           ///< parameters per material pair
  const std::uint32_t* param;    ///< particle q uses table[param[q]] (its material, the wall's)
  const double* reach;           ///< R_i + model range at the wall, m
  const double* constant;        ///< the normal law's per-contact constant at a wall (Hooke k_n), or 0
  bool uniform;                  ///< every particle uses table[param[0]] (one material)
  std::size_t stride;            ///< wall history of particle q, wall w at w * stride + q
  /// Bit w set: wall w may come within reach of particle q before the next list build (it was
  /// within reach + skin at the last build; a particle moves less than skin / 2 in between). The
  /// loops test only these walls: in a thin bed most particles touch no wall.
  const std::uint8_t* candidates;
  const std::uint32_t* record_begin;   ///< per particle + 1: where its candidate walls' WallRecords start
  /// The particles with a candidate wall or a wall history in use at the last build, in order (a
  /// history in use outside the candidates is cleared at the next evaluation; none is begun
  /// there): the only ones the batched loop looks at.
  const std::uint32_t* near_wall;
  const std::uint32_t* near_wall_before;   ///< per particle + 1: how many of near_wall precede it
};

/// Index of particle q's record for wall bit `bit` among its candidate walls (wall order).
inline std::uint32_t wall_record_index(const std::uint32_t* record_begin, unsigned candidates, std::size_t q,
                                       unsigned bit) noexcept {
  return record_begin[q] + static_cast<std::uint32_t>(std::popcount(candidates & (bit - 1u)));
}

}  // namespace dempack
