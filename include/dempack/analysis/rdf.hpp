#pragma once
// Radial distribution function g(r) of sphere centres in a bounded region D (no periodic images).
//
// Normalisation: exact shell-box volume correction. For reference particle i the shell of bin k,
// [r_k, r_k+1], is clipped to D and its volume is computed exactly (the difference of two exact
// sphere-box volumes), so
//     g_k = sum_i n_ik / (rho sum_i |shell_ik n D|),   rho = N_D / |D|,
// where n_ik counts the other centres in the shell and N_D the centres in D. Every particle is a
// reference particle, also near the walls and up to r_max, which a bed 3 diameters deep needs:
// the other choice (reference particles only where the whole shell fits) leaves none there.
// The uncorrected g_ideal (full shells 4/3 pi (r_k+1^3 - r_k^3), what a code without the
// correction prints) is reported next to it; it falls below 1 where shells leave D.
//
// Bins are [k w, (k+1) w) from r = 0, so r = d is a bin edge when w divides d (the default 0.02 d):
// the contacts of a settled monosized bed, at d less overlaps of about 1e-4 d, all fall in the bin
// below it, and the first peak reads d - w/2 (0.99 d) whatever the code that made the bed. Exact
// contacts (a lattice, a hard-sphere generator's bed) fall on either side by rounding: two copies of
// one simple-cubic lattice read 0.99 and 1.01. Kept so: the study records made so far hold
// only these bins. A caller who wants the contact peak in the middle of a bin picks w with
// d / w = n + 1/2 (for example w = d / 49.5).
//
// D is the box with its top lowered to the bed surface h_bed (porosity.hpp): the box above a
// settled bed is empty and would halve rho. So g -> 1 means "the mean density of the bed",
// with the wall layers included in the mean.
//
// That D holds a layer, a radius r wide along the side walls and the floor, where no centre can
// be; rho and the clipped shells count it as if centres could. So even structureless centres (a
// uniform set in the region they can reach) read g > 1 at small r, by up to |D| / |D'|, falling
// towards 1 as the shells grow: 1.37 at r -> 0 and 1.10 at r = 0.49 for spheres of r = 0.05 in a
// unit box; in a bed 2.6 d deep (the paper's at 75 um) about 1.25 at r = d, in one 4.9 d deep 1.16.
// The heights of the peaks carry this slowly varying factor, by an amount that depends on the bed's
// depth in diameters. centre_region() gives the region D' the centres reach; the same estimator over
// D' (the centres in it, their shells clipped to it) is 1 for structureless centres and is reported
// beside g as g_centres (analysis/report.hpp). D' is inset by the smallest radius less 1% (settled
// overlaps are about 1e-4 d), so that every centre of a sphere resting on a wall is in it; with
// several sizes, the layers that only the larger spheres cannot enter stay in D' in part. g over D
// stays the study's curve, so that the records of a study analysed before D' existed stay comparable.
//
// rho counts all N_D centres, the reference one included, so N_D structureless centres read
// (N_D - 1) / N_D rather than 1: -1e-3 for the 1000 spheres of a --reduced bed, far below the
// layer factor above. Kept for the same reason.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <dempack/analysis/packing.hpp>
#include <dempack/analysis/pair_search.hpp>
#include <dempack/analysis/sphere_box_volume.hpp>
#include <dempack/core/error.hpp>

namespace dempack::analysis {

struct RadialDistribution {
  Box domain;                          ///< D, m
  double bin_width = 0;                ///< m
  double number_density = 0;           ///< rho = N_D / |D|, 1/m^3
  std::size_t particles = 0;           ///< N_D
  std::vector<std::uint64_t> pairs;    ///< pairs (each once) with distance in bin k
  std::vector<double> g;               ///< with the exact shell-box correction (NaN where no shell volume)
  std::vector<double> g_ideal;         ///< normalised by full shells

  std::size_t size() const noexcept { return g.size(); }
  double r_lo(std::size_t k) const noexcept { return static_cast<double>(k) * bin_width; }
  double r_mid(std::size_t k) const noexcept { return (static_cast<double>(k) + 0.5) * bin_width; }
  double r_hi(std::size_t k) const noexcept { return static_cast<double>(k + 1) * bin_width; }
};

/// g(r) for 0 <= r < r_max (m) in bins of `bin_width` (m), of the centres inside `domain`.
inline RadialDistribution radial_distribution(const Packing& p, const Box& domain, double r_max, double bin_width) {
  require(bin_width > 0 && std::isfinite(bin_width), "rdf bin width", bin_width, "must be > 0");
  require(r_max > bin_width && std::isfinite(r_max), "rdf r_max", r_max, "must be larger than one bin");
  domain.validate();
  RadialDistribution out;
  out.domain = domain;
  out.bin_width = bin_width;
  const auto bins = static_cast<std::size_t>(std::ceil(r_max / bin_width - 1e-9));
  out.pairs.assign(bins, 0);
  out.g.assign(bins, std::numeric_limits<double>::quiet_NaN());
  out.g_ideal.assign(bins, std::numeric_limits<double>::quiet_NaN());

  std::vector<Vec3> x;
  for (const Vec3& c : p.position)
    if ((c.array() >= domain.lo.array()).all() && (c.array() <= domain.hi.array()).all()) x.push_back(c);
  out.particles = x.size();
  if (x.size() < 2) return out;
  out.number_density = static_cast<double>(x.size()) / domain.volume();

  const double r_end = static_cast<double>(bins) * bin_width;
  for_each_pair_within(x, r_end, [&](std::size_t, std::size_t, double r) {
    const auto k = static_cast<std::size_t>(r / bin_width);
    if (k < bins) ++out.pairs[k];
  });

  // Sum over reference particles of the clipped shell volumes. Threads take fixed chunks of
  // particles, each summed in particle order, and the chunks are added in chunk order: the same
  // bits for any thread count.
  constexpr std::size_t chunk = 64;
  const std::size_t chunks = (x.size() + chunk - 1) / chunk;
  std::vector<double> partial(chunks * bins, 0.0);
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1)
#endif
  for (long c = 0; c < static_cast<long>(chunks); ++c) {
    std::vector<double> ball(bins + 1, 0.0);
    double* sum = &partial[static_cast<std::size_t>(c) * bins];
    const std::size_t end = std::min(x.size(), (static_cast<std::size_t>(c) + 1) * chunk);
    for (std::size_t i = static_cast<std::size_t>(c) * chunk; i < end; ++i) {
      const Vec3& centre = x[i];
      const double inner = (centre - domain.lo).cwiseMin(domain.hi - centre).minCoeff();   // largest ball in D
      for (std::size_t k = 0; k <= bins; ++k) {
        const double r = static_cast<double>(k) * bin_width;
        ball[k] = r <= inner ? (4.0 / 3.0) * pi * r * r * r : sphere_box_volume(centre, r, domain);
      }
      for (std::size_t k = 0; k < bins; ++k) sum[k] += ball[k + 1] - ball[k];
    }
  }
  std::vector<double> shell_volume(bins, 0.0);
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t k = 0; k < bins; ++k) shell_volume[k] += partial[c * bins + k];
  const auto n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < bins; ++k) {
    const double counted = 2.0 * static_cast<double>(out.pairs[k]);   // each pair seen from both ends
    if (shell_volume[k] > 0) out.g[k] = counted / (out.number_density * shell_volume[k]);
    const double r0 = out.r_lo(k), r1 = out.r_hi(k);
    out.g_ideal[k] = counted / (n * out.number_density * (4.0 / 3.0) * pi * (r1 * r1 * r1 - r0 * r0 * r0));
  }
  return out;
}

/// The region D' that sphere centres can reach in `domain`: `inset` (m) in from its side walls and
/// floor, and as far below its top (the bed surface, where the top layer's centres lie about a radius
/// down). Its top equals its bottom where the bed is thinner than two insets.
inline Box centre_region(const Box& domain, double inset) {
  Box b = domain;
  b.lo.array() += inset;
  b.hi.x() -= inset;
  b.hi.y() -= inset;
  b.hi.z() = std::max(b.lo.z(), b.hi.z() - inset);
  return b;
}

/// The inset of centre_region() for a bed whose smallest sphere has `min_radius` (m): 1% less, so
/// that the centres of spheres pressed a little into a wall are inside.
inline double centre_region_inset(double min_radius) { return 0.99 * min_radius; }

/// The position (bin centre, m) of the largest g within [r_from, r_to]; NaN when no bin has g.
/// The callers search [0.5 d, 1.5 d], which holds a simple-cubic lattice's second shell at sqrt 2 d,
/// nearly as high as its first (24.0 against 24.4 in 0.02 d bins): on such a lattice the clipped
/// g_centres can peak there. Settled random beds peak at contact by far.
inline double peak_position(const RadialDistribution& rdf, double r_from, double r_to) {
  double best = -1, where = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < rdf.size(); ++k) {
    const double r = rdf.r_mid(k);
    if (r < r_from || r > r_to || !(rdf.g[k] > best)) continue;
    best = rdf.g[k];
    where = r;
  }
  return where;
}

}  // namespace dempack::analysis
