#pragma once
// Tangential force with history and a Coulomb cap: the paper's Eq. 6, as LIGGGHTS 3.8
// tangential_model_history.h computes it (formulas.md section 4):
//   xi += v_slip dt;  xi -= (xi . n) n          (projection, no rescale)
//   spring F = -k_t xi; if k_t |xi| > mu |F_n|: F = -mu |F_n| xi/|xi|, xi = -F / k_t (no damping)
//   else F = -k_t xi - gamma_t v_slip           (damping added after the test, not capped)
// Computed as: slide when (k_t |xi|)^2 > (mu |F_n|)^2, then xi *= mu |F_n| / (k_t |xi|), F = -k_t xi:
// the same law (to rounding) with the square root and one division only where a contact slides.
// The paper caps spring + damping together with min[.]; LIGGGHTS caps the spring only. dempack
// follows LIGGGHTS. Reset on separation (or LIGGGHTS 3.8's keep-until-rebuild) is ContactModel's job.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <cmath>
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct TangentialHistory {
  static constexpr std::string_view name = "history";

  template <class T>
  struct ParamsOf {};
  using Params = ParamsOf<double>;
  /// Accumulated tangential displacement xi, m.
  template <class T>
  struct StateOf {
    vec3_t<T> displacement = vec3_t<T>::Zero();
    friend bool operator==(const StateOf&, const StateOf&) = default;
  };
  using State = StateOf<double>;

  static Params make(const PairProperties&, const ContactOptions&) { return {}; }

  template <class T>
  DEMPACK_LANES_INLINE static vec3_t<T> evaluate(const ParamsOf<T>&, const ContactGeometryOf<T>& g,
                                                 const NormalResultOf<T>& nr, const T& coulomb_limit,
                                                 StateOf<T>& s) noexcept {
    using V = vec3_t<T>;
    V& xi = s.displacement;
    xi += g.v_slip * g.dt;
    xi -= xi.dot(g.normal) * g.normal;
    const T kt2 = nr.kt * nr.kt;
    const T spring2 = kt2 * xi.squaredNorm();   // (k_t |xi|)^2
    const auto slide = spring2 > coulomb_limit * coulomb_limit;
    V f = -nr.kt * xi - nr.gamma_t * g.v_slip;
    if (lanes::any(slide)) {   // rare once a bed is settled: the root and the division only then
      const T scale = coulomb_limit / lanes::sqrt(spring2);
      xi = lanes::select(slide, V(xi * scale), xi);
      f = lanes::select(slide, V(-nr.kt * xi), f);
    }
    return f;
  }
};

static_assert(check_tangential_law<TangentialHistory>() && (lane_tangential_law<TangentialHistory> || !lane_checks_available));

}  // namespace dempack
