// The batched pair and wall loops (private), written for a pack type `KernelPack` and included by
// contact_batch.hpp once per instruction set. No include guard and no includes of its own:
// contact_batch.hpp includes what it needs first, then this file inside its namespace. No law is
// written here: the loops gather a pack of contacts, call the model's own evaluate() on it
// (contact_model.hpp, the laws' headers) and scatter the results. They use only the vocabulary of
// simd/pack.hpp. Both loops are flattened: every call in them is inlined, the model's laws included,
// so that no pack crosses a call between code of different ISAs (simd/pack.hpp) and the packs
// stay in registers.

/// Four flag bytes (0 or 1) from a 4-bit mask, and back.
inline constexpr std::uint32_t lane_bytes[16] = {
    0x00000000, 0x00000001, 0x00000100, 0x00000101, 0x00010000, 0x00010001, 0x00010100, 0x00010101,
    0x01000000, 0x01000001, 0x01000100, 0x01000101, 0x01010000, 0x01010001, 0x01010100, 0x01010101};
DEMPACK_KERNEL_INLINE unsigned active_bits(std::uint32_t bytes) noexcept {
  // Little endian: byte l holds lane l's flag (0 or 1).
  return (bytes & 1u) | ((bytes >> 7) & 2u) | ((bytes >> 14) & 4u) | ((bytes >> 21) & 8u);
}

/// The model's parameters for lanes whose scalar parameters are q[0..W).
template <class Model, class P>
DEMPACK_KERNEL_INLINE typename Model::template ParamsOf<P> load_params(const typename Model::Params* const* q) noexcept {
  typename Model::template ParamsOf<P> lanes_params;
  simd::load_lanes<P>(lanes_params, q);
  return lanes_params;
}

/// Phase (a), a pack of contacts at a time. Per block of the list: (1) the pairs within reach are
/// picked without branches; (2) pack by pack, their inputs are loaded straight into lanes, the
/// model evaluates them and the results go back to the pairs' slots and history. Each pair gets
/// exactly what the scalar loop (compute_pair_forces_scalar) gives it, records included.
template <ContactLaw Model, bool UpdateHistory>
[[gnu::flatten]] ContactTally pair_forces_batched(const ParticleSystem& p, const PairInputs<typename Model::Params>& in,
                                 typename Model::History* history, ForceSlot* out, PairRecords record,
                                 std::uint8_t* active, bool reset_when_out_of_reach, double dt, std::size_t begin,
                                 std::size_t end) noexcept {
  using History = typename Model::History;
  using P = KernelPack;
  using V = simd::PackVec3<P>;
  using LaneHistory = typename Model::template HistoryOf<P>;
  constexpr int W = P::width;
  // A block's last pack is partial: blocks as long as a call's list (chunk_rows rows, a few
  // hundred pairs) leave one partial pack per call, not one per 64 pairs (8% of the packs).
  constexpr int block = 1024, slots = block + W;
  ContactTally tally;
  if (begin >= end) return tally;
  std::uint32_t lane_k[slots], idle[block];
  typename Model::template ParamsOf<P> uniform_lanes{};
  if (in.uniform) {
    const typename Model::Params* q[W];
    for (int l = 0; l < W; ++l) q[l] = &in.table[0];
    uniform_lanes = load_params<Model, P>(q);
  }
  const double* const position = p.position.front().data();
  const double* const velocity = p.velocity.front().data();
  const double* const omega = p.omega.front().data();
  double* const slot = out[0].force.data();   // ForceSlot = 6 doubles: force, torque
  static_assert(sizeof(ForceSlot) == 6 * sizeof(double) && sizeof(Vec3) == 3 * sizeof(double));
  P max_ratio(0.0);

  for (std::size_t k0 = begin; k0 < end; k0 += block) {
    const std::size_t k1 = std::min(end, k0 + block);
    // (1) Pick: only the indices of the pairs in reach are kept (the evaluation recomputes their
    // separation, with the same operations).
    int n = 0, m = 0;
    std::size_t k = k0;
    for (; k + W <= k1; k += W) {   // a pack of distances at a time (same operations as below)
      std::uint32_t i[W], j[W];
      for (int l = 0; l < W; ++l) {
        i[l] = in.i[k + static_cast<std::size_t>(l)];
        j[l] = in.j[k + static_cast<std::size_t>(l)];
      }
      V xi, xj;
      P::gather3(position, i, 3, xi.x, xi.y, xi.z);
      P::gather3(position, j, 3, xj.x, xj.y, xj.z);
      const V d = xi - xj;
      const unsigned reach = static_cast<unsigned>((d.squaredNorm() < P::load(in.reach_squared + k)).bits());
      // Compress without branches: the lanes in reach, then those that just left it.
      std::uint32_t was;
      std::memcpy(&was, active + k, sizeof was);
      const unsigned left = active_bits(was) & ~reach;
      simd::store_lane_numbers(reach, static_cast<std::uint32_t>(k), lane_k + n);
      simd::store_lane_numbers(left, static_cast<std::uint32_t>(k), idle + m);
      n += std::popcount(reach);
      m += std::popcount(left);
      const std::uint32_t now = lane_bytes[reach];
      std::memcpy(active + k, &now, sizeof now);
    }
    for (; k < k1; ++k) {
      const std::uint32_t i = in.i[k], j = in.j[k];
      const double dist2 = (p.position[i] - p.position[j]).squaredNorm();   // (dx dx + dy dy) + dz dz
      const bool reach = dist2 < in.reach_squared[k];
      lane_k[n] = idle[m] = static_cast<std::uint32_t>(k);
      n += reach;
      m += active[k] & !reach;   // just left reach (or a fresh list)
      active[k] = reach;
    }
    for (int s = 0; s < m; ++s) {
      out[in.slot_i[idle[s]]] = ForceSlot{Vec3::Zero(), Vec3::Zero()};
      out[in.slot_j[idle[s]]] = ForceSlot{Vec3::Zero(), Vec3::Zero()};
      if (record.normal_force) {
        record.normal_force[idle[s]] = 0;
        record.touching[idle[s]] = 0;
      }
      if constexpr (UpdateHistory) {
        if (reset_when_out_of_reach) history[idle[s]] = History{};
      }
    }
    // Idle lanes of the last pack repeat the first pair; their results are not written.
    const int padded = (n + W - 1) / W * W;
    for (int s = n; s < padded; ++s) lane_k[s] = lane_k[0];
    // (2) Evaluate, pack by pack.
    for (int s = 0; s < padded; s += W) {
      const std::uint32_t* k = &lane_k[s];
      const int valid = std::min(W, n - s);
      std::uint32_t i[W], j[W], si[W], sj[W];
      for (int l = 0; l < W; ++l) {
        i[l] = in.i[k[l]];
        j[l] = in.j[k[l]];
        si[l] = in.slot_i[k[l]];
        sj[l] = in.slot_j[k[l]];
      }
      V xi, xj, vi, vj, wi, wj;
      P::gather3(position, i, 3, xi.x, xi.y, xi.z);
      P::gather3(position, j, 3, xj.x, xj.y, xj.z);
      P::gather3(velocity, i, 3, vi.x, vi.y, vi.z);
      P::gather3(velocity, j, 3, vj.x, vj.y, vj.z);
      P::gather3(omega, i, 3, wi.x, wi.y, wi.z);
      P::gather3(omega, j, 3, wj.x, wj.y, wj.z);
      const V d = xi - xj;
      const P r = lanes::sqrt(d.squaredNorm());
      const P ri = P::gather(p.radius.data(), i), rj = P::gather(p.radius.data(), j);
      const ContactGeometryOf<P> g = pair_geometry_of<P>(d, r, ri, rj, P::gather(in.radius_eff, k),
                                                         P::gather(in.mass_eff, k), vi, vj, wi, wj,
                                                         history_step<UpdateHistory>(dt));
      const History* hq[W];
      for (int l = 0; l < W; ++l) hq[l] = &history[k[l]];
      LaneHistory h;
      simd::load_lanes<P>(h, hq);
      const P constant = detail::HasPairConstant<typename Model::Normal> ? P::gather(in.constant, k) : P(0.0);
      PairForceOf<P> f;
      if (in.uniform) {
        f = Model::evaluate(uniform_lanes, g, h, constant);
      } else {
        const typename Model::Params* q[W];
        for (int l = 0; l < W; ++l) q[l] = &in.table[in.param[k[l]]];
        const typename Model::template ParamsOf<P> lane_params = load_params<Model, P>(q);
        f = Model::evaluate(lane_params, g, h, constant);
      }
      // Slots: (force, torque_i) for i, (-force, torque_j) for j; then the records and history.
      // Written once for a whole pack (`lanes` a constant: no test per lane) and once for the last,
      // partial one.
      const auto write_back = [&](int lanes) {
        P::scatter3(f.force.x, f.force.y, f.force.z, slot, si, 6, lanes);
        P::scatter3(f.torque_i.x, f.torque_i.y, f.torque_i.z, slot + 3, si, 6, lanes);
        P::scatter3(-f.force.x, -f.force.y, -f.force.z, slot, sj, 6, lanes);
        P::scatter3(f.torque_j.x, f.torque_j.y, f.torque_j.z, slot + 3, sj, 6, lanes);
        if (record.normal_force) {
          double normal[W];
          f.normal_force.store(normal);
          const int touch = f.touching.bits();
          for (int l = 0; l < lanes; ++l) {
            record.normal_force[k[l]] = normal[l];
            record.touching[k[l]] = static_cast<std::uint8_t>((touch >> l) & 1);
          }
        }
        if constexpr (UpdateHistory) {
          History* ho[W];
          for (int l = 0; l < W; ++l) ho[l] = &history[k[l]];
          simd::store_lanes<P>(h, ho, lanes);
        }
      };
      if (valid == W) {
        write_back(W);
      } else {
        write_back(valid);
      }
      // Diagnostics: touching pairs and max overlap / smaller radius (a max is exact in any order).
      const auto counted = f.touching & P::first_lanes(valid);
      tally.pairs += static_cast<std::uint64_t>(std::popcount(static_cast<unsigned>(counted.bits())));
      max_ratio = lanes::select(counted, lanes::max(max_ratio, g.overlap / lanes::min(ri, rj)), max_ratio);
    }
  }
  for (int l = 0; l < W; ++l) tally.max_overlap_ratio = std::max(tally.max_overlap_ratio, max_ratio.lane(l));
  return tally;
}

/// The wall contacts of particles [q0, q1) within reach, in (particle, wall) order: their particle,
/// wall, record slot and centre-wall distance; clears the history of walls left behind. Returns
/// how many. Only the particles of WallInputs::near_wall are looked at (in a thin bed, most have
/// no wall near: a test per particle was a branch the CPU mispredicted). Not inlined into the wall
/// loop: a loop of its own keeps its few variables in registers, which the evaluation after it
/// needs all of. What it reads is taken into locals first: the stores of flag bytes may alias
/// anything, and would make the compiler reload every pointer and the box after each.
template <ContactLaw Model, bool UpdateHistory>
[[gnu::noinline]] int queue_wall_contacts(const ParticleSystem& p, const Box& box,
                                          const WallInputs<typename Model::Params>& in,
                                          typename Model::History* history, std::uint8_t* touched,
                                          const WallRecords& record, std::size_t q0, std::size_t q1,
                                          std::uint32_t* lane_q, std::uint32_t* lane_w, std::uint32_t* lane_record,
                                          double* lane_dist) noexcept {
  using History = typename Model::History;
  const Vec3* const position = p.position.data();
  const std::uint8_t* const candidate = in.candidates;
  const double* const reach_of = in.reach;
  const std::uint32_t* const record_begin = in.record_begin;
  const std::uint32_t* const near = in.near_wall;
  const std::size_t stride = in.stride;
  std::uint8_t* const reached = record.reached;
  const bool recording = record.record != nullptr;
  const double lo_x = box.lo.x(), hi_x = box.hi.x(), lo_y = box.lo.y(), hi_y = box.hi.y(), lo_z = box.lo.z(),
               hi_z = box.hi.z();
  int n = 0;
  for (std::uint32_t s = in.near_wall_before[q0], s_end = in.near_wall_before[q1]; s < s_end; ++s) {
    const std::uint32_t q = near[s];
    const unsigned candidates = candidate[q];
    if ((candidates | touched[q]) == 0) continue;   // its wall history was cleared since the build
    const Vec3 x = position[q];
    const double reach = reach_of[q];
    // Centre-wall distances in wall order, as Box::wall_distance computes them.
    const double distance[6] = {x.x() - lo_x, hi_x - x.x(), x.y() - lo_y, hi_y - x.y(), x.z() - lo_z, hi_z - x.z()};
    unsigned within = 0;
    for (int w = 0; w < 6; ++w) within |= static_cast<unsigned>(!(distance[w] > reach)) << w;
    within &= candidates;
    if (reached) reached[q] = static_cast<std::uint8_t>(within);
    if constexpr (UpdateHistory) {
      // A wall left behind: its history goes (rare; the bits say which).
      if (const unsigned stale = touched[q] & ~within) {
        for (int w = 0; w < 6; ++w)
          if (stale & (1u << w)) history[static_cast<std::size_t>(w) * stride + q] = History{};
        touched[q] = static_cast<std::uint8_t>(touched[q] & within);
      }
    }
    // Queue the walls within reach, in wall order.
    for (unsigned left = within; left != 0; left &= left - 1) {
      const int w = std::countr_zero(left);
      lane_q[n] = q;
      lane_w[n] = static_cast<std::uint32_t>(w);
      if (recording) lane_record[n] = wall_record_index(record_begin, candidates, q, 1u << w);
      lane_dist[n] = distance[w];
      ++n;
    }
  }
  return n;
}

/// Walls and gravity for particles [begin, end), a pack of wall contacts at a time, with the bits of
/// add_wall_forces_scalar: per block of particles, the (particle, wall) contacts within reach are
/// listed in (particle, wall) order, evaluated, and added in that order; then gravity.
template <ContactLaw Model, bool UpdateHistory>
[[gnu::flatten]] ContactTally wall_forces_batched(ParticleSystem& p, const Box& box, const WallInputs<typename Model::Params>& in,
                                 typename Model::History* history, std::uint8_t* touched, WallRecords record,
                                 const Vec3& gravity, double dt, std::size_t begin, std::size_t end) noexcept {
  using History = typename Model::History;
  using P = KernelPack;
  using V = simd::PackVec3<P>;
  using LaneHistory = typename Model::template HistoryOf<P>;
  constexpr int W = P::width;
  constexpr std::size_t block = 64;
  constexpr int slots = 6 * static_cast<int>(block) + W;   // six walls per particle, padded to whole packs
  ContactTally tally;
  enum Res { fx, fy, fz, tx, ty, tz, fn, overlap, outputs };
  alignas(64) double lane_dist[slots];
  alignas(64) double res[outputs][slots];
  // Uninitialised storage: History's default constructor zeroes it, and zeroing all 388 slots per
  // call cost more than the wall contacts of a small system. A slot is constructed when a pack
  // stores into it.
  union LaneHistorySlot {
    History h;
    LaneHistorySlot() noexcept {}
  };
  LaneHistorySlot lane_history[UpdateHistory ? slots : 1];
  std::uint32_t lane_q[slots], lane_w[slots], lane_record[slots];
  int touch_bits[slots / W + 1];
  if (begin >= end) return tally;
  // The six wall normals, as Box::wall_normal gives them.
  double normals[18];
  for (int w = 0; w < 6; ++w)
    for (int c = 0; c < 3; ++c) normals[3 * w + c] = Box::wall_normal(w)[c];
  const double* const velocity = p.velocity.front().data();
  const double* const omega = p.omega.front().data();
  const std::uint32_t stride = static_cast<std::uint32_t>(in.stride);
  typename Model::template ParamsOf<P> uniform_lanes{};
  if (in.uniform) {
    const typename Model::Params* q[W];
    for (int l = 0; l < W; ++l) q[l] = &in.table[in.param[begin]];
    uniform_lanes = load_params<Model, P>(q);
  }

  for (std::size_t q0 = begin; q0 < end; q0 += block) {
    const std::size_t q1 = std::min(end, q0 + block);
    const int n = queue_wall_contacts<Model, UpdateHistory>(p, box, in, history, touched, record, q0, q1, lane_q,
                                                            lane_w, lane_record, lane_dist);
    if (n > 0) {
      const int padded = (n + W - 1) / W * W;
      for (int s = n; s < padded; ++s) {
        lane_q[s] = lane_q[0];
        lane_w[s] = lane_w[0];
        lane_dist[s] = lane_dist[0];
      }
      for (int s = 0; s < padded; s += W) {
        const std::uint32_t* q = &lane_q[s];
        std::uint32_t slot[W];
        for (int l = 0; l < W; ++l) slot[l] = static_cast<std::uint32_t>(lane_w[s + l]) * stride + q[l];
        V normal, vi, wi;
        P::gather3(normals, &lane_w[s], 3, normal.x, normal.y, normal.z);
        P::gather3(velocity, q, 3, vi.x, vi.y, vi.z);
        P::gather3(omega, q, 3, wi.x, wi.y, wi.z);
        const ContactGeometryOf<P> g = wall_geometry_of<P>(normal, P::load(&lane_dist[s]), P::gather(p.radius.data(), q),
                                                           P::gather(p.mass.data(), q), vi, wi,
                                                           history_step<UpdateHistory>(dt));
        const History* hq[W];
        for (int l = 0; l < W; ++l) hq[l] = &history[slot[l]];
        LaneHistory h;
        simd::load_lanes<P>(h, hq);
        const P constant = detail::HasPairConstant<typename Model::Normal> ? P::gather(in.constant, q) : P(0.0);
        PairForceOf<P> f;
        if (in.uniform) {
          f = Model::evaluate(uniform_lanes, g, h, constant);
        } else {
          const typename Model::Params* qp[W];
          for (int l = 0; l < W; ++l) qp[l] = &in.table[in.param[q[l]]];
          const typename Model::template ParamsOf<P> lane_params = load_params<Model, P>(qp);
          f = Model::evaluate(lane_params, g, h, constant);
        }
        f.force.x.store(&res[fx][s]), f.force.y.store(&res[fy][s]), f.force.z.store(&res[fz][s]);
        f.torque_i.x.store(&res[tx][s]), f.torque_i.y.store(&res[ty][s]), f.torque_i.z.store(&res[tz][s]);
        f.normal_force.store(&res[fn][s]);
        g.overlap.store(&res[overlap][s]);
        touch_bits[s / W] = f.touching.bits();
        if constexpr (UpdateHistory) {
          History* ho[W];
          for (int l = 0; l < W; ++l) ho[l] = std::construct_at(&lane_history[s + l].h);
          simd::store_lanes<P>(h, ho, W);
        }
      }
      for (int s = 0; s < n; ++s) {
        const std::uint32_t q = lane_q[s];
        const Vec3 force(res[fx][s], res[fy][s], res[fz][s]), torque(res[tx][s], res[ty][s], res[tz][s]);
        p.force[q] += force;
        p.torque[q] += torque;
        const bool touch = touch_bits[s / W] & (1 << (s % W));
        if (record.record) record.record[lane_record[s]] = WallRecord{force, torque, res[fn][s], touch};
        if constexpr (UpdateHistory) {
          // As the scalar loop: updated while touching, else reset (walls never keep stale history).
          History& h = history[static_cast<std::size_t>(lane_w[s]) * in.stride + q];
          const std::uint8_t bit = static_cast<std::uint8_t>(1u << lane_w[s]);
          if (touch) {
            h = lane_history[s].h;
            touched[q] = static_cast<std::uint8_t>(touched[q] | bit);
          } else {
            h = History{};
            touched[q] = static_cast<std::uint8_t>(touched[q] & ~bit);
          }
        }
        if (touch) {
          ++tally.walls;
          tally.max_overlap_ratio = std::max(tally.max_overlap_ratio, res[overlap][s] / p.radius[q]);
        }
      }
    }
    for (std::size_t q = q0; q < q1; ++q) p.force[q] += p.mass[q] * gravity;
  }
  return tally;
}
