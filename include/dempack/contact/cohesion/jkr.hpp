#pragma once
// Full JKR adhesion (Johnson, Kendall and Roberts 1971; Johnson, Contact Mechanics, 1985, sec. 5.5):
// the elastic contact of Hertz's theory with surface energy. With the pair's E* (the Hertz law's
// Y*), R*, and the work of adhesion W (J/m^2; W = 2 gamma for two like surfaces, Dupre), a
// contact of radius a has
//   overlap  delta(a) = a^2 / R* - sqrt(2 pi W a / E*)
//   force    F(a)     = 4 E* a^3 / (3 R*) - sqrt(8 pi W E* a^3)           (repulsive > 0)
// and, under displacement control as in DEM:
//   contact radius at zero load      a0 = (9 pi W R*^2 / (2 E*))^(1/3)
//   largest tension (pull-off)       F_c = 3/2 pi W R*, at a = a0 / 4^(1/3)
//   separation limit                 delta_c = -3 a_c^2 / R*, a_c = (pi W R*^2 / (8 E*))^(1/3) = a0 / 6^(2/3),
//                                    where F = -5/6 pi W R*.
// Hysteresis (per-contact state): a contact forms on approach when the surfaces meet (delta = 0,
// where F jumps to -8/9 F_c) and then holds, in tension after the surfaces part, until delta falls
// below delta_c. range() reports |delta_c| so that the neighbour list and the walls cover it.
//
// JKR is a normal contact law with adhesion, not a force added to one: as a cohesion policy it
// defines the contact (ContactModel calls respond() instead of the normal law), so it is valid
// with Hertz only, whose elastic constants it takes. Choices, documented:
//   * damping: Hertz's (formulas.md section 2) with the current contact stiffness S_n = 2 E* a in
//     place of Hertz's 2 E* sqrt(R* delta): gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*); tangential
//     stiffness S_t = 8 G* a, gamma_t likewise. No limitForce clamp: tension is physical here;
//   * friction: the tangential (Coulomb) and rolling (CDT) laws see the load F_e + 2 F_c (the
//     elastic JKR force shifted by twice the pull-off force, >= F_c > 0 on the stable branch): an
//     adhesive contact resists sliding at zero load (Thornton and Yin 1991; LAMMPS' granular jkr);
//   * the contact radius is the largest root of x^4 - c R* x - R* delta = 0, x = sqrt(a),
//     c = sqrt(2 pi W / E*), by Ferrari's method (a resolvent cubic by Cardano), closed form: one
//     cube root and four square roots per contact, no iteration. The cubic's discriminant is zero
//     exactly at delta_c, which is how respond() tests the limit.
// Walls: R* = R_i (geometry.hpp), E* of the particle and wall materials.
// Written once over the value type T (one contact, or a pack of them: concepts.hpp).
#include <cmath>
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct Jkr {
  static constexpr std::string_view name = "jkr";
  /// The adhesion acts through respond(), not as an added force (see the file comment).
  static constexpr bool defines_contact = true;
  static constexpr bool adds_to_coulomb_limit = false;

  template <class T>
  struct ParamsOf {
    T young_eff;                ///< E* (Hertz's Y*), Pa
    T shear_eff;                ///< G*, Pa
    T work_of_adhesion;         ///< W, J/m^2
    T adhesion_root;            ///< c = sqrt(2 pi W / E*), m^(1/2)
    T damping_factor;           ///< -2 sqrt(5/6) beta >= 0 (as Hertz)
    T tangential_root_factor;   ///< as Hertz: gamma_t = tangential_root_factor sqrt(S_n m*)
  };
  using Params = ParamsOf<double>;

  /// Whether the contact holds (formed and not yet pulled beyond delta_c).
  template <class T>
  struct StateOf {
    mask_t<T> bonded = false;
    friend bool operator==(const StateOf&, const StateOf&) = default;
  };
  using State = StateOf<double>;

  static Params make(const PairProperties& pp, const ContactOptions& o) {
    const double c = -2.0 * std::sqrt(5.0 / 6.0) * pp.beta;
    const double ct = o.tangential_damping ? c : 0.0;
    const double w = pp.work_of_adhesion;
    return {pp.young_eff, pp.shear_eff, w, std::sqrt(2.0 * pi * w / pp.young_eff), c,
            ct * std::sqrt(4.0 * pp.shear_eff / pp.young_eff)};
  }

  /// F_c = 3/2 pi W R*, N: the largest tension the contact holds.
  static double pull_off_force(const Params& p, double radius_eff) noexcept {
    return 1.5 * pi * p.work_of_adhesion * radius_eff;
  }
  /// The same for spheres of radii r_i and r_j (r_j = 0: a wall, R* = r_i).
  static double pull_off_force(const Params& p, double ri, double rj) noexcept {
    return pull_off_force(p, rj > 0 ? ri * rj / (ri + rj) : ri);
  }
  /// a0 = (9 pi W R*^2 / (2 E*))^(1/3), m: the contact radius at zero load.
  static double zero_load_radius(const Params& p, double radius_eff) noexcept {
    return std::cbrt(9.0 * pi * p.work_of_adhesion * radius_eff * radius_eff / (2.0 * p.young_eff));
  }
  /// delta_c = -3 a_c^2 / R* = -3 (c^4 R* / 256)^(1/3) < 0, m: where a held contact breaks.
  static double separation_limit(const Params& p, double radius_eff) noexcept {
    const double c2 = p.adhesion_root * p.adhesion_root;
    return -3.0 * std::cbrt(c2 * c2 * radius_eff / 256.0);
  }
  /// The gap beyond touching at which a held contact still acts: |delta_c| of the pair, plus a
  /// margin so that the pair is still evaluated (and breaks) there. A wall: r_j = 0, R* = r_i.
  static double range(const Params& p, double ri, double rj) noexcept {
    const double radius_eff = rj > 0 ? ri * rj / (ri + rj) : ri;
    return -separation_limit(p, radius_eff) * (1.0 + 1e-6);
  }

  /// The terms of the resolvent cubic m^3 + P m - 2u = 0 at overlap delta (see the file comment):
  /// cr = c R*, u = c^2 R*^2 / 16 and P/3, with P = R* delta.
  template <class T>
  struct Resolvent {
    T cr, u, p3;
    /// The cubic's discriminant u^2 + (P/3)^3: zero at delta_c, negative beyond it.
    DEMPACK_LANES_INLINE T discriminant() const noexcept { return u * u + p3 * p3 * p3; }
    /// delta >= delta_c.
    DEMPACK_LANES_INLINE auto within_limit() const noexcept { return discriminant() >= 0.0; }
  };
  template <class T>
  DEMPACK_LANES_INLINE static Resolvent<T> resolvent(const T& c, const T& radius_eff, const T& delta) noexcept {
    const T cr = c * radius_eff;
    return {cr, cr * cr / 16.0, radius_eff * delta / 3.0};
  }

  /// x = sqrt(a) of the contact radius at overlap delta >= delta_c: the cubic's real root
  /// m = A + B, A = cbrt(u + sqrt(u^2 + (P/3)^3)), B = -P / (3A), evaluated as
  /// 2u / (A^2 + B^2 + P/3), which does not cancel for any sign of delta; then s = sqrt(2m) and
  /// x = (s + sqrt(2 c R* / s - s^2)) / 2.
  template <class T>
  DEMPACK_LANES_INLINE static T root_of_contact_radius(const Resolvent<T>& q) noexcept {
    const T disc = lanes::max(q.discriminant(), T(0.0));   // < 0 only beyond delta_c (rounding)
    const T a = lanes::cbrt(q.u + lanes::sqrt(disc));
    const T b = -q.p3 / a;
    const T m = 2.0 * q.u / (a * a + b * b + q.p3);
    const T s = lanes::sqrt(2.0 * m);
    return 0.5 * (s + lanes::sqrt(lanes::max(2.0 * q.cr / s - s * s, T(0.0))));
  }
  template <class T>
  DEMPACK_LANES_INLINE static T root_of_contact_radius(const T& c, const T& radius_eff, const T& delta) noexcept {
    return root_of_contact_radius(resolvent(c, radius_eff, delta));
  }

  /// The contact at this geometry and state: the normal response (replacing the normal law's),
  /// the load the friction laws see, whether it holds, and its state after this step.
  template <class T>
  DEMPACK_LANES_INLINE static ContactResponseOf<T, StateOf<T>> respond(const ParamsOf<T>& p,
                                                                      const ContactGeometryOf<T>& g,
                                                                      const StateOf<T>& s) noexcept {
    const T r = g.radius_eff;
    const Resolvent<T> q = resolvent(p.adhesion_root, r, g.overlap);
    const mask_t<T> held = g.touching() | (s.bonded & q.within_limit());

    const T x = root_of_contact_radius(q);
    const T a = x * x;
    const T x3 = a * x;
    const T sn = 2.0 * p.young_eff * a;
    const T root = lanes::sqrt(sn * g.mass_eff);
    ContactResponseOf<T, StateOf<T>> out;
    out.normal.kn = (4.0 / 3.0) * p.young_eff * a;
    out.normal.kt = 8.0 * p.shear_eff * a;
    out.normal.gamma_t = p.tangential_root_factor * root;
    out.normal.fn_elastic = p.young_eff * x3 * ((4.0 / 3.0) * x3 / r - 2.0 * p.adhesion_root);
    out.normal.fn_damping = -(p.damping_factor * root) * g.v_normal;
    out.friction_load = out.normal.fn_elastic + 3.0 * pi * p.work_of_adhesion * r;   // F_e + 2 F_c
    out.held = held;
    out.state.bonded = held;
    return out;
  }
};

static_assert(check_cohesion_law<Jkr>() && (lane_cohesion_law<Jkr> || !lane_checks_available));

}  // namespace dempack
