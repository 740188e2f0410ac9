#pragma once
// Particle size distributions of the paper (section "Simulation"): monosized; uniform over a range
// of 40 um ("the sizes of particles linearly increase from the minimum to the maximum"); Gaussian
// with sigma = 13.33 um. All radii are in metres.
//
// Uniform: by default the N radii are evenly spaced from R - w/2 to R + w/2, both ends included,
//   exactly as the paper describes; `uniform_random` draws them independently instead.
// Gaussian: r = R + sigma z, z standard normal, and a draw with |z| > t (t = truncation_sigmas,
//   default 3) is discarded and redrawn. The result is the normal law truncated to
//   [R - t sigma, R + t sigma] and renormalised (not clipped: nothing piles up at the bounds).
//
// Weighting. `number` (default): the stated law is the distribution of particle counts over radius.
// `mass`: the stated law is the distribution of particle MASS (equivalently solid volume, one
//   material) over radius, as sieve or laser sizing reports it: the fraction of the total mass in
//   [r, r + dr] is f(r) dr. The number density is then proportional to f(r) / r^3, which is what is
//   sampled:
//     uniform, evenly spaced: radius k at number-CDF quantile q_k = k / (N-1) of F(r) proportional
//       to r_lo^-2 - r^-2, i.e. r_k = (r_lo^-2 - q_k (r_lo^-2 - r_hi^-2))^(-1/2);
//     uniform, random: the same inverse CDF at q uniform in [0, 1);
//     Gaussian: a truncated-normal draw r is kept with probability (r_lo / r)^3 (r_lo the lower
//       truncation bound), else the whole draw is repeated (rejection sampling, exact).
//   Monosized is the same under both weightings.
//
// Reproducible: every number comes from dempack::Rng on its own stream of the seed.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/core/vec3.hpp>
#include <dempack/setup/random.hpp>

namespace dempack {

enum class SizeDistributionKind { monosized, uniform, gaussian };
enum class SizeWeighting { number, mass };

inline constexpr std::array<std::string_view, 3> size_distribution_names = {"monosized", "uniform", "gaussian"};
inline constexpr std::array<std::string_view, 2> size_weighting_names = {"number", "mass"};

inline std::string_view to_string(SizeDistributionKind k) { return size_distribution_names[static_cast<int>(k)]; }
inline std::string_view to_string(SizeWeighting w) { return size_weighting_names[static_cast<int>(w)]; }

namespace detail {
template <std::size_t N>
std::string join_names(const std::array<std::string_view, N>& names) {
  std::string s;
  for (auto n : names) s.append(s.empty() ? "" : ", ").append(n);
  return s;
}
}  // namespace detail

/// Throws InputError(field, name, ...) listing the valid names when `name` is unknown.
inline SizeDistributionKind parse_size_distribution(std::string_view name, std::string_view field = "distribution") {
  for (std::size_t k = 0; k < size_distribution_names.size(); ++k)
    if (name == size_distribution_names[k]) return static_cast<SizeDistributionKind>(k);
  throw InputError(field, name, "unknown size distribution; valid: " + detail::join_names(size_distribution_names));
}

inline SizeWeighting parse_size_weighting(std::string_view name, std::string_view field = "weighting") {
  for (std::size_t k = 0; k < size_weighting_names.size(); ++k)
    if (name == size_weighting_names[k]) return static_cast<SizeWeighting>(k);
  throw InputError(field, name, "unknown weighting; valid: " + detail::join_names(size_weighting_names));
}

/// The Rng stream that draws radii (insertion uses another).
inline constexpr std::uint64_t radius_stream = 1;

struct SizeDistribution {
  SizeDistributionKind distribution = SizeDistributionKind::monosized;
  double mean_radius = 75e-6;                 ///< R, m: the centre of the stated law
  double uniform_width = 40e-6;               ///< w, m: uniform radii span [R - w/2, R + w/2]
  bool uniform_random = false;                ///< uniform: independent draws instead of evenly spaced
  double gaussian_sigma = 13.33e-6;           ///< sigma, m
  double gaussian_truncation_sigmas = 3.0;    ///< t: Gaussian radii lie in [R - t sigma, R + t sigma]
  SizeWeighting weighting = SizeWeighting::number;

  /// Smallest radius the law can produce, m.
  double min_radius() const noexcept {
    switch (distribution) {
      case SizeDistributionKind::uniform: return mean_radius - 0.5 * uniform_width;
      case SizeDistributionKind::gaussian: return mean_radius - gaussian_truncation_sigmas * gaussian_sigma;
      default: return mean_radius;
    }
  }
  /// Largest radius the law can produce, m.
  double max_radius() const noexcept {
    switch (distribution) {
      case SizeDistributionKind::uniform: return mean_radius + 0.5 * uniform_width;
      case SizeDistributionKind::gaussian: return mean_radius + gaussian_truncation_sigmas * gaussian_sigma;
      default: return mean_radius;
    }
  }

  /// Throws InputError naming the first bad field; `prefix` is the owner ("particles").
  void validate(const std::string& prefix = "particles") const {
    require(mean_radius > 0 && std::isfinite(mean_radius), prefix + ".mean_radius", mean_radius, "must be > 0");
    // Checked whichever distribution is chosen: a scenario file keeps every value, and a negative
    // one is an error even where it is not used.
    require(uniform_width >= 0 && std::isfinite(uniform_width), prefix + ".uniform_width", uniform_width,
            "must be >= 0");
    require(gaussian_sigma >= 0 && std::isfinite(gaussian_sigma), prefix + ".gaussian_sigma", gaussian_sigma,
            "must be >= 0");
    require(gaussian_truncation_sigmas > 0 && gaussian_truncation_sigmas <= 10, prefix + ".gaussian_truncation_sigmas",
            gaussian_truncation_sigmas, "must be in (0, 10]");
    if (distribution == SizeDistributionKind::uniform) {
      require(min_radius() > 0, prefix + ".uniform_width", uniform_width,
              "must be < 2 mean_radius (the smallest radius R - w/2 would be <= 0)");
    }
    if (distribution == SizeDistributionKind::gaussian) {
      require(min_radius() > 0, prefix + ".gaussian_sigma", gaussian_sigma,
              "mean_radius - truncation_sigmas * sigma must be > 0 (no zero or negative radii)");
    }
  }
};

namespace detail {

/// Inverse of the number CDF for a mass-uniform law on [lo, hi] (number density ~ r^-3).
inline double mass_uniform_quantile(double lo, double hi, double q) {
  const double a = 1.0 / (lo * lo), b = 1.0 / (hi * hi);
  return 1.0 / std::sqrt(a - q * (a - b));
}

/// Normal draws a truncated, possibly mass-weighted Gaussian law may take for `count` radii before
/// it is refused as near-empty: a law that keeps fewer than one draw in a thousand (a truncation
/// below 0.0013 sigma, or a mass weighting whose smallest radius is below a tenth of the mean)
/// would otherwise spin for hours before any refusal. The paper's laws keep one in ten or more.
inline std::uint64_t draw_budget(std::size_t count) { return 1000 * static_cast<std::uint64_t>(count) + 1'000'000; }

/// A draw of the normal law truncated at +-t sigma; `draws` counts every normal draw taken.
inline double truncated_normal(Rng& rng, double mean, double sigma, double t, std::uint64_t& draws,
                               std::uint64_t budget) {
  while (draws < budget) {
    ++draws;
    const double z = rng.normal();
    if (std::fabs(z) <= t) return mean + sigma * z;
  }
  throw InputError("particles.gaussian_truncation_sigmas", format_value(t),
                   "with this law keeps fewer than one draw in a thousand: too narrow a truncation, or (mass "
                   "weighting) too small a smallest radius against the mean");
}

}  // namespace detail

/// Draws `count` radii (m) from `d` with `seed`. Evenly spaced uniform radii come out in increasing
/// order; random laws in draw order. Same seed, same bits, on every platform.
inline std::vector<double> draw_radii(const SizeDistribution& d, std::size_t count, std::uint64_t seed) {
  d.validate();
  std::vector<double> r(count);
  Rng rng(seed, radius_stream);
  const double lo = d.min_radius(), hi = d.max_radius();
  const bool mass = d.weighting == SizeWeighting::mass;
  std::uint64_t draws = 0;
  const std::uint64_t budget = detail::draw_budget(count);
  for (std::size_t k = 0; k < count; ++k) {
    switch (d.distribution) {
      case SizeDistributionKind::monosized: r[k] = d.mean_radius; break;
      case SizeDistributionKind::uniform: {
        const double q = d.uniform_random ? rng.uniform01()
                         : count > 1      ? static_cast<double>(k) / static_cast<double>(count - 1)
                                          : 0.5;
        if (mass && hi > lo) {
          r[k] = detail::mass_uniform_quantile(lo, hi, q);
          // The quantile formula reproduces the end points only to rounding; pin them.
          if (!d.uniform_random && count > 1 && k == 0) r[k] = lo;
          if (!d.uniform_random && count > 1 && k == count - 1) r[k] = hi;
        } else {
          // R + w (q - 1/2) is symmetric about R and hits both ends exactly.
          r[k] = d.mean_radius + d.uniform_width * (q - 0.5);
        }
        break;
      }
      case SizeDistributionKind::gaussian: {
        const double t = d.gaussian_truncation_sigmas;
        double x = detail::truncated_normal(rng, d.mean_radius, d.gaussian_sigma, t, draws, budget);
        if (mass)
          while (rng.uniform01() >= (lo / x) * (lo / x) * (lo / x))
            x = detail::truncated_normal(rng, d.mean_radius, d.gaussian_sigma, t, draws, budget);
        r[k] = x;
        break;
      }
    }
  }
  return r;
}

/// Summary of a set of radii. d10/d50/d90 are DIAMETERS (m), as powder sizing reports them: D_x is
/// 2 r_k for the smallest sorted radius r_k at which the cumulative weight reaches x % of the
/// total, the weight of a particle being 1 (number weighting) or r^3 (mass weighting). No
/// interpolation: with number weighting D_x is twice the ceil(x N / 100)-th smallest radius.
struct SizeReport {
  std::size_t count = 0;
  SizeWeighting weighting = SizeWeighting::number;
  double min_radius = 0;      ///< m
  double max_radius = 0;      ///< m
  double mean_radius = 0;     ///< number mean, m
  double std_radius = 0;      ///< number standard deviation (1/N), m
  double d10 = 0, d50 = 0, d90 = 0;   ///< diameters, m
  double solid_volume = 0;    ///< sum of 4/3 pi r^3, m^3
};

inline SizeReport size_report(std::span<const double> radii, SizeWeighting weighting = SizeWeighting::number) {
  SizeReport s;
  s.count = radii.size();
  s.weighting = weighting;
  if (radii.empty()) return s;
  std::vector<double> r(radii.begin(), radii.end());
  std::sort(r.begin(), r.end());
  s.min_radius = r.front();
  s.max_radius = r.back();
  double sum = 0, sum_cube = 0;
  for (double x : r) {
    sum += x;
    sum_cube += x * x * x;
  }
  const double n = static_cast<double>(r.size());
  s.mean_radius = sum / n;
  double var = 0;
  for (double x : r) var += square(x - s.mean_radius);
  s.std_radius = std::sqrt(var / n);
  s.solid_volume = 4.0 / 3.0 * pi * sum_cube;

  const bool mass = weighting == SizeWeighting::mass;
  const double total = mass ? sum_cube : n;
  const auto percentile = [&](double percent) {
    const double threshold = percent * total / 100.0;
    double cumulative = 0;
    for (double x : r) {
      cumulative += mass ? x * x * x : 1.0;
      if (cumulative >= threshold) return 2.0 * x;
    }
    return 2.0 * r.back();   // rounding in the mass sum: the largest particle
  };
  s.d10 = percentile(10);
  s.d50 = percentile(50);
  s.d90 = percentile(90);
  return s;
}

}  // namespace dempack
