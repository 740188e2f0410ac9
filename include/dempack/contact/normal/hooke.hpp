#pragma once
// Linear (Hooke) normal contact with viscous damping: the paper's "Gran-Hooke-History", Eq. 5.
// As LIGGGHTS 3.8 normal_model_hooke.h computes it (formulas.md section 3), with V the
// characteristic velocity:
//   k_n = (16/15)^(4/5) (Y* sqrt(R*))^(4/5) (m* V^2)^(1/5),  k_t = k_n,
//   gamma_n = -2 beta sqrt(m* k_n) = gamma_t,  F_n = k_n delta - gamma_n v_n.
// The paper's printed k_n puts Y under the square root and its gamma_n has pi^2 and ln^2 e swapped
// (formulas.md 13.3-13.4); the source forms are used here.
// k_n is constant during a contact, so the contact lasts pi / (omega_0 sqrt(1 - beta^2)),
// omega_0 = sqrt(k_n / m*), at any impact speed. It depends on the pair only (R*, m*): the law
// declares it as its per-pair constant, which the force loop computes once per listed pair.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <cmath>
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct Hooke {
  static constexpr std::string_view name = "hooke";

  template <class T>
  struct ParamsOf {
    T stiffness_factor;     ///< (16/15)^(4/5) Y*^(4/5) V^(2/5): k_n = factor R*^(2/5) m*^(1/5)
    T damping_factor;       ///< -2 beta >= 0
    T tangential_factor;    ///< damping_factor, or 0 with tangential_damping off
    bool limit_force;
  };
  using Params = ParamsOf<double>;

  static Params make(const PairProperties& pp, const ContactOptions& o) {
    const double f = std::pow(16.0 / 15.0, 0.8) * std::pow(pp.young_eff, 0.8) *
                     std::pow(pp.characteristic_velocity, 0.4);
    const double c = -2.0 * pp.beta;
    return {f, c, o.tangential_damping ? c : 0.0, o.limit_force};
  }

  /// k_n of a pair with effective radius r_eff (m) and mass m_eff (kg), N/m.
  static double stiffness(const Params& p, double r_eff, double m_eff) noexcept {
    return p.stiffness_factor * std::pow(r_eff, 0.4) * std::pow(m_eff, 0.2);
  }
  /// The per-pair constant: k_n.
  static double pair_constant(const Params& p, double r_eff, double m_eff) noexcept {
    return stiffness(p, r_eff, m_eff);
  }

  /// One contact, computing k_n.
  static NormalResult evaluate(const Params& p, const ContactGeometry& g) noexcept {
    return evaluate<double>(p, g, stiffness(p, g.radius_eff, g.mass_eff));
  }
  /// `kn` = pair_constant(params, R*, m*) of each contact.
  template <class T>
  DEMPACK_LANES_INLINE static NormalResultOf<T> evaluate(const ParamsOf<T>& p, const ContactGeometryOf<T>& g,
                                                         const T& kn) noexcept {
    NormalResultOf<T> r;
    r.kn = kn;
    r.kt = r.kn;
    const T root = lanes::sqrt(g.mass_eff * r.kn);
    r.gamma_t = p.tangential_factor * root;
    r.fn_elastic = r.kn * g.overlap;
    r.fn_damping = -p.damping_factor * root * g.v_normal;
    if (p.limit_force) r.fn_damping = lanes::select(r.fn_elastic + r.fn_damping < 0.0, -r.fn_elastic, r.fn_damping);
    return r;
  }
};

static_assert(check_normal_law<Hooke>() && (lane_normal_law<Hooke> || !lane_checks_available));

}  // namespace dempack
