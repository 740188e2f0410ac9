#pragma once
// Constant directional torque (CDT) rolling resistance, the paper's Eq. 12, as LIGGGHTS 3.8
// rolling_model_cdt.h computes it (formulas.md section 6):
//   w_r = w_i - w_j (wall: w_i), M = mu_r (k_n delta) R* w_r / |w_r|, then M -= (M . n) n,
//   applied as tau_i -= M, tau_j += M.
// k_n delta is the elastic normal force only (no damping, no cohesion, no limitForce). The
// magnitude is fixed before the torsional part is removed, as in the code. There is no guard at
// w_r -> 0: the torque flips sign step by step near rest (a limit cycle), which bounds how still a
// bed can get (see the stop rule). At w_r = 0 exactly there is no torque.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct RollingCdt {
  static constexpr std::string_view name = "cdt";

  template <class T>
  struct ParamsOf {
    T rolling_friction;   ///< mu_r
  };
  using Params = ParamsOf<double>;
  template <class T>
  using StateOf = NoState;
  using State = NoState;

  static Params make(const PairProperties& pp, const ContactOptions&) { return {pp.rolling_friction}; }

  template <class T>
  DEMPACK_LANES_INLINE static vec3_t<T> torque(const ParamsOf<T>& p, const ContactGeometryOf<T>& g,
                                               const NormalResultOf<T>& nr, NoState&) noexcept {
    using V = vec3_t<T>;
    const T w = g.w_rel.norm();
    const auto turning = w > 0.0;
    if (lanes::none(turning)) return V::Zero();
    V m = (p.rolling_friction * nr.fn_elastic * g.radius_eff / w) * g.w_rel;
    m -= m.dot(g.normal) * g.normal;
    return lanes::select(turning, m, V::Zero());
  }
};

static_assert(check_rolling_law<RollingCdt>() && (lane_rolling_law<RollingCdt> || !lane_checks_available));

}  // namespace dempack
