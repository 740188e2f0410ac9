#pragma once
// Replicate statistics of a study: the mean of K replicate runs and its 95% confidence interval
// from Student's t distribution with K - 1 degrees of freedom (the replicates are independent runs
// that differ only in their seed, so their spread is the seed-to-seed noise of the packing).
#include <cmath>
#include <cstddef>
#include <vector>

namespace dempack::study {

/// The 0.975 quantile of Student's t with `dof` degrees of freedom (dof >= 1): the two-sided 95%
/// factor. Exact to 9 digits for dof <= 30 (tabulated); beyond that the Cornish-Fisher expansion
/// about the normal quantile, which is within 1e-5 of the exact value there.
inline double student_t_975(std::size_t dof) {
  static constexpr double table[31] = {
      NAN,         12.706204736, 4.302652730, 3.182446305, 2.776445105, 2.570581836, 2.446911851, 2.364624252,
      2.306004135, 2.262157163,  2.228138852, 2.200985160, 2.178812830, 2.160368656, 2.144786688, 2.131449546,
      2.119905299, 2.109815578,  2.100922040, 2.093024054, 2.085963447, 2.079613845, 2.073873068, 2.068657610,
      2.063898562, 2.059538553,  2.055529439, 2.051830516, 2.048407142, 2.045229642, 2.042272456};
  if (dof == 0) return NAN;
  if (dof <= 30) return table[dof];
  const double z = 1.959963984540054, n = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

/// Mean and 95% confidence interval of replicate values. With one value (or none) the interval is
/// unknown: half_width is NaN, which reports print as an empty cell. So it is where the replicates
/// agree (to 1e-12 of their mean): `tied`.
struct Estimate {
  std::size_t count = 0;
  double mean = NAN;
  double std_dev = NAN;      ///< sample standard deviation (K - 1 in the denominator)
  double half_width = NAN;   ///< t_{0.975, K-1} s / sqrt(K)

  /// Two or more values, all equal: no estimate of their spread, so no interval.
  bool tied() const { return count >= 2 && std_dev == 0; }
  double low() const { return mean - half_width; }
  double high() const { return mean + half_width; }
};

/// NaN values (a quantity a run could not measure, e.g. forces of a packing without contacts) are
/// left out, and `count` says how many were used.
inline Estimate estimate(const std::vector<double>& values) {
  Estimate e;
  double sum = 0;
  for (double v : values)
    if (!std::isnan(v)) sum += v, ++e.count;
  if (e.count == 0) return e;
  e.mean = sum / static_cast<double>(e.count);
  if (e.count < 2) return e;
  double ss = 0;
  for (double v : values)
    if (!std::isnan(v)) ss += (v - e.mean) * (v - e.mean);
  e.std_dev = std::sqrt(ss / static_cast<double>(e.count - 1));
  // Replicates that agree exactly: a coordination number repeats (it moves in steps of 2/N), an RDF
  // peak falls in the same bin. Their s = 0 (or 1e-16, from rounding the sum) is a draw of a noisy
  // quantity, not a measured absence of noise: a zero-width interval would claim a precision the
  // runs do not have, so there is none, as for one run.
  if (e.std_dev <= 1e-12 * std::abs(e.mean)) {
    e.std_dev = 0;
    return e;
  }
  e.half_width = student_t_975(e.count - 1) * e.std_dev / std::sqrt(static_cast<double>(e.count));
  return e;
}

}  // namespace dempack::study
