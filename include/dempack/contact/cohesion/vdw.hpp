#pragma once
// Van der Waals attraction between spheres (Hamaker), the paper's Eq. 9, with Eq. 10's minimum
// separation. Exactly -dU/dr of the Hamaker sphere-sphere potential (formulas.md section 11):
//   h = r - R_i - R_j,  S1 = h^2 + 2 h (R_i + R_j),  S2 = S1 + 4 R_i R_j,
//   F = -(A_H / 6) 64 R_i^3 R_j^3 (h + R_i + R_j) / (S1^2 S2^2)          (on i, along n)
//   sphere-wall (R_j -> infinity): F = -2 A_H R_i^3 / (3 h^2 (h + 2 R_i)^2).
// Choices the paper leaves open, documented here:
//   * h_eff = max(h, h_min): for h < h_min, overlap included, the force stays at F(h_min), so the
//     law is finite and continuous through h = 0 and keeps acting during contact;
//   * an outer cut-off h_max = vdw_cutoff_factor * h_min (default 100, leaving 1e-4 of the peak):
//     zero beyond it. range() reports h_max so that the neighbour list includes it.
// LIGGGHTS-PUBLIC has no vdW law; it is the authors' "modification" of Gran-Hertz-History.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct VanDerWaals {
  static constexpr std::string_view name = "vdw";
  static constexpr bool adds_to_coulomb_limit = false;

  template <class T>
  struct ParamsOf {
    T hamaker_constant;   ///< A_H, J
    T min_separation;     ///< h_min, m
    T cutoff_gap;         ///< h_max, m
  };
  using Params = ParamsOf<double>;

  static Params make(const PairProperties& pp, const ContactOptions& o) {
    return {pp.hamaker_constant, pp.min_separation, o.vdw_cutoff_factor * pp.min_separation};
  }

  /// Eq. 9 at surface gap h (> 0), m; signed along n (negative = attraction), N.
  template <class T>
  DEMPACK_LANES_INLINE static T pair_force_at(const T& hamaker, const T& h, const T& ri, const T& rj) noexcept {
    const T s1 = h * (h + 2 * (ri + rj));
    const T s2 = s1 + 4 * ri * rj;
    const T rr = ri * rj;
    return -(hamaker / 6.0) * 64.0 * rr * rr * rr * (h + ri + rj) / (s1 * s1 * s2 * s2);
  }

  /// Sphere-wall limit of Eq. 9 at gap h (> 0), N.
  template <class T>
  DEMPACK_LANES_INLINE static T wall_force_at(const T& hamaker, const T& h, const T& ri) noexcept {
    const T q = h * (h + 2 * ri);
    return -2.0 * hamaker * ri * ri * ri / (3.0 * q * q);
  }

  template <class T>
  DEMPACK_LANES_INLINE static T force(const ParamsOf<T>& p, const ContactGeometryOf<T>& g) noexcept {
    const T h = g.gap();
    const auto beyond = h > p.cutoff_gap;
    if (lanes::all(beyond)) return T(0.0);
    const T h_eff = lanes::max(h, p.min_separation);
    const T f = g.wall ? wall_force_at(p.hamaker_constant, h_eff, g.radius_i)
                       : pair_force_at(p.hamaker_constant, h_eff, g.radius_i, g.radius_j);
    return lanes::select(beyond, T(0.0), f);
  }

  static double range(const Params& p, double, double) noexcept { return p.cutoff_gap; }

  /// The attraction at contact, the plateau F(h_min), N (r_j = 0: a wall). For R >> h_min it is
  /// A_H R* / (6 h_min^2) = 2 pi W R* with W = A_H / (12 pi h_min^2): the DMT pull-off force.
  static double pull_off_force(const Params& p, double ri, double rj) noexcept {
    return rj > 0 ? -pair_force_at(p.hamaker_constant, p.min_separation, ri, rj)
                  : -wall_force_at(p.hamaker_constant, p.min_separation, ri);
  }
};

static_assert(check_cohesion_law<VanDerWaals>() && (lane_cohesion_law<VanDerWaals> || !lane_checks_available));

}  // namespace dempack
