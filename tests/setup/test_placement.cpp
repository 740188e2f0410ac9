// The one sphere placement (setup/placement.hpp): contact-free with the gap rule for any gap,
// checked pair by pair independently of its grid; in the box with the wall gaps, wherever the box
// lies; the order it promises; its failure reported, not thrown; the same bits for the same seed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/setup/placement.hpp>
#include <dempack/setup/random.hpp>

using namespace dempack;

namespace {

/// Radii uniform in [r_min, r_max] from Rng(seed).
std::vector<double> uniform_radii(std::size_t n, double r_min, double r_max, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> r(n);
  for (double& x : r) x = rng.uniform(r_min, r_max);
  return r;
}

/// The smallest ratio (distance / required distance) over all pairs (O(N^2)) and all walls.
struct Worst {
  double pair = 1e300, wall = 1e300;
};
Worst worst_gaps(const Placement& p, const std::vector<double>& r, const Box& box, double f) {
  Worst w;
  for (std::size_t i = 0; i < r.size(); ++i) {
    for (std::size_t j = i + 1; j < r.size(); ++j) {
      const double need = r[i] + r[j] + f * 2 * std::min(r[i], r[j]);
      w.pair = std::min(w.pair, (p.position[i] - p.position[j]).norm() / need);
    }
    for (int k = 0; k < Box::wall_count; ++k)
      w.wall = std::min(w.wall, box.wall_distance(k, p.position[i]) / (r[i] * (1 + 2 * f)));
  }
  return w;
}

}  // namespace

TEST_CASE("placement: contact-free with the gap rule for small and large gaps, polydisperse (ratio 3)") {
  const Box box{Vec3(-1e-3, 2e-3, 5e-4), Vec3(0.2e-3, 3.2e-3, 1.7e-3)};   // not at the origin
  const std::vector<double> radii = uniform_radii(150, 30e-6, 90e-6, 4);
  // f = 0.6: the conflict distance reaches 2 r_max (1 + f) = 2.88e-4 m, beyond a cell of 2.2 r_max.
  for (double f : {0.0, 0.01, 0.2, 0.6}) {
    CAPTURE(f);
    PlacementSpec spec;
    spec.gap_fraction = f;
    Rng rng(7, 2);
    const Placement p = place_spheres(radii, box, rng, spec);
    REQUIRE(p.complete());
    REQUIRE(p.position.size() == radii.size());
    CHECK(p.placed == radii.size());
    CHECK(p.attempts >= radii.size());
    double volume = 0;
    for (double r : radii) volume += 4.0 / 3.0 * pi * r * r * r;
    CHECK(p.placed_volume == doctest::Approx(volume).epsilon(1e-12));
    const Worst w = worst_gaps(p, radii, box, f);
    CHECK(w.pair >= 1.0);
    CHECK(w.wall >= 1.0);
  }
}

TEST_CASE("placement: the order decides who is placed first, and the same generator state gives the same bits") {
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  const std::vector<double> radii = uniform_radii(100, 30e-6, 90e-6, 9);
  PlacementSpec largest, given;
  given.order = PlacementOrder::as_given;
  Rng r1(3), r2(3), r3(3), r4(4);
  const Placement a = place_spheres(radii, box, r1, largest);
  const Placement a2 = place_spheres(radii, box, r2, largest);
  const Placement g = place_spheres(radii, box, r3, given);
  const Placement other = place_spheres(radii, box, r4, largest);
  REQUIRE((a.complete() && a2.complete() && g.complete() && other.complete()));
  CHECK(std::memcmp(a.position.data(), a2.position.data(), radii.size() * sizeof(Vec3)) == 0);
  CHECK(a.attempts == a2.attempts);
  CHECK(r1.state() == r2.state());   // and the generator left in the same state
  // As given, the first sphere takes the first draw; largest first, the largest one does.
  const std::size_t big = static_cast<std::size_t>(std::max_element(radii.begin(), radii.end()) - radii.begin());
  REQUIRE(big != 0);
  Rng fresh(3);
  Vec3 first;
  for (int k = 0; k < 3; ++k) first[k] = fresh.uniform(radii[0] * (1.0 + 2.0 * 0.01), 1e-3 - radii[0] * (1.0 + 2.0 * 0.01));
  CHECK(g.position[0] == first);
  Rng fresh2(3);
  Vec3 first_big;
  for (int k = 0; k < 3; ++k) first_big[k] = fresh2.uniform(radii[big] * (1.0 + 2.0 * 0.01), 1e-3 - radii[big] * (1.0 + 2.0 * 0.01));
  CHECK(a.position[big] == first_big);
  std::size_t same = 0;
  for (std::size_t k = 0; k < radii.size(); ++k) same += a.position[k] == other.position[k];
  CHECK(same == 0);
}

TEST_CASE("placement: a sphere with no place is reported with its index, its rank and the volume placed") {
  const Box box{Vec3::Zero(), Vec3(4e-4, 4e-4, 4e-4)};
  const std::vector<double> radii(200, 50e-6);   // far more than fits
  PlacementSpec spec;
  spec.max_attempts = 500;
  spec.order = PlacementOrder::as_given;
  Rng rng(1);
  const Placement p = place_spheres(radii, box, rng, spec);
  REQUIRE_FALSE(p.complete());
  CHECK(p.failed == p.failed_rank);   // as given: the rank is the index
  CHECK(p.placed == p.failed);
  CHECK(p.placed > 0);
  CHECK(p.position.empty());
  CHECK(p.placed_volume == doctest::Approx(static_cast<double>(p.placed) * 4.0 / 3.0 * pi * std::pow(50e-6, 3)));
}

TEST_CASE("placement: bad input is refused with an InputError naming the field") {
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  const auto field_of = [&](const std::vector<double>& radii, PlacementSpec spec, Box b) {
    Rng rng(1);
    try {
      (void)place_spheres(radii, b, rng, spec);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  PlacementSpec spec;
  CHECK(field_of({50e-6}, spec, box) == "(accepted)");
  CHECK(field_of({}, spec, box) == "(accepted)");   // nothing to place
  CHECK(field_of({50e-6, 0.0}, spec, box) == "radius");
  CHECK(field_of({0.6e-3}, spec, box) == "radius");   // does not fit
  spec.gap_fraction = -0.1;
  CHECK(field_of({50e-6}, spec, box) == "placement.gap_fraction");
  spec = PlacementSpec{};
  spec.max_attempts = 0;
  CHECK(field_of({50e-6}, spec, box) == "placement.max_attempts");
  CHECK(field_of({50e-6}, PlacementSpec{}, Box{Vec3::Zero(), Vec3(1e-3, 0, 1e-3)}) == "box.y extent");
}
