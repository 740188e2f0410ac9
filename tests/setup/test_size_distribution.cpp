// Size distributions against their exact laws: evenly spaced uniform radii exactly, random laws
// within 5 standard errors of the sample size, the truncated Gaussian against its analytic
// standard deviation, mass weighting against the mass fractions it must give.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/setup/size_distribution.hpp>

using namespace dempack;

namespace {

SizeDistribution law(SizeDistributionKind kind, SizeWeighting w = SizeWeighting::number) {
  SizeDistribution d;
  d.distribution = kind;
  d.weighting = w;
  return d;
}

double mean_of(const std::vector<double>& r) { return std::accumulate(r.begin(), r.end(), 0.0) / r.size(); }

double std_of(const std::vector<double>& r) {
  const double m = mean_of(r);
  double v = 0;
  for (double x : r) v += (x - m) * (x - m);
  return std::sqrt(v / r.size());
}

/// Standard deviation of N(0, 1) truncated to [-t, t]: sqrt(1 - 2 t phi(t) / (2 Phi(t) - 1)).
double truncated_normal_sigma(double t) {
  const double phi = std::exp(-0.5 * t * t) / std::sqrt(2.0 * pi);
  const double mass = std::erf(t / std::sqrt(2.0));
  return std::sqrt(1.0 - 2.0 * t * phi / mass);
}

/// Fraction of the total r^3 carried by radii <= x.
double mass_fraction_below(const std::vector<double>& r, double x) {
  double below = 0, total = 0;
  for (double v : r) {
    total += v * v * v;
    if (v <= x) below += v * v * v;
  }
  return below / total;
}

}  // namespace

TEST_CASE("monosized: every radius is the mean radius") {
  const auto r = draw_radii(law(SizeDistributionKind::monosized), 100, 1);
  for (double x : r) CHECK(x == 75e-6);
  const SizeReport s = size_report(r);
  CHECK(s.min_radius == 75e-6);
  CHECK(s.max_radius == 75e-6);
  CHECK(s.mean_radius == doctest::Approx(75e-6).epsilon(1e-15));
  CHECK(s.d10 == 150e-6);
  CHECK(s.d50 == 150e-6);
  CHECK(s.d90 == 150e-6);
  CHECK(s.solid_volume == doctest::Approx(100 * 4.0 / 3.0 * pi * std::pow(75e-6, 3)).epsilon(1e-14));
}

TEST_CASE("uniform, evenly spaced: radii rise linearly from R - w/2 to R + w/2 (the paper's wording)") {
  const std::size_t n = 1000;
  const auto r = draw_radii(law(SizeDistributionKind::uniform), n, 1);
  REQUIRE(r.size() == n);
  CHECK(r.front() == 75e-6 - 0.5 * 40e-6);   // R - w/2 and R + w/2, to the last bit
  CHECK(r.back() == 75e-6 + 0.5 * 40e-6);
  const double h = 40e-6 / (n - 1);
  for (std::size_t k = 1; k < n; ++k) CHECK(r[k] - r[k - 1] == doctest::Approx(h).epsilon(1e-9));
  // Evenly spaced points: mean R, variance h^2 (n^2 - 1) / 12.
  const SizeReport s = size_report(r);
  CHECK(s.mean_radius == doctest::Approx(75e-6).epsilon(1e-14));
  CHECK(s.std_radius == doctest::Approx(h * std::sqrt((n * n - 1.0) / 12.0)).epsilon(1e-10));
  // Number percentiles: the ceil(x n / 100)-th smallest radius.
  CHECK(s.d10 == 2 * r[99]);
  CHECK(s.d50 == 2 * r[499]);
  CHECK(s.d90 == 2 * r[899]);
}

TEST_CASE("uniform, random: independent draws within R +- w/2 with mean R and sigma w / sqrt 12") {
  SizeDistribution d = law(SizeDistributionKind::uniform);
  d.uniform_random = true;
  const std::size_t n = 100000;
  const auto r = draw_radii(d, n, 5);
  CHECK(*std::min_element(r.begin(), r.end()) >= 55e-6);
  CHECK(*std::max_element(r.begin(), r.end()) < 95e-6);
  const double sigma = 40e-6 / std::sqrt(12.0);
  CHECK(std::fabs(mean_of(r) - 75e-6) < 5 * sigma / std::sqrt(n));
  // SE of the sample sigma of a uniform law: sigma sqrt((kurtosis - 1) / (4 n)), kurtosis 9/5.
  CHECK(std::fabs(std_of(r) - sigma) < 5 * sigma * std::sqrt(0.8 / (4.0 * n)));
  // The number median of a uniform law is its centre.
  const SizeReport s = size_report(r);
  CHECK(std::fabs(s.d50 / 2 - 75e-6) < 5 * 40e-6 * 0.5 / std::sqrt(n));
}

TEST_CASE("Gaussian: truncated at 3 sigma by redrawing, sigma of the truncated law") {
  const std::size_t n = 400000;
  const auto r = draw_radii(law(SizeDistributionKind::gaussian), n, 3);
  const double R = 75e-6, sigma = 13.33e-6;
  const double lo = *std::min_element(r.begin(), r.end()), hi = *std::max_element(r.begin(), r.end());
  CHECK(lo >= R - 3 * sigma);
  CHECK(hi <= R + 3 * sigma);
  // Redrawing (not clipping): no pile-up at the bounds, and the tails up to 3 sigma are populated
  // (expected 2 (Phi(3) - Phi(2.9)) / 0.9973 n = 413 draws beyond 2.9 sigma).
  std::size_t at_bound = 0, beyond_29 = 0, within_1 = 0;
  for (double x : r) {
    at_bound += std::fabs(std::fabs(x - R) - 3 * sigma) < 1e-18;
    beyond_29 += std::fabs(x - R) > 2.9 * sigma;
    within_1 += std::fabs(x - R) < sigma;
  }
  CHECK(at_bound == 0);
  CHECK(beyond_29 > 300);
  CHECK(beyond_29 < 530);
  const double s_t = sigma * truncated_normal_sigma(3.0);   // 0.98658 sigma
  CHECK(std::fabs(mean_of(r) - R) < 5 * s_t / std::sqrt(n));
  // SE of the sample sigma ~ sigma / sqrt(2 n) (slightly less for the lighter-tailed truncated law);
  // 4 SE = 0.45 %, so an untruncated sigma (1.4 % larger) fails.
  CHECK(std::fabs(std_of(r) - s_t) < 4 * s_t / std::sqrt(2.0 * n));
  const double p1 = std::erf(1 / std::sqrt(2.0)) / std::erf(3 / std::sqrt(2.0));   // 0.684537
  CHECK(std::fabs(static_cast<double>(within_1) / n - p1) < 5 * std::sqrt(p1 * (1 - p1) / n));
}

TEST_CASE("mass weighting, uniform evenly spaced: the mass is spread uniformly over R +- w/2") {
  const auto r = draw_radii(law(SizeDistributionKind::uniform, SizeWeighting::mass), 4000, 1);
  CHECK(r.front() == 75e-6 - 0.5 * 40e-6);   // R - w/2 and R + w/2, to the last bit
  CHECK(r.back() == 75e-6 + 0.5 * 40e-6);
  CHECK(std::is_sorted(r.begin(), r.end()));
  // Mass-uniform: a fraction q of the mass lies below lo + q w. (Number-uniform radii would put
  // only 0.311 of the mass below the centre.) The discrete quantiles are exact to O(1/N).
  for (double q : {0.1, 0.25, 0.5, 0.75, 0.9}) CHECK(std::fabs(mass_fraction_below(r, 55e-6 + q * 40e-6) - q) < 2e-3);
  const SizeReport s = size_report(r, SizeWeighting::mass);
  CHECK(s.d50 == doctest::Approx(150e-6).epsilon(2e-3));   // mass median diameter = 2 x centre
  CHECK(s.d10 == doctest::Approx(2 * (55e-6 + 4e-6)).epsilon(2e-3));
  CHECK(s.d90 == doctest::Approx(2 * (55e-6 + 36e-6)).epsilon(2e-3));
  CHECK(s.mean_radius < 75e-6);   // more small particles than large ones by number
}

TEST_CASE("mass weighting, uniform random: the mass fractions of a mass-uniform law") {
  SizeDistribution d = law(SizeDistributionKind::uniform, SizeWeighting::mass);
  d.uniform_random = true;
  const std::size_t n = 100000;
  const auto r = draw_radii(d, n, 9);
  // Mass fraction below the centre is 1/2; its sampling SE is below 1/sqrt(n) (weights <= 5.2x the
  // smallest, so the effective sample size stays above n / 2).
  CHECK(std::fabs(mass_fraction_below(r, 75e-6) - 0.5) < 5 * std::sqrt(0.25 * 2.0 / n));
}

TEST_CASE("mass weighting, Gaussian: the mass-weighted law is the truncated Gaussian") {
  const std::size_t n = 200000;
  const auto r = draw_radii(law(SizeDistributionKind::gaussian, SizeWeighting::mass), n, 4);
  const double R = 75e-6, s_t = 13.33e-6 * truncated_normal_sigma(3.0);
  double w = 0, w1 = 0, w2 = 0, ww = 0;
  for (double x : r) {
    const double m = x * x * x;
    w += m;
    ww += m * m;
    w1 += m * x;
    w2 += m * x * x;
  }
  const double n_eff = w * w / ww;   // Kish effective sample size of the weighted mean
  const double mean_m = w1 / w, sigma_m = std::sqrt(w2 / w - mean_m * mean_m);
  CHECK(std::fabs(mean_m - R) < 5 * s_t / std::sqrt(n_eff));
  CHECK(std::fabs(sigma_m - s_t) < 5 * s_t / std::sqrt(2.0 * n_eff));
  // By number the small particles dominate: the number mean lies clearly below R.
  CHECK(mean_of(r) < R - 0.05 * s_t);
}

TEST_CASE("size_report percentiles follow the documented definition") {
  std::vector<double> r;
  for (int k = 10; k >= 1; --k) r.push_back(k);   // unsorted on purpose
  const SizeReport n = size_report(r, SizeWeighting::number);
  CHECK(n.d10 == 2);
  CHECK(n.d50 == 10);
  CHECK(n.d90 == 18);
  CHECK(n.mean_radius == 5.5);
  CHECK(n.min_radius == 1);
  CHECK(n.max_radius == 10);
  // Mass weights k^3; cumulative 1 9 36 100 225 441 784 1296 2025 3025: 10 % -> 441 (r = 6),
  // 50 % -> 2025 (r = 9), 90 % -> 3025 (r = 10).
  const SizeReport m = size_report(r, SizeWeighting::mass);
  CHECK(m.d10 == 12);
  CHECK(m.d50 == 18);
  CHECK(m.d90 == 20);
}

TEST_CASE("draws are reproducible from the seed, bit for bit, and differ between seeds") {
  for (auto kind : {SizeDistributionKind::uniform, SizeDistributionKind::gaussian}) {
    SizeDistribution d = law(kind);
    d.uniform_random = true;
    const auto a = draw_radii(d, 5000, 77), b = draw_radii(d, 5000, 77), c = draw_radii(d, 5000, 78);
    CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    std::size_t same = 0;
    for (std::size_t k = 0; k < a.size(); ++k) same += a[k] == c[k];
    CHECK(same == 0);
  }
}

TEST_CASE("size distribution: bad values are refused naming the field") {
  const auto field_of = [](const SizeDistribution& d) {
    try {
      d.validate("particles");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  SizeDistribution d;
  d.mean_radius = -1e-6;
  CHECK(field_of(d) == "particles.mean_radius");
  d.mean_radius = 0;
  CHECK(field_of(d) == "particles.mean_radius");
  d = law(SizeDistributionKind::gaussian);
  d.gaussian_sigma = -1e-6;
  CHECK(field_of(d) == "particles.gaussian_sigma");
  d.gaussian_sigma = 30e-6;   // 75 - 3 * 30 < 0
  CHECK(field_of(d) == "particles.gaussian_sigma");
  d.gaussian_sigma = 13.33e-6;
  d.gaussian_truncation_sigmas = 0;
  CHECK(field_of(d) == "particles.gaussian_truncation_sigmas");
  d = law(SizeDistributionKind::uniform);
  d.uniform_width = 150e-6;
  CHECK(field_of(d) == "particles.uniform_width");
  // Laws that keep almost no draw are refused at the draw, naming the field, instead of spinning for
  // hours: a truncation of 1e-9 sigma keeps 8e-10 of the normal draws; mass weighting with
  // R - 3 sigma = 0.03 um keeps about 3e-6 of them.
  const auto draw_field = [](const SizeDistribution& law_) {
    try {
      draw_radii(law_, 1000, 1);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  d = law(SizeDistributionKind::gaussian);
  d.gaussian_truncation_sigmas = 1e-9;
  CHECK(field_of(d) == "(accepted)");   // a valid law, but a near-empty one
  CHECK(draw_field(d) == "particles.gaussian_truncation_sigmas");
  d = law(SizeDistributionKind::gaussian);
  d.gaussian_sigma = 24.99e-6;
  d.weighting = SizeWeighting::mass;
  CHECK(draw_field(d) == "particles.gaussian_truncation_sigmas");
  d.gaussian_sigma = 13.33e-6;   // the paper's law, mass-weighted: drawn
  CHECK(draw_field(d) == "(accepted)");
  CHECK_THROWS_AS(parse_size_distribution("lognormal"), InputError);
  CHECK(parse_size_distribution("gaussian") == SizeDistributionKind::gaussian);
  CHECK_THROWS_AS(parse_size_weighting("volume"), InputError);
}
