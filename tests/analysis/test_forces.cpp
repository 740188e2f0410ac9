// A sphere resting on another on the floor, under gravity. Statics: the upper contact carries the
// upper sphere's weight m g, the floor carries 2 m g, and each sphere's net contact force is m g
// (it balances gravity). Once by hand from the static solution (bookkeeping: pairs vs walls, force
// on j = -force on i), once settled by the solver (the record conventions match the solver's).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <dempack/analysis/forces.hpp>
#include <dempack/analysis/from_simulation.hpp>
#include <dempack/analysis/report.hpp>
#include <dempack/contact/models.hpp>
#include <dempack/solver/simulation.hpp>

using namespace dempack;

namespace {

constexpr double radius = 75e-6;   // m, the paper's smallest spheres
constexpr double gravity = 9.81;   // m/s^2

double mass() { return Material{}.density * 4.0 / 3.0 * pi * radius * radius * radius; }

analysis::Packing stack_geometry() {
  analysis::Packing p;
  p.box.lo = Vec3::Zero();
  p.box.hi = Vec3(1e-3, 1e-3, 1e-3);
  p.add(Vec3(5e-4, 5e-4, radius), radius);          // 0: on the floor
  p.add(Vec3(5e-4, 5e-4, 3 * radius), radius);      // 1: on sphere 0
  return p;
}

}  // namespace

TEST_CASE("forces: a hand-built static stack of two spheres (pair m g, floor 2 m g, net m g each)") {
  const double w = mass() * gravity;
  analysis::Packing p = stack_geometry();
  // Pair record with i = 1 (upper): pushed up by w. Floor (wall 4 = lower z face) pushes 0 up by 2w.
  p.contacts = std::vector<analysis::ContactRecord>{{1, 0, w, Vec3(0, 0, w)}, {0, -1 - 4, 2 * w, Vec3(0, 0, 2 * w)}};
  const auto f = analysis::force_statistics(p);
  REQUIRE(f.has_contacts);
  REQUIRE(f.has_net);
  CHECK(f.pair.normal == std::vector<double>{w});
  CHECK(f.wall.normal == std::vector<double>{2 * w});
  REQUIRE(f.net.size() == 2);
  CHECK(f.net[0] == doctest::Approx(w).epsilon(1e-15));   // 2w up from the floor, w down from sphere 1
  CHECK(f.net[1] == doctest::Approx(w).epsilon(1e-15));
  CHECK(f.sum_of_magnitudes[0] == doctest::Approx(3 * w).epsilon(1e-15));
  CHECK(f.sum_of_magnitudes[1] == doctest::Approx(w).epsilon(1e-15));
  CHECK(f.pair.tensile == 0);
}

TEST_CASE("forces: two spheres settled by the solver carry m g and 2 m g, net contact force m g") {
  ParticleSystem ps;
  const Material iron{};
  const analysis::Packing geometry = stack_geometry();
  for (std::size_t k = 0; k < geometry.size(); ++k) ps.add(geometry.position[k], radius, iron);
  SimulationConfig config;
  config.dt = 1e-8;
  config.gravity = Vec3(0, 0, -gravity);
  Simulation<HertzModel> sim({iron}, 0, ps, geometry.box, config);
  // Hertz under the load m g: contact stiffness ~7e3 N/m, period ~6 us = 600 steps; the damping
  // of e = 0.75 (damping ratio ~0.09) takes ~11 us per e-fold, so 4e4 steps leave ~1e-15 of the drop.
  sim.run(40000);
  const analysis::Packing p = analysis::packing_from_simulation(sim);
  const auto f = analysis::force_statistics(p);
  const double w = mass() * gravity;
  REQUIRE(f.pair.normal.size() == 1);
  REQUIRE(f.wall.normal.size() == 1);
  CHECK(f.pair.normal[0] == doctest::Approx(w).epsilon(1e-6));
  CHECK(f.wall.normal[0] == doctest::Approx(2 * w).epsilon(1e-6));
  CHECK(f.pair.magnitude[0] == doctest::Approx(w).epsilon(1e-6));   // no tangential force on a vertical stack
  REQUIRE(f.net.size() == 2);
  CHECK(f.net[0] == doctest::Approx(w).epsilon(1e-6));
  CHECK(f.net[1] == doctest::Approx(w).epsilon(1e-6));
  // And the geometry: one pair contact, the lower sphere on the floor.
  analysis::AnalysisOptions o;
  o.rdf_max_diameters = 2;
  const auto a = analysis::analyze(p, o);
  CHECK(a.coordination.pair_contact_count == 1);
  CHECK(a.coordination.wall_contact_count == 1);
}

TEST_CASE("forces from the solver: van der Waals across a gap is in the net forces, not a contact record") {
  // Two spheres 5 nm apart (within the vdW range, not touching), no gravity: no contact, yet each
  // is pulled towards the other by the same force.
  ParticleSystem ps;
  const Material iron{};
  ps.add(Vec3(4e-4, 5e-4, 5e-4), radius, iron);
  ps.add(Vec3(4e-4 + 2 * radius + 5e-9, 5e-4, 5e-4), radius, iron);
  SimulationConfig config;
  config.gravity = Vec3::Zero();
  Simulation<HertzVdwModel> sim({iron}, 0, ps, stack_geometry().box, config);
  sim.run(10);
  const analysis::Packing p = analysis::packing_from_simulation(sim);
  REQUIRE(p.contacts.has_value());
  CHECK(p.contacts->empty());
  REQUIRE(p.net_contact_force.has_value());
  const auto& net = *p.net_contact_force;
  const auto& q = sim.particles();
  const std::size_t left = q.position[0].x() < q.position[1].x() ? 0 : 1, right = 1 - left;
  CHECK(net[left].x() > 0);   // pulled towards +x, the other sphere
  CHECK(net[right].x() == -net[left].x());
  // The solver's forces are those contact forces (no gravity here).
  CHECK(net[left].x() == q.force[left].x());
  const auto f = analysis::force_statistics(p);
  CHECK(f.pair.normal.empty());
  REQUIRE(f.net.size() == 2);
  CHECK(f.net[0] > 0);
}

// Figures 12-14 are these histograms. Samples at the quantiles of an exponential law with mean f0
// (the classic shape of a granular bed's contact forces): each bin's probability density must be
// the law's mean density over that bin, (exp(-lo/f0) - exp(-hi/f0)) / width, to within the
// count of one sample; the densities integrate to 1, and f_mid_over_mean is the bin centre over
// the samples' mean.
TEST_CASE("force distribution files: the density of exponential forces, bin by bin, and the CSV's columns") {
  constexpr double f0 = 2.5e-7;   // N, about a 75 um sphere's weight
  constexpr std::size_t samples = 200000, bins = 50;
  std::vector<double> f(samples);
  double sum = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    f[k] = -f0 * std::log1p(-(static_cast<double>(k) + 0.5) / static_cast<double>(samples));
    sum += f[k];
  }
  const double mean = sum / static_cast<double>(samples);
  const analysis::Histogram h = analysis::histogram(f, bins);
  REQUIRE(h.counts.size() == bins);
  CHECK(h.total == samples);
  const double largest = *std::max_element(f.begin(), f.end());
  CHECK(h.hi(bins - 1) == doctest::Approx(largest).epsilon(1e-12));   // the largest sample is in the last bin
  std::size_t counted = 0;
  for (std::size_t c : h.counts) counted += c;
  CHECK(counted == samples);

  const std::filesystem::path file = "force_histogram_test.csv";
  analysis::detail::write_histogram(file, f, bins);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  CHECK(line == "f_lo_N,f_hi_N,f_mid_over_mean,count,probability_density_per_N");
  double integral = 0;
  std::size_t rows = 0, compared = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) v.push_back(std::stod(c));
    REQUIRE(v.size() == 5);
    const double lo = v[0], hi = v[1], width = hi - lo;
    CHECK(lo == doctest::Approx(h.lo(rows)).epsilon(1e-11));
    CHECK(v[2] == doctest::Approx(0.5 * (lo + hi) / mean).epsilon(1e-10));
    CHECK(v[3] == static_cast<double>(h.counts[rows]));
    integral += v[4] * width;
    const double expected = (std::exp(-lo / f0) - std::exp(-hi / f0)) / width;   // 1/N
    const double one_sample = 1.0 / (static_cast<double>(samples) * width);
    if (expected * width * static_cast<double>(samples) > 50) {   // bins with 50 or more samples
      CHECK(std::abs(v[4] - expected) <= 1.01 * one_sample);
      ++compared;
    }
    ++rows;
  }
  CHECK(rows == bins);
  CHECK(compared >= 20);
  CHECK(integral == doctest::Approx(1.0).epsilon(1e-9));
  // The mean of the exponential samples is f0 (to the quantile rule's error at the tail).
  CHECK(mean == doctest::Approx(f0).epsilon(2e-4));
}

TEST_CASE("forces: a contact held by cohesion, with a tangential part, and a sphere on two walls") {
  // Pair (1, 0) pulls: F_n = -1e-7 N on sphere 1, with a sideways 3e-8 N; sphere 0 also rests on the
  // floor (2e-7 N up) and presses a side wall (1e-7 N along +x). By hand: |F_pair| =
  // sqrt(1e-14 + 9e-16) N; the net on 0 is -(3e-8, 0, -1e-7) + (0, 0, 2e-7) + (1e-7, 0, 0) =
  // (7e-8, 0, 3e-7) N.
  analysis::Packing p = stack_geometry();
  p.contacts = std::vector<analysis::ContactRecord>{{1, 0, -1e-7, Vec3(3e-8, 0, -1e-7)},
                                                    {0, -1 - 4, 2e-7, Vec3(0, 0, 2e-7)},
                                                    {0, -1 - 0, 1e-7, Vec3(1e-7, 0, 0)}};
  const auto f = analysis::force_statistics(p);
  const double pair = std::sqrt(1e-14 + 9e-16);
  CHECK(f.pair.tensile == 1);
  CHECK(f.wall.tensile == 0);
  CHECK(f.pair.normal == std::vector<double>{1e-7});   // |F_n|: the histogram holds magnitudes
  CHECK(f.pair.signed_normal == std::vector<double>{-1e-7});   // and the signed one the sign
  CHECK(f.wall.signed_normal == std::vector<double>{2e-7, 1e-7});
  REQUIRE(f.pair.magnitude.size() == 1);
  CHECK(f.pair.magnitude[0] == doctest::Approx(pair).epsilon(1e-15));
  CHECK(f.wall.normal == std::vector<double>{2e-7, 1e-7});
  REQUIRE(f.net.size() == 2);
  CHECK(f.net[1] == doctest::Approx(pair).epsilon(1e-15));
  CHECK(f.net[0] == doctest::Approx(std::sqrt(49e-16 + 9e-14)).epsilon(1e-15));
  CHECK(f.sum_of_magnitudes[0] == doctest::Approx(pair + 3e-7).epsilon(1e-15));
  CHECK(f.sum_of_magnitudes[1] == doctest::Approx(pair).epsilon(1e-15));
}

TEST_CASE("forces: the signed histogram has 0 as a bin edge, tensile forces below it, compressive above") {
  // -3 ... 5 N in 8 bins: the negative side gets 8 x 3/8 = 3 bins, both sides 1 N wide.
  const analysis::Histogram h = analysis::signed_histogram({-3, -1, 0, 0.5, 2, 5}, 8);
  CHECK(h.zero_bin == 3);
  CHECK(h.width == 1.0);
  CHECK(h.lo(0) == -3.0);
  CHECK(h.lo(3) == 0.0);
  CHECK(h.hi(7) == 5.0);
  // Bins are [lo, hi): -1 starts the bin [-1, 0), 0 is compressive (F_n >= 0), 5 closes the last.
  CHECK(h.counts == std::vector<std::size_t>{1, 0, 1, 2, 0, 1, 0, 1});
  CHECK(h.total == 6);
  // Density: a bin's share over its width (1 N): 2 of 6 samples in [0, 1) N.
  CHECK(h.density(3) == doctest::Approx(2.0 / 6.0).epsilon(1e-15));
  CHECK(h.density(1) == 0.0);
  CHECK(analysis::signed_histogram({}, 5).density(0) == 0.0);
  // Unequal sides: the wider bin of the two serves both, so the range covers both ends, exactly
  // (the width is widened by ulps where its quotient rounded down).
  // -1 and 4 in 4 bins: one bin below 0 (4 x 1/5 rounds to 1), three above, 4/3 wide.
  const analysis::Histogram u = analysis::signed_histogram({-1e-7, 1e-7, 4e-7}, 4);
  CHECK(u.width == doctest::Approx(4e-7 / 3).epsilon(1e-14));
  CHECK(u.lo(1) == 0.0);
  CHECK(u.lo(0) <= -1e-7);
  CHECK(u.hi(3) >= 4e-7);
  CHECK(u.counts == std::vector<std::size_t>{1, 1, 0, 1});
  // Widths whose quotients round: every extreme inside, over many ranges.
  for (int k = 1; k <= 200; ++k) {
    const double lo = -0.1 * k / 7.0, hi = 0.05 * k / 3.0;
    const analysis::Histogram r = analysis::signed_histogram({lo, hi, 0.0, lo / 3}, 7);
    CAPTURE(k);
    CHECK(r.lo(0) <= lo);
    CHECK(r.hi(6) >= hi);
    CHECK(r.lo(r.zero_bin) == 0.0);
    CHECK(r.counts[0] == 1);          // the smallest, in the first bin
    CHECK(r.counts[6] >= 1);          // the largest, in the last
    CHECK(r.counts[r.zero_bin] >= 1);   // 0, in the first bin above 0
  }
  // One sign only: the bins start or end at 0. Both signs in one bin asked: two bins.
  CHECK(analysis::signed_histogram({-2, -1}, 2).counts == std::vector<std::size_t>{1, 1});
  CHECK(analysis::signed_histogram({-2, -1}, 2).hi(1) == 0.0);
  CHECK(analysis::signed_histogram({1, 2}, 2).lo(0) == 0.0);
  CHECK(analysis::signed_histogram({1, 2}, 2).counts == std::vector<std::size_t>{0, 2});
  CHECK(analysis::signed_histogram({-1, 1}, 1).counts == std::vector<std::size_t>{1, 1});
  CHECK(analysis::signed_histogram({}, 5).counts == std::vector<std::size_t>(5, 0));
  CHECK(analysis::signed_histogram({0, 0}, 3).counts == std::vector<std::size_t>{2, 0, 0});
}
