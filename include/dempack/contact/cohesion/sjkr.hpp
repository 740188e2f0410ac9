#pragma once
// Simplified JKR cohesion, the paper's Eq. 7-8: |F| = k A, attractive, only while touching.
// As LIGGGHTS 3.8 cohesion_model_sjkr.h / sjkr2.h compute it (formulas.md section 5):
//   k in J/m^3 (LIGGGHTS' cohesionEnergyDensity; the paper calls it a surface energy in J/m^2),
//   sjkr pair:  A = -pi/4 (r-Ri-Rj)(r+Ri-Rj)(r-Ri+Rj)(r+Ri+Rj) / r^2  (intersection circle of the
//               undeformed spheres; the paper's Eq. 8 lacks the leading minus)
//   sjkr wall:  A = pi (2 R delta - delta^2)
//   sjkr2:      A = 4 pi R* delta (pair), 2 pi R delta (wall).
// The force is not clamped by limitForce and, as LIGGGHTS' default tangential_reduce off, does not
// enter the Coulomb limit.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct SimplifiedJkr {
  static constexpr std::string_view name = "sjkr";
  static constexpr bool adds_to_coulomb_limit = false;

  template <class T>
  struct ParamsOf {
    T energy_density;   ///< k, J/m^3
    bool sjkr2_area;
  };
  using Params = ParamsOf<double>;

  static Params make(const PairProperties& pp, const ContactOptions& o) {
    return {pp.cohesion_energy_density, o.sjkr2_area};
  }

  /// Contact area A of the law, m^2 (zero when not touching).
  template <class T>
  DEMPACK_LANES_INLINE static T area(const ParamsOf<T>& p, const ContactGeometryOf<T>& g) noexcept {
    const auto touching = g.touching();
    if (lanes::none(touching)) return T(0.0);
    const T d = g.overlap;
    T a;
    if (g.wall) {
      a = p.sjkr2_area ? T(2 * pi * g.radius_i * d) : T(pi * (2 * g.radius_i * d - d * d));
    } else if (p.sjkr2_area) {
      a = 4 * pi * g.radius_eff * d;
    } else {
      const T r = g.distance, ri = g.radius_i, rj = g.radius_j;
      a = -0.25 * pi * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj) / (r * r);
    }
    return lanes::select(touching, a, T(0.0));
  }

  template <class T>
  DEMPACK_LANES_INLINE static T force(const ParamsOf<T>& p, const ContactGeometryOf<T>& g) noexcept {
    return -p.energy_density * area(p, g);
  }
  static double range(const Params&, double, double) noexcept { return 0.0; }
  /// 0: the force vanishes with the overlap, so the spheres part without tension.
  static double pull_off_force(const Params&, double, double) noexcept { return 0.0; }
};

static_assert(check_cohesion_law<SimplifiedJkr>() && (lane_cohesion_law<SimplifiedJkr> || !lane_checks_available));

}  // namespace dempack
