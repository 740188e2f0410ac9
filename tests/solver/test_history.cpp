// Contact history across neighbour rebuilds (issue 3 item 3): the tangential displacement of a
// pair is keyed by the particles' ids, so a rebuild that re-sorts the particles carries it over
// unchanged; and the two history rules (reset on separation, LIGGGHTS 3.8's keep-until-rebuild).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <cstdint>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/solver/simulation.hpp>

#include "solver/beds.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

struct PairSample {
  bool touching = false;
  Vec3 tangential = Vec3::Zero();   // tangential part of the force on the lower id, N
  double normal = 0;                // normal force, N
};

/// The contact between ids 0 and 1, as for_each_contact reports it.
template <class Sim>
PairSample sample_pair(const Sim& sim) {
  PairSample s;
  const auto& p = sim.particles();
  sim.for_each_contact([&](std::size_t i, long j, const PairForce& f) {
    if (j < 0) return;
    const auto a = p.id[i], b = p.id[static_cast<std::size_t>(j)];
    if (!((a == 0 && b == 1) || (a == 1 && b == 0))) return;
    const Vec3 n = (p.position[i] - p.position[static_cast<std::size_t>(j)]).normalized();
    s.touching = f.touching;
    s.normal = f.normal_force;
    s.tangential = f.force - f.force.dot(n) * n;
  });
  return s;
}

std::size_t index_of(const ParticleSystem& p, std::uint32_t id) {
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.id[q] == id) return q;
  return p.size();
}

}  // namespace

TEST_CASE("a sliding contact's tangential force is continuous across a rebuild that re-sorts the particles") {
  // Two iron spheres held together by van der Waals attraction (no gravity) slide past each other;
  // a third, far away, is moved across the grid to force a rebuild that changes everyone's index.
  const Material m = Material::table1_iron();
  const double r = 75e-6;
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem start;
  start.add(Vec3(0.5e-3, 0.5e-3, 0.5e-3), r, m, 0, Vec3(0, 0.02, 0));                    // id 0
  start.add(Vec3(0.5e-3 - (2 * r - 3e-9), 0.5e-3, 0.5e-3), r, m, 0, Vec3(0, -0.02, 0));   // id 1
  start.add(Vec3(0.5e-3, 0.9e-3, 0.5e-3), r, m);                                          // id 2, a tracer
  SimulationConfig config;
  config.dt = 1e-9;
  config.gravity = Vec3::Zero();
  Simulation<HertzSjkrVdwModel> steady({m}, 0, start, box, config);
  Simulation<HertzSjkrVdwModel> moved({m}, 0, start, box, config);
  const double mu = m.friction;

  const std::uint64_t rebuild_at = 300, total = 600;
  std::vector<PairSample> a, b;
  std::size_t index_before = 0, index_after = 0;
  for (std::uint64_t s = 0; s < total; ++s) {
    if (s == rebuild_at) {
      index_before = index_of(moved.particles(), 0);
      // From after the pair in cell order (larger y) to before it.
      moved.particles().position[index_of(moved.particles(), 2)] = Vec3(0.5e-3, 0.1e-3, 0.5e-3);
    }
    steady.step();
    moved.step();
    if (s == rebuild_at) index_after = index_of(moved.particles(), 0);
    a.push_back(sample_pair(steady));
    b.push_back(sample_pair(moved));
  }
  // The tracer's jump made exactly one rebuild, and it moved the pair in memory.
  REQUIRE(steady.diagnostics().neighbor_rebuilds == 0);
  REQUIRE(moved.diagnostics().neighbor_rebuilds == 1);
  CHECK(index_before != index_after);
  // The contact is sliding around the rebuild (the spring is at the Coulomb limit), so the history
  // carries a large tangential displacement.
  const PairSample& at = b[rebuild_at];
  REQUIRE(at.touching);
  CHECK(at.tangential.norm() > 0.9 * mu * at.normal);
  for (std::uint64_t s = 0; s < total; ++s) {
    INFO("step " << s);
    REQUIRE(b[s].touching);
    // Bitwise: the rebuild changed nothing for the pair (the same bits as the run without it).
    CHECK(a[s].tangential.x() == b[s].tangential.x());
    CHECK(a[s].tangential.y() == b[s].tangential.y());
    CHECK(a[s].tangential.z() == b[s].tangential.z());
    CHECK(a[s].normal == b[s].normal);
  }
  // And continuous across it: no jump beyond the step-to-step change of the neighbouring steps.
  const double jump = (b[rebuild_at + 1].tangential - b[rebuild_at].tangential).norm();
  const double before = (b[rebuild_at].tangential - b[rebuild_at - 1].tangential).norm();
  CHECK(jump <= 2 * before + 1e-3 * at.tangential.norm());
}

namespace {

/// Two spheres rattling between each other and two walls in a narrow box (no gravity): they
/// touch, separate and touch again many times, with spin making each contact slide.
struct Rattle {
  Material m = soft_material();   // e = 0.9 below: many touches before the motion dies
  Box box;
  ParticleSystem start;
  Rattle() {
    m.restitution = 0.9;
    const double r = 75e-6, free = 0.04 * r;
    box = Box{Vec3(-2 * r - free, -1e-3, -1e-3), Vec3(2 * r + free, 1e-3, 1e-3)};
    start.add(Vec3(r + 0.5 * free, 0, 0), r, m, 0, Vec3(-0.1, 0, 0), Vec3(0, 0, 800));   // id 0
    start.add(Vec3(-r - 0.5 * free, 0, 0), r, m, 0, Vec3(0.1, 0, 0), Vec3(0, 0, -300));  // id 1
  }
  SimulationConfig config(bool keep, bool every_step) const {
    SimulationConfig c;
    c.dt = 2e-7;
    c.gravity = Vec3::Zero();
    c.skin = 75e-6;   // 1 R: no rebuild ever happens on its own
    c.options.keep_history_until_rebuild = keep;
    c.rebuild_every_step = every_step;
    return c;
  }
};

/// Number of separate touches of the pair (ids 0, 1) over `steps`.
template <class Sim>
int count_touches(Sim& sim, std::uint64_t steps) {
  int touches = 0;
  bool was = false;
  for (std::uint64_t s = 0; s < steps; ++s) {
    sim.step();
    const bool now = sample_pair(sim).touching;
    if (now && !was) ++touches;
    was = now;
  }
  return touches;
}

}  // namespace

TEST_CASE("history rules: reset on separation (default) against LIGGGHTS 3.8's keep-until-rebuild") {
  const Rattle r;
  const std::uint64_t steps = 5000;
  Simulation<HertzModel> reset({r.m}, 0, r.start, r.box, r.config(false, false));
  Simulation<HertzModel> keep({r.m}, 0, r.start, r.box, r.config(true, false));
  Simulation<HertzModel> keep_every({r.m}, 0, r.start, r.box, r.config(true, true));
  const int touches = count_touches(reset, steps);
  count_touches(keep, steps);
  count_touches(keep_every, steps);
  REQUIRE(touches >= 3);
  REQUIRE(reset.diagnostics().neighbor_rebuilds == 0);
  REQUIRE(keep.diagnostics().neighbor_rebuilds == 0);
  // Keep-until-rebuild with no rebuild: a re-touching pair starts from its stale displacement, so
  // the runs part (LIGGGHTS 3.8's behaviour, formulas.md 4.7).
  CHECK_FALSE(bitwise_equal_states(reset.particles(), keep.particles()));
  // With a rebuild at every step the stale history is dropped as soon as the pair does not touch
  // at a rebuild, which is what resetting on separation does: the same bits.
  CHECK(bitwise_equal_states(reset.particles(), keep_every.particles()));
}

TEST_CASE("the set-up evaluation advances no history: its tangential force is the damping alone, whatever dt") {
  // Two touching spheres sliding past each other, zero history. LIGGGHTS' set-up evaluation
  // (shearupdate = 0) takes the stored spring, here zero: F_t = -gamma_t v_t, with no k_t v_t dt
  // increment (formulas.md 4.1). So the initial forces must not depend on dt; with the increment
  // they would differ by k_t |v_t| (dt2 - dt1), about 4e-6 N here, against a damping force of 1e-4 N.
  const Material m = Material::table1_iron();
  const double r = 75e-6;
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem start;
  start.add(Vec3(0.5e-3, 0.5e-3, 0.5e-3), r, m, 0, Vec3(0, 0.02, 0));
  start.add(Vec3(0.5e-3 - (2 * r - 3e-9), 0.5e-3, 0.5e-3), r, m, 0, Vec3(0, -0.02, 0));
  const auto initial_force_on_0 = [&](double dt) {
    SimulationConfig config;
    config.dt = dt;
    config.gravity = Vec3::Zero();
    const Simulation<HertzModel> sim({m}, 0, start, box, config);
    return sim.particles().force[index_of(sim.particles(), 0)];
  };
  const Vec3 f1 = initial_force_on_0(1e-9), f2 = initial_force_on_0(3e-9);
  CHECK(f1.x() > 0);                         // the normal push on id 0 (at larger x)
  CHECK(f1.y() < 0);                         // damping against its +y slip
  CHECK(std::abs(f1.y()) > 1e-5);            // a force to see, far above the 4e-6 N an increment would add
  CHECK(f1 == f2);                           // the same bits for any dt: no increment
}

namespace {

/// The field of the InputError that building a one-sphere simulation of `Model` with these options
/// throws ("" if none): the checks of options against the law, before any work.
template <class Model>
std::string refused_field(const ContactOptions& options) {
  const Material m = Material::table1_iron();
  ParticleSystem start;
  start.add(Vec3(0.5e-3, 0.5e-3, 0.5e-3), 75e-6, m);
  SimulationConfig config;
  config.dt = 1e-9;
  config.options = options;
  try {
    Simulation<Model>({m}, 0, start, Box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)}, config);
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST_CASE("LIGGGHTS 3.8's history rule is refused with JKR, whose bonds hold beyond overlap") {
  ContactOptions o;
  o.keep_history_until_rebuild = true;
  CHECK(refused_field<HertzJkrModel>(o) == "options.keep_history_until_rebuild");
  CHECK(refused_field<HertzSjkrModel>(o).empty());
}

TEST_CASE("limitForce is refused with JKR, whose tension is physical (a clamp at 0 would cut the adhesion)") {
  ContactOptions o;
  o.limit_force = true;
  CHECK(refused_field<HertzJkrModel>(o) == "options.limit_force");
  CHECK(refused_field<HertzSjkrModel>(o).empty());
  CHECK(refused_field<HookeModel>(o).empty());
}

namespace {

/// Two iron spheres apart at rest in a 1 mm box without gravity, after 10 quiet steps: a run to
/// spoil by hand, as a diverging one would be.
Simulation<HertzModel> two_spheres_at_rest() {
  const Material m = Material::table1_iron();
  ParticleSystem start;
  start.add(Vec3(0.3e-3, 0.5e-3, 0.5e-3), 75e-6, m);
  start.add(Vec3(0.7e-3, 0.5e-3, 0.5e-3), 75e-6, m);
  SimulationConfig config;
  config.dt = 1e-8;
  config.gravity = Vec3::Zero();
  Simulation<HertzModel> sim({m}, 0, start, Box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)}, config);
  sim.run(10);
  return sim;
}

}  // namespace

TEST_CASE("a particle whose position became NaN stops the run (the skin check keeps the NaN)") {
  Simulation<HertzModel> sim = two_spheres_at_rest();
  const std::uint32_t id = sim.particles().id[0];
  const std::uint64_t step = sim.step_count() + 1;   // the first step of the run
  sim.particles().velocity[0].x() = std::numeric_limits<double>::quiet_NaN();
  std::string what;
  try {
    sim.run(10);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  // Named by its id (the index in the cell-sorted order means nothing to the caller).
  CHECK(what == "particle id " + std::to_string(id) +
                    " has a non-finite position in step " + std::to_string(step) +
                    " (x = nan; the run diverged; try a smaller dt)");
}

TEST_CASE("a sphere driven through a wall stops the run at the next rebuild, naming it") {
  Simulation<HertzModel> sim = two_spheres_at_rest();
  // Set past the floor as one step far too long for its speed would leave it.
  const std::size_t q = sim.particles().id[0] == 1 ? 0 : 1;
  sim.particles().position[q].z() = -0.1e-3;
  std::string what;
  try {
    sim.run(10);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  CHECK(what == "particle id 1 left the box in step 11: its centre z = -0.0001 m is beyond the wall at 0 m "
                "(the run diverged; try a smaller dt)");
  // That step had begun: the simulation neither runs on nor saves a state half-way through it.
  std::ostringstream blob;
  CHECK_THROWS_AS(sim.write_state(blob), std::logic_error);
  CHECK_THROWS_AS(sim.run(1), std::logic_error);
  // A saved state makes it whole again.
  Simulation<HertzModel> good = two_spheres_at_rest();
  std::stringstream saved;
  good.write_state(saved);
  sim.read_state(saved);
  CHECK(sim.state_checksum() == good.state_checksum());
  sim.run(5);
  good.run(5);
  CHECK(sim.state_checksum() == good.state_checksum());
}

TEST_CASE("a vdW cut-off factor that would leave touching pairs unlisted is refused by the solver") {
  const Material m = Material::table1_iron();
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem start;
  start.add(Vec3(0.5e-3, 0.5e-3, 0.5e-3), 75e-6, m);
  SimulationConfig config;
  config.dt = 1e-8;
  for (const double f : {0.5, -1e5, std::numeric_limits<double>::quiet_NaN()}) {
    CAPTURE(f);
    config.options.vdw_cutoff_factor = f;
    CHECK_THROWS_AS(Simulation<HertzVdwModel>({m}, 0, start, box, config), InputError);
  }
}
