// Neighbour search: the sorted cell grid, the Verlet list against an O(N^2) search, the skin
// rule, and the key order and merge-join that carry history across rebuilds.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

#include <dempack/history/carry_over.hpp>
#include <dempack/history/pair_history.hpp>
#include <dempack/neighbor/cell_grid.hpp>
#include <dempack/neighbor/rebuild.hpp>
#include <dempack/neighbor/verlet_list.hpp>

#include "solver/beds.hpp"

using namespace dempack;
using dempack::test::TestRng;

namespace {

using Key = std::pair<std::uint32_t, std::uint32_t>;

/// Every pair (by key, lower first) closer than cutoff, by brute force.
template <class Cutoff>
std::set<Key> brute_force_pairs(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& key, Cutoff cutoff) {
  std::set<Key> out;
  for (std::uint32_t a = 0; a < x.size(); ++a)
    for (std::uint32_t b = a + 1; b < x.size(); ++b) {
      const double c = cutoff(a, b);
      if ((x[a] - x[b]).squaredNorm() < c * c) out.insert(std::minmax(key[a], key[b]));
    }
  return out;
}

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<std::uint32_t> key;   // a random permutation, standing for id ranks
};

/// Overlapping random spheres (no placement rule), radii spanning a ratio of 3.
Cloud random_cloud(std::size_t n, double side, std::uint64_t seed) {
  TestRng rng{seed};
  Cloud c;
  for (std::size_t k = 0; k < n; ++k) {
    c.x.emplace_back(rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, 0.5 * side));
    c.r.push_back(rng.uniform(35e-6, 105e-6));
  }
  c.key.resize(n);
  std::iota(c.key.begin(), c.key.end(), 0u);
  for (std::size_t k = n; k > 1; --k) std::swap(c.key[k - 1], c.key[rng.next() % k]);
  return c;
}

template <class T>
std::vector<T> permuted(const std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  for (auto k : order) out.push_back(v[k]);
  return out;
}

/// Builds grid + list for the cloud with per-pair cut-off R_a + R_b + skin and checks it against
/// brute force: same set of pairs, each once, oriented by key.
void check_list(const Cloud& c, double skin, std::size_t max_cells) {
  const double r_max = c.r.empty() ? 1e-4 : *std::max_element(c.r.begin(), c.r.end());
  const double edge = 2 * r_max + skin;
  CellGrid grid;
  grid.build(c.x, edge, max_cells);
  const auto& order = grid.order();
  const auto x = permuted(c.x, order);
  const auto r = permuted(c.r, order);
  const auto key = permuted(c.key, order);
  const auto cutoff = [&](std::uint32_t a, std::uint32_t b) { return r[a] + r[b] + skin; };
  VerletList list;
  list.build(grid, x, key, edge, cutoff);

  const auto expected = brute_force_pairs(x, key, cutoff);
  std::set<Key> found;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const auto i = list.i()[k], j = list.j()[k];
    REQUIRE(key[i] < key[j]);
    const bool fresh = found.insert({key[i], key[j]}).second;
    REQUIRE(fresh);   // each pair once
  }
  CHECK(found.size() == expected.size());
  CHECK(found == expected);
}

}  // namespace

TEST_CASE("cell grid: a stable counting sort by cell, every particle in the cell of its position") {
  const Cloud c = random_cloud(2000, 2e-3, 11);
  CellGrid grid;
  const double edge = 250e-6;
  grid.build(c.x, edge, 1 << 20);
  const auto& order = grid.order();
  // A permutation.
  std::vector<std::uint32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < sorted.size(); ++k) REQUIRE(sorted[k] == k);
  // Cells non-decreasing along the new order; within a cell the old order is kept (stable).
  for (std::size_t k = 1; k < order.size(); ++k) {
    REQUIRE(grid.cell_of(k - 1) <= grid.cell_of(k));
    if (grid.cell_of(k - 1) == grid.cell_of(k)) REQUIRE(order[k - 1] < order[k]);
  }
  // Cell ranges match, and each cell edge is at least the requested size.
  std::size_t total = 0;
  for (std::size_t cell = 0; cell < grid.cell_count(); ++cell) {
    for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_begin(cell + 1); ++k) REQUIRE(grid.cell_of(k) == cell);
    total += grid.cell_begin(cell + 1) - grid.cell_begin(cell);
  }
  CHECK(total == c.x.size());
  Vec3 lo = c.x[0], hi = c.x[0];
  for (const auto& p : c.x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (int a = 0; a < 3; ++a) {
    CHECK(grid.dims()[static_cast<std::size_t>(a)] >= 1);
    CHECK((hi[a] - lo[a]) / static_cast<double>(grid.dims()[static_cast<std::size_t>(a)]) >= edge);
  }
  // A particle's cell coordinates follow its position.
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto cc = grid.coords(grid.cell_of(k));
    for (int a = 0; a < 3; ++a) {
      const double cell_size = (hi[a] - lo[a]) / static_cast<double>(grid.dims()[static_cast<std::size_t>(a)]);
      const double f = (c.x[order[k]][a] - lo[a]) / cell_size;
      CHECK(std::abs(static_cast<double>(cc[static_cast<std::size_t>(a)]) -
                     std::min(std::floor(f), static_cast<double>(grid.dims()[static_cast<std::size_t>(a)] - 1))) <= 1e-9);
    }
  }
}

TEST_CASE("cell grid refuses a non-finite position (a diverged run) and caps the number of cells") {
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1, 1, 1)};
  CellGrid grid;
  grid.build(x, 1e-6, 100);   // 1e18 cells at this edge: capped
  CHECK(grid.cell_count() <= 100);
  x[1].y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(grid.build(x, 1e-3, 100), std::runtime_error);
}

TEST_CASE("Verlet list equals an O(N^2) search on a polydisperse random set (radius ratio 3)") {
  SUBCASE("dense cloud, skin 0.2 R_min") { check_list(random_cloud(1500, 1.5e-3, 3), 7e-6, 1 << 20); }
  SUBCASE("large skin") { check_list(random_cloud(800, 1.5e-3, 4), 80e-6, 1 << 20); }
  SUBCASE("few cells (capped grid, many particles per cell)") { check_list(random_cloud(600, 1.5e-3, 5), 7e-6, 8); }
  SUBCASE("one cell") { check_list(random_cloud(60, 0.2e-3, 6), 7e-6, 1 << 20); }
  SUBCASE("flat set: particles on a plane (zero extent in z)") {
    Cloud c = random_cloud(500, 1.5e-3, 7);
    for (auto& p : c.x) p.z() = 1e-3;
    check_list(c, 7e-6, 1 << 20);
  }
  SUBCASE("empty and single") {
    check_list(Cloud{}, 1e-6, 10);
    Cloud one;
    one.x = {Vec3(1, 2, 3)};
    one.r = {1e-4};
    one.key = {0};
    check_list(one, 1e-6, 10);
  }
}

TEST_CASE("skin rule: rebuild exactly when a particle moved more than half the skin") {
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0)};
  RebuildTrigger trigger;
  const double skin = 1e-5;
  trigger.reset(x, skin);
  CHECK_FALSE(trigger.exceeded(trigger.max_displacement_squared(x, 0, 2)));
  x[1].x() += 0.49 * skin;
  CHECK_FALSE(trigger.exceeded(trigger.max_displacement_squared(x, 0, 2)));
  x[0].y() -= 0.51 * skin;   // this one has moved more than skin / 2
  CHECK(trigger.exceeded(trigger.max_displacement_squared(x, 0, 2)));
  CHECK_FALSE(trigger.exceeded(trigger.max_displacement_squared(x, 1, 2)));
  CHECK(trigger.exceeded(std::numeric_limits<double>::quiet_NaN()));
  // A NaN position among finite ones, first, last or in between, is a rebuild (whose grid then
  // refuses it): std::max would have dropped it.
  for (std::size_t at = 0; at < 3; ++at) {
    std::vector<Vec3> y = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0), Vec3(2e-3, 0, 0)};
    trigger.reset(y, skin);
    y[at].x() = std::numeric_limits<double>::quiet_NaN();
    CAPTURE(at);
    CHECK(trigger.exceeded(trigger.max_displacement_squared(y, 0, 3)));
  }
  CHECK(std::isnan(max_keeping_nan(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  CHECK(max_keeping_nan(2.0, 1.0) == 2.0);
}

TEST_CASE("key order: pairs sorted by (lower rank, upper rank), a CSR over the lower rank") {
  TestRng rng{21};
  const std::size_t n = 300;
  std::set<Key> keys;
  while (keys.size() < 2000) {
    auto a = static_cast<std::uint32_t>(rng.next() % n), b = static_cast<std::uint32_t>(rng.next() % n);
    if (a != b) keys.insert(std::minmax(a, b));
  }
  std::vector<Key> shuffled(keys.begin(), keys.end());
  for (std::size_t k = shuffled.size(); k > 1; --k) std::swap(shuffled[k - 1], shuffled[rng.next() % k]);
  std::vector<std::uint32_t> ri, rj;
  for (const auto& [a, b] : shuffled) {
    ri.push_back(a);
    rj.push_back(b);
  }
  PairKeyIndex index;
  index.build(ri, rj, n);
  std::vector<Key> walked;
  for (std::size_t r = 0; r < index.rows(); ++r)
    for (std::uint32_t s = index.row_begin(r); s < index.row_end(r); ++s) {
      const auto k = index.pair(s);
      REQUIRE(ri[k] == r);
      REQUIRE(rj[k] == index.partner(s));
      walked.push_back({ri[k], rj[k]});
    }
  CHECK(walked == std::vector<Key>(keys.begin(), keys.end()));
  // A pair not oriented by rank is a bug in the caller.
  CHECK_THROWS_AS(index.build({5}, {2}, n), std::logic_error);
}

TEST_CASE("carry-over by merge-join: kept pairs keep their state, new pairs start fresh, vanished pairs go") {
  // States are doubles here; the merge only needs a regular type.
  TestRng rng{33};
  const std::size_t n = 200;
  const auto random_pairs = [&](std::size_t count) {
    std::set<Key> s;
    while (s.size() < count) {
      auto a = static_cast<std::uint32_t>(rng.next() % n), b = static_cast<std::uint32_t>(rng.next() % n);
      if (a != b) s.insert(std::minmax(a, b));
    }
    std::vector<Key> v(s.begin(), s.end());
    for (std::size_t k = v.size(); k > 1; --k) std::swap(v[k - 1], v[rng.next() % k]);
    return v;
  };
  const auto old_pairs = random_pairs(900);
  // The new list: half of the old pairs (another order) plus new ones.
  std::vector<Key> new_pairs(old_pairs.begin(), old_pairs.begin() + 450);
  for (const auto& k : random_pairs(600))
    if (std::find(new_pairs.begin(), new_pairs.end(), k) == new_pairs.end()) new_pairs.push_back(k);
  for (std::size_t k = new_pairs.size(); k > 1; --k) std::swap(new_pairs[k - 1], new_pairs[rng.next() % k]);

  const auto index_of = [&](const std::vector<Key>& v) {
    std::vector<std::uint32_t> ri, rj;
    for (const auto& [a, b] : v) {
      ri.push_back(a);
      rj.push_back(b);
    }
    PairKeyIndex idx;
    idx.build(ri, rj, n);
    return idx;
  };
  std::vector<double> old_state;
  std::map<Key, double> reference;
  for (const auto& k : old_pairs) {
    old_state.push_back(rng.uniform(1, 2));
    reference[k] = old_state.back();
  }
  const PairKeyIndex old_index = index_of(old_pairs), new_index = index_of(new_pairs);

  SUBCASE("every old state offered") {
    const auto collected = collect_history(old_index, old_state, [](std::uint32_t) { return true; });
    std::vector<double> state;
    carry_over(collected, new_index, state, new_pairs.size());
    REQUIRE(state.size() == new_pairs.size());
    for (std::size_t k = 0; k < new_pairs.size(); ++k) {
      const auto it = reference.find(new_pairs[k]);
      CHECK(state[k] == (it == reference.end() ? 0.0 : it->second));
    }
  }
  SUBCASE("only selected old states offered (LIGGGHTS 3.8 keeps touching pairs only)") {
    const auto keep = [&](std::uint32_t k) { return old_pairs[k].first % 2 == 0; };
    const auto collected = collect_history(old_index, old_state, keep);
    std::vector<double> state;
    carry_over(collected, new_index, state, new_pairs.size());
    for (std::size_t k = 0; k < new_pairs.size(); ++k) {
      const auto it = reference.find(new_pairs[k]);
      const bool kept = it != reference.end() && new_pairs[k].first % 2 == 0;
      CHECK(state[k] == (kept ? it->second : 0.0));
    }
  }
}
