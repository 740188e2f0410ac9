// Bitwise reproducibility of the solver (issue 3 items 3-4): the result must not depend on the
// number of OpenMP threads, nor on when the neighbour list is rebuilt. The theory: every pair
// force is computed by one thread from the same inputs, and every particle sums its forces in an
// order fixed by particle ids, so IEEE arithmetic gives the same bits whatever the schedule or the
// particles' internal order.
//
// Scaled-down versions (the issue sizes, 2000 particles x 20000 steps and 1000 x 20000, are at the
// end of this file, and skipped under the sanitizers) keep the suite
// fast under AddressSanitizer: 400 particles x 1000 steps for the threads (above the size at
// which the solver starts a thread team), 250 x 2000 for the rebuilds. A soft material and
// dt = 4e-7 s let contacts form and break within that, and each test asserts that contacts and
// rebuilds did occur.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/solver/simulation.hpp>

#include "solver/beds.hpp"
#include "support/thread_count.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

struct Run {
  ParticleSystem particles;
  std::uint64_t checksum;
  SimulationDiagnostics diagnostics;
  std::uint64_t contacts_seen;   ///< touching pairs summed over samples every 50 steps
};

template <class Model>
Run run_bed(const ParticleSystem& start, const Box& box, const Material& m, const SimulationConfig& config,
            std::uint64_t steps) {
  Simulation<Model> sim({m}, 0, start, box, config);
  // Many run() calls: a run continues exactly where the last one stopped.
  const std::uint64_t seen = run_counting_contacts(sim, steps);
  return {sim.particles(), sim.state_checksum(), sim.diagnostics(), seen};
}

/// Runs `Model` from `start` with 1, 2, 3 and 4 threads and checks every run against the one-thread
/// run, bit for bit; returns that run (for the test's own checks that something happened).
template <class Model>
Run check_thread_invariance(const ParticleSystem& start, const Box& box, const Material& m,
                            const SimulationConfig& config, std::uint64_t steps) {
  std::vector<Run> runs;
  for (int threads = 1; threads <= 4; ++threads) {
    ThreadCount tc(threads);
    runs.push_back(run_bed<Model>(start, box, m, config, steps));
  }
  const Run& ref = runs[0];
  for (std::size_t t = 1; t < runs.size(); ++t) {
    INFO("threads = " << t + 1);
    CHECK(bitwise_equal_states(ref.particles, runs[t].particles));
    CHECK(runs[t].checksum == ref.checksum);
    CHECK(runs[t].diagnostics.contacts.pairs == ref.diagnostics.contacts.pairs);
    CHECK(runs[t].diagnostics.contacts.walls == ref.diagnostics.contacts.walls);
    CHECK(runs[t].diagnostics.contacts.max_overlap_ratio == ref.diagnostics.contacts.max_overlap_ratio);
    CHECK(runs[t].diagnostics.neighbor_rebuilds == ref.diagnostics.neighbor_rebuilds);
  }
  return ref;
}

/// Runs `Model` from `start` rebuilding the list when the skin says so (returned) and at every
/// step, and checks that both end in the same bits.
template <class Model>
Run check_rebuild_invariance(const ParticleSystem& start, const Box& box, const Material& m,
                             const SimulationConfig& lazy, std::uint64_t steps) {
  SimulationConfig eager = lazy;
  eager.rebuild_every_step = true;
  const Run a = run_bed<Model>(start, box, m, lazy, steps);
  const Run b = run_bed<Model>(start, box, m, eager, steps);
  CHECK(b.diagnostics.neighbor_rebuilds == steps);
  CHECK(bitwise_equal_states(a.particles, b.particles));
  CHECK(a.checksum == b.checksum);
  return a;
}

}  // namespace

TEST_CASE("thread-count invariance: 1, 2, 3 and 4 threads give the same bits (sJKR + vdW, polydisperse)") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1.2e-3, 1.2e-3, 1.2e-3)};
  BedSpec spec;
  spec.count = 400;   // above the size at which the solver starts threads
  spec.speed = 0.3;
  spec.seed = 5;
  const ParticleSystem start = random_bed(spec, box, m);
  SimulationConfig config;
  config.dt = 4e-7;
  const std::uint64_t steps = 1000;

  const Run ref = check_thread_invariance<HertzSjkrVdwModel>(start, box, m, config, steps);
  // The test means something only if contacts formed and the list was rebuilt on the way.
  CHECK(ref.diagnostics.contacts.pairs > 150);
  CHECK(ref.diagnostics.contacts.walls > 30);
  CHECK(ref.diagnostics.neighbor_rebuilds >= 3);
}

TEST_CASE("rebuilding the list every step gives the same bits as rebuilding when the skin says so") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1.2e-3, 1.2e-3, 1.0e-3)};
  BedSpec spec;
  spec.count = 250;
  spec.speed = 0.3;
  spec.spin = 2e3;
  spec.seed = 9;
  const ParticleSystem start = random_bed(spec, box, m);
  SimulationConfig lazy;
  lazy.dt = 4e-7;
  lazy.gravity = Vec3(0, 0, -50.0);   // a bed under (strong) gravity, so that it also settles
  const std::uint64_t steps = 2000;

  SUBCASE("Hertz, no cohesion: contacts form and break") {
    const Run a = check_rebuild_invariance<HertzModel>(start, box, m, lazy, steps);
    CHECK(a.contacts_seen > 100);
    CHECK(a.diagnostics.neighbor_rebuilds >= 3);
    CHECK(a.diagnostics.neighbor_rebuilds < steps / 10);
  }
  SUBCASE("Hooke + sJKR") {
    const Run a = check_rebuild_invariance<HookeSjkrModel>(start, box, m, lazy, steps);
    CHECK(a.contacts_seen > 100);
    CHECK(a.diagnostics.neighbor_rebuilds >= 3);
  }
  // Laws that act beyond contact: their reach (the vdW cut-off gap, a JKR bond's separation
  // distance) widens the list, and a pair missing from it would change the bits.
  SUBCASE("Hertz + sJKR + vdW: attraction across gaps") {
    const Run a = check_rebuild_invariance<HertzSjkrVdwModel>(start, box, m, lazy, steps);
    CHECK(a.contacts_seen > 100);
    CHECK(a.diagnostics.neighbor_rebuilds >= 3);
  }
  SUBCASE("Hertz + JKR: bonds held beyond contact") {
    const Run a = check_rebuild_invariance<HertzJkrModel>(start, box, m, lazy, steps);
    CHECK(a.contacts_seen > 100);
    CHECK(a.diagnostics.neighbor_rebuilds >= 3);
  }
}

TEST_CASE("the checksum follows the state, not the internal order") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  BedSpec spec;
  spec.count = 80;
  spec.speed = 0.2;
  const ParticleSystem start = random_bed(spec, box, m);
  SimulationConfig config;
  config.dt = 4e-7;
  Simulation<HertzModel> a({m}, 0, start, box, config);
  Simulation<HertzModel> b({m}, 0, start, box, config);
  a.run(300);
  b.run(300);
  REQUIRE(a.state_checksum() == b.state_checksum());
  // The cell sort reorders the arrays: the checksum is still that of the same physical state.
  CHECK(a.particles().id != start.id);
  b.particles().velocity[0].x() = std::nextafter(b.particles().velocity[0].x(), 1.0);   // one bit
  CHECK(a.state_checksum() != b.state_checksum());
}

// The same two properties at the sizes issue 3 names. They take tens of seconds, so the
// sanitizer pass of CI leaves them out (ctest -E "issue size"); the release suite runs them.
TEST_CASE("issue size: 2000 polydisperse particles with sJKR + vdW falling and settling for 20000 steps give the same bits on 1 to 4 threads") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(2.4e-3, 2.4e-3, 1.6e-3)};
  BedSpec spec;
  spec.count = 2000;
  spec.speed = 0.3;
  spec.seed = 21;
  const ParticleSystem start = random_bed(spec, box, m);
  SimulationConfig config;
  config.dt = 4e-7;
  config.gravity = Vec3(0, 0, -50.0);   // falls and settles within the 8 ms simulated
  const std::uint64_t steps = 20000;

  const Run ref = check_thread_invariance<HertzSjkrVdwModel>(start, box, m, config, steps);
  CHECK(ref.diagnostics.contacts.pairs > 1500);
  CHECK(ref.diagnostics.contacts.walls > 200);
  CHECK(ref.diagnostics.neighbor_rebuilds >= 10);
}

TEST_CASE("issue size: a 1000-particle bed under gravity rebuilt every step equals one rebuilt when needed after 20000 steps") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(2.0e-3, 2.0e-3, 1.2e-3)};
  BedSpec spec;
  spec.count = 1000;
  spec.speed = 0.3;
  spec.spin = 2e3;
  spec.seed = 23;
  const ParticleSystem start = random_bed(spec, box, m);
  SimulationConfig lazy;
  lazy.dt = 4e-7;
  lazy.gravity = Vec3(0, 0, -50.0);
  const std::uint64_t steps = 20000;
  const Run a = check_rebuild_invariance<HertzModel>(start, box, m, lazy, steps);
  CHECK(a.diagnostics.contacts.pairs > 300);   // a bed, not a gas: contacts persist at the end
  CHECK(a.diagnostics.neighbor_rebuilds >= 10);
  CHECK(a.diagnostics.neighbor_rebuilds < steps / 10);
}

TEST_CASE("balancing the threads' blocks at every step moves the blocks, not the bits (2, 3 and 4 threads)") {
  // detail::BlockSplit moves the blocks after the clock, which differs from run to run; the
  // result must not follow. Balancing at every step moves them as often as possible.
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1.2e-3, 1.2e-3, 1.2e-3)};
  BedSpec spec;
  spec.count = 400;
  spec.speed = 0.3;
  spec.seed = 7;
  const ParticleSystem start = random_bed(spec, box, m);
  SimulationConfig config;
  config.dt = 4e-7;
  config.balance_every_steps = 0;
  const Run ref = run_bed<HertzSjkrVdwModel>(start, box, m, config, 600);
  REQUIRE(ref.diagnostics.contacts.pairs > 150);
  config.balance_every_steps = 1;
  bool moved = false;
  for (int threads = 2; threads <= 4; ++threads) {
    INFO("threads = " << threads);
    ThreadCount tc(threads);
    Simulation<HertzSjkrVdwModel> sim({m}, 0, start, box, config);
    for (int piece = 0; piece < 12; ++piece) sim.run(50);
    CHECK(sim.state_checksum() == ref.checksum);
    CHECK(bitwise_equal_states(sim.particles(), ref.particles));
    const auto& bounds = sim.thread_blocks();
    REQUIRE(bounds.size() == static_cast<std::size_t>(threads) + 1);
    CHECK(bounds.front() == 0);
    CHECK(bounds.back() == start.size());
    for (std::size_t t = 0; t + 1 < bounds.size(); ++t) {
      CHECK(bounds[t + 1] - bounds[t] >= start.size() / (4 * threads));   // no thread starved
      moved = moved || bounds[t] != start.size() * t / threads;
    }
  }
  CHECK(moved);   // else this test did not test balancing
}

TEST_CASE("small simulations run inside a caller's parallel region, one per thread, as they run alone") {
  // Below the team size a run stays on the calling thread; inside a caller's OpenMP region that
  // thread's number in the caller's team must not be taken for one of the solver's own.
  static_assert(std::is_copy_constructible_v<Simulation<HertzModel>>, "a Simulation can be copied");
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  BedSpec spec;
  spec.count = 120;   // below the size at which the solver starts threads
  spec.speed = 0.3;
  SimulationConfig config;
  config.dt = 4e-7;
  std::vector<ParticleSystem> starts;
  std::vector<std::uint64_t> alone;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    spec.seed = seed;
    starts.push_back(random_bed(spec, box, m));
    Simulation<HertzModel> sim({m}, 0, starts.back(), box, config);
    sim.run(200);
    alone.push_back(sim.state_checksum());
  }
  std::vector<std::uint64_t> inside(2, 0);
  ThreadCount tc(2);
#if defined(_OPENMP)
#pragma omp parallel for num_threads(2) schedule(static, 1)
#endif
  for (int k = 0; k < 2; ++k) {
    Simulation<HertzModel> sim({m}, 0, starts[static_cast<std::size_t>(k)], box, config);
    sim.run(100);
    sim.run(100);
    inside[static_cast<std::size_t>(k)] = sim.state_checksum();
  }
  CHECK(inside == alone);
}
