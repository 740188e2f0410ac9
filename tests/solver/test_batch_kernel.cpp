// The four-at-a-time loops (solver/detail/batch_kernel.inc, AVX2 and portable) against the scalar
// loop that calls each model's evaluate() one contact at a time: for every row of the model table
// (and one without friction or rolling), for pairs and walls, the forces, torques, history and
// diagnostics must be the same bits. The theory: each lane performs the scalar law's IEEE
// operations in the same order (the law is one source, a template over the value type). The
// inputs are drawn to reach every branch of the laws: apart, in the van der Waals range, touching,
// sticking and sliding, spinning or not, limitForce and sjkr2 on and off, one or two materials.
#include <doctest/doctest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/contact/rolling/none.hpp>
#include <dempack/contact/tangential/none.hpp>
#include <dempack/solver/force_loop.hpp>
#include <dempack/solver/simulation.hpp>

#include "solver/beds.hpp"
#include "solver/user_laws.hpp"
#include "support/same_bits.hpp"

using namespace dempack;
using dempack::test::same_bits;
using dempack::test::TestRng;

namespace {

/// Same bits of every state (a law without state has none to compare).
template <class History>
bool same_history(const History& a, const History& b) {
  if constexpr (requires { a.tangential.displacement; }) {
    return same_bits(a.tangential.displacement, b.tangential.displacement);
  } else {
    return true;
  }
}

struct Options {
  bool two_materials = false;
  bool keep = false;
  bool limit_force = false;
  bool sjkr2 = false;
};

std::vector<Material> materials_for(bool two) {
  Material a = Material::table1_iron();
  a.cohesion_energy_density = 3e7;   // sJKR visible against the elastic force
  if (!two) return {a};
  Material b = a;
  b.young_modulus = 70e9;
  b.density = 2700;
  b.restitution = 0.5;
  b.friction = 0.3;
  b.rolling_friction = 1e-3;
  b.hamaker_constant = 4e-19;
  return {a, b};
}

/// A cloud of random pairs and a particle system: separations from well apart to deep overlap,
/// velocities and spins from zero to large, histories from zero to beyond the Coulomb limit.
struct PairCase {
  ParticleSystem p;
  std::vector<std::uint32_t> i, j, param, slot_i, slot_j;
  std::vector<double> reach2, reff, meff, constant;
  std::size_t materials = 1;
};

template <class Model>
PairCase make_pairs(const std::vector<Material>& mats, const std::vector<typename Model::Params>& table, int pairs,
                    std::uint64_t seed) {
  TestRng rng{seed};
  PairCase c;
  c.materials = mats.size();
  for (int k = 0; k < pairs; ++k) {
    const double ri = rng.uniform(30e-6, 110e-6), rj = rng.uniform(30e-6, 110e-6);
    const auto mi = static_cast<std::uint16_t>(rng.next() % mats.size());
    const auto mj = static_cast<std::uint16_t>(rng.next() % mats.size());
    Vec3 n(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    n.normalize();
    // Gap: deep overlap, slight overlap, exact contact, within the vdW range, beyond.
    double gap = 0;
    switch (rng.next() % 6) {
      case 0: gap = -rng.uniform(0, 2e-6); break;
      case 1: gap = -rng.uniform(0, 2e-9); break;
      case 2: gap = rng.uniform(0, 2e-10); break;
      case 3: gap = rng.uniform(0, 1.2e-8); break;
      case 4: gap = rng.uniform(1e-8, 5e-6); break;
      default: gap = -rng.uniform(0, 5e-8); break;
    }
    const Vec3 xi(rng.uniform(0, 1e-3), rng.uniform(0, 1e-3), rng.uniform(0, 1e-3));
    const Vec3 xj = xi - (ri + rj + gap) * n;
    const double speed = (rng.next() % 4 == 0) ? 0.0 : rng.uniform(0, 0.5);
    const Vec3 vi = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 vj = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double spin = (rng.next() % 4 == 0) ? 0.0 : rng.uniform(0, 3e3);
    const Vec3 wi = spin * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 wj = (rng.next() % 5 == 0) ? wi : Vec3(spin * Vec3(rng.uniform(-1, 1), 0, rng.uniform(-1, 1)));
    const auto a = static_cast<std::uint32_t>(c.p.size());
    c.p.add(xi, ri, mats[mi], mi, vi, wi);
    c.p.add(xj, rj, mats[mj], mj, vj, wj);
    c.i.push_back(a);
    c.j.push_back(a + 1);
    c.slot_i.push_back(static_cast<std::uint32_t>(2 * k + 1));   // any one-to-one placement
    c.slot_j.push_back(static_cast<std::uint32_t>(2 * k));
    const auto idx = static_cast<std::uint32_t>(mi * mats.size() + mj);
    c.param.push_back(idx);
    const double reach = ri + rj + Model::range(table[idx], ri, rj);
    c.reach2.push_back(reach * reach);
    const double r_eff = effective(ri, rj);
    const double m_eff = effective(c.p.mass[a], c.p.mass[a + 1]);
    c.reff.push_back(r_eff);
    c.meff.push_back(m_eff);
    c.constant.push_back(normal_constant<Model>(table[idx], r_eff, m_eff));
  }
  return c;
}

template <class History>
std::vector<History> random_history(int n, std::uint64_t seed) {
  TestRng rng{seed};
  std::vector<History> h(static_cast<std::size_t>(n));
  if constexpr (requires(History x) { x.tangential.displacement; }) {
    for (auto& s : h) {
      const double scale = (rng.next() % 3 == 0) ? 0.0 : (rng.next() % 2 ? 1e-12 : 1e-7);   // 1e-7: sliding
      s.tangential.displacement = scale * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    }
  }
  return h;
}

template <class Model>
std::vector<typename Model::Params> table_for(const std::vector<Material>& mats, const Options& o) {
  ContactOptions co;
  co.keep_history_until_rebuild = o.keep;
  co.limit_force = o.limit_force;
  co.sjkr2_area = o.sjkr2;
  std::vector<typename Model::Params> t;
  for (const auto& a : mats)
    for (const auto& b : mats) t.push_back(Model::make(a, b, co));
  return t;
}

struct PairResult {
  std::vector<ForceSlot> out;
  std::vector<std::uint8_t> active;
  std::vector<double> normal_force;   // the records for_each_contact reports from
  std::vector<std::uint8_t> touching;
  ContactTally tally;

  /// Same bits of pair k's slots and records.
  bool same_pair(const PairResult& o, std::size_t k) const {
    return active[k] == o.active[k] && same_bits(normal_force[k], o.normal_force[k]) && touching[k] == o.touching[k] &&
           same_bits(out[2 * k].force, o.out[2 * k].force) && same_bits(out[2 * k].torque, o.out[2 * k].torque) &&
           same_bits(out[2 * k + 1].force, o.out[2 * k + 1].force) &&
           same_bits(out[2 * k + 1].torque, o.out[2 * k + 1].torque);
  }
};

template <class Model, bool Update, class Kernel>
PairResult run_pairs(const PairCase& c, const std::vector<typename Model::Params>& table,
                     std::vector<typename Model::History>& history, bool reset, Kernel kernel) {
  const std::size_t n = c.i.size();
  PairInputs<typename Model::Params> in{c.i.data(),      c.j.data(),      c.reach2.data(),   table.data(),
                                        c.param.data(),  c.reff.data(),   c.meff.data(),     c.constant.data(),
                                        c.slot_i.data(), c.slot_j.data(), c.materials == 1};
  PairResult r;
  r.out.assign(2 * n, ForceSlot{Vec3::Constant(7), Vec3::Constant(7)});
  r.active.assign(n, 1);
  r.normal_force.assign(n, 7.0);   // every pair's record written: the evaluated ones, and zero for the others
  r.touching.assign(n, 7);
  r.tally = kernel(c.p, in, history.data(), r.out.data(), PairRecords{r.normal_force.data(), r.touching.data()},
                   r.active.data(), reset, 1e-8, std::size_t{0}, n);
  return r;
}

template <class Model>
void check_pairs(const Options& o, std::uint64_t seed) {
  using History = typename Model::History;
  const auto mats = materials_for(o.two_materials);
  const auto table = table_for<Model>(mats, o);
  const int n = 1003;   // not a multiple of 4 or of the block
  const PairCase c = make_pairs<Model>(mats, table, n, seed);
  const auto start = random_history<History>(n, seed + 1);
  const bool reset = !o.keep;

  const auto scalar = [](auto&&... a) { return compute_pair_forces_scalar<Model, true>(a...); };
  auto h_ref = start;
  const PairResult ref = run_pairs<Model, true>(c, table, h_ref, reset, scalar);
  REQUIRE(ref.tally.pairs > 50);
  // The records hold what the law gave each pair: vdW pairs across a gap among them where the
  // model has a range.
  int gap_pairs = 0, wrong = 0;
  for (int k = 0; k < n; ++k) {
    const auto s = static_cast<std::size_t>(k);
    wrong += ref.touching[s] > 1 || (!ref.active[s] && (ref.normal_force[s] != 0 || ref.touching[s] != 0));
    gap_pairs += ref.active[s] && !ref.touching[s] && ref.normal_force[s] != 0;
  }
  CHECK(wrong == 0);
  // (A law that defines the contact, JKR, acts beyond touching only while it holds the contact,
  // which its records then report as touching.)
  if (Model::range(table[0], 50e-6, 50e-6) > 0 && !detail::DefinesContact<typename Model::Cohesion>)
    CHECK(gap_pairs > 20);

  const auto compare = [&](const char* which, auto kernel) {
    INFO(which);
    auto h = start;
    const PairResult got = run_pairs<Model, true>(c, table, h, reset, kernel);
    CHECK(got.tally.pairs == ref.tally.pairs);
    CHECK(same_bits(got.tally.max_overlap_ratio, ref.tally.max_overlap_ratio));
    int bad = 0;
    for (int k = 0; k < n; ++k) {
      const auto s = static_cast<std::size_t>(k);
      bad += !(got.same_pair(ref, s) && same_history(h[s], h_ref[s]));
    }
    CHECK(bad == 0);
  };
#if defined(DEMPACK_HAVE_AVX512_LOOPS)
  if (detail::cpu_has_avx512())
    compare("AVX-512VL", [](auto&&... a) { return detail::avx512::pair_forces_batched<Model, true>(a...); });
#endif
#if defined(DEMPACK_HAVE_AVX2_PACK)
  if (detail::cpu_has_avx2())
    compare("AVX2", [](auto&&... a) { return detail::avx2::pair_forces_batched<Model, true>(a...); });
#endif
#if defined(DEMPACK_HAVE_PACKS)
  compare("portable pack", [](auto&&... a) { return detail::portable::pair_forces_batched<Model, true>(a...); });
#endif
  compare("dispatch", [](auto&&... a) { return compute_pair_forces<Model, true>(a...); });
  // The set-up evaluation reads the history without writing it.
  auto h_read = start;
  const PairResult read_only = run_pairs<Model, false>(
      c, table, h_read, reset, [](auto&&... a) { return compute_pair_forces<Model, false>(a...); });
  auto h_read_ref = start;
  const PairResult read_only_ref = run_pairs<Model, false>(
      c, table, h_read_ref, reset, [](auto&&... a) { return compute_pair_forces_scalar<Model, false>(a...); });
  int bad = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
    bad += !(same_history(h_read[k], start[k]) && read_only.same_pair(read_only_ref, k));
  CHECK(bad == 0);
}

template <class Model>
void check_walls(const Options& o, std::uint64_t seed) {
  using History = typename Model::History;
  const auto mats = materials_for(o.two_materials);
  const auto table = table_for<Model>(mats, o);
  TestRng rng{seed};
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem p;
  std::vector<std::uint32_t> param;
  std::vector<double> reach, constant;
  const int n = 701;
  for (int k = 0; k < n; ++k) {
    const double r = rng.uniform(30e-6, 110e-6);
    const auto m = static_cast<std::uint16_t>(rng.next() % mats.size());
    Vec3 x(rng.uniform(0.3e-3, 0.7e-3), rng.uniform(0.3e-3, 0.7e-3), rng.uniform(0.3e-3, 0.7e-3));
    // Near one or two walls (an edge), at gaps from overlap to beyond the vdW range.
    for (int near = 0; near < 1 + static_cast<int>(rng.next() % 2); ++near) {
      const int w = static_cast<int>(rng.next() % 6), axis = w >> 1;
      const double gap = (rng.next() % 2) ? -rng.uniform(0, 1e-7) : rng.uniform(0, 2e-8);
      x[axis] = (w & 1) ? box.hi[axis] - r - gap : box.lo[axis] + r + gap;
    }
    const double speed = (rng.next() % 4 == 0) ? 0.0 : rng.uniform(0, 0.3);
    const Vec3 v = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 w = (rng.next() % 4 == 0) ? Vec3::Zero() : Vec3(rng.uniform(-2e3, 2e3), rng.uniform(-2e3, 2e3), 0);
    p.add(x, r, mats[m], m, v, w);
    const auto idx = static_cast<std::uint32_t>(m * mats.size() + 0);   // wall material 0
    param.push_back(idx);
    reach.push_back(r + Model::range(table[idx], r, 0.0));
    constant.push_back(normal_constant<Model>(table[idx], r, p.mass.back()));
  }
  // Candidate walls as a list build with a 2 um skin marks them; a few particles with none.
  std::vector<std::uint8_t> candidates(static_cast<std::size_t>(n), 0);
  for (std::size_t q = 0; q < candidates.size(); ++q)
    for (int w = 0; w < Box::wall_count; ++w)
      if (q % 50 != 7 && !(box.wall_distance(w, p.position[q]) > reach[q] + 2e-6))
        candidates[q] = static_cast<std::uint8_t>(candidates[q] | (1u << w));
  std::vector<std::uint32_t> record_begin(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t q = 0; q < candidates.size(); ++q)
    record_begin[q + 1] = record_begin[q] + static_cast<std::uint32_t>(std::popcount(unsigned{candidates[q]}));
  // Wall histories in use at random, also outside the candidates (cleared at the evaluation).
  std::vector<std::uint8_t> touched0(static_cast<std::size_t>(n));
  for (auto& t : touched0) t = static_cast<std::uint8_t>(rng.next() & 63u);
  touched0[107] = 0;   // q % 50 == 7: no candidates; with no history either, the batched loop skips it
  std::vector<std::uint32_t> near_wall, near_wall_before(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t q = 0; q < candidates.size(); ++q) {
    if ((candidates[q] | touched0[q]) != 0) near_wall.push_back(static_cast<std::uint32_t>(q));
    near_wall_before[q + 1] = static_cast<std::uint32_t>(near_wall.size());
  }
  REQUIRE(near_wall_before[108] == near_wall_before[107]);   // 107 is not listed
  const WallInputs<typename Model::Params> in{table.data(),      param.data(),       reach.data(),
                                              constant.data(),   mats.size() == 1,   static_cast<std::size_t>(n),
                                              candidates.data(), record_begin.data(), near_wall.data(),
                                              near_wall_before.data()};
  // Records filled with a marker: those of walls out of reach are not written.
  const WallRecord marker{Vec3::Constant(7), Vec3::Constant(7), 7.0, 7};
  const std::vector<WallRecord> records0(record_begin.back(), marker);
  const std::vector<std::uint8_t> reached0(static_cast<std::size_t>(n), 0xff);
  const auto start = random_history<History>(n * Box::wall_count, seed + 3);
  const Vec3 g(0, 0, -9.81);

  auto p_ref = p;
  auto h_ref = start;
  auto t_ref = touched0;
  for (auto& f : p_ref.force) f = Vec3(1e-9, -2e-9, 3e-9);   // as if the pairs had added something
  auto p_got0 = p_ref;
  auto rec_ref = records0;
  auto reached_ref = reached0;
  const ContactTally ref = add_wall_forces_scalar<Model, true>(p_ref, box, in, h_ref.data(), t_ref.data(),
                                                               WallRecords{rec_ref.data(), reached_ref.data()}, g,
                                                               1e-8, 0, static_cast<std::size_t>(n));
  REQUIRE(ref.walls > 50);
  // A record per evaluated contact, touching or not (vdW across a gap where the model has a range).
  int gap_walls = 0, evaluated = 0, untouched = 0;
  for (std::size_t q = 0; q < candidates.size(); ++q) {
    if (candidates[q] == 0) continue;
    for (int w = 0; w < Box::wall_count; ++w) {
      const unsigned bit = 1u << w;
      if (!(candidates[q] & bit)) continue;
      const WallRecord& r = rec_ref[wall_record_index(record_begin.data(), candidates[q], q, bit)];
      if (reached_ref[q] & bit) {
        ++evaluated;
        gap_walls += !r.touching && r.normal_force != 0;
      } else {
        untouched += same_bits(r.normal_force, 7.0);
      }
    }
  }
  CHECK(static_cast<std::uint64_t>(evaluated) >= ref.walls);
  CHECK(untouched + evaluated == static_cast<int>(record_begin.back()));
  if (Model::range(table[0], 50e-6, 0.0) > 0 && !detail::DefinesContact<typename Model::Cohesion>)
    CHECK(gap_walls > 20);
  const auto compare = [&](const char* which, auto kernel) {
    INFO(which);
    auto q = p_got0;
    auto h = start;
    auto t = touched0;
    auto rec = records0;
    auto reached = reached0;
    const ContactTally got = kernel(q, box, in, h.data(), t.data(), WallRecords{rec.data(), reached.data()}, g, 1e-8,
                                    std::size_t{0}, static_cast<std::size_t>(n));
    CHECK(got.walls == ref.walls);
    CHECK(same_bits(got.max_overlap_ratio, ref.max_overlap_ratio));
    int bad = 0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
      bad += !(same_bits(q.force[k], p_ref.force[k]) && same_bits(q.torque[k], p_ref.torque[k]) && t[k] == t_ref[k]);
    for (std::size_t k = 0; k < h.size(); ++k) bad += !same_history(h[k], h_ref[k]);
    for (std::size_t k = 0; k < candidates.size(); ++k) bad += candidates[k] != 0 && reached[k] != reached_ref[k];
    for (std::size_t k = 0; k < rec.size(); ++k)
      bad += !(same_bits(rec[k].force, rec_ref[k].force) && same_bits(rec[k].torque, rec_ref[k].torque) &&
               same_bits(rec[k].normal_force, rec_ref[k].normal_force) && rec[k].touching == rec_ref[k].touching);
    CHECK(bad == 0);
  };
#if defined(DEMPACK_HAVE_AVX512_LOOPS)
  if (detail::cpu_has_avx512())
    compare("AVX-512VL", [](auto&&... a) { return detail::avx512::wall_forces_batched<Model, true>(a...); });
#endif
#if defined(DEMPACK_HAVE_AVX2_PACK)
  if (detail::cpu_has_avx2())
    compare("AVX2", [](auto&&... a) { return detail::avx2::wall_forces_batched<Model, true>(a...); });
#endif
#if defined(DEMPACK_HAVE_PACKS)
  compare("portable pack", [](auto&&... a) { return detail::portable::wall_forces_batched<Model, true>(a...); });
#endif
  compare("dispatch", [](auto&&... a) { return add_wall_forces<Model, true>(a...); });
}

template <class Model>
void check_model(std::uint64_t seed) {
  for (int variant = 0; variant < 4; ++variant) {
    Options o;
    o.two_materials = variant & 1;
    o.keep = variant == 2;
    o.limit_force = variant == 3;
    o.sjkr2 = variant == 1;
    INFO("variant " << variant << " (two materials " << o.two_materials << ", keep " << o.keep << ", limitForce "
                    << o.limit_force << ", sjkr2 " << o.sjkr2 << ")");
    check_pairs<Model>(o, seed + static_cast<std::uint64_t>(variant));
    check_walls<Model>(o, seed + 10 + static_cast<std::uint64_t>(variant));
  }
}

}  // namespace

TEST_CASE("batch kernel: the same bits as each law's scalar evaluate, for every model") {
#if defined(DEMPACK_HAVE_AVX512_LOOPS)
  if (!detail::cpu_has_avx512()) MESSAGE("this CPU has no AVX-512VL: the AVX-512VL loops were not compared");
#endif
#if defined(DEMPACK_HAVE_AVX2_PACK)
  if (!detail::cpu_has_avx2()) MESSAGE("this CPU has no AVX2: the AVX2 loops were not compared (the portable pack was)");
#elif defined(DEMPACK_HAVE_PACKS)
  MESSAGE("no AVX2 pack in this build (not x86, not optimised, or DEMPACK_NO_AVX2): the portable pack was compared");
#else
  MESSAGE("no pack type with this compiler: compared nothing (the scalar loop is the only one)");
#endif
  // Every row of the model table (contact/models.hpp), each with its own seeds.
  std::uint64_t seed = 100;
  for_each_model([&]<class M>(std::string_view normal, std::string_view cohesion) {
    SUBCASE((std::string(normal) + " + " + std::string(cohesion)).c_str()) { check_model<M>(seed); }
    seed += 100;
  });
  SUBCASE("hertz, no friction, no rolling") {
    check_model<ContactModel<Hertz, NoTangential, NoCohesion, NoRolling>>(900);
  }
}

TEST_CASE("a model with a user's own law runs the scalar loops, with the same bits as the batched kernel") {
  using Builtin = HertzSjkrVdwModel;
  using User = ContactModel<Hertz, TangentialHistory, CohesionSum<SimplifiedJkr, test::UserVanDerWaals>, RollingCdt>;
#if defined(DEMPACK_HAVE_PACKS)
  static_assert(detail::batched_model<Builtin> && !detail::batched_model<User>);
#endif
  const Material m = test::soft_material();
  const Box box{Vec3::Zero(), Vec3(1.2e-3, 1.2e-3, 1.2e-3)};
  test::BedSpec spec;
  spec.count = 300;
  spec.speed = 0.3;
  spec.seed = 8;
  const ParticleSystem start = test::random_bed(spec, box, m);
  SimulationConfig config;
  config.dt = 4e-7;
  Simulation<Builtin> a({m}, 0, start, box, config);
  Simulation<User> b({m}, 0, start, box, config);
  a.run(800);
  b.run(800);
  CHECK(a.diagnostics().contacts.pairs > 50);
  CHECK(test::bitwise_equal_states(a.particles(), b.particles()));
  CHECK(a.state_checksum() == b.state_checksum());
}

TEST_CASE("Eigen's Vec3 dot and squaredNorm add (x + y) + z, as the packs do") {
  // The scalar laws take dot products from Eigen, the packs from PackVec3 ((x x + y y) + z z).
  // Eigen's order depends on how it vectorises: with SSE2's two-double packets (every x86-64
  // build) it is (x + y) + z; without vectorisation (EIGEN_DONT_VECTORIZE, targets without a
  // double packet) x + (y + z), and the batched loops would no longer give the scalar bits.
  // Sums of three terms of very different sizes tell the two orders apart.
  std::uint64_t state = 12345;
  const auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
  };
  int differ_from_other_order = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 a(next(), next() * 1e-3, next() * 1e-6), b(next(), next(), next());
    const double ours = (a.x() * b.x() + a.y() * b.y()) + a.z() * b.z();
    const double other = a.x() * b.x() + (a.y() * b.y() + a.z() * b.z());
    differ_from_other_order += ours != other;
    REQUIRE(std::bit_cast<std::uint64_t>(a.dot(b)) == std::bit_cast<std::uint64_t>(ours));
    REQUIRE(std::bit_cast<std::uint64_t>(a.squaredNorm()) ==
            std::bit_cast<std::uint64_t>((a.x() * a.x() + a.y() * a.y()) + a.z() * a.z()));
  }
  CHECK(differ_from_other_order > 0);   // the vectors do tell the orders apart
}

TEST_CASE("WallCache: near_wall lists, in order, the particles with a candidate wall or a wall history in use") {
  // Four particles in a 1 mm box: near the floor, in the middle, near the floor and a side, in the
  // middle with a wall history still in use (left behind since the last build).
  const Material m = dempack::test::soft_material();
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem p;
  const double r = 50e-6;
  p.add(Vec3(0.5e-3, 0.5e-3, r + 1e-7), r, m, 0);
  p.add(Vec3(0.5e-3, 0.5e-3, 0.5e-3), r, m, 0);
  p.add(Vec3(r + 1e-7, 0.5e-3, r + 1e-7), r, m, 0);
  p.add(Vec3(0.4e-3, 0.4e-3, 0.4e-3), r, m, 0);
  const auto params = HertzModel::make(m, m);
  WallCache<HertzModel> cache;
  cache.refresh(p, &params, [](std::uint16_t) { return 0u; });
  const std::vector<std::uint8_t> touched = {1u << 4, 0, 0, 1u << 4};
  cache.refresh_candidates(box, p.position, 1e-6, touched);
  CHECK(cache.candidates == std::vector<std::uint8_t>{1u << 4, 0, (1u << 0) | (1u << 4), 0});
  CHECK(cache.near_wall == std::vector<std::uint32_t>{0, 2, 3});
  CHECK(cache.near_wall_before == std::vector<std::uint32_t>{0, 1, 1, 2, 3});
  // Without the history in use, the fourth is left out.
  cache.refresh_candidates(box, p.position, 1e-6, {1u << 4, 0, 0, 0});
  CHECK(cache.near_wall == std::vector<std::uint32_t>{0, 2});
}
