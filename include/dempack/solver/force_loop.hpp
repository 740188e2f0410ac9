#pragma once
// The force loop, in two phases, so that results are bitwise identical for any number of threads
// and whenever the neighbour list is rebuilt:
//   (a) pairs:  each listed pair k is evaluated by exactly one thread, which writes its PairForce
//               parts and its history slot k (the "per-thread history buffers" are the threads'
//               blocks of the list; no atomics, no per-thread force copies);
//   (b) gather: each particle sums the forces of its pairs in increasing order of the partner's
//               id (pairs out of reach hold zeros, which change no bit of the sum), then its walls
//               in wall order, then gravity.
// Phase (b)'s order depends on ids only, never on the list order, on which pairs are listed but
// out of reach, or on the thread count. Counts and maxima (the diagnostics) are reduced with +
// and max, which are exact in any order. For a lane model (contact/concepts.hpp), phase (a) and the
// walls run four contacts at a time (detail/contact_batch.hpp), with the bits of the scalar evaluation.
// Beside the forces they sum, both phases record what each evaluated contact gave (PairRecords,
// WallRecords: a few stores per contact), so that the last step's contact forces can be reported
// without evaluating a law again (solver/contact_records.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>


#include <dempack/contact/concepts.hpp>
#include <dempack/contact/geometry.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/solver/detail/contact_batch.hpp>
#include <dempack/solver/force_data.hpp>
#include <dempack/walls/box.hpp>

namespace dempack {

/// The per-pair constant the loops read (Hooke's k_n for R*, m*); 0 when unused.
template <ContactLaw Model>
double normal_constant(const typename Model::Params& p, double radius_eff, double mass_eff) {
  return Model::pair_constant(p, radius_eff, mass_eff);
}

namespace detail {
/// Model::evaluate with the cached per-pair constant where the model takes one (ContactModel), so
/// that the scalar loop does not recompute it per contact (the same bits: the same function).
template <ContactLaw Model>
PairForce evaluate_cached(const typename Model::Params& p, const ContactGeometry& g, typename Model::History& h,
                          double constant) noexcept {
  if constexpr (requires { Model::template evaluate<double>(p, g, h, constant); })
    return Model::template evaluate<double>(p, g, h, constant);
  else
    return Model::evaluate(p, g, h);
}
}  // namespace detail

/// Phase (a) for pairs [begin, end), one contact at a time with the model's own evaluate(): the
/// reference, and the path of a model with a law written for double only. With UpdateHistory false the
/// history is read but neither advanced (history_step) nor written: the set-up evaluation, as
/// LIGGGHTS' shearupdate = 0.
/// `reset_when_out_of_reach` is the default history rule (reset on separation); LIGGGHTS 3.8 mode
/// keeps it until the rebuild. `record` gets each evaluated pair's normal force and touching flag
/// (what the slots do not hold), for reporting the forces of this evaluation later.
template <ContactLaw Model, bool UpdateHistory>
ContactTally compute_pair_forces_scalar(const ParticleSystem& p, const PairInputs<typename Model::Params>& in,
                                        typename Model::History* history, ForceSlot* out, PairRecords record,
                                        std::uint8_t* active, bool reset_when_out_of_reach, double dt,
                                        std::size_t begin, std::size_t end) noexcept {
  using History = typename Model::History;
  ContactTally tally;
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t i = in.i[k], j = in.j[k];
    const Vec3 d = p.position[i] - p.position[j];
    const double r2 = d.squaredNorm();
    if (!(r2 < in.reach_squared[k])) {
      if (active[k]) {   // just left reach (or a fresh list): nothing to add, history reset
        active[k] = 0;
        out[in.slot_i[k]] = ForceSlot{Vec3::Zero(), Vec3::Zero()};
        out[in.slot_j[k]] = ForceSlot{Vec3::Zero(), Vec3::Zero()};
        if (record.normal_force) {
          record.normal_force[k] = 0;
          record.touching[k] = 0;
        }
        if constexpr (UpdateHistory) {
          if (reset_when_out_of_reach) history[k] = History{};
        }
      }
      continue;
    }
    const double r = std::sqrt(r2);
    const ContactGeometry g = pair_geometry(d, r, p.radius[i], p.radius[j], p.mass[i], p.mass[j], p.velocity[i],
                                            p.velocity[j], p.omega[i], p.omega[j], history_step<UpdateHistory>(dt));
    PairForce f;
    if constexpr (UpdateHistory) {
      f = detail::evaluate_cached<Model>(in.table[in.param[k]], g, history[k], in.constant[k]);
    } else {
      History h = history[k];
      f = detail::evaluate_cached<Model>(in.table[in.param[k]], g, h, in.constant[k]);
    }
    out[in.slot_i[k]] = ForceSlot{f.force, f.torque_i};
    out[in.slot_j[k]] = ForceSlot{-f.force, f.torque_j};
    if (record.normal_force) {
      record.normal_force[k] = f.normal_force;
      record.touching[k] = f.touching;
    }
    active[k] = 1;
    if (f.touching) {
      ++tally.pairs;
      tally.max_overlap_ratio = std::max(tally.max_overlap_ratio, g.overlap / std::min(g.radius_i, g.radius_j));
    }
  }
  return tally;
}

namespace detail {
/// The instances of the batched loops a build can hold.
enum class BatchedIsa { avx512vl, avx2, portable, scalar };

/// The instance that runs a lane model on this CPU: the first of AVX-512VL, AVX2, portable that
/// this build holds and the CPU runs. The order is written only here. Optimised x86 builds hold
/// the AVX2 (and AVX-512VL) instances but not the portable one, which would cost another
/// instantiation of the flattened loops for CPUs older than AVX2: those run the scalar loop.
inline BatchedIsa batched_isa() noexcept {
#if defined(DEMPACK_HAVE_AVX512_LOOPS)
  if (cpu_has_avx512()) return BatchedIsa::avx512vl;
#endif
#if defined(DEMPACK_HAVE_AVX2_PACK)
  if (cpu_has_avx2()) return BatchedIsa::avx2;
  return BatchedIsa::scalar;
#elif defined(DEMPACK_HAVE_PACKS)
  return BatchedIsa::portable;
#else
  return BatchedIsa::scalar;
#endif
}
}  // namespace detail

/// The instance of the batched loops that runs a lane model on this CPU: "avx512vl", "avx2",
/// "portable" (baseline instructions), or "scalar" (one contact at a time: no pack type with this
/// compiler or build, or an x86 CPU without AVX2 in an optimised build).
inline const char* batched_loops_isa() noexcept {
  switch (detail::batched_isa()) {
    case detail::BatchedIsa::avx512vl: return "avx512vl";
    case detail::BatchedIsa::avx2: return "avx2";
    case detail::BatchedIsa::portable: return "portable";
    case detail::BatchedIsa::scalar: break;
  }
  return "scalar";
}

/// Phase (a) for pairs [begin, end): four at a time for a lane model (the same
/// bits as the scalar loop; the AVX-512VL, AVX2 or portable instance, the first the CPU runs), else
/// one at a time.
template <ContactLaw Model, bool UpdateHistory>
ContactTally compute_pair_forces(const ParticleSystem& p, const PairInputs<typename Model::Params>& in,
                                 typename Model::History* history, ForceSlot* out, PairRecords record,
                                 std::uint8_t* active, bool reset_when_out_of_reach, double dt, std::size_t begin,
                                 std::size_t end) noexcept {
#if defined(DEMPACK_HAVE_PACKS)
  if constexpr (detail::batched_model<Model>) {
    switch (detail::batched_isa()) {
#if defined(DEMPACK_HAVE_AVX512_LOOPS)
      case detail::BatchedIsa::avx512vl:
        return detail::avx512::pair_forces_batched<Model, UpdateHistory>(p, in, history, out, record, active,
                                                                         reset_when_out_of_reach, dt, begin, end);
#endif
#if defined(DEMPACK_HAVE_AVX2_PACK)
      case detail::BatchedIsa::avx2:
        return detail::avx2::pair_forces_batched<Model, UpdateHistory>(p, in, history, out, record, active,
                                                                       reset_when_out_of_reach, dt, begin, end);
#else
      case detail::BatchedIsa::portable:
        return detail::portable::pair_forces_batched<Model, UpdateHistory>(p, in, history, out, record, active,
                                                                           reset_when_out_of_reach, dt, begin, end);
#endif
      default: break;
    }
  }
#endif
  return compute_pair_forces_scalar<Model, UpdateHistory>(p, in, history, out, record, active,
                                                          reset_when_out_of_reach, dt, begin, end);
}

/// A particle's pairs, for the gather: CSR over particles (current order), each particle's slots
/// sorted by the partner's id. Pair k's two slots are slot_i[k] and slot_j[k].
struct Incidence {
  std::vector<std::uint32_t> begin;    ///< particles + 1: particle q owns slots [begin[q], begin[q + 1])
  std::vector<std::uint32_t> slot_i;   ///< per pair
  std::vector<std::uint32_t> slot_j;   ///< per pair

  /// Builds it for the pairs (i[k], j[k]); `rank` orders the partners.
  void build(const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j,
             const std::vector<std::uint32_t>& rank) {
    const std::size_t n = rank.size(), pairs = i.size();
    begin.assign(n + 1, 0);
    for (std::size_t k = 0; k < pairs; ++k) {
      ++begin[i[k] + 1];
      ++begin[j[k] + 1];
    }
    for (std::size_t q = 0; q < n; ++q) begin[q + 1] += begin[q];
    // Entries 2k + role, then sorted by partner rank within each particle.
    std::vector<std::uint32_t> entry(2 * pairs);
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (std::size_t k = 0; k < pairs; ++k) {
      const auto kk = static_cast<std::uint32_t>(k);
      entry[fill[i[k]]++] = 2 * kk;
      entry[fill[j[k]]++] = 2 * kk + 1;
    }
    const auto partner_rank = [&](std::uint32_t e) { return (e & 1u) ? rank[i[e >> 1]] : rank[j[e >> 1]]; };
    for (std::size_t q = 0; q < n; ++q) {
      for (std::uint32_t s = begin[q] + 1; s < begin[q + 1]; ++s) {
        const std::uint32_t e = entry[s], key = partner_rank(e);
        std::uint32_t t = s;
        for (; t > begin[q] && partner_rank(entry[t - 1]) > key; --t) entry[t] = entry[t - 1];
        entry[t] = e;
      }
    }
    slot_i.resize(pairs);
    slot_j.resize(pairs);
    for (std::size_t s = 0; s < entry.size(); ++s) ((entry[s] & 1u) ? slot_j : slot_i)[entry[s] >> 1] = static_cast<std::uint32_t>(s);
  }
};

/// Phase (b), pairs: force and torque of particles [begin, end), the sum of their slots in order
/// (partner id). A pair out of reach holds zeros: adding +0.0 (or -0.0) changes nothing, because a
/// sum that starts at +0.0 can never be -0.0 (the one value +0.0 would change), so the result is
/// that of summing the interacting pairs alone, whatever else the list holds.
inline void gather_pair_forces(ParticleSystem& p, const Incidence& inc, const ForceSlot* slot, std::size_t begin,
                               std::size_t end) noexcept {
#if defined(DEMPACK_HAVE_PACKS)
  // The same component-wise sums, two components per instruction: a slot is six doubles
  // (fx fy | fz tx | ty tz).
  static_assert(sizeof(ForceSlot) == 6 * sizeof(double));
  using simd::f64x2;
  const double* const base = slot != nullptr ? slot[0].force.data() : nullptr;   // no pairs: no slots
  for (std::size_t q = begin; q < end; ++q) {
    f64x2 a = {}, b = {}, c = {};
    for (std::uint32_t s = inc.begin[q]; s < inc.begin[q + 1]; ++s) {
      const double* x = base + 6 * static_cast<std::size_t>(s);
      f64x2 xa, xb, xc;
      std::memcpy(&xa, x, sizeof xa);
      std::memcpy(&xb, x + 2, sizeof xb);
      std::memcpy(&xc, x + 4, sizeof xc);
      a += xa;
      b += xb;
      c += xc;
    }
    // Straight into the Vec3s (fx fy, fz | tx, ty tz): no round trip through the stack.
    double* f = p.force[q].data();
    double* t = p.torque[q].data();
    std::memcpy(f, &a, sizeof a);
    f[2] = b[0];
    t[0] = b[1];
    std::memcpy(t + 1, &c, sizeof c);
  }
#else
  for (std::size_t q = begin; q < end; ++q) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::uint32_t s = inc.begin[q]; s < inc.begin[q + 1]; ++s) {
      f += slot[s].force;
      t += slot[s].torque;
    }
    p.force[q] = f;
    p.torque[q] = t;
  }
#endif
}

/// Phase (b), walls and gravity, added to particles [begin, end) after their pairs. Wall history
/// is per particle per wall (wall-major: slot w * stride + q); `touched` has bit w set while wall w's
/// history may be non-zero; only the candidate walls of a particle (WallInputs::candidates) are
/// tested. A wall contact's history is reset as soon as it does not touch (LIGGGHTS primitive
/// walls, in both history modes). `record` gets each evaluated contact, as it was added.
template <ContactLaw Model, bool UpdateHistory>
ContactTally add_wall_forces_scalar(ParticleSystem& p, const Box& box, const WallInputs<typename Model::Params>& in,
                                    typename Model::History* history, std::uint8_t* touched, WallRecords record,
                                    const Vec3& gravity, double dt, std::size_t begin, std::size_t end) noexcept {
  using History = typename Model::History;
  ContactTally tally;
  for (std::size_t q = begin; q < end; ++q) {
    const Vec3 x = p.position[q];
    const double reach = in.reach[q];
    std::uint8_t bits = touched[q];
    const unsigned candidates = in.candidates[q];
    unsigned reached = 0;
    for (int w = 0; w < Box::wall_count; ++w) {
      const std::uint8_t bit = static_cast<std::uint8_t>(1u << w);
      History& h = history[static_cast<std::size_t>(w) * in.stride + q];
      // A wall that is not a candidate is out of reach (no distance needed).
      const double distance = (candidates & bit) ? box.wall_distance(w, x) : reach + 1.0;
      if (distance > reach) {
        if constexpr (UpdateHistory) {
          if (bits & bit) {
            h = History{};
            bits = static_cast<std::uint8_t>(bits & ~bit);
          }
        }
        continue;
      }
      const ContactGeometry g =
          wall_geometry(Box::wall_normal(w), distance, p.radius[q], p.mass[q], p.velocity[q], p.omega[q],
                        history_step<UpdateHistory>(dt));
      PairForce f;
      if constexpr (UpdateHistory) {
        f = detail::evaluate_cached<Model>(in.table[in.param[q]], g, h, in.constant[q]);
        if (f.touching) {
          bits = static_cast<std::uint8_t>(bits | bit);
        } else {
          h = History{};
          bits = static_cast<std::uint8_t>(bits & ~bit);
        }
      } else {
        History copy = h;
        f = detail::evaluate_cached<Model>(in.table[in.param[q]], g, copy, in.constant[q]);
      }
      p.force[q] += f.force;
      p.torque[q] += f.torque_i;
      reached |= bit;
      if (record.record)
        record.record[wall_record_index(in.record_begin, candidates, q, bit)] =
            WallRecord{f.force, f.torque_i, f.normal_force, f.touching};
      if (f.touching) {
        ++tally.walls;
        tally.max_overlap_ratio = std::max(tally.max_overlap_ratio, g.overlap / g.radius_i);
      }
    }
    if constexpr (UpdateHistory) touched[q] = bits;
    if (candidates != 0 && record.reached) record.reached[q] = static_cast<std::uint8_t>(reached);
    p.force[q] += p.mass[q] * gravity;
  }
  return tally;
}

/// Phase (b), walls and gravity for particles [begin, end): batched for a lane model.
template <ContactLaw Model, bool UpdateHistory>
ContactTally add_wall_forces(ParticleSystem& p, const Box& box, const WallInputs<typename Model::Params>& in,
                             typename Model::History* history, std::uint8_t* touched, WallRecords record,
                             const Vec3& gravity, double dt, std::size_t begin, std::size_t end) noexcept {
#if defined(DEMPACK_HAVE_PACKS)
  if constexpr (detail::batched_model<Model>) {
    switch (detail::batched_isa()) {
#if defined(DEMPACK_HAVE_AVX512_LOOPS)
      case detail::BatchedIsa::avx512vl:
        return detail::avx512::wall_forces_batched<Model, UpdateHistory>(p, box, in, history, touched, record,
                                                                         gravity, dt, begin, end);
#endif
#if defined(DEMPACK_HAVE_AVX2_PACK)
      case detail::BatchedIsa::avx2:
        return detail::avx2::wall_forces_batched<Model, UpdateHistory>(p, box, in, history, touched, record,
                                                                       gravity, dt, begin, end);
#else
      case detail::BatchedIsa::portable:
        return detail::portable::wall_forces_batched<Model, UpdateHistory>(p, box, in, history, touched, record,
                                                                           gravity, dt, begin, end);
#endif
      default: break;
    }
  }
#endif
  return add_wall_forces_scalar<Model, UpdateHistory>(p, box, in, history, touched, record, gravity, dt, begin,
                                                      end);
}

}  // namespace dempack
