// Known structures: simple cubic, BCC and FCC lattices of touching spheres. Theory: coordination
// 6, 8, 12; solid fractions pi/6 = 0.5236, pi sqrt3/8 = 0.6802, pi/(3 sqrt2) = 0.7405; every pair
// distance is a lattice distance (a/2) sqrt(i^2 + j^2 + k^2) with the lattice's parity rule.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <dempack/analysis/coordination.hpp>
#include <dempack/analysis/porosity.hpp>
#include <dempack/analysis/rdf.hpp>
#include <dempack/analysis/report.hpp>

#include "analysis/lattices.hpp"

using namespace dempack;
using dempack::test::Lattice;

namespace {

struct Case {
  Lattice lattice;
  int cells;
  const char* name;
};

// A few thousand spheres at most: 1728, 3456, 2048. BCC needs the most cells: its margin of
// 2 d = 1.73 a cuts its (100) layers part-way at every face of the interior box, which biases the
// solid fraction by about -2 a / L percent (L the interior box side); 12 cells give L = 8.5 a.
const Case cases[] = {{Lattice::simple_cubic, 12, "simple cubic"},
                      {Lattice::body_centred, 12, "BCC"},
                      {Lattice::face_centred, 8, "FCC"}};

/// Whether the centre lies at least `gap` inside every face of the box.
bool interior(const analysis::Packing& p, std::size_t k, double gap) {
  const Vec3& x = p.position[k];
  return ((x - p.box.lo).array() > gap).all() && ((p.box.hi - x).array() > gap).all();
}

}  // namespace

TEST_CASE("lattices: interior particles have Z = 6, 8, 12 at f = 1.01, none more anywhere") {
  const double a = 3e-4;   // m: sizes like the paper's (d = 75 - 300 um)
  for (const Case& c : cases) {
    CAPTURE(std::string(c.name));
    const analysis::Packing p = test::lattice(c.lattice, c.cells, a);
    const auto z = analysis::coordination(p, 1.01);
    const int expected = test::theory(c.lattice).coordination;
    std::size_t inside = 0, wrong = 0, above = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (z.pair_contacts[k] > static_cast<unsigned>(expected)) ++above;
      if (!interior(p, k, 0.9 * a)) continue;
      ++inside;
      if (z.pair_contacts[k] != static_cast<unsigned>(expected)) ++wrong;
    }
    CHECK(inside > 200);
    CHECK(wrong == 0);
    CHECK(above == 0);
    // Each contact is counted at both ends once.
    std::size_t sum = 0;
    for (auto zi : z.pair_contacts) sum += zi;
    CHECK(sum == 2 * z.pair_contact_count);
  }
}

TEST_CASE("lattices: a simple-cubic block that fills its box touches a wall wherever it misses a neighbour") {
  // Spheres of radius a/2 at (i + 1/2) a in [0, n a]^3: each face sphere is a/2 from its wall, a
  // contact by the mirror rule. So every sphere has 6 contacts with the walls counted, and the
  // walls carry 6 n^2 of them; raise the lid and the top layer loses its wall: 6 - 1/n.
  const double a = 3e-4;   // m
  for (int n : {3, 5}) {
    CAPTURE(n);
    const auto filled = analysis::coordination(test::lattice(test::Lattice::simple_cubic, n, a), 1.01);
    CHECK(filled.wall_contact_count == static_cast<std::size_t>(6 * n * n));
    CHECK(filled.with_walls.all == 6.0);
    CHECK(filled.with_walls.distribution.size() == 7);   // Z = 6 only
    CHECK(filled.with_walls.distribution[6] == static_cast<std::size_t>(n * n * n));
    CHECK(filled.pairs_only.all == doctest::Approx(6.0 * (n - 1) / n).epsilon(1e-15));   // 3 n^2 (n - 1) pairs
    const auto open = analysis::coordination(test::lattice(test::Lattice::simple_cubic, n, a, n, (n + 1) * a), 1.01);
    CHECK(open.wall_contact_count == static_cast<std::size_t>(5 * n * n));
    CHECK(open.with_walls.all == doctest::Approx(6.0 - 1.0 / n).epsilon(1e-15));
  }
}

TEST_CASE("lattices: a contact factor past the second shell adds it (BCC: 8 + 6 = 14 at f = 1.2)") {
  // BCC's second neighbours are at a = 1.1547 d: inside 1.2 d, outside 1.01 d.
  const double a = 1.0;
  const analysis::Packing p = test::lattice(Lattice::body_centred, 6, a);
  const auto z = analysis::coordination(p, 1.2);
  std::size_t wrong = 0, inside = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (interior(p, k, 1.3 * a)) {
      ++inside;
      wrong += z.pair_contacts[k] != 14;
    }
  CHECK(inside > 20);
  CHECK(wrong == 0);
}

TEST_CASE("lattices: bulk solid fraction in the interior box is the lattice's within 0.2%") {
  const double a = 3e-4;
  for (const Case& c : cases) {
    CAPTURE(std::string(c.name));
    const analysis::Packing p = test::lattice(c.lattice, c.cells, a);
    const double d = p.mean_diameter();
    const auto por = analysis::porosity(p, 2 * d, 0.05 * d, d);
    const double expected = test::theory(c.lattice).solid_fraction;
    CAPTURE(por.bulk.solid_fraction);
    CHECK(!por.bulk.shrunk);
    CHECK(std::abs(por.bulk.solid_fraction - expected) < 0.002 * expected);
    CHECK(por.bulk.porosity == doctest::Approx(1 - por.bulk.solid_fraction).epsilon(1e-15));
    CHECK(por.bed.surface_z == por.bulk.surface_z);   // the bed and its bulk box: one surface
  }
}

TEST_CASE("lattices: a box of whole unit cells holds exactly the lattice's solid fraction (exact volumes)") {
  // Periodicity: any box spanning whole cells, wherever it starts, contains exactly the cell's
  // solid volume per cell. Here the margin is 2 cells, so sampling or approximate volumes would show.
  const double a = 1.0;
  for (const Case& c : cases) {
    CAPTURE(std::string(c.name));
    const analysis::Packing p = test::lattice(c.lattice, 8, a);
    const auto bulk = analysis::bulk_porosity(p, 2 * a, p.box.hi.z());
    CHECK(bulk.solid_fraction == doctest::Approx(test::theory(c.lattice).solid_fraction).epsilon(1e-12));
    // Shifted by a quarter cell (not aligned with the layers): still whole cells, still exact.
    const Box shifted{Vec3::Constant(1.25 * a), Vec3::Constant(5.25 * a)};
    CHECK(analysis::solid_volume_in(p, shifted) / shifted.volume() ==
          doctest::Approx(test::theory(c.lattice).solid_fraction).epsilon(1e-12));
  }
}

TEST_CASE("lattices: every RDF bin with pairs holds a lattice distance, and every lattice distance shows") {
  // Lattices 8 diameters across, so that every distance up to 5 d occurs.
  const double a = 1.0;
  for (const Case& c : cases) {
    CAPTURE(std::string(c.name));
    const int cells = static_cast<int>(std::ceil(8 * test::theory(c.lattice).diameter));
    const analysis::Packing p = test::lattice(c.lattice, cells, a);
    const double d = p.mean_diameter();
    const auto rdf = analysis::radial_distribution(p, p.box, 5 * d, 0.02 * d);
    const auto distances = test::lattice_distances(c.lattice, a, 5 * d);
    REQUIRE(distances.front() == doctest::Approx(d));
    const double slack = 1e-9 * d;
    for (std::size_t k = 0; k < rdf.size(); ++k) {
      if (rdf.pairs[k] == 0) continue;
      bool found = false;
      for (double r : distances) found = found || (r >= rdf.r_lo(k) - slack && r <= rdf.r_hi(k) + slack);
      CAPTURE(rdf.r_mid(k));
      CHECK(found);
    }
    for (double r : distances) {
      if (r > rdf.r_hi(rdf.size() - 1) - 0.02 * d) continue;
      const auto k = static_cast<std::size_t>(r / rdf.bin_width);
      const bool seen = rdf.pairs[k] > 0 || (k > 0 && rdf.pairs[k - 1] > 0) || rdf.pairs[k + 1] > 0;
      CAPTURE(r);
      CHECK(seen);
    }
    // The first peak sits at contact, far above the mean density.
    const double peak = analysis::peak_position(rdf, 0.5 * d, 1.5 * d);
    CHECK(std::abs(peak - d) < 0.02 * d);
    CHECK(rdf.g[static_cast<std::size_t>(peak / rdf.bin_width)] > 10);
  }
}

TEST_CASE("simple cubic in a taller box: h_bed is the lattice top and the bed porosity is 1 - pi/6") {
  const double a = 1.0;
  const int layers = 8;
  const analysis::Packing p = test::lattice(Lattice::simple_cubic, 10, a, layers, 2.0 * layers * a);
  const auto por = analysis::porosity(p, 2 * a, 0.05 * a, a);
  // A window of one diameter straddling the flat top face holds half a layer: exactly half bulk,
  // and the bulk box [2, 6] a whole number of layers (in thinner beds it does not: porosity.hpp).
  CHECK(por.bed.height == doctest::Approx(layers * a).epsilon(1e-9));
  CHECK(por.bed.porosity == doctest::Approx(1 - pi / 6).epsilon(1e-9));
  CHECK(por.bed.top_height == doctest::Approx(layers * a).epsilon(1e-12));
  CHECK(por.bed.top_porosity == doctest::Approx(1 - pi / 6).epsilon(1e-12));
  CHECK(por.bulk.solid_fraction == doctest::Approx(pi / 6).epsilon(1e-9));
  // The profile: exact slab fractions average to the lattice value over whole layers.
  double sum = 0;
  std::size_t bins = 0;
  for (std::size_t k = 0; k < por.profile.size() && por.profile.bin_hi(k) <= layers * a + 1e-12; ++k, ++bins)
    sum += por.profile.phi[k];
  CHECK(sum / static_cast<double>(bins) == doctest::Approx(pi / 6).epsilon(1e-9));
  // Bin by bin: an SC layer's cross-section is pi (r^2 - u^2) per cell area a^2 (u = z - centre),
  // so a bin [u0, u1] holds pi (r^2 - (u1^3 - u0^3) / (3 (u1 - u0))).
  const auto slab = [](double u0, double u1) { return pi * (0.25 - (u1 * u1 * u1 - u0 * u0 * u0) / (3 * (u1 - u0))); };
  CHECK(por.profile.phi[0] == doctest::Approx(slab(-0.5, -0.45)).epsilon(1e-10));
  CHECK(por.profile.phi[9] == doctest::Approx(slab(-0.05, 0.0)).epsilon(1e-10));
  CHECK(por.profile.phi[13] == doctest::Approx(slab(0.15, 0.2)).epsilon(1e-10));
}

TEST_CASE("thin bed: the bulk margins shrink to a quarter of the bed height, and the value is exact") {
  // 3 SC layers under a lid at the lattice top: margin requested 2 d, bed 3 d deep -> 0.75 d from
  // the floor and the surface; the sides keep 2 d. Solid fraction of z in [0.75, 2.25] (r = 1/2,
  // layer centres 0.5, 1.5, 2.5): (pi/6 + 2 pi int_{1/4}^{1/2} (1/4 - u^2) du) / 1.5.
  const double a = 1.0;
  const analysis::Packing p = test::lattice(Lattice::simple_cubic, 12, a, 3);
  const auto por = analysis::porosity(p, 2 * a, 0.05 * a, a);
  CHECK(por.bulk.shrunk);
  CHECK(por.bulk.margin_side_x == doctest::Approx(2 * a));
  CHECK(por.bulk.margin_floor == doctest::Approx(0.75 * a));
  CHECK(por.bulk.margin_surface == doctest::Approx(0.75 * a));
  const double partial = pi * ((0.25 * 0.5 - 0.125 / 3) - (0.25 * 0.25 - 0.015625 / 3));
  const double expected = (pi / 6 + 2 * partial) / 1.5;
  CHECK(por.bulk.solid_fraction == doctest::Approx(expected).epsilon(1e-12));
}
