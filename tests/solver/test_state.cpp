// write_state / read_state: the blob holds the complete dynamic state, so a run resumed from it is
// bitwise identical to the uninterrupted run (the checkpoint/restart contract of issue 4).
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include <dempack/contact/models.hpp>
#include <dempack/contact/rolling/none.hpp>
#include <dempack/contact/tangential/none.hpp>
#include <dempack/solver/simulation.hpp>

#include "solver/beds.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

struct Case {
  Material m = soft_material();
  Box box{Vec3::Zero(), Vec3(1.2e-3, 1.2e-3, 1.2e-3)};
  ParticleSystem start;
  Case() {
    BedSpec spec;
    spec.count = 250;
    spec.speed = 0.3;
    spec.seed = 17;
    start = random_bed(spec, box, m);
  }
};

template <class Model>
void check_resume(const SimulationConfig& config) {
  const Case c;
  Simulation<Model> original({c.m}, 0, c.start, c.box, config);
  original.run(700);
  std::stringstream blob;
  original.write_state(blob);
  const std::uint64_t rebuilds_at_save = original.diagnostics().neighbor_rebuilds;
  const std::uint64_t contacts_seen = run_counting_contacts(original, 900);

  // A second simulation, built from another state, takes the blob over.
  BedSpec other;
  other.count = 50;
  other.seed = 99;
  Simulation<Model> resumed({c.m}, 0, random_bed(other, c.box, c.m), c.box, config);
  resumed.read_state(blob);
  CHECK(resumed.step_count() == 700);
  CHECK(resumed.diagnostics().neighbor_rebuilds == rebuilds_at_save);
  run_counting_contacts(resumed, 900, 300);   // other run() lengths: no difference

  CHECK(original.diagnostics().neighbor_rebuilds > rebuilds_at_save);   // the list changed after the save
  CHECK(contacts_seen > 100);
  CHECK(resumed.step_count() == original.step_count());
  CHECK(resumed.time() == original.time());
  CHECK(bitwise_equal_states(original.particles(), resumed.particles()));
  CHECK(resumed.state_checksum() == original.state_checksum());
  CHECK(resumed.diagnostics().contacts.pairs == original.diagnostics().contacts.pairs);
  // The blob of the resumed run is the blob of the original: nothing was left out.
  std::stringstream a, b;
  original.write_state(a);
  resumed.write_state(b);
  CHECK(a.str() == b.str());
}

}  // namespace

TEST_CASE("write_state / read_state round trip: the resumed run is bitwise the uninterrupted one") {
  SimulationConfig config;
  config.dt = 4e-7;
  SUBCASE("default history rule, sJKR + vdW") { check_resume<HertzSjkrVdwModel>(config); }
  SUBCASE("LIGGGHTS 3.8 keep-until-rebuild (the list itself must be restored), Hooke + sJKR") {
    config.options.keep_history_until_rebuild = true;
    check_resume<HookeSjkrModel>(config);
  }
}

TEST_CASE("a rebuild requested before a save happens at the resumed run's next step") {
  const Case c;
  SimulationConfig config;
  config.dt = 4e-7;
  config.options.keep_history_until_rebuild = true;   // where a rebuild changes the state
  Simulation<HookeSjkrModel> original({c.m}, 0, c.start, c.box, config);
  original.run(50);
  original.request_rebuild();
  std::stringstream blob;
  original.write_state(blob);
  Simulation<HookeSjkrModel> resumed({c.m}, 0, c.start, c.box, config);
  resumed.read_state(blob);
  const std::uint64_t rebuilds = resumed.diagnostics().neighbor_rebuilds;
  original.run(1);
  resumed.run(1);
  CHECK(original.diagnostics().neighbor_rebuilds == rebuilds + 1);
  CHECK(resumed.diagnostics().neighbor_rebuilds == rebuilds + 1);
  original.run(200);
  resumed.run(200);
  CHECK(resumed.state_checksum() == original.state_checksum());
}

TEST_CASE("read_state refuses a damaged or foreign blob and leaves the simulation unchanged") {
  const Case c;
  SimulationConfig config;
  config.dt = 4e-7;
  Simulation<HertzModel> sim({c.m}, 0, c.start, c.box, config);
  sim.run(50);
  std::stringstream blob;
  sim.write_state(blob);
  const std::string bytes = blob.str();
  const std::uint64_t before = sim.state_checksum();

  SUBCASE("truncated") {
    std::istringstream in(bytes.substr(0, bytes.size() / 2));
    CHECK_THROWS_AS(sim.read_state(in), std::runtime_error);
  }
  SUBCASE("not a state") {
    std::istringstream in("this is not a dempack state at all, just some text");
    CHECK_THROWS_AS(sim.read_state(in), std::runtime_error);
  }
  SUBCASE("a model with another history layout") {
    using Frictionless = ContactModel<Hertz, NoTangential, NoCohesion, NoRolling>;
    Simulation<Frictionless> other({c.m}, 0, c.start, c.box, config);
    std::stringstream foreign;
    other.write_state(foreign);
    CHECK_THROWS_AS(sim.read_state(foreign), std::runtime_error);
  }
  SUBCASE("a particle count that the rest of the blob cannot hold: refused before allocating for it") {
    std::string damaged = bytes;
    // After the 8-byte magic, four 32-bit header words and the step and rebuild counts: the
    // particle count (solver/state_io.hpp).
    const std::size_t count_at = 8 + 4 * sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);
    std::uint64_t n = 0;
    std::memcpy(&n, damaged.data() + count_at, sizeof n);
    REQUIRE(n == c.start.size());
    const std::uint64_t huge = 4000000000ull;   // 4e9 particles: about 1.5 TB of arrays
    damaged.replace(count_at, sizeof huge, reinterpret_cast<const char*>(&huge), sizeof huge);
    std::istringstream in(damaged);
    try {
      sim.read_state(in);
      FAIL("accepted");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "read_state: truncated state");
    }
  }
  SUBCASE("a pair naming an unknown particle") {
    std::string damaged = bytes;
    // The last pair's upper id sits just before the history array: make it an id nobody has.
    const std::size_t history_bytes = sim.neighbor_list().size() * sizeof(HertzModel::History);
    REQUIRE(sim.neighbor_list().size() > 0);
    const std::size_t at = damaged.size() - history_bytes - sizeof(std::uint32_t);
    const std::uint32_t bogus = 123456789;
    damaged.replace(at, sizeof bogus, reinterpret_cast<const char*>(&bogus), sizeof bogus);
    std::istringstream in(damaged);
    CHECK_THROWS_AS(sim.read_state(in), std::runtime_error);
  }
  SUBCASE("a pair listed twice") {
    std::string damaged = bytes;
    // The blob ends with the lower ids, the upper ids and the histories of the pairs (list order):
    // give a pair the partner of the pair before it in its row.
    const std::size_t pairs = sim.neighbor_list().size();
    const std::size_t history_bytes = pairs * sizeof(HertzModel::History);
    const std::size_t upper_at = damaged.size() - history_bytes - pairs * sizeof(std::uint32_t);
    const std::size_t lower_at = upper_at - pairs * sizeof(std::uint32_t);
    const auto id_at = [&](std::size_t at, std::size_t k) {
      std::uint32_t x = 0;
      std::memcpy(&x, damaged.data() + at + k * sizeof x, sizeof x);
      return x;
    };
    std::size_t k = 1;
    while (k < pairs && id_at(lower_at, k) != id_at(lower_at, k - 1)) ++k;
    REQUIRE(k < pairs);   // a row with two pairs
    const std::uint32_t partner = id_at(upper_at, k - 1);
    REQUIRE(partner != id_at(upper_at, k));
    damaged.replace(upper_at + k * sizeof partner, sizeof partner, reinterpret_cast<const char*>(&partner),
                    sizeof partner);
    std::istringstream in(damaged);
    try {
      sim.read_state(in);
      FAIL("accepted");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "read_state: the pair of ids " + std::to_string(id_at(lower_at, k)) + " and " +
                                         std::to_string(partner) + " is listed twice");
    }
  }
  CHECK(sim.state_checksum() == before);
  sim.run(10);   // still usable
  CHECK(sim.step_count() == 60);
}

TEST_CASE("read_state's pair list: a pair listed twice is found wherever it repeats in its row") {
  // Particles at indices 0, 1, 2 with ids 5, 1, 2. Row 0 (index 0, id 5) holds both pairs with
  // id 5, though id 5 is their upper member; the repeat is not next to its twin.
  const std::vector<std::uint32_t> id{5, 1, 2}, rank = id_ranks(id);
  const auto list_of = [&](std::vector<std::uint32_t> lower, std::vector<std::uint32_t> upper) {
    return detail::state_io::list_from_ids(id, rank, lower, upper);
  };
  CHECK(list_of({1, 2}, {5, 5}).size() == 2);
  CHECK_THROWS_WITH_AS(list_of({1, 2, 1}, {5, 5, 5}), "read_state: the pair of ids 1 and 5 is listed twice",
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(list_of({1, 1}, {5, 5}), "read_state: the pair of ids 1 and 5 is listed twice",
                       std::runtime_error);
}
