#pragma once
// Contact-force statistics of a packing that carries its forces (contact records and/or per-
// particle net contact forces).
//
//  - normal-force magnitudes |F_n| over particle-particle contacts, and separately over
//    particle-wall contacts (with the count of tensile, i.e. cohesion-held, contacts; their
//    histograms hold the magnitudes, tensile and compressive together, as the paper's Figures
//    13-14 plot a force's size);
//  - the signed normal forces F_n, same split (> 0 pushes apart, < 0 held by cohesion): in a
//    cohesive bed about half the contacts are tensile, which only a signed histogram shows;
//  - magnitudes of the whole contact force |F_ij| (normal + tangential), same split;
//  - per particle: the magnitude of the net contact force |sum_j F_ij| (no gravity), and the sum
//    of the magnitudes sum_j |F_ij|.
//
// The paper's Tables 6-7 "magnitude of mean net contact force" has three readings: the per-particle
// resultant |sum_j F_ij|, the per-contact |F_ij|, or the per-particle sum_j |F_ij|. In a settled bed
// the resultant balances gravity, so its mean is about m g and grows as r^3 (it would be 1.36e-7 N
// at r = 75 um and 5.6e-7 N at 120 um, iron). Table 6 (monosized, cohesion) gives 1.4 m g at 75 um
// rising to 4.1 m g at 120 um (x12 over the range, r^5 gives x10.5; 1.4-4.4 m g over Tables 6-7): about 0.55 m g times the bed depth in diameters, the
// growth of a contact's load under the weight above it (4500 spheres in a fixed box: depth ~ r^2
// diameters, times the r^3 weight). So the tables read as a contact-force magnitude, per contact or
// summed per particle, not as the resultant; all three are reported.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <dempack/analysis/packing.hpp>

namespace dempack::analysis {

struct SampleStats {
  std::size_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

inline SampleStats stats_of(const std::vector<double>& v) {
  SampleStats s;
  s.count = v.size();
  if (v.empty()) return s;
  double sum = 0, mx = v.front();
  for (double x : v) {
    sum += x;
    mx = std::max(mx, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  s.max = mx;
  return s;
}

/// Equal bins (N); bin `zero_bin` starts at 0 (0 for magnitudes). An edge is (k - zero_bin) times
/// the width, one product and no sum, so that 0 is an edge exactly however the caller compiles.
struct Histogram {
  std::size_t zero_bin = 0;
  double width = 0;
  std::vector<std::size_t> counts;
  std::size_t total = 0;
  double lo(std::size_t k) const noexcept { return edge(k); }
  double hi(std::size_t k) const noexcept { return edge(k + 1); }
  /// Bin k's probability density (per newton for forces): its share of the samples over its width.
  double density(std::size_t k) const noexcept {
    return total > 0 ? static_cast<double>(counts[k]) / (static_cast<double>(total) * width) : 0.0;
  }

 private:
  double edge(std::size_t k) const noexcept {
    return (static_cast<double>(k) - static_cast<double>(zero_bin)) * width;
  }
};

inline Histogram histogram(const std::vector<double>& samples, std::size_t bins) {
  Histogram h;
  h.total = samples.size();
  h.counts.assign(std::max<std::size_t>(bins, 1), 0);
  double mx = 0;
  for (double s : samples) mx = std::max(mx, s);
  h.width = mx > 0 ? mx / static_cast<double>(h.counts.size()) : 1.0;
  for (double s : samples) {
    const auto k = std::min(h.counts.size() - 1, static_cast<std::size_t>(std::max(0.0, s) / h.width));
    ++h.counts[k];
  }
  return h;
}

/// Equal bins over signed (finite) samples, the smallest and the largest inside them, with 0 always
/// an edge: a bin holds tensile (< 0) or compressive (>= 0) forces, never both. Of `bins`, the
/// negative side gets its share of the range (at least one bin when a sample is negative).
inline Histogram signed_histogram(const std::vector<double>& samples, std::size_t bins) {
  Histogram h;
  h.total = samples.size();
  double lo = 0, hi = 0;
  bool tensile = false, compressive = false;
  for (double s : samples) {
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    (s < 0 ? tensile : compressive) = true;
  }
  // Both signs need a bin each.
  const std::size_t n = std::max<std::size_t>(bins, tensile && compressive ? 2 : 1);
  h.counts.assign(n, 0);
  std::size_t below = 0;   // bins below 0
  if (tensile && compressive) {
    const double share = std::round(static_cast<double>(n) * -lo / (hi - lo));
    below = std::clamp<std::size_t>(static_cast<std::size_t>(share), 1, n - 1);
  } else if (tensile) {
    below = n;
  }
  h.zero_bin = below;
  const double width_below = below > 0 ? -lo / static_cast<double>(below) : 0.0;
  const double width_above = below < n ? hi / static_cast<double>(n - below) : 0.0;
  h.width = std::max(width_below, width_above);
  if (!(h.width > 0)) h.width = 1.0;   // no samples, or all zero
  // The quotients above round: widen by ulps until the end edges hold the extremes.
  while (h.lo(0) > lo || h.hi(n - 1) < hi) h.width = std::nextafter(h.width, INFINITY);
  for (double s : samples) {
    // The side by the sign, the bin within it by the distance from 0: bins are [lo, hi), so a
    // tensile force of exactly m widths starts the m-th bin below 0.
    std::size_t k;
    if (s < 0) {
      const double widths = std::ceil(-s / h.width);   // >= 1 unless the quotient underflows
      k = below - std::clamp<std::size_t>(static_cast<std::size_t>(widths), 1, below);
    } else {
      k = below + std::min(n - 1 - below, static_cast<std::size_t>(s / h.width));
    }
    ++h.counts[k];
  }
  return h;
}

struct ContactForceSamples {
  std::vector<double> signed_normal;   ///< F_n per contact, N: > 0 pushes apart, < 0 tensile
  std::vector<double> normal;      ///< |F_n| per contact, N
  std::vector<double> magnitude;   ///< |F| per contact, N
  std::size_t tensile = 0;         ///< contacts with F_n < 0 (held by cohesion)
};

struct ForceStatistics {
  bool has_contacts = false;       ///< contact records were given
  bool has_net = false;            ///< per-particle net forces are known (given or summed from records)
  ContactForceSamples pair, wall;
  std::vector<double> net;         ///< |sum_j F_ij| per particle, N
  std::vector<double> sum_of_magnitudes;   ///< sum_j |F_ij| per particle, N (needs records)
};

inline ForceStatistics force_statistics(const Packing& p) {
  ForceStatistics f;
  std::optional<std::vector<Vec3>> net = p.net_contact_force;
  if (p.contacts) {
    f.has_contacts = true;
    std::vector<Vec3> summed(p.size(), Vec3::Zero());
    f.sum_of_magnitudes.assign(p.size(), 0.0);
    for (const ContactRecord& c : *p.contacts) {
      ContactForceSamples& s = c.is_wall() ? f.wall : f.pair;
      const double magnitude = c.force.norm();
      s.signed_normal.push_back(c.normal_force);
      s.normal.push_back(std::abs(c.normal_force));
      s.magnitude.push_back(magnitude);
      if (c.normal_force < 0) ++s.tensile;
      summed[c.i] += c.force;
      f.sum_of_magnitudes[c.i] += magnitude;
      if (!c.is_wall()) {
        const auto j = static_cast<std::size_t>(c.j);
        summed[j] -= c.force;
        f.sum_of_magnitudes[j] += magnitude;
      }
    }
    if (!net) net = std::move(summed);
  }
  if (net) {
    f.has_net = true;
    f.net.reserve(net->size());
    for (const Vec3& v : *net) f.net.push_back(v.norm());
  }
  return f;
}

}  // namespace dempack::analysis
