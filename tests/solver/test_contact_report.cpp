// Simulation::for_each_contact reports what the force loops recorded at the last step taken: every
// contact within reach, van der Waals across a gap included, with the forces the step added up.
// Checked against the vdW law itself, against the solver's own force sums (bit for bit, summed in
// the gather's order), across the scalar and batched loops and thread counts, and across a resume.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string_view>
#include <tuple>
#include <vector>

#include <dempack/contact/cohesion/vdw.hpp>
#include <dempack/contact/models.hpp>
#include <dempack/solver/simulation.hpp>

#include "solver/beds.hpp"
#include "solver/user_laws.hpp"
#include "support/same_bits.hpp"
#include "support/thread_count.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {


/// One reported contact, keyed by ids (j: the partner's id, or -1 - w for wall w).
struct Reported {
  std::uint32_t i = 0;
  long j = 0;
  PairForce f;

  friend bool operator<(const Reported& a, const Reported& b) { return std::tie(a.i, a.j) < std::tie(b.i, b.j); }
  bool same(const Reported& o) const {
    return i == o.i && j == o.j && same_bits(f.force, o.f.force) && same_bits(f.torque_i, o.f.torque_i) &&
           same_bits(f.torque_j, o.f.torque_j) && same_bits(f.normal_force, o.f.normal_force) &&
           f.touching == o.f.touching;
  }
};

template <class Sim>
std::vector<Reported> reported(const Sim& sim) {
  std::vector<Reported> out;
  const auto& p = sim.particles();
  sim.for_each_contact([&](std::size_t i, long j, const PairForce& f) {
    out.push_back({p.id[i], j >= 0 ? static_cast<long>(p.id[static_cast<std::size_t>(j)]) : j, f});
  });
  std::sort(out.begin(), out.end());
  return out;
}

bool same_reports(const std::vector<Reported>& a, const std::vector<Reported>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!a[k].same(b[k])) return false;
  return true;
}

using Batched = HertzSjkrVdwModel;
using Scalar = ContactModel<Hertz, TangentialHistory, CohesionSum<SimplifiedJkr, UserVanDerWaals>, RollingCdt>;

/// A bed of colliding spheres under gravity with sJKR and a van der Waals range widened to 2 um
/// (the default, 10 nm, is rarely within reach in a short test), so that many pairs and walls
/// pull across a gap.
struct CohesiveBed {
  Material m = soft_material();
  Box box{Vec3::Zero(), Vec3(1.2e-3, 1.2e-3, 1.2e-3)};
  ParticleSystem start;
  SimulationConfig config;
  explicit CohesiveBed(int count = 300) {
    BedSpec spec;
    spec.count = count;   // 300: above the size at which the solver starts threads
    spec.speed = 0.3;
    spec.spin = 500;
    spec.seed = 21;
    start = random_bed(spec, box, m);
    config.dt = 4e-7;
    config.gravity = Vec3(0, 0, -9.81);
    config.options.vdw_cutoff_factor = 2e4;   // h_max = 2 um
  }
};

}  // namespace

TEST_CASE("for_each_contact: a pair and a wall at a small gap are reported with the van der Waals force, not touching") {
  const Material m = Material::table1_iron();
  const double r = 75e-6, gap = 5e-9;   // h_min = 0.1 nm < gap < h_max = 10 nm
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem p;
  p.add(Vec3(0.5e-3, 0.5e-3, 0.5e-3), r, m);                          // id 0
  p.add(Vec3(0.5e-3 + 2 * r + gap, 0.5e-3, 0.5e-3), r, m);            // id 1, along +x
  p.add(Vec3(0.2e-3, 0.5e-3, r + gap), r, m);                         // id 2, above the floor (wall 4)
  SimulationConfig config;
  config.dt = 1e-9;
  config.gravity = Vec3::Zero();
  Simulation<HertzVdwModel> sim({m}, 0, p, box, config);
  const auto& vdw = sim.pair_params(0, 0).cohesion;

  const auto check = [&] {
    const auto& q = sim.particles();
    int pairs = 0, walls = 0;
    sim.for_each_contact([&](std::size_t i, long j, const PairForce& f) {
      CHECK_FALSE(f.touching);
      CHECK(f.normal_force < 0);   // attraction
      if (j >= 0) {
        ++pairs;
        const auto js = static_cast<std::size_t>(j);
        const Vec3 d = q.position[i] - q.position[js];
        const double h = -(q.radius[i] + q.radius[js] - d.norm());
        const double expected = VanDerWaals::pair_force_at(vdw.hamaker_constant, h, q.radius[i], q.radius[js]);
        CHECK(std::abs(f.normal_force - expected) <= 1e-12 * std::abs(expected));
        CHECK((f.force - f.normal_force * d.normalized()).norm() <= 1e-12 * std::abs(expected));
        CHECK(f.torque_i.norm() == 0);
        CHECK(f.torque_j.norm() == 0);
      } else {
        ++walls;
        CHECK(j == -1 - 4);
        CHECK(q.id[i] == 2);
        const double h = -(q.radius[i] - box.wall_distance(4, q.position[i]));
        const double expected = VanDerWaals::wall_force_at(vdw.hamaker_constant, h, q.radius[i]);
        CHECK(std::abs(f.normal_force - expected) <= 1e-12 * std::abs(expected));
        CHECK(f.force.z() == doctest::Approx(f.normal_force).epsilon(1e-15));
      }
    });
    CHECK(pairs == 1);
    CHECK(walls == 1);
    CHECK(sim.diagnostics().contacts.pairs == 0);   // nothing touches
    CHECK(sim.diagnostics().contacts.walls == 0);
  };
  SUBCASE("the set-up evaluation") { check(); }
  SUBCASE("after steps: the forces at the positions the last step evaluated") {
    sim.run(50);
    check();
  }
}

TEST_CASE("for_each_contact: the reported forces are those the step added up, bit for bit") {
  const CohesiveBed bed;
  Simulation<Batched> sim({bed.m}, 0, bed.start, bed.box, bed.config);
  int gap_pairs = 0, gap_walls = 0, touching_pairs = 0, touching_walls = 0, gap_not_pulling = 0;
  for (int round = 0; round < 6; ++round) {
    sim.run(round == 0 ? 1 : 300);
    const auto& p = sim.particles();
    const std::size_t n = p.size();
    // Each particle's contributions as the gather takes them: pairs by the partner's id, then walls
    // in wall order, then gravity.
    struct Part {
      long key;
      Vec3 force, torque;
    };
    std::vector<std::vector<Part>> pair_parts(n), wall_parts(n);
    std::uint64_t touching[2] = {0, 0};
    sim.for_each_contact([&](std::size_t i, long j, const PairForce& f) {
      const bool wall = j < 0;
      touching[wall] += f.touching;
      gap_not_pulling += !f.touching && !(f.normal_force < 0);   // within reach across a gap: vdW pulls
      if (wall) {
        wall_parts[i].push_back({-1 - j, f.force, f.torque_i});
        (f.touching ? touching_walls : gap_walls) += 1;
        return;
      }
      const auto js = static_cast<std::size_t>(j);
      pair_parts[i].push_back({p.id[js], f.force, f.torque_i});
      pair_parts[js].push_back({p.id[i], -f.force, f.torque_j});
      (f.touching ? touching_pairs : gap_pairs) += 1;
    });
    CHECK(touching[0] == sim.diagnostics().contacts.pairs);
    CHECK(touching[1] == sim.diagnostics().contacts.walls);
    int bad = 0;
    for (std::size_t q = 0; q < n; ++q) {
      auto& parts = pair_parts[q];
      std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.key < b.key; });
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      for (const Part& s : parts) {
        force += s.force;
        torque += s.torque;
      }
      for (const Part& s : wall_parts[q]) {   // reported in wall order
        force += s.force;
        torque += s.torque;
      }
      force += p.mass[q] * sim.config().gravity;
      bad += !(same_bits(force, p.force[q]) && same_bits(torque, p.torque[q]));
    }
    CHECK(bad == 0);
  }
  // The run saw every kind of contact the records hold.
  CHECK(touching_pairs > 300);
  CHECK(touching_walls > 100);
  CHECK(gap_pairs > 20);
  CHECK(gap_walls > 5);
  CHECK(gap_not_pulling == 0);
}

TEST_CASE("for_each_contact: the pairs out of reach are not reported, every pair within reach is") {
  const CohesiveBed bed;
  Simulation<Batched> sim({bed.m}, 0, bed.start, bed.box, bed.config);
  sim.run(900);
  const auto& p = sim.particles();
  const auto& list = sim.neighbor_list();
  const auto prm = sim.pair_params(0, 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> expected, got;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::uint32_t i = list.i()[k], j = list.j()[k];
    const double reach = p.radius[i] + p.radius[j] + Batched::range(prm, p.radius[i], p.radius[j]);
    if ((p.position[i] - p.position[j]).squaredNorm() < reach * reach) expected.emplace_back(i, j);
  }
  sim.for_each_contact([&](std::size_t i, long j, const PairForce&) {
    if (j >= 0) got.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  });
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  CHECK(list.size() > expected.size());   // some listed pairs are out of reach
  CHECK(got == expected);
}

TEST_CASE("for_each_contact: the same records from the scalar and the batched loops, on 1 and 2 threads") {
  const CohesiveBed bed;
  const auto run = [&]<class Model>(int threads) {
    ThreadCount tc(threads);
    Simulation<Model> sim({bed.m}, 0, bed.start, bed.box, bed.config);
    sim.run(700);
    return reported(sim);
  };
#if defined(DEMPACK_HAVE_PACKS)
  static_assert(detail::batched_model<Batched> && !detail::batched_model<Scalar>);
#endif
  const auto reference = run.operator()<Scalar>(1);
  CHECK(reference.size() > 200);
  CHECK(same_reports(run.operator()<Batched>(1), reference));
  CHECK(same_reports(run.operator()<Batched>(2), reference));
  CHECK(same_reports(run.operator()<Scalar>(2), reference));
}

TEST_CASE("for_each_contact after read_state: the same contacts as the uninterrupted run, the same bits after a step") {
  const CohesiveBed bed;
  Simulation<Batched> original({bed.m}, 0, bed.start, bed.box, bed.config);
  original.run(600);
  std::stringstream blob;
  original.write_state(blob);
  Simulation<Batched> resumed({bed.m}, 0, bed.start, bed.box, bed.config);
  resumed.read_state(blob);
  // The blob has no records: until the next step they come from an evaluation at the restored
  // state (see Simulation::read_state), with the same contacts and touching flags.
  const auto a = reported(original), b = reported(resumed);
  REQUIRE(a.size() == b.size());
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) differ += a[k].i != b[k].i || a[k].j != b[k].j || a[k].f.touching != b[k].f.touching;
  CHECK(differ == 0);
  CHECK(a.size() > 200);
  // The dynamics were not touched: the next steps are the uninterrupted run's, records included.
  original.run(3);
  resumed.run(3);
  CHECK(bitwise_equal_states(original.particles(), resumed.particles()));
  CHECK(same_reports(reported(original), reported(resumed)));
}

TEST_CASE("for_each_contact: a run taken in pieces reports and moves as one run, in both loops") {
  // Only the last step of each run() records; the steps before it run the loops with nothing to
  // record. Splitting a run must change neither the dynamics nor the last step's records.
  const CohesiveBed bed;
  const auto compare = [&]<class Model>() {
    Simulation<Model> whole({bed.m}, 0, bed.start, bed.box, bed.config);
    whole.run(700);
    Simulation<Model> pieces({bed.m}, 0, bed.start, bed.box, bed.config);
    pieces.run(350);
    pieces.run(349);
    pieces.run(1);
    CHECK(bitwise_equal_states(whole.particles(), pieces.particles()));
    const auto a = reported(whole);
    CHECK(a.size() > 200);
    CHECK(same_reports(a, reported(pieces)));
    return whole.particles();
  };
  const ParticleSystem scalar = compare.operator()<Scalar>();
  const ParticleSystem batched = compare.operator()<Batched>();
  CHECK(bitwise_equal_states(scalar, batched));
}
