// Neighbour search on the paper's beds (dense: data/dense_bed_4500.txt; dilute: its contact-free
// start): the cell sort, the Verlet list build, and a whole rebuild inside the solver (sort,
// list, history carry-over, incidence), per call.
//   build/<preset>/bin/dempack_bench_neighbor
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/neighbor/cell_grid.hpp>
#include <dempack/neighbor/verlet_list.hpp>
#include <dempack/solver/simulation.hpp>

#include "../examples/dempack/bench_beds.hpp"

namespace {

using namespace dempack;

bench::Bed bed_of(int dilute) {
  const Material iron = Material::table1_iron();
  if (dilute) return bench::dilute_bed(iron);
  const auto file = bench::find_dense_bed();
  if (!file) throw std::runtime_error("data/dense_bed_4500.txt not found (set DEMPACK_DATA_DIR)");
  return bench::read_bed(*file, iron);
}

constexpr double skin = 15e-6;   // the solver's default for 75 um spheres (0.2 R)

void BM_CellGrid(benchmark::State& state) {
  const bench::Bed bed = bed_of(static_cast<int>(state.range(0)));
  const double edge = 2 * 75e-6 + skin;
  CellGrid grid;
  for (auto _ : state) {
    grid.build(bed.particles.position, edge, 8 * bed.particles.size() + 64);
    benchmark::DoNotOptimize(grid.order().data());
  }
  state.counters["particles"] = static_cast<double>(bed.particles.size());
  state.counters["cells"] = static_cast<double>(grid.cell_count());
}
BENCHMARK(BM_CellGrid)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_VerletList(benchmark::State& state) {
  const bench::Bed bed = bed_of(static_cast<int>(state.range(0)));
  const double edge = 2 * 75e-6 + skin;
  CellGrid grid;
  grid.build(bed.particles.position, edge, 8 * bed.particles.size() + 64);
  std::vector<Vec3> x;
  std::vector<std::uint32_t> key;
  for (auto k : grid.order()) {
    x.push_back(bed.particles.position[k]);
    key.push_back(bed.particles.id[k]);
  }
  const std::vector<double>& r = bed.particles.radius;
  VerletList list;
  for (auto _ : state) {
    list.build(grid, x, key, edge, [&](std::uint32_t a, std::uint32_t b) { return r[a] + r[b] + skin; });
    benchmark::DoNotOptimize(list.i().data());
  }
  state.counters["pairs_per_particle"] = static_cast<double>(list.size()) / static_cast<double>(x.size());
}
BENCHMARK(BM_VerletList)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// A step that rebuilds (sort + list + carry-over + incidence) against one that does not: the
/// difference is what a rebuild costs the solver.
void BM_StepWithRebuild(benchmark::State& state) {
  const bench::Bed bed = bed_of(0);
  const Material iron = Material::table1_iron();
  SimulationConfig config;
  Simulation<HertzModel> sim({iron}, 0, bed.particles, bed.box, config);
  const bool rebuild = state.range(0) != 0;
  for (auto _ : state) {
    if (rebuild) sim.request_rebuild();
    sim.step();
  }
  state.counters["rebuilds"] = static_cast<double>(sim.diagnostics().neighbor_rebuilds);
}
BENCHMARK(BM_StepWithRebuild)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
