#pragma once
// Porosity of a bed settled on the floor z = box.lo.z, three ways, all from exact sphere-box
// intersection volumes (analysis/sphere_box_volume.hpp):
//
//  - profile phi(z): the solid fraction of horizontal slabs of the whole box cross-section A.
//    phi_smoothed(z) is the solid fraction of a window of width w (default one mean diameter)
//    centred at z and clipped to the box; averaging over one layer spacing removes the layering.
//
//  - bulk: 1 - V_solid / V in a measurement box kept a margin m (default 2 mean diameters) from
//    the side walls, the floor and the free surface. Where the bed is thinner the margin is
//    shrunk to a quarter of the extent (so the measurement box keeps half of it) and the
//    margins used are reported. The paper's beds are only 2.5-6.5 diameters deep, so for most of
//    them the bulk box is shrunk into the wall-ordered bottom layers.
//
//  - bed: 1 - V_solid / (A h_bed), V_solid every sphere's volume inside the box, and h_bed the
//    height above the floor where phi_smoothed falls to half the bulk solid fraction (linear
//    interpolation between window centres). For a layered top this is the "equivalent flat
//    surface": on a simple-cubic lattice the window of one diameter straddling the top face holds
//    exactly half a layer, so h_bed is the lattice's top face and the bed porosity equals the
//    lattice porosity, where the bulk box spans whole layers (8 layers at the default margin).
//    Two known limits, kept because the study records hold this definition:
//     - in a thinner bed the shrunk bulk box cuts the layering, its solid fraction is not the
//       lattice's, and neither is the level: 5 simple-cubic layers give h_bed = 4.975 d and a bed
//       porosity of 0.4738 against 1 - pi/6 = 0.4764; on settled random beds, moving the margin or
//       the window moves the bed porosity by 0.001-0.003;
//     - h_bed is never above the highest sphere top, where the profile ends: a flat top whose
//       level lies above it (3 simple-cubic layers: 3.04 d) reads the top face.
//    The free surface used for the bulk box's upper margin is h_bed too
//    (iterated: first with the highest sphere top, then with h_bed). Also reported: the same
//    ratio with h_top = the highest sphere top, which counts the roughness of the surface as void.
//
// Which one matches the paper's Tables 2-5: the bed porosity. The paper treats porosity as a
// property of the packing as a whole ("packing density, which is equals to unity minus its
// porosity"), quotes its initial state the same way (porosity 0.75 of the insertion volume), and
// names no interior measurement region. (Its wording "void space to the volume taken by all the
// particles" would be the void ratio; the numbers rule that out: a void ratio of 0.41 means a solid
// fraction of 0.71, denser than random close packing, 0.64.) Its thinnest beds cannot hold an
// interior region: 4500 spheres of r = 75 um in 6 mm x 6 mm stand 2.6 d deep at porosity 0.43
// (Tables 4-5) and 4.9 d at 0.70 (Tables 2-3); the first is thinner than the 4 d that margins of
// 2 d from the floor and the surface take, the second leaves under 1 d. Its non-cohesive values
// (0.41-0.51, mostly higher for the thinner beds) also sit above the bulk random packing of spheres
// with friction 0.4-0.5 (about 0.40), as a whole-bed measure that includes the looser wall, floor
// and surface layers does. How h is fixed (h_bed or h_top) moves a thin bed's value by several
// hundredths and the paper does not say, so both are reported.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <dempack/analysis/packing.hpp>
#include <dempack/analysis/sphere_box_volume.hpp>
#include <dempack/core/error.hpp>

namespace dempack::analysis {

struct SolidFractionProfile {
  double z_floor = 0;          ///< box.lo.z, m
  double z_end = 0;            ///< top of the profile: min(box top, highest sphere top), m
  double bin_width = 0;        ///< m
  double window = 0;           ///< smoothing window actually used (a whole number of bins), m
  double area = 0;             ///< box cross-section, m^2
  std::vector<double> phi;             ///< exact solid fraction of bin k
  std::vector<double> phi_smoothed;    ///< solid fraction of the window centred on bin k, clipped to the box

  std::size_t size() const noexcept { return phi.size(); }
  double bin_lo(std::size_t k) const noexcept { return z_floor + static_cast<double>(k) * bin_width; }
  double bin_mid(std::size_t k) const noexcept { return bin_lo(k) + 0.5 * bin_width; }
  double bin_hi(std::size_t k) const noexcept { return bin_lo(k) + bin_width; }
};

struct BulkPorosity {
  Box region;                  ///< the measurement box, m
  double margin_requested = 0; ///< m
  double margin_side_x = 0;    ///< margin used from the x walls, m
  double margin_side_y = 0;    ///< margin used from the y walls, m
  double margin_floor = 0;     ///< margin used from the floor, m
  double margin_surface = 0;   ///< margin used below the free surface, m
  double surface_z = 0;        ///< free surface the upper margin was measured from, m
  bool shrunk = false;         ///< whether any margin is below the requested one
  double solid_volume = 0;     ///< m^3
  double solid_fraction = 0;
  double porosity = 0;
};

struct BedPorosity {
  double surface_z = 0;        ///< h_bed as a z coordinate, m
  double height = 0;           ///< h_bed above the floor, m
  double porosity = 0;         ///< 1 - V_solid / (A h_bed)
  double top_z = 0;            ///< highest sphere top (clipped to the box), m
  double top_height = 0;       ///< m
  double top_porosity = 0;     ///< 1 - V_solid / (A h_top)
};

struct Porosity {
  double solid_volume = 0;     ///< every sphere's volume inside the box, m^3
  SolidFractionProfile profile;
  BulkPorosity bulk;
  BedPorosity bed;
};

/// Exact solid volume of all spheres inside `region`, m^3.
inline double solid_volume_in(const Packing& p, const Vec3& lo, const Vec3& hi) {
  double v = 0;
  for (std::size_t k = 0; k < p.size(); ++k) v += sphere_box_volume(p.position[k], p.radius[k], lo, hi);
  return v;
}
inline double solid_volume_in(const Packing& p, const Box& region) { return solid_volume_in(p, region.lo, region.hi); }

/// Highest sphere top, clipped to the box, m.
inline double highest_top(const Packing& p) {
  double top = p.box.lo.z();
  for (std::size_t k = 0; k < p.size(); ++k) top = std::max(top, p.position[k].z() + p.radius[k]);
  return std::min(top, p.box.hi.z());
}

/// phi(z) in bins of `bin_width` from the floor to the highest sphere top, and its average over a
/// window of about `window` (rounded to a whole number of bins), all in m.
inline SolidFractionProfile solid_fraction_profile(const Packing& p, double bin_width, double window) {
  require(bin_width > 0 && std::isfinite(bin_width), "profile bin width", bin_width, "must be > 0");
  require(window >= 0 && std::isfinite(window), "profile smoothing window", window, "must be >= 0");
  SolidFractionProfile s;
  const Box& box = p.box;
  s.z_floor = box.lo.z();
  s.z_end = highest_top(p);
  s.bin_width = bin_width;
  s.area = box.extent().x() * box.extent().y();
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::ceil((s.z_end - s.z_floor) / bin_width - 1e-9)));
  // Cumulative solid volume below the points z_j = floor + j * bin / 2 (bin edges and centres).
  const double step = 0.5 * bin_width;
  const std::size_t points = 2 * bins + 1;
  std::vector<double> increment(points, 0.0);
  const auto z_at = [&](std::size_t j) { return s.z_floor + static_cast<double>(j) * step; };
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.position[k];
    const double r = p.radius[k];
    const double first = std::floor((x.z() - r - s.z_floor) / step);
    const auto j0 = static_cast<std::size_t>(std::max(0.0, first));
    const auto j1 = static_cast<std::size_t>(
        std::clamp(std::ceil((x.z() + r - s.z_floor) / step), 0.0, static_cast<double>(points - 1)));
    double below_prev = 0;
    for (std::size_t j = j0 + 1; j <= j1; ++j) {
      Vec3 hi = box.hi;
      hi.z() = std::min(z_at(j), box.hi.z());
      const double below = sphere_box_volume(x, r, box.lo, hi);
      increment[j] += below - below_prev;
      below_prev = below;
    }
  }
  std::vector<double> cumulative(points, 0.0);
  for (std::size_t j = 1; j < points; ++j) cumulative[j] = cumulative[j - 1] + increment[j];
  const auto cumulative_at = [&](long j) {
    return cumulative[static_cast<std::size_t>(std::clamp(j, 0L, static_cast<long>(points - 1)))];
  };
  // The window spans `half` half-bins either side of a bin centre, so its ends are grid points.
  const long half = std::max(1L, std::lround(window / bin_width));
  s.window = static_cast<double>(half) * bin_width;
  s.phi.resize(bins);
  s.phi_smoothed.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double slab_top = std::min(z_at(2 * k + 2), box.hi.z());
    const double slab = std::max(slab_top - z_at(2 * k), 0.0);
    s.phi[k] = slab > 0 ? (cumulative[2 * k + 2] - cumulative[2 * k]) / (s.area * slab) : 0.0;
    const long centre = static_cast<long>(2 * k + 1);
    const long a = centre - half, b = centre + half;
    const double za = std::max(s.z_floor + static_cast<double>(a) * step, box.lo.z());
    const double zb = std::min(s.z_floor + static_cast<double>(b) * step, box.hi.z());
    s.phi_smoothed[k] = zb > za ? (cumulative_at(b) - cumulative_at(a)) / (s.area * (zb - za)) : 0.0;
  }
  return s;
}

/// Where phi_smoothed last falls to `level` going up (linear between bin centres), m; the profile's
/// top when it never does.
inline double surface_height(const SolidFractionProfile& s, double level) {
  const std::size_t n = s.size();
  for (std::size_t k = n; k-- > 0;) {
    if (s.phi_smoothed[k] < level) continue;
    if (k + 1 == n) return s.z_end;
    const double f = (s.phi_smoothed[k] - level) / (s.phi_smoothed[k] - s.phi_smoothed[k + 1]);
    return std::min(s.bin_mid(k) + f * s.bin_width, s.z_end);
  }
  return s.z_end;
}

/// Porosity in the box kept `margin` (m) from the side walls, the floor and `surface_z`.
inline BulkPorosity bulk_porosity(const Packing& p, double margin, double surface_z) {
  require(margin >= 0 && std::isfinite(margin), "porosity margin", margin, "must be >= 0");
  BulkPorosity b;
  const Box& box = p.box;
  b.margin_requested = margin;
  b.surface_z = std::clamp(surface_z, box.lo.z(), box.hi.z());
  const Vec3 e = box.extent();
  b.margin_side_x = std::min(margin, 0.25 * e.x());
  b.margin_side_y = std::min(margin, 0.25 * e.y());
  const double height = b.surface_z - box.lo.z();
  b.margin_floor = b.margin_surface = std::min(margin, 0.25 * height);
  b.shrunk = b.margin_side_x < margin || b.margin_side_y < margin || b.margin_floor < margin;
  b.region.lo = Vec3(box.lo.x() + b.margin_side_x, box.lo.y() + b.margin_side_y, box.lo.z() + b.margin_floor);
  b.region.hi = Vec3(box.hi.x() - b.margin_side_x, box.hi.y() - b.margin_side_y, b.surface_z - b.margin_surface);
  const double volume = b.region.volume();
  b.solid_volume = solid_volume_in(p, b.region);
  b.solid_fraction = volume > 0 ? b.solid_volume / volume : std::numeric_limits<double>::quiet_NaN();
  b.porosity = 1.0 - b.solid_fraction;
  return b;
}

/// All three porosities. Lengths in m: margin, profile bin, smoothing window.
inline Porosity porosity(const Packing& p, double margin, double profile_bin, double window) {
  Porosity out;
  out.solid_volume = solid_volume_in(p, p.box);
  out.profile = solid_fraction_profile(p, profile_bin, window);
  const double area = out.profile.area;
  BedPorosity& bed = out.bed;
  bed.top_z = out.profile.z_end;
  bed.top_height = bed.top_z - p.box.lo.z();
  bed.top_porosity = 1.0 - out.solid_volume / (area * bed.top_height);
  // First the surface is the highest sphere top, then h_bed of the previous pass, until h_bed
  // settles (two or three passes; a fixed cap keeps the result a pure function of the input).
  BulkPorosity bulk = bulk_porosity(p, margin, bed.top_z);
  double surface = surface_height(out.profile, 0.5 * bulk.solid_fraction);
  // At the cap the surface stays the one the last bulk box was cut at, so that the bed and the
  // bulk porosity describe the same surface.
  for (int pass = 0;; ++pass) {
    bulk = bulk_porosity(p, margin, surface);
    const double next = surface_height(out.profile, 0.5 * bulk.solid_fraction);
    if (next == surface || pass == 7) break;
    surface = next;
  }
  out.bulk = bulk;
  bed.surface_z = surface;
  bed.height = surface - p.box.lo.z();
  bed.porosity = 1.0 - out.solid_volume / (area * bed.height);
  return out;
}

}  // namespace dempack::analysis
