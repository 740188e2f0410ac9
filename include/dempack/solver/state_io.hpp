#pragma once
// The binary blob of Simulation::write_state / read_state: the complete dynamic state, so that a
// run read back continues bitwise as the uninterrupted one. Native byte order; the checkpoint file
// around it (io/checkpoint.hpp) carries the version, model name and checksum. Layout, version 1:
//   "dempackS" | u32 version | u32 sizeof(History) | u32 wall count | u32 flags (bit 0: a rebuild
//   requested for the next step; blobs written before the flags have 0 there) |
//   u64 steps | u64 neighbour rebuilds | u64 particles n | u64 listed pairs | f64 list skin (m) |
//   u64 touching pairs | u64 touching walls | f64 max overlap ratio          (the last diagnostics)
//   per particle, internal order: u32 id | u16 material | f64 radius, mass, inv_mass, inv_inertia |
//   (3 f64 per particle) position, velocity, omega, force, torque, skin-check reference position |
//   u8 per particle: wall touched bits | History per wall per particle (w * n + q) |
//   u32 lower id per pair | u32 upper id per pair (list order) | History per pair (list order).
// Pairs are saved by id, not index, so that reading does not depend on how indices were assigned.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/history/pair_history.hpp>
#include <dempack/neighbor/verlet_list.hpp>
#include <dempack/solver/force_data.hpp>
#include <dempack/walls/box.hpp>

namespace dempack {

/// What write_simulation_state() saves, by reference (a checkpoint copies nothing).
template <class History>
struct SimulationStateRefs {
  std::uint64_t steps;
  std::uint64_t neighbor_rebuilds;
  double skin;                                     ///< of the current list, m
  ContactTally contacts;                           ///< the last evaluation's diagnostics
  const ParticleSystem& particles;                 ///< internal order
  const std::vector<Vec3>& reference;              ///< the skin check's reference positions, m
  const std::vector<std::uint8_t>& wall_touched;   ///< per particle: bit w = wall w's history in use
  const std::vector<History>& wall_history;        ///< w * n + q
  const VerletList& list;
  const std::vector<History>& pair_history;        ///< list order
  bool rebuild_requested = false;                  ///< request_rebuild() pending for the next step
};

/// What read_simulation_state() gives back, checked: ranks and list rebuilt from the ids.
template <class History>
struct SimulationState {
  std::uint64_t steps = 0;
  std::uint64_t neighbor_rebuilds = 0;
  double skin = 0;   ///< m
  ContactTally contacts;
  ParticleSystem particles;
  std::vector<std::uint32_t> rank;   ///< of each particle's id (id_ranks)
  std::vector<Vec3> reference;
  std::vector<std::uint8_t> wall_touched;
  std::vector<History> wall_history;
  VerletList list;
  std::vector<History> pair_history;
  bool rebuild_requested = false;
};

namespace detail::state_io {

/// Bits of the header's flag word (0 in blobs of before it had any: none pending).
inline constexpr std::uint32_t flag_rebuild_requested = 1;

inline constexpr char magic[8] = {'d', 'e', 'm', 'p', 'a', 'c', 'k', 'S'};
inline constexpr std::uint32_t version = 1;

template <class T>
void put(std::ostream& os, T v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T get(std::istream& is) {
  T v{};
  is.read(reinterpret_cast<char*>(&v), sizeof v);
  return v;
}
template <class T>
void put_array(std::ostream& os, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get_array(std::istream& is, std::vector<T>& v, std::uint64_t n) {
  static_assert(std::is_trivially_copyable_v<T>);
  v.resize(n);
  is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
inline void put_vectors(std::ostream& os, const std::vector<Vec3>& v) {
  for (const Vec3& x : v)
    for (int a = 0; a < 3; ++a) put<double>(os, x[a]);
}
inline void get_vectors(std::istream& is, std::vector<Vec3>& v, std::uint64_t n) {
  v.resize(n);
  for (Vec3& x : v)
    for (int a = 0; a < 3; ++a) x[a] = get<double>(is);
}
// A model's history is plain data (doubles in Eigen vectors, empty states): copied as bytes.
template <class History>
void put_history(std::ostream& os, const std::vector<History>& v) {
  static_assert(std::is_standard_layout_v<History>);
  for (const History& h : v) os.write(reinterpret_cast<const char*>(&h), sizeof(History));
}
template <class History>
void get_history(std::istream& is, std::vector<History>& v, std::uint64_t n) {
  static_assert(std::is_standard_layout_v<History>);
  v.assign(n, History{});
  char buffer[sizeof(History)];
  for (History& h : v) {
    is.read(buffer, sizeof buffer);
    std::memcpy(static_cast<void*>(&h), buffer, sizeof buffer);
  }
}

/// The listed pairs of a blob (ids, list order) as a list over the blob's particle indices; throws
/// std::runtime_error unless every id is known, each pair is ordered by id and the pairs are in row order.
inline VerletList list_from_ids(const std::vector<std::uint32_t>& id, const std::vector<std::uint32_t>& rank,
                                const std::vector<std::uint32_t>& id_i, const std::vector<std::uint32_t>& id_j) {
  const std::size_t n = id.size(), pairs = id_i.size();
  std::vector<std::uint32_t> index_of_rank(n);
  for (std::size_t q = 0; q < n; ++q) index_of_rank[rank[q]] = static_cast<std::uint32_t>(q);
  std::vector<std::uint32_t> sorted_ids(id);
  std::sort(sorted_ids.begin(), sorted_ids.end());
  const auto index_of_id = [&](std::uint32_t x) -> std::uint32_t {
    const auto it = std::lower_bound(sorted_ids.begin(), sorted_ids.end(), x);
    if (it == sorted_ids.end() || *it != x) throw std::runtime_error("read_state: a pair names an unknown id");
    return index_of_rank[static_cast<std::size_t>(it - sorted_ids.begin())];
  };
  std::vector<std::uint32_t> pi(pairs), pj(pairs);
  for (std::size_t k = 0; k < pairs; ++k) {
    pi[k] = index_of_id(id_i[k]);
    pj[k] = index_of_id(id_j[k]);
    if (!(rank[pi[k]] < rank[pj[k]])) throw std::runtime_error("read_state: a pair is not ordered by id");
  }
  // A pair listed twice would have its force added twice. A pair's row is its lower index (either
  // member, whichever sorts first), and the pairs of a row are contiguous (the row order is
  // checked below): a mark per partner (the higher index), stamped with the row, finds a repeat.
  std::vector<std::uint32_t> seen_in_row(n, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t k = 0; k < pairs; ++k) {
    const std::uint32_t row = std::min(pi[k], pj[k]), partner = std::max(pi[k], pj[k]);
    if (seen_in_row[partner] == row)
      throw std::runtime_error("read_state: the pair of ids " + std::to_string(id_i[k]) + " and " +
                               std::to_string(id_j[k]) + " is listed twice");
    seen_in_row[partner] = row;
  }
  VerletList list;
  try {
    list.assign(std::move(pi), std::move(pj), n);
  } catch (const std::invalid_argument&) {
    throw std::runtime_error("read_state: the pairs are not in the list's row order");
  }
  return list;
}

}  // namespace detail::state_io

template <class History>
void write_simulation_state(std::ostream& os, const SimulationStateRefs<History>& s) {
  using namespace detail::state_io;
  const ParticleSystem& p = s.particles;
  const std::uint64_t n = p.size(), pairs = s.list.size();
  os.write(magic, sizeof magic);
  put<std::uint32_t>(os, version);
  put<std::uint32_t>(os, static_cast<std::uint32_t>(sizeof(History)));
  put<std::uint32_t>(os, static_cast<std::uint32_t>(Box::wall_count));
  put<std::uint32_t>(os, s.rebuild_requested ? flag_rebuild_requested : 0);
  put<std::uint64_t>(os, s.steps);
  put<std::uint64_t>(os, s.neighbor_rebuilds);
  put<std::uint64_t>(os, n);
  put<std::uint64_t>(os, pairs);
  put<double>(os, s.skin);
  put<std::uint64_t>(os, s.contacts.pairs);
  put<std::uint64_t>(os, s.contacts.walls);
  put<double>(os, s.contacts.max_overlap_ratio);
  put_array(os, p.id);
  put_array(os, p.material);
  put_array(os, p.radius);
  put_array(os, p.mass);
  put_array(os, p.inv_mass);
  put_array(os, p.inv_inertia);
  put_vectors(os, p.position);
  put_vectors(os, p.velocity);
  put_vectors(os, p.omega);
  put_vectors(os, p.force);
  put_vectors(os, p.torque);
  put_vectors(os, s.reference);
  put_array(os, s.wall_touched);
  put_history(os, s.wall_history);
  std::vector<std::uint32_t> id_i(pairs), id_j(pairs);
  for (std::size_t k = 0; k < pairs; ++k) {
    id_i[k] = p.id[s.list.i()[k]];
    id_j[k] = p.id[s.list.j()[k]];
  }
  put_array(os, id_i);
  put_array(os, id_j);
  put_history(os, s.pair_history);
  if (!os) throw std::runtime_error("write_state: the stream failed");
}

/// Reads a blob of write_simulation_state() for a simulation with `material_count` materials.
/// Throws std::runtime_error if it is truncated, of another layout or model history size, or
/// inconsistent (so a caller that commits only what this returns is left unchanged).
template <class History>
SimulationState<History> read_simulation_state(std::istream& is, std::size_t material_count) {
  using namespace detail::state_io;
  char header[sizeof magic];
  is.read(header, sizeof header);
  if (!is || std::memcmp(header, magic, sizeof header) != 0)
    throw std::runtime_error("read_state: not a dempack simulation state");
  if (get<std::uint32_t>(is) != version) throw std::runtime_error("read_state: unknown state layout version");
  if (get<std::uint32_t>(is) != sizeof(History))
    throw std::runtime_error("read_state: the state was written by a model with another contact history");
  if (get<std::uint32_t>(is) != static_cast<std::uint32_t>(Box::wall_count))
    throw std::runtime_error("read_state: wall count differs");
  const auto flags = get<std::uint32_t>(is);
  if (flags & ~flag_rebuild_requested) throw std::runtime_error("read_state: unknown state flags");
  SimulationState<History> s;
  s.rebuild_requested = (flags & flag_rebuild_requested) != 0;
  s.steps = get<std::uint64_t>(is);
  s.neighbor_rebuilds = get<std::uint64_t>(is);
  const auto n = get<std::uint64_t>(is);
  const auto pairs = get<std::uint64_t>(is);
  s.skin = get<double>(is);
  s.contacts.pairs = get<std::uint64_t>(is);
  s.contacts.walls = get<std::uint64_t>(is);
  s.contacts.max_overlap_ratio = get<double>(is);
  if (n > std::numeric_limits<std::uint32_t>::max() || pairs > std::numeric_limits<std::uint32_t>::max() / 2 ||
      !(s.skin > 0) || !std::isfinite(s.skin))
    throw std::runtime_error("read_state: implausible sizes");
  // Where the stream can tell how much is left, a count that the rest cannot hold is refused
  // before any array is allocated for it (a damaged count would otherwise ask for gigabytes).
  const std::uint64_t per_particle = sizeof(std::uint32_t) + sizeof(std::uint16_t) + 4 * sizeof(double) +
                                     6 * 3 * sizeof(double) + 1 + Box::wall_count * sizeof(History);
  const std::uint64_t per_pair = 2 * sizeof(std::uint32_t) + sizeof(History);
  if (const std::streampos here = is.tellg(); here != std::streampos(-1)) {
    is.seekg(0, std::ios::end);
    const std::streampos end = is.tellg();
    is.seekg(here);
    if (end != std::streampos(-1) &&
        n * per_particle + pairs * per_pair > static_cast<std::uint64_t>(end - here))
      throw std::runtime_error("read_state: truncated state");
  }
  ParticleSystem& p = s.particles;
  get_array(is, p.id, n);
  get_array(is, p.material, n);
  get_array(is, p.radius, n);
  get_array(is, p.mass, n);
  get_array(is, p.inv_mass, n);
  get_array(is, p.inv_inertia, n);
  get_vectors(is, p.position, n);
  get_vectors(is, p.velocity, n);
  get_vectors(is, p.omega, n);
  get_vectors(is, p.force, n);
  get_vectors(is, p.torque, n);
  get_vectors(is, s.reference, n);
  get_array(is, s.wall_touched, n);
  get_history(is, s.wall_history, n * Box::wall_count);
  std::vector<std::uint32_t> id_i, id_j;
  get_array(is, id_i, pairs);
  get_array(is, id_j, pairs);
  get_history(is, s.pair_history, pairs);
  if (!is) throw std::runtime_error("read_state: truncated state");
  for (auto m : p.material)
    if (m >= material_count) throw std::runtime_error("read_state: material index out of range");
  try {
    s.rank = id_ranks(p.id);
  } catch (const InputError&) {
    throw std::runtime_error("read_state: duplicate particle ids");
  }
  s.list = list_from_ids(p.id, s.rank, id_i, id_j);
  return s;
}

}  // namespace dempack
