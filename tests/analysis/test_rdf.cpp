// g(r) of uniformly random (ideal-gas) centres is 1 at every r. In a bounded box that holds only
// with the boundary correction: without it, shells that leave the box lose neighbours and g falls.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <dempack/analysis/rdf.hpp>
#include <dempack/analysis/report.hpp>

#include "support/thread_count.hpp"

using namespace dempack;
using dempack::test::ThreadCount;

namespace {

analysis::Packing random_points(std::size_t n, double radius, std::uint64_t seed) {
  analysis::Packing p;
  p.box.lo = Vec3::Zero();
  p.box.hi = Vec3::Ones();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) p.add(Vec3(u(rng), u(rng), u(rng)), radius);
  return p;
}

}  // namespace

TEST_CASE("rdf: uniform random points give g = 1 within 5% beyond one bin width, only with the correction") {
  // 4000 points in the unit box, bins of 0.02 up to 0.5. Expected counts per bin beyond the first
  // are >= 3700, so the counting noise is <= 1.6% and 5% is >= 3 sigma; the first bin (about 540
  // counts, 4.3%) is excluded as the issue says.
  const analysis::Packing p = random_points(4000, 0.01, 2024);
  const auto rdf = analysis::radial_distribution(p, p.box, 0.5, 0.02);
  REQUIRE(rdf.size() == 25);
  CHECK(rdf.number_density == doctest::Approx(4000.0));
  for (std::size_t k = 1; k < rdf.size(); ++k) {
    CAPTURE(rdf.r_mid(k));
    CHECK(std::abs(rdf.g[k] - 1.0) < 0.05);
  }
  // Without the correction a shell of radius 0.45 keeps about 45% of its volume in the box on
  // average, and g_ideal says so.
  CHECK(rdf.g_ideal.back() < 0.6);
  CHECK(rdf.g_ideal[1] < rdf.g[1]);
}

TEST_CASE("rdf: centres kept a radius from the walls read g > 1 over the box, and g = 1 over the region they reach") {
  // Spheres of radius 0.05 in the unit box: their centres lie in [0.05, 0.95]^3, which is 0.729 of
  // the box. g over the box reads the layer they cannot enter as if it were empty by chance: its
  // expectation is |D| / |D'| = 1.372 as r -> 0 (less as shells grow and are clipped). Over D' it is 1.
  constexpr double radius = 0.05;
  analysis::Packing p = random_points(6000, radius, 31);
  for (auto& x : p.position) x = Vec3::Constant(radius) + (1 - 2 * radius) * x;
  const Box reach = analysis::centre_region(p.box, radius);
  // centre_region lowers the top by a radius too, as below a bed surface: here the box's top is a
  // radius above the highest centres, as a bed's surface is.
  CHECK(reach.lo.x() == doctest::Approx(radius));
  CHECK(reach.hi.y() == doctest::Approx(1 - radius));
  CHECK(reach.hi.z() == doctest::Approx(1 - radius));
  const auto over_box = analysis::radial_distribution(p, p.box, 0.5, 0.02);
  const auto over_reach = analysis::radial_distribution(p, reach, 0.5, 0.02);
  CHECK(over_reach.particles == 6000);
  // Counting noise: >= 1500 pairs per bin from the second on (<= 2.6%); 6% is > 2 sigma and far
  // below the box's bias at small r (> 20% at r = 0.03, from the expectation above).
  for (std::size_t k = 1; k < over_reach.size(); ++k) {
    CAPTURE(over_reach.r_mid(k));
    CHECK(std::abs(over_reach.g[k] - 1.0) < 0.06);
  }
  CHECK(over_box.g[1] > 1.2);
  CHECK(over_box.g[1] < 1.45);
  CHECK(over_box.g[1] > over_box.g[over_box.size() - 1]);   // the bias falls as the shells grow
}

TEST_CASE("rdf through analyze: g_centres beside g, over the region the smallest radius less 1% in from the walls") {
  analysis::Packing p = random_points(3000, 0.02, 17);
  for (auto& x : p.position) x = Vec3::Constant(0.02) + 0.96 * x;
  analysis::AnalysisOptions o;
  o.rdf_max_diameters = 5;
  o.rdf_bin_diameters = 0.5;
  const auto a = analysis::analyze(p, o);
  REQUIRE(a.rdf_centres.size() == a.rdf.size());
  CHECK(a.rdf_centres.domain.lo.x() == doctest::Approx(0.0198));
  CHECK(a.rdf_centres.domain.hi.x() == doctest::Approx(0.9802));
  CHECK(a.rdf_centres.domain.hi.z() == doctest::Approx(a.rdf.domain.hi.z() - 0.0198));
  CHECK(a.rdf_centres.particles <= a.rdf.particles);
  // A sphere pressed 1e-4 of its radius into the floor or a side wall has its centre in the region:
  // D' holds the wall layers.
  CHECK(0.02 * (1 - 1e-4) > a.rdf_centres.domain.lo.z());
  CHECK(1 - 0.02 * (1 - 1e-4) < a.rdf_centres.domain.hi.y());
}

TEST_CASE("rdf: the number of pairs is exact and independent of the bins") {
  // The histogram holds every pair closer than r_max once: compare with brute force.
  const analysis::Packing p = random_points(500, 0.01, 7);
  const auto rdf = analysis::radial_distribution(p, p.box, 0.3, 0.01);
  std::uint64_t counted = 0;
  for (auto c : rdf.pairs) counted += c;
  std::uint64_t brute = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) brute += (p.position[i] - p.position[j]).norm() < 0.3;
  CHECK(counted == brute);
}

TEST_CASE("rdf through analyze: the domain stops at the bed surface, so an empty box above does not halve g") {
  // Random points fill the lower half of a box twice as tall: the RDF domain must be that half.
  analysis::Packing p = random_points(3000, 0.01, 99);
  for (auto& x : p.position) x.z() *= 0.5;
  p.box.hi.z() = 1.0;
  analysis::AnalysisOptions o;
  o.rdf_max_diameters = 10;   // r up to 0.2
  o.rdf_bin_diameters = 1;    // bins of 0.02
  const auto a = analysis::analyze(p, o);
  CHECK(a.rdf.domain.hi.z() == doctest::Approx(0.5).epsilon(0.02));
  for (std::size_t k = 2; k < a.rdf.size(); ++k) {
    CAPTURE(a.rdf.r_mid(k));
    CHECK(std::abs(a.rdf.g[k] - 1.0) < 0.08);
  }
}

#if defined(_OPENMP)
TEST_CASE("rdf: the same bits for 1 and 3 threads") {
  const analysis::Packing p = random_points(1500, 0.01, 5);
  const auto on = [&](int threads) {
    const ThreadCount tc(threads);
    return analysis::radial_distribution(p, p.box, 0.4, 0.01);
  };
  const auto one = on(1);
  const auto three = on(3);
  REQUIRE(one.size() == three.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.size(); ++k) differ += one.g[k] != three.g[k];
  CHECK(differ == 0);
}
#endif

TEST_CASE("rdf: the normalisation is exact on a lattice whose shells all lie inside the domain") {
  // A 4 x 4 x 4 simple-cubic block of spacing 1 in the middle of the box [0, 14]^3: every shell up
  // to r = 5 around every centre (5.5 to 8.5 on each axis) is whole, so the shell-box correction is
  // the full shell and g = g_ideal = 2 n_k / (rho N (4/3) pi (r1^3 - r0^3)), rho = 64 / 14^3. Bins of
  // 1/49.5 put the shells at 1, sqrt 2, sqrt 3 and sqrt 5 well inside bins 49, 70, 85 and 110.
  // The pairs, by direction: 3 axes x 48; 6 face diagonals x 36; 4 body diagonals x 27;
  // 12 (2, 1, 0) directions x 24.
  analysis::Packing p;
  p.box.lo = Vec3::Zero();
  p.box.hi = Vec3::Constant(14.0);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) p.add(Vec3(5.5 + i, 5.5 + j, 5.5 + k), 0.5);
  const double w = 1 / 49.5;
  const auto rdf = analysis::radial_distribution(p, p.box, 5.0, w);
  REQUIRE(rdf.particles == 64);
  CHECK(rdf.number_density == doctest::Approx(64 / (14.0 * 14.0 * 14.0)).epsilon(1e-15));
  const std::size_t shell_bins[4] = {49, 70, 85, 110};
  const std::uint64_t shell_pairs[4] = {144, 216, 108, 288};
  for (int s = 0; s < 4; ++s) {
    const std::size_t k = shell_bins[s];
    CAPTURE(k);
    CHECK(rdf.pairs[k] == shell_pairs[s]);
    const double r0 = static_cast<double>(k) * w, r1 = static_cast<double>(k + 1) * w;
    const double expected = 2.0 * static_cast<double>(shell_pairs[s]) * 14 * 14 * 14 /
                            (64.0 * 64.0 * (4.0 / 3.0) * pi * (r1 * r1 * r1 - r0 * r0 * r0));
    CHECK(rdf.g[k] == doctest::Approx(expected).epsilon(1e-12));
  }
  CHECK(rdf.g[49] == doctest::Approx(759.97133488).epsilon(1e-9));   // the value above, worked by hand
  std::uint64_t below_contact = 0;
  for (std::size_t k = 0; k < 49; ++k) below_contact += rdf.pairs[k];
  CHECK(below_contact == 0);
  for (std::size_t k = 0; k < rdf.size(); ++k) {
    CAPTURE(k);
    CHECK(rdf.g[k] == doctest::Approx(rdf.g_ideal[k]).epsilon(1e-12));
  }
}
