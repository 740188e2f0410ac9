#pragma once
// Tangential force with history and a Coulomb cap: the paper's Eq. 6, as LIGGGHTS 3.8
// tangential_model_history.h computes it (formulas.md section 4):
//   xi += v_slip dt;  xi -= (xi . n) n          (projection, no rescale)
//   spring F = -k_t xi; if k_t |xi| > mu |F_n|: F = -mu |F_n| xi/|xi|, xi = -F / k_t (no damping)
//   else F = -k_t xi - gamma_t v_slip           (damping added after the test, not capped)
// Computed as: slide when (k_t |xi|)^2 > (mu |F_n|)^2, then xi *= mu |F_n| / (k_t |xi|), F = -k_t xi:
// the same law (to rounding) with the square root and one division only for sliding contacts.
// The paper caps spring + damping together with min[.]; LIGGGHTS caps the spring only. dempack
// follows LIGGGHTS. Reset on separation (or LIGGGHTS 3.8's keep-until-rebuild) is ContactModel's job.
#include <cmath>
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct TangentialHistory {
  static constexpr std::string_view name = "history";

  struct Params {};
  /// Accumulated tangential displacement xi, m.
  struct State {
    Vec3 displacement = Vec3::Zero();
    friend bool operator==(const State&, const State&) = default;
  };

  static Params make(const PairProperties&, const ContactOptions&) { return {}; }

  static Vec3 evaluate(const Params&, const ContactGeometry& g, const NormalResult& nr, double coulomb_limit,
                       State& s) noexcept {
    Vec3& xi = s.displacement;
    xi += g.v_slip * g.dt;
    xi -= xi.dot(g.normal) * g.normal;
    const double kt2 = nr.kt * nr.kt;
    if (kt2 * xi.squaredNorm() > coulomb_limit * coulomb_limit) {   // k_t |xi| > limit
      const double spring = std::sqrt(kt2 * xi.squaredNorm());
      xi *= coulomb_limit / spring;
      return -nr.kt * xi;
    }
    return -nr.kt * xi - nr.gamma_t * g.v_slip;
  }
};

static_assert(TangentialLaw<TangentialHistory>);

}  // namespace dempack
