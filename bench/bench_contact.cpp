// One pair-force evaluation, ContactModel::evaluate, for each law combination the study runs:
// Hertz x {none, sJKR+vdW} and Hooke x {none, sJKR}, all with tangential history and CDT rolling.
//
// The contacts are realistic for the packing: Table 1 iron, radii 75 and 120 um, overlaps of
// 1e-11 to 3e-8 m (resting to impacting at 0.1 m/s), oblique relative velocities and spins, so
// that some contacts stick and some slide. 1024 such contacts, each with its own history, are
// evaluated in turn (the history is updated, as in a time step); the counter "time_per_call" is the
// CPU time of one evaluation, in seconds (printed with an SI prefix, e.g. "34.1ns").
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include <dempack/contact/models.hpp>

namespace {

using namespace dempack;

struct Contacts {
  std::vector<ContactGeometry> geometry;
};

Contacts make_contacts(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0), log_overlap(-11.0, -7.5);
  const Material iron = Material::table1_iron();
  const double radii[2] = {75e-6, 120e-6};
  Contacts c;
  c.geometry.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double ri = radii[k % 2], rj = radii[(k / 2) % 2];
    const double mi = iron.density * 4.0 / 3.0 * pi * ri * ri * ri, mj = iron.density * 4.0 / 3.0 * pi * rj * rj * rj;
    const Vec3 n_ij = Vec3(u(rng), u(rng), u(rng)).normalized();
    const double r = ri + rj - std::pow(10.0, log_overlap(rng));
    const Vec3 vi = 0.05 * Vec3(u(rng), u(rng), u(rng)), vj = 0.05 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 wi = 300.0 * Vec3(u(rng), u(rng), u(rng)), wj = 300.0 * Vec3(u(rng), u(rng), u(rng));
    c.geometry.push_back(pair_geometry(r * n_ij, r, ri, rj, mi, mj, vi, vj, wi, wj, 1e-8));
  }
  return c;
}

template <class Model>
void BM_pair_force(benchmark::State& state) {
  const Material iron = Material::table1_iron();
  const typename Model::Params params = Model::make(iron, iron);
  const Contacts contacts = make_contacts(1024);
  std::vector<typename Model::History> history(contacts.geometry.size());
  std::size_t k = 0;
  for (auto _ : state) {
    PairForce f = Model::evaluate(params, contacts.geometry[k], history[k]);
    benchmark::DoNotOptimize(f);
    k = (k + 1) & 1023;
  }
  // An inverted rate: seconds per evaluation.
  state.counters["time_per_call"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_pair_force, HertzModel)->Name("pair_force/hertz/history/none/cdt");
BENCHMARK_TEMPLATE(BM_pair_force, HertzSjkrVdwModel)->Name("pair_force/hertz/history/sjkr+vdw/cdt");
BENCHMARK_TEMPLATE(BM_pair_force, HookeModel)->Name("pair_force/hooke/history/none/cdt");
BENCHMARK_TEMPLATE(BM_pair_force, HookeSjkrModel)->Name("pair_force/hooke/history/sjkr/cdt");

BENCHMARK_MAIN();
