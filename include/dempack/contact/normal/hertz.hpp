#pragma once
// Hertz normal contact with viscous damping: the paper's "modified Gran-Hertz-History", Eq. 5.
// As LIGGGHTS 3.8 normal_model_hertz.h computes it (formulas.md section 2):
//   s = sqrt(R* delta), S_n = 2 Y* s, S_t = 8 G* s, k_n = 4/3 Y* s, k_t = S_t,
//   gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) >= 0, gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*),
//   F_n = k_n delta - gamma_n v_n.
// The paper prints gamma_n with a + sign (Eq. 5), which would be negative: the source has the minus.
// This law returns the input restitution exactly, at any impact speed, unless limitForce is on.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <cmath>
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct Hertz {
  static constexpr std::string_view name = "hertz";

  template <class T>
  struct ParamsOf {
    T young_eff;                 ///< Y*, Pa
    T shear_eff;                 ///< G*, Pa
    T damping_factor;            ///< -2 sqrt(5/6) beta >= 0
    T tangential_factor;         ///< damping_factor, or 0 with tangential_damping off
    /// tangential_factor sqrt(S_t / S_n) = tangential_factor sqrt(4 G* / Y*): gamma_t from the root
    /// of gamma_n (one square root fewer per contact; the same value to rounding)
    T tangential_root_factor;
    bool limit_force;
  };
  using Params = ParamsOf<double>;

  static Params make(const PairProperties& pp, const ContactOptions& o) {
    const double c = -2.0 * std::sqrt(5.0 / 6.0) * pp.beta;
    const double ct = o.tangential_damping ? c : 0.0;
    return {pp.young_eff, pp.shear_eff, c, ct, ct * std::sqrt(4.0 * pp.shear_eff / pp.young_eff), o.limit_force};
  }

  template <class T>
  DEMPACK_LANES_INLINE static NormalResultOf<T> evaluate(const ParamsOf<T>& p, const ContactGeometryOf<T>& g) noexcept {
    const T s = lanes::sqrt(g.radius_eff * g.overlap);
    const T sn = 2.0 * p.young_eff * s;
    const T st = 8.0 * p.shear_eff * s;
    NormalResultOf<T> r;
    r.kn = (4.0 / 3.0) * p.young_eff * s;
    r.kt = st;
    const T root = lanes::sqrt(sn * g.mass_eff);   // sqrt(S_n m*); sqrt(S_t m*) = sqrt(4 G*/Y*) root
    r.gamma_t = p.tangential_root_factor * root;
    const T gamma_n = p.damping_factor * root;
    r.fn_elastic = r.kn * g.overlap;
    r.fn_damping = -gamma_n * g.v_normal;
    if (p.limit_force) r.fn_damping = lanes::select(r.fn_elastic + r.fn_damping < 0.0, -r.fn_elastic, r.fn_damping);
    return r;
  }
};

static_assert(check_normal_law<Hertz>() && (lane_normal_law<Hertz> || !lane_checks_available));

}  // namespace dempack
