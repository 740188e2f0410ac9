#pragma once
// Simulation<Model>: the DEM solver. One velocity-Verlet step (formulas.md section 8) is
//   half kick + drift  ->  [neighbour rebuild]  ->  pair forces  ->  wall forces, gravity  ->  half kick.
//
// Neighbours: a sorted cell grid and a half Verlet list with a skin (neighbor/), rebuilt when a
// particle has moved more than half the skin since the last build. At every rebuild the particle
// arrays are re-sorted by cell: particles() is in that internal order, which changes; ids are
// stable and are how a caller follows a particle. Contact history is keyed by ids (history/) and
// carried across rebuilds; wall history is per particle per wall.
//
// Threads: OpenMP, with each pair and each particle written by one thread and every sum taken in
// an order fixed by particle ids (solver/force_loop.hpp). Results are bitwise identical for any
// thread count, and whether the list is rebuilt every step or only when needed (default history
// mode; LIGGGHTS 3.8's keep-until-rebuild mode depends on when rebuilds happen, by design).
//
// Schedule of a step (run()): each thread owns a block of particles and of list rows (the pairs a
// particle finds); it computes its rows chunk by chunk and, right after each chunk, finishes the
// particles whose pairs are all done (gather, walls, gravity, the second half kick and the next
// step's first half), while their data is in cache. The rows whose pairs reach the next thread's
// particles go first, and the few particles with a pair found by an earlier thread's rows wait
// for that thread's flag (detail::StepFlag), not for a barrier: one barrier per step, at its start
// (the rebuild decision). The blocks follow the threads' measured work time (detail::BlockSplit).
// A lane model (every law written over a value type, as the built-in ones are) runs four contacts
// at a time (detail/contact_batch.hpp; AVX2 where the CPU has it), with the bits of one contact at a time.
//
// Around the loop: the per-contact constants it reads (solver/contact_cache.hpp), what it leaves
// per contact for for_each_contact (solver/contact_records.hpp), the state blob (solver/state_io.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <istream>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <dempack/contact/concepts.hpp>
#include <dempack/contact/geometry.hpp>
#include <dempack/core/error.hpp>
#include <dempack/core/pair_table.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/history/carry_over.hpp>
#include <dempack/history/pair_history.hpp>
#include <dempack/integrate/velocity_verlet.hpp>
#include <dempack/neighbor/cell_grid.hpp>
#include <dempack/neighbor/rebuild.hpp>
#include <dempack/neighbor/verlet_list.hpp>
#include <dempack/solver/contact_cache.hpp>
#include <dempack/solver/contact_records.hpp>
#include <dempack/solver/detail/parallel.hpp>
#include <dempack/solver/force_loop.hpp>
#include <dempack/solver/state_io.hpp>
#include <dempack/walls/box.hpp>

namespace dempack {

/// Skin used when SimulationConfig::skin is 0, as a fraction of the smallest radius. Rebuilds stay
/// rare (a particle falling at 0.13 m/s with dt = 1e-8 s needs ~6000 steps to move half the skin
/// of a 75 um sphere) while the list stays short (see BENCHMARKS.md).
inline constexpr double default_skin_fraction = 0.2;

struct SimulationConfig {
  double dt = 1e-8;                         ///< s
  Vec3 gravity = Vec3(0, 0, -9.81);         ///< m/s^2
  ContactOptions options{};
  /// Verlet skin, m: pairs are listed up to (R_i + R_j + model range + skin). 0 = automatic,
  /// default_skin_fraction * the smallest radius. The constructor stores the skin in use here.
  double skin = 0;
  /// Rebuild the neighbour list at every step. Slower, the same state (tests use it). Sums over
  /// the particles in storage order (stop.hpp's motion_stats and equilibrium) follow the order of
  /// the last rebuild and may differ in their last bit.
  bool rebuild_every_step = false;
  /// With several threads, the threads' blocks of particles are moved every this many steps
  /// towards equal work time per thread (detail::BlockSplit); 0 = equal blocks. Same results.
  std::uint64_t balance_every_steps = 256;

  void validate() const {
    require(dt > 0 && std::isfinite(dt), "dt", dt, "must be > 0");
    require(gravity.allFinite(), "gravity", gravity.norm(), "must be finite");
    require(skin >= 0 && std::isfinite(skin), "skin", skin, "must be >= 0 (0 = automatic)");
    // The vdW reach is factor h_min: a factor below 1 (or NaN) would leave touching pairs unlisted.
    require(options.vdw_cutoff_factor > 1 && std::isfinite(options.vdw_cutoff_factor), "options.vdw_cutoff_factor",
            options.vdw_cutoff_factor, "must be > 1 (h_max = factor h_min)");
  }
};

/// Seconds of wall-clock time spent per phase, summed over steps, as the master thread sees them
/// (a wait at the barrier closing a phase counts in that phase).
struct SolverTimings {
  double neighbor_seconds = 0;      ///< rebuilds: cell sort, list, history carry-over
  double pair_seconds = 0;          ///< pair forces and their gather per particle
  double wall_seconds = 0;          ///< wall forces and gravity
  double integration_seconds = 0;   ///< both half kicks, the drift and the skin check
};

struct SimulationDiagnostics {
  ContactTally contacts;                ///< touching pairs and walls at the last force evaluation
  std::uint64_t listed_pairs = 0;       ///< pairs in the Verlet list
  std::uint64_t neighbor_rebuilds = 0;  ///< rebuilds during steps (the build at construction excluded)
  SolverTimings timings;
};

template <ContactLaw Model>
class Simulation {
 public:
  using History = typename Model::History;
  using Params = typename Model::Params;

  /// Throws InputError for a bad configuration, box, material index or particle before any work.
  /// Forces at the initial state are evaluated without advancing any history (LIGGGHTS' set-up
  /// evaluation), so a run starting from rest with touching contacts starts exactly at rest.
  Simulation(std::vector<Material> materials, std::uint16_t wall_material, ParticleSystem particles, Box box,
             SimulationConfig config)
      : materials_(std::move(materials)),
        wall_material_(wall_material),
        particles_(std::move(particles)),
        box_(box),
        config_(config) {
    validate_inputs();
    table_ = PairTable<Params>(materials_, [&](const Material& a, const Material& b) {
      return Model::make(a, b, config_.options);
    });
    if (config_.skin == 0) config_.skin = default_skin_fraction * min_radius();
    reset_per_particle_state();
    rebuild_now();
    refuse_coincident_centres();
    evaluate_initial_forces();
  }

  /// Advances one step.
  void step() { run(1); }

  /// Advances n steps (one OpenMP parallel region for all of them).
  void run(std::uint64_t n) {
    refuse_if_failed("run");
    if (n == 0) return;
    const std::size_t np = particles_.size();
    const int team = detail::max_threads();
    slots_.assign(static_cast<std::size_t>(team), Slot{});
    std::exception_ptr error, setup_error;
    bool failed = false;
    const bool parallel = np >= parallel_threshold;
    using Clock = std::chrono::steady_clock;
    // The team is formed once for all n steps; the phases are separated by a spin-then-sleep
    // barrier (detail::Barrier), not OpenMP's.
    detail::Barrier* barrier = nullptr;
    std::optional<detail::Barrier> barrier_storage;
    // Per thread: the last step of this run whose tail rows are done.
    std::unique_ptr<detail::StepFlag[]> tail_flags;
    // Thread t of `threads`: passed in, because the small path runs outside any region of its own
    // (possibly inside a caller's parallel region, whose thread numbers are not this team's).
    const auto team_body = [&](std::size_t t, std::size_t threads) {
      const bool master = t == 0;
      if (master) {
        // The team's size is known only here. An exception may not leave a parallel region (it
        // would terminate the program): one thrown here (bad_alloc) is kept for run() to rethrow
        // once the region is over, and no step is begun.
        try {
          barrier_storage.emplace(static_cast<unsigned>(threads));
          barrier = &*barrier_storage;
          if (!split_.matches(threads, np)) split_.reset(threads, np);
          tail_flags = std::make_unique<detail::StepFlag[]>(threads);
        } catch (...) {
          setup_error = std::current_exception();
        }
      }
      if (threads > 1) {
        DEMPACK_OMP(omp barrier)
      }
      if (setup_error) return;
      auto& P = particles_;
      const double dt = config_.dt;
      auto [b, e] = split_.block(t);
      auto mark = Clock::now();
      const auto lap = [&](double& into) {
        if (!master) return;
        const auto now = Clock::now();
        into += std::chrono::duration<double>(now - mark).count();
        mark = now;
      };
      // This thread's work time between barriers, for the split.
      const bool balancing = threads > 1 && config_.balance_every_steps > 0;
      auto work_start = Clock::now();
      const auto work_done = [&] {
        if (balancing) split_.add_busy(t, std::chrono::duration<double>(Clock::now() - work_start).count());
      };
      const auto work_resumes = [&] {
        if (balancing) work_start = Clock::now();
      };
      place_block(slots_[t], b, e);
      const std::uint64_t first_step = steps_;   // steps_ is the master's to change
      bool drifted = false;   // this step's first half already done, at the end of the last step
      for (std::uint64_t s = 0; s < n; ++s) {
        // What decides a rebuild is read before the barrier: the thread that rebuilds changes it.
        const bool forced = rebuild_requested_ || config_.rebuild_every_step;
        const double threshold = trigger_.threshold_squared();
        if (!drifted) {
          verlet_first_half(P, dt, b, e);
          slots_[t].displacement[s % 2] = trigger_.max_displacement_squared(P.position, b, e);
        }
        work_done();
        barrier->arrive_and_wait();
        lap(timings().integration_seconds);
        double moved = 0;
        for (std::size_t q = 0; q < threads; ++q) moved = max_keeping_nan(moved, slots_[q].displacement[s % 2]);
        if (forced || !(moved <= threshold)) {
          if (master) {
            try {
              rebuild_now();
              rebuild_requested_ = false;
              ++diagnostics_.neighbor_rebuilds;
            } catch (...) {
              error = std::current_exception();
              failed = true;
            }
          }
          barrier->arrive_and_wait();
          if (failed) break;
          place_block(slots_[t], b, e);
          lap(timings().neighbor_seconds);
        }
        const std::uint64_t step = first_step + s;   // the same in every thread
        if (balancing && step > 0 && step % config_.balance_every_steps == 0) {
          if (master) split_.rebalance();
          barrier->arrive_and_wait();
          std::tie(b, e) = split_.block(t);
          place_block(slots_[t], b, e);
        }
        work_resumes();
        // First the tail rows [tail, e), whose pairs the next threads' particles need, so that those
        // threads wait for them as little as possible. Then rows [b, tail) in chunks: the pairs of
        // a chunk's rows, then the particles of the chunk whose pairs are all done (found by rows
        // of this thread), to the end of the step while their data is in cache. Last, once the
        // tails of the threads before are done, the rest: the deferred particles [b, d) (with
        // pairs found by other threads' rows) and the tail's particles.
        // A finished particle also takes the next step's half kick and drift at once (when there
        // is a next step in this run): the same operations in the same order, while it is in cache.
        ContactTally pair_tally, wall_tally;
        const std::size_t d = std::max(b, slots_[t].deferred_end);
        const std::size_t tail = std::max(b, slots_[t].tail_begin);
        const bool next = s + 1 < n;
        // Only the last step of a run() is recorded: for_each_contact is called between runs, so
        // no report reads the records of any other step (and the stores cost a few percent).
        const PairRecords pair_records = next ? PairRecords{nullptr, nullptr} : records_.pair_records();
        const WallRecords wall_records = next ? WallRecords{nullptr, nullptr} : records_.wall_records();
        double moved_next = 0;
        const auto finish = [&](std::size_t from, std::size_t to) {
          gather_pair_forces(P, incidence_, records_.slot.data(), from, to);
          lap(timings().pair_seconds);
          wall_tally.merge(add_wall_forces<Model, true>(P, box_, wall_inputs(), wall_history_.data(),
                                                        wall_touched_.data(), wall_records,
                                                        config_.gravity, dt, from, to));
          lap(timings().wall_seconds);
          verlet_second_half(P, dt, from, to);
          if (next) {
            verlet_first_half(P, dt, from, to);
            moved_next = max_keeping_nan(moved_next, trigger_.max_displacement_squared(P.position, from, to));
          }
          lap(timings().integration_seconds);
        };
        const auto rows = [&](std::size_t r0, std::size_t r1) {
          pair_tally.merge(compute_pair_forces<Model, true>(P, pair_inputs(), history_.data(), records_.slot.data(),
                                                            pair_records, records_.active.data(),
                                                            reset_out_of_reach(), dt, list_.row_begin(r0),
                                                            list_.row_begin(r1)));
        };
        if (tail < e) rows(tail, e);
        if (threads > 1) tail_flags[t].publish(s + 1);
        for (std::size_t r0 = b; r0 < tail; r0 += chunk_rows) {
          const std::size_t r1 = std::min(tail, r0 + chunk_rows);
          rows(r0, r1);
          const std::size_t from = std::max(r0, d);
          if (from < r1) {
            finish(from, r1);
          } else {
            lap(timings().pair_seconds);
          }
        }
        // The tail's particles need no other thread unless the deferred ones reach into it.
        const bool tail_deferred = d > tail;
        if (!tail_deferred && tail < e) finish(tail, e);
        if (b < d) {   // a row of an earlier thread found a pair of these
          work_done();
          for (std::size_t q = 0; q < t; ++q) tail_flags[q].wait_for(s + 1);
          work_resumes();
          lap(timings().pair_seconds);
          finish(b, std::min(d, tail));
        }
        if (tail_deferred && tail < e) finish(tail, e);
        slots_[t].pairs = pair_tally;
        slots_[t].walls = wall_tally;
        // For the next step; a thread still in this one reads the other parity.
        if (next) slots_[t].displacement[(s + 1) % 2] = moved_next;
        drifted = next;
        if (master) ++steps_;
      }
    };
    // A small system runs on the calling thread without entering a parallel region at all: even an
    // `if (false)` region costs libgomp futex calls, which dominate a step of a two-sphere impact.
    if (parallel) {
      DEMPACK_OMP(omp parallel num_threads(team))
      team_body(static_cast<std::size_t>(detail::thread_index()), static_cast<std::size_t>(detail::thread_count()));
    } else {
      team_body(0, 1);
    }
    if (setup_error) std::rethrow_exception(setup_error);   // no step was begun: the state is whole
    if (error) {
      // The step that threw had begun (half kick and drift done, not counted): nothing consistent
      // is left to continue from or to save.
      failed_ = true;
      std::rethrow_exception(error);
    }
    collect_tally(slots_);
  }

  /// Particles in the internal (cell-sorted) order, which changes at every neighbour rebuild; ids
  /// are stable. Velocities may be changed between steps. Moving positions is allowed (the skin
  /// check sees it at the next step); radii, masses, materials and the order must not be changed.
  const ParticleSystem& particles() const noexcept { return particles_; }
  ParticleSystem& particles() noexcept { return particles_; }
  const Box& box() const noexcept { return box_; }
  const SimulationConfig& config() const noexcept { return config_; }
  double time() const noexcept { return static_cast<double>(steps_) * config_.dt; }
  std::uint64_t step_count() const noexcept { return steps_; }
  const Params& pair_params(std::uint16_t mi, std::uint16_t mj) const { return table_(mi, mj); }
  const std::vector<Material>& materials() const noexcept { return materials_; }
  std::uint16_t wall_material() const noexcept { return wall_material_; }

  /// Makes the next step rebuild the neighbour list (re-sort, carry history over) whatever the
  /// skin check says. Results do not change in the default history mode.
  void request_rebuild() noexcept { rebuild_requested_ = true; }

  const SimulationDiagnostics& diagnostics() const noexcept { return diagnostics_; }
  /// The particle blocks of the threads of the last run(): thread t had [b[t], b[t + 1]) (empty
  /// before the first run; {0, n} after a run on one thread). With balancing on, they show how
  /// unequal the cores were.
  const std::vector<std::size_t>& thread_blocks() const noexcept { return split_.bounds(); }
  void reset_timings() noexcept { diagnostics_.timings = SolverTimings{}; }

  /// The contact forces of the last step taken (before the first step: of the set-up evaluation),
  /// as the force loops recorded them, nothing evaluated again: f(i, j, PairForce) for every pair
  /// within reach (particle indices, i the lower id), then f(i, -1 - w, PairForce) for every wall w
  /// within reach of particle i. That is every contact that exerted a force, touching or not (van
  /// der Waals across a gap: touching == false, normal_force < 0); with gravity they add up to
  /// particles().force. They were evaluated at the current positions (unless the caller has moved
  /// particles since) and the step's half-step velocities. A wall's torque_j is 0. After
  /// read_state(), until the next step: the same contacts, from one evaluation at the restored state
  /// (the blob holds no records), with forces that differ from the step's by one step's change.
  template <class F>
  void for_each_contact(F&& f) const {
    records_.for_each(list_, incidence_, walls_.candidates.data(), walls_.record_begin.data(), particles_.size(),
                      std::forward<F>(f));
  }

  /// The complete dynamic state as a binary blob (solver/state_io.hpp; native byte order; the
  /// checkpoint file around it carries the version, model name and checksum): step count, every
  /// particle array in the internal order (ids and materials included), the skin and the reference
  /// positions of the skin check, the Verlet list with each pair's history keyed by ids, wall
  /// history. read_state() of it gives a run bitwise identical to the uninterrupted one (same
  /// materials, box and configuration; the skin comes from the blob).
  void write_state(std::ostream& os) const {
    refuse_if_failed("write_state");
    write_simulation_state<History>(os, {steps_, diagnostics_.neighbor_rebuilds, list_skin_, diagnostics_.contacts,
                                         particles_, trigger_.reference(), wall_touched_, wall_history_, list_,
                                         history_, rebuild_requested_});
  }

  /// Replaces the whole dynamic state by one written by write_state(). Throws std::runtime_error
  /// (and leaves this simulation unchanged) if the blob is truncated, of another layout or model
  /// history size, or inconsistent.
  void read_state(std::istream& is) {
    SimulationState<History> s = read_simulation_state<History>(is, materials_.size());
    particles_ = std::move(s.particles);
    rank_ = std::move(s.rank);
    steps_ = s.steps;
    diagnostics_.neighbor_rebuilds = s.neighbor_rebuilds;
    diagnostics_.contacts = s.contacts;
    wall_touched_ = std::move(s.wall_touched);
    wall_history_ = std::move(s.wall_history);
    list_ = std::move(s.list);
    history_ = std::move(s.pair_history);
    list_skin_ = s.skin;
    config_.skin = s.skin;   // the skin is part of the state: it decides when rebuilds happen
    update_cell_edge();
    refresh_wall_inputs();
    refresh_pairs();
    trigger_.reset(s.reference, list_skin_);
    refresh_wall_candidates(s.reference);
    record_contacts_of_restored_state();
    rebuild_requested_ = s.rebuild_requested;
    failed_ = false;   // a whole state again
  }

  /// FNV-1a (64 bit) of the bytes (little endian) of every position, velocity and angular
  /// velocity (x, y, z each), particle by particle in increasing id order: equal states give
  /// equal checksums whatever the internal order.
  std::uint64_t state_checksum() const {
    const auto& p = particles_;
    std::vector<std::uint32_t> by_id(p.size());
    for (std::size_t q = 0; q < p.size(); ++q) by_id[rank_[q]] = static_cast<std::uint32_t>(q);
    std::uint64_t h = 14695981039346656037ull;
    const auto mix = [&](double v) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      for (int byte = 0; byte < 8; ++byte) {
        h ^= (bits >> (8 * byte)) & 0xffu;
        h *= 1099511628211ull;
      }
    };
    for (std::uint32_t q : by_id) {
      for (int a = 0; a < 3; ++a) mix(p.position[q][a]);
      for (int a = 0; a < 3; ++a) mix(p.velocity[q][a]);
      for (int a = 0; a < 3; ++a) mix(p.omega[q][a]);
    }
    return h;
  }

  /// The Verlet list (particle indices, current order) and its skin (m), for tests and tools.
  const VerletList& neighbor_list() const noexcept { return list_; }
  double list_skin() const noexcept { return list_skin_; }

 private:
  /// Below this many particles a step runs on one thread (a thread team costs more than it saves).
  static constexpr std::size_t parallel_threshold = 256;
  /// The most particles a simulation takes: its cell grid (up to 8 n + 64 cells) and its wall
  /// slots (6 n) are numbered in 32 bits.
  static constexpr std::size_t max_particles = 500000000;

  struct alignas(64) Slot {
    /// The largest squared displacement of the thread's particles, by step parity: written at the
    /// end of a step for the next, while a slower thread may still read this step's.
    double displacement[2] = {0, 0};
    std::size_t deferred_end = 0;
    std::size_t tail_begin = 0;
    ContactTally pairs;
    ContactTally walls;
  };

  /// The thread's block [b, e) in the current order: which of its particles wait for other
  /// threads' rows (deferred_end), which of its rows other threads wait for (tail_begin).
  void place_block(Slot& slot, std::size_t b, std::size_t e) const noexcept {
    slot.deferred_end = deferred_end(b, e);
    slot.tail_begin = tail_begin(b, e);
  }

  /// Rows per chunk of the fused force loop (a few tens of kilobytes of pair data, in cache).
  static constexpr std::size_t chunk_rows = 256;

  /// End of the block [b, e)'s leading particles with a pair found by a row before b (another
  /// thread's): their forces are complete only once the earlier threads' tails are done.
  std::size_t deferred_end(std::size_t b, std::size_t e) const noexcept {
    std::size_t d = b;
    for (std::size_t q = b; q < e; ++q)
      if (first_row_[q] < b) d = q + 1;
    return d;
  }

  /// Start of the block [b, e)'s trailing rows that include every row with a pair of a particle
  /// beyond e (another thread's); e if none. A row before it finds partners before e only.
  std::size_t tail_begin(std::size_t b, std::size_t e) const noexcept {
    return std::max<std::size_t>(b, std::min<std::size_t>(e, first_row_from_[e]));
  }

  SolverTimings& timings() noexcept { return diagnostics_.timings; }

  void validate_inputs() const {
    config_.validate();
    box_.validate();
    require(!materials_.empty(), "materials", 0, "at least one material is needed");
    for (std::size_t m = 0; m < materials_.size(); ++m) materials_[m].validate("materials[" + std::to_string(m) + "]");
    require(wall_material_ < materials_.size(), "wall_material", wall_material_, "is not an index into the materials");
    const auto& p = particles_;
    const std::size_t n = p.size();
    require(n <= max_particles, "particles", static_cast<double>(n),
            "too many: the cell grid's (8 n cells) and the walls' (6 n slots) 32-bit indices hold up to 5e8");
    const bool sizes = p.material.size() == n && p.radius.size() == n && p.mass.size() == n &&
                       p.inv_mass.size() == n && p.inv_inertia.size() == n && p.position.size() == n &&
                       p.velocity.size() == n && p.omega.size() == n && p.force.size() == n && p.torque.size() == n;
    require(sizes, "particles", static_cast<double>(n), "arrays of different lengths");
    for (std::size_t q = 0; q < n; ++q) {
      const std::string who = "particle id " + std::to_string(p.id[q]);
      require(p.material[q] < materials_.size(), who + " material", p.material[q], "is not an index into the materials");
      require(p.radius[q] > 0 && std::isfinite(p.radius[q]), who + " radius", p.radius[q], "must be > 0");
      require(p.mass[q] > 0 && std::isfinite(p.mass[q]), who + " mass", p.mass[q], "must be > 0");
      // The laws use the mass, the integrator its inverse: they must be the same mass. (Any
      // positive inertia is accepted: a hollow or coated sphere has its own.)
      if (!(std::isfinite(p.inv_mass[q]) && std::abs(p.inv_mass[q] * p.mass[q] - 1) <= 1e-12))
        throw InputError(who + " inv_mass", format_value(p.inv_mass[q]),
                         "must be 1 / mass (" + format_value(1 / p.mass[q]) + " 1/kg)");
      require(p.inv_inertia[q] > 0 && std::isfinite(p.inv_inertia[q]), who + " inv_inertia", p.inv_inertia[q],
              "must be > 0");
      require(p.position[q].allFinite(), who + " position", p.position[q].norm(), "must be finite");
      box_.require_inside(who, p.position[q], " m");
      require(p.velocity[q].allFinite() && p.omega[q].allFinite(), who + " velocity", p.velocity[q].norm(),
              "must be finite");
    }
    (void)id_ranks(p.id);
    // At a rebuild that rule keeps the state of the pairs that overlap; a law that defines its own
    // contact (JKR) holds bonds beyond overlap, which it would break at whatever step a rebuild fell.
    if constexpr (requires { typename Model::Cohesion; }) {
      if constexpr (detail::DefinesContact<typename Model::Cohesion>) {
        require(!config_.options.keep_history_until_rebuild, "options.keep_history_until_rebuild", 1,
                "cannot be combined with a cohesion law that defines the contact (JKR): it would break bonds "
                "in tension at neighbour rebuilds");
        // Its normal force is the JKR law's own (formulas.md section 10): LIGGGHTS' limitForce clamp
        // would be silently ignored.
        require(!config_.options.limit_force, "options.limit_force", 1,
                "cannot be combined with a cohesion law that defines the contact (JKR): its normal force is "
                "the JKR law's, with no elastic and damping parts to clamp");
      }
    }
  }

  /// Two spheres at one centre have no line of centres: every force on them would be NaN, and the
  /// run would stop a step later on a "diverged" position. Overlap is allowed (a dense bed's
  /// restart), this is not. Any such pair is within reach, so it is in the list just built.
  void refuse_coincident_centres() const {
    const auto& p = particles_;
    for (std::size_t k = 0; k < list_.size(); ++k) {
      const std::uint32_t a = list_.i()[k], b = list_.j()[k];
      if (p.position[a] != p.position[b]) continue;   // the message is built only for the pair refused
      throw InputError("particle ids " + std::to_string(std::min(p.id[a], p.id[b])) + " and " +
                           std::to_string(std::max(p.id[a], p.id[b])) + " centre distance",
                       format_value(0.0), "must be > 0 (two spheres at the same centre)");
    }
  }

  /// After a step threw (a particle left the box, a position became NaN), the state is half a
  /// step on: running on or saving it would resume a run that never was. read_state() restores one.
  void refuse_if_failed(const char* what) const {
    if (failed_)
      throw std::logic_error(std::string("Simulation::") + what + ": an earlier step of this simulation failed and "
                             "left its state half-way through that step; read_state() a saved state first");
  }

  double min_radius() const {
    double r = std::numeric_limits<double>::infinity();
    for (double x : particles_.radius) r = std::min(r, x);
    return std::isfinite(r) ? r : 1.0;
  }

  void reset_per_particle_state() {
    const std::size_t n = particles_.size();
    rank_ = id_ranks(particles_.id);
    wall_history_.assign(n * Box::wall_count, History{});
    wall_touched_.assign(n, 0);
    list_skin_ = config_.skin;
    update_cell_edge();
  }

  /// What the neighbour list's cut-off adds to reach + skin, m: 1e-12 of the box's largest
  /// coordinate or extent. Two particles may each move a hair under skin / 2 before a rebuild, so
  /// the skin alone leaves no room for the rounding of positions and distances (a few units in the
  /// last place of the coordinates): with a skin below about 1e-7 of the reach, a pair could come
  /// within reach unlisted. A pair listed by the margin alone is out of reach and adds zeros,
  /// which change no bit.
  double list_margin() const {
    const double scale = std::max({box_.lo.cwiseAbs().maxCoeff(), box_.hi.cwiseAbs().maxCoeff(), box_.extent().maxCoeff()});
    return 1e-12 * scale;
  }

  /// Reach of pair (a, b) oriented by id: R_i + R_j + range, m.
  double reach(std::uint32_t a, std::uint32_t b) const {
    const auto& p = particles_;
    if (rank_[a] > rank_[b]) std::swap(a, b);
    return p.radius[a] + p.radius[b] + Model::range(table_(p.material[a], p.material[b]), p.radius[a], p.radius[b]);
  }

  /// Cell edge: the largest listing distance, 2 R_max + the largest range + skin, assuming (as for
  /// every law here) that a law's range does not shrink when the radii grow.
  void update_cell_edge() {
    double r_max = 0;
    for (double r : particles_.radius) r_max = std::max(r_max, r);
    double range = 0;
    for (std::size_t a = 0; a < table_.size(); ++a)
      for (std::size_t b = 0; b < table_.size(); ++b) range = std::max(range, Model::range(table_(a, b), r_max, r_max));
    cell_edge_ = (2 * r_max + range + config_.skin + list_margin()) * (1 + 1e-9);
  }

  void refresh_wall_inputs() {
    walls_.refresh(particles_, table_.data(),
                   [&](std::uint16_t material) { return param_index(material, wall_material_); });
  }

  /// The walls each particle may reach before the next list build (from the positions the skin
  /// check measures from), and room for their records.
  void refresh_wall_candidates(const std::vector<Vec3>& reference) {
    walls_.refresh_candidates(box_, reference, list_skin_, wall_touched_);
    records_.reset_walls(walls_.record_count(), reference.size());
  }

  /// Per-pair constants, key order and incidence of the current list.
  void refresh_pairs() {
    const auto& p = particles_;
    const std::size_t pairs = list_.size();
    // A pair's two force slots are numbered 2k and 2k + 1 in 32 bits (Incidence).
    if (pairs > std::numeric_limits<std::uint32_t>::max() / 2)
      throw std::runtime_error("the neighbour list holds " + std::to_string(pairs) +
                               " pairs: more than the 32-bit force-slot indices address (2^31 - 1)");
    pairs_.refresh(
        p, list_, table_.data(), [&](std::uint32_t i, std::uint32_t j) { return reach(i, j); },
        [&](std::uint32_t i, std::uint32_t j) { return param_index(p.material[i], p.material[j]); });
    std::vector<std::uint32_t> rank_i(pairs), rank_j(pairs);
    for (std::size_t k = 0; k < pairs; ++k) {
      rank_i[k] = rank_[list_.i()[k]];
      rank_j[k] = rank_[list_.j()[k]];
    }
    key_index_.build(rank_i, rank_j, p.size());
    incidence_.build(list_.i(), list_.j(), rank_);
    // The first row that finds a pair of q (rows find partners of higher index only).
    first_row_.resize(p.size());
    for (std::size_t q = 0; q < p.size(); ++q) first_row_[q] = static_cast<std::uint32_t>(q);
    for (std::size_t k = 0; k < pairs; ++k) {
      const std::uint32_t a = std::min(list_.i()[k], list_.j()[k]), c = std::max(list_.i()[k], list_.j()[k]);
      first_row_[c] = std::min(first_row_[c], a);
    }
    first_row_from_.resize(p.size() + 1);
    first_row_from_[p.size()] = static_cast<std::uint32_t>(p.size());
    for (std::size_t q = p.size(); q-- > 0;) first_row_from_[q] = std::min(first_row_[q], first_row_from_[q + 1]);
    records_.reset_pairs(pairs);
    diagnostics_.listed_pairs = pairs;
  }

  template <class T>
  static void permute_vector(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t block = 1) {
    std::vector<T> out(v.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t c = 0; c < block; ++c) out[k * block + c] = v[order[k] * block + c];
    v.swap(out);
  }

  /// Wall history is wall-major (w * N + q): each wall's slice follows the particle order.
  void permute_walls(std::vector<History>& v, const std::vector<std::uint32_t>& order) {
    const std::size_t n = order.size();
    std::vector<History> out(v.size());
    for (std::size_t w = 0; w < static_cast<std::size_t>(Box::wall_count); ++w)
      for (std::size_t k = 0; k < n; ++k) out[w * n + k] = v[w * n + order[k]];
    v.swap(out);
  }

  /// A centre beyond a wall plane went through the wall: an overlap above the radius, which only a
  /// time step far too large for the impact speed (or a diverged run) gives. Stopped here, at the
  /// rebuild that its motion triggers, before the wall's force throws it back at any speed and the
  /// cell grid stretches over its path. A non-finite position is named by its particle's id too.
  void require_inside_box() const {
    const auto& p = particles_;
    for (std::size_t q = 0; q < p.size(); ++q)
      for (int a = 0; a < 3; ++a) {
        const double x = p.position[q][a];
        if (!std::isfinite(x))
          throw std::runtime_error("particle id " + std::to_string(p.id[q]) + " has a non-finite position in step " +
                                   std::to_string(steps_ + 1) + " (" + "xyz"[a] + " = " + format_value(x) +
                                   "; the run diverged; try a smaller dt)");
        if (box_.contains(a, x)) continue;
        const bool low = x < box_.lo[a];
        throw std::runtime_error("particle id " + std::to_string(p.id[q]) + " left the box in step " +
                                 std::to_string(steps_ + 1) + ": its centre " + "xyz"[a] + " = " + format_value(x) +
                                 " m is beyond the wall at " + format_value(low ? box_.lo[a] : box_.hi[a]) +
                                 " m (the run diverged; try a smaller dt)");
      }
  }

  /// Sorts the particles by cell, builds the list, carries the history over.
  void rebuild_now() {
    auto& p = particles_;
    const std::size_t n = p.size();
    require_inside_box();
    // The old pairs' history in key order, taken while the old indices are still valid. LIGGGHTS
    // 3.8 mode keeps only the pairs that touch now; the default mode keeps all (a pair that does not
    // touch has an empty history already).
    KeyedHistory<History> old;
    if (key_index_.rows() == n) {
      if (config_.options.keep_history_until_rebuild) {
        old = collect_history(key_index_, history_, [&](std::uint32_t k) {
          const std::uint32_t i = list_.i()[k], j = list_.j()[k];
          const double r = (p.position[i] - p.position[j]).norm();
          return p.radius[i] + p.radius[j] - r > 0;
        });
      } else {
        old = collect_history(key_index_, history_, [](std::uint32_t) { return true; });
      }
    }
    grid_.build(p.position, cell_edge_, 8 * n + 64);
    const auto& order = grid_.order();
    p.permute(order);
    permute_vector(rank_, order);
    permute_vector(wall_touched_, order);
    permute_walls(wall_history_, order);
    refresh_wall_inputs();
    list_skin_ = config_.skin;
    list_.build(grid_, p.position, rank_, cell_edge_,
                [&, margin = list_margin()](std::uint32_t a, std::uint32_t b) { return reach(a, b) + list_skin_ + margin; });
    refresh_pairs();
    carry_over(old, key_index_, history_, list_.size());
    trigger_.reset(p.position, list_skin_);
    refresh_wall_candidates(p.position);
#ifdef DEMPACK_CHECK_NEIGHBORS
    check_list_against_brute_force();
#endif
  }

#ifdef DEMPACK_CHECK_NEIGHBORS
  /// Debug builds: the list must be exactly the pairs an O(N^2) search finds.
  void check_list_against_brute_force() const {
    const auto& p = particles_;
    std::vector<std::uint64_t> expected, found;
    for (std::uint32_t a = 0; a < p.size(); ++a)
      for (std::uint32_t b = a + 1; b < p.size(); ++b) {
        const double c = reach(a, b) + list_skin_ + list_margin();
        if ((p.position[a] - p.position[b]).squaredNorm() < c * c) {
          const auto lo = std::min(p.id[a], p.id[b]), hi = std::max(p.id[a], p.id[b]);
          expected.push_back((std::uint64_t{lo} << 32) | hi);
        }
      }
    for (std::size_t k = 0; k < list_.size(); ++k)
      found.push_back((std::uint64_t{p.id[list_.i()[k]]} << 32) | p.id[list_.j()[k]]);
    std::sort(expected.begin(), expected.end());
    std::sort(found.begin(), found.end());
    if (expected != found)
      throw std::logic_error("neighbour list differs from the O(N^2) search: " + std::to_string(found.size()) +
                             " listed, " + std::to_string(expected.size()) + " expected");
  }
#endif

  bool reset_out_of_reach() const noexcept { return !config_.options.keep_history_until_rebuild; }

  std::uint32_t param_index(std::uint16_t a, std::uint16_t b) const noexcept {
    return static_cast<std::uint32_t>(table_.index(a, b));
  }
  PairInputs<Params> pair_inputs() const noexcept {
    return pairs_.inputs(list_, incidence_, table_.data(), table_.size() == 1);
  }
  WallInputs<Params> wall_inputs() const noexcept { return walls_.inputs(table_.data(), table_.size() == 1); }

  void evaluate_initial_forces() {
    const std::size_t np = particles_.size();
    const int team = detail::max_threads();
    std::vector<Slot> slots(static_cast<std::size_t>(team));
    DEMPACK_OMP(omp parallel num_threads(team) if (np >= parallel_threshold))
    {
      const auto t = static_cast<std::size_t>(detail::thread_index());
      const auto [pb, pe] = detail::thread_block(list_.size());
      // The scalar loops: the same bits as the batched ones, and one evaluation needs no speed.
      slots[t].pairs = compute_pair_forces_scalar<Model, false>(particles_, pair_inputs(), history_.data(),
                                                                records_.slot.data(), records_.pair_records(),
                                                                records_.active.data(), reset_out_of_reach(),
                                                                config_.dt, pb, pe);
      DEMPACK_OMP(omp barrier)
      const auto [b, e] = detail::thread_block(np);
      gather_pair_forces(particles_, incidence_, records_.slot.data(), b, e);
      slots[t].walls = add_wall_forces_scalar<Model, false>(particles_, box_, wall_inputs(), wall_history_.data(),
                                                            wall_touched_.data(), records_.wall_records(),
                                                            config_.gravity, config_.dt, b, e);
    }
    collect_tally(slots);
  }

  /// The blob holds no contact records (its layout predates them), and the last step's cannot be
  /// rebuilt bit for bit: it ran at the half-step velocities and the history before its update.
  /// So for_each_contact() reports, until the next step, one evaluation at the restored state that
  /// advances no history: the same contacts, touching flags and positions as the uninterrupted
  /// run, forces that differ from its by one step's change. The particles' forces, torques and the
  /// diagnostics stay those read back, so the dynamics are exactly the uninterrupted run's.
  void record_contacts_of_restored_state() {
    const std::vector<Vec3> force = particles_.force, torque = particles_.torque;
    const ContactTally contacts = diagnostics_.contacts;
    evaluate_initial_forces();
    particles_.force = force;
    particles_.torque = torque;
    diagnostics_.contacts = contacts;
  }

  void collect_tally(const std::vector<Slot>& slots) {
    ContactTally total;
    for (const Slot& s : slots) {
      total.merge(s.pairs);
      total.merge(s.walls);
    }
    diagnostics_.contacts = total;
  }

  std::vector<Material> materials_;
  std::uint16_t wall_material_;
  ParticleSystem particles_;
  Box box_;
  SimulationConfig config_;
  PairTable<Params> table_;

  std::vector<std::uint32_t> rank_;           ///< rank of each particle's id (current order)
  double cell_edge_ = 0;                      ///< m
  double list_skin_ = 0;                      ///< skin the current list was built with, m
  CellGrid grid_;
  VerletList list_;
  RebuildTrigger trigger_;
  PairKeyIndex key_index_;
  Incidence incidence_;
  PairCache<Model> pairs_;
  WallCache<Model> walls_;
  std::vector<History> history_;               ///< per listed pair
  std::vector<std::uint32_t> first_row_;        ///< per particle: the lowest row with one of its pairs
  std::vector<std::uint32_t> first_row_from_;   ///< [q]: the lowest first_row_ of particles q..n-1; [n] = n
  std::vector<History> wall_history_;          ///< per wall per particle: w * N + q
  std::vector<std::uint8_t> wall_touched_;     ///< per particle: bit w = wall w's history is in use
  ContactRecords records_;                     ///< the last evaluation, per contact

  std::vector<Slot> slots_;
  detail::BlockSplit split_;   ///< the threads' blocks of particles and rows in run()

  SimulationDiagnostics diagnostics_;
  std::uint64_t steps_ = 0;
  bool rebuild_requested_ = false;
  bool failed_ = false;   ///< a step threw: see refuse_if_failed
};

}  // namespace dempack
