// Contact-free insertion: every drawn radius placed, nothing within the gap of another particle
// or of a wall, inside the box, and the initial porosity exact by construction,
// H = V_solid / ((1 - porosity) x y).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/setup/insertion.hpp>
#include <dempack/setup/size_distribution.hpp>

using namespace dempack;

namespace {

BoxSpec reduced_box() {
  BoxSpec b;   // the reduced default: 1000 particles, side 6 mm * sqrt(1000 / 4500)
  b.x *= std::sqrt(1000.0 / 4500.0);
  b.y = b.x;
  return b;
}

/// Checks every pair (O(N^2), independent of the insertion's grid) and every wall.
void check_contact_free(const Insertion& ins, double f) {
  const ParticleSystem& p = ins.particles;
  double worst_pair = 1e300, worst_wall = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double need = p.radius[i] + p.radius[j] + f * 2 * std::min(p.radius[i], p.radius[j]);
      worst_pair = std::min(worst_pair, (p.position[i] - p.position[j]).norm() / need);
    }
    for (int w = 0; w < Box::wall_count; ++w)
      worst_wall = std::min(worst_wall, ins.box.wall_distance(w, p.position[i]) / (p.radius[i] * (1 + 2 * f)));
  }
  CHECK(worst_pair >= 1.0);
  CHECK(worst_wall >= 1.0);
}

}  // namespace

TEST_CASE("insertion: the reduced default (1000 monosized) is contact-free at porosity 0.75 exactly") {
  const BoxSpec b = reduced_box();
  SizeDistribution d;
  const auto radii = draw_radii(d, 1000, 1);
  const Insertion ins = insert_particles(radii, b, Material{}, 1);
  REQUIRE(ins.particles.size() == radii.size());
  const double v = 1000 * 4.0 / 3.0 * pi * std::pow(75e-6, 3);
  CHECK(ins.box.lo == Vec3::Zero());
  CHECK(ins.box.hi.x() == b.x);
  CHECK(ins.box.hi.y() == b.y);
  CHECK(ins.box.hi.z() == doctest::Approx(v / (0.25 * b.x * b.y)).epsilon(1e-13));
  CHECK(ins.solid_volume == doctest::Approx(v).epsilon(1e-13));
  CHECK(1.0 - ins.solid_volume / ins.box.volume() == doctest::Approx(0.75).epsilon(1e-14));
  CHECK(ins.porosity == doctest::Approx(0.75).epsilon(1e-14));
  check_contact_free(ins, b.min_gap_fraction);
}

TEST_CASE("insertion: polydisperse beds keep every drawn radius, in draw order, with the gap rule") {
  for (auto kind : {SizeDistributionKind::uniform, SizeDistributionKind::gaussian}) {
    CAPTURE(to_string(kind));
    SizeDistribution d;
    d.distribution = kind;
    d.uniform_random = true;
    const auto radii = draw_radii(d, 1000, 2);
    BoxSpec b = reduced_box();
    b.min_gap_fraction = 0.05;   // a wider gap than the default, so a wrong rule would show
    const Insertion ins = insert_particles(radii, b, Material{}, 3);
    REQUIRE(ins.particles.size() == radii.size());
    for (std::size_t k = 0; k < radii.size(); ++k) {
      CHECK(ins.particles.id[k] == k);
      CHECK(ins.particles.radius[k] == radii[k]);   // the drawn distribution, exactly
      CHECK(ins.particles.velocity[k] == Vec3::Zero());
      CHECK(ins.particles.omega[k] == Vec3::Zero());
      CHECK(ins.particles.mass[k] == doctest::Approx(7870 * 4.0 / 3.0 * pi * std::pow(radii[k], 3)).epsilon(1e-14));
    }
    CHECK(ins.porosity == doctest::Approx(0.75).epsilon(1e-14));
    CHECK(ins.attempts >= radii.size());
    check_contact_free(ins, b.min_gap_fraction);
  }
}

TEST_CASE("insertion: the same seed gives the same bits, another seed another bed") {
  const auto radii = draw_radii(SizeDistribution{}, 300, 1);
  BoxSpec b;   // the paper's bed depth: side scaled by sqrt(300 / 4500)
  b.x *= std::sqrt(300.0 / 4500.0);
  b.y = b.x;
  const Insertion a = insert_particles(radii, b, Material{}, 10);
  const Insertion a2 = insert_particles(radii, b, Material{}, 10);
  const Insertion c = insert_particles(radii, b, Material{}, 11);
  CHECK(std::memcmp(a.particles.position.data(), a2.particles.position.data(), 300 * sizeof(Vec3)) == 0);
  std::size_t same = 0;
  for (std::size_t k = 0; k < 300; ++k) same += a.particles.position[k] == c.particles.position[k];
  CHECK(same == 0);
}

TEST_CASE("insertion: an impossible fill names the radius that did not fit and the solid fraction reached") {
  BoxSpec b = reduced_box();
  b.initial_porosity = 0.5;   // solid fraction 0.5, above the random-sequential-addition limit (~0.38)
  b.max_attempts = 2000;
  const auto radii = draw_radii(SizeDistribution{}, 1000, 1);
  try {
    insert_particles(radii, b, Material{}, 1);
    FAIL("an impossible fill was accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "radius");
    CHECK(e.value() == "7.5e-05");
    const std::string what = e.what();
    CHECK(what.find("solid fraction reached") != std::string::npos);
    CHECK(what.find("of the target 0.5") != std::string::npos);
    CHECK(what.find("2000 random tries") != std::string::npos);
  }
}

TEST_CASE("insertion: a box too small for the largest particle is refused before any placement") {
  const auto field_of = [](const std::vector<double>& radii, const BoxSpec& b) {
    try {
      insert_particles(radii, b, Material{}, 1);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  BoxSpec b;
  b.x = 150e-6;   // < 2 R (1 + 2 f) = 153 um
  CHECK(field_of({75e-6}, b) == "box.x");
  b = BoxSpec{};
  b.y = 100e-6;
  CHECK(field_of({75e-6}, b) == "box.y");
  // Two particles in the 6 mm box: H = V / (0.25 x y) is far below one diameter.
  CHECK(field_of({75e-6, 75e-6}, BoxSpec{}) == "box.initial_porosity");
  b = BoxSpec{};
  b.initial_porosity = 1.0;
  CHECK(field_of({75e-6}, b) == "box.initial_porosity");
  // A porosity so close to 1 that the box is kilometres high: refused, not a placement grid that
  // does not fit in memory (it ended in std::bad_alloc, naming nothing).
  b = BoxSpec{};
  b.initial_porosity = 0.999999999999;
  CHECK(field_of(std::vector<double>(1000, 75e-6), b) == "box.initial_porosity");
  b.initial_porosity = 0.99;   // a dilute but sensible start is still placed
  CHECK(field_of(std::vector<double>(100, 75e-6), b) == "(accepted)");
  CHECK(field_of({75e-6, -1e-6}, BoxSpec{}) == "radius");
  CHECK(field_of({}, BoxSpec{}) == "particles.count");
}
