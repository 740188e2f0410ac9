#pragma once
// The C++20 concepts that each contact-law policy satisfies. ContactModel<Normal, Tangential,
// Cohesion, Rolling> composes one of each at compile time; the force loop is a template over the
// model, so the inner loop has no virtual call and no branch on the model.
//
// Every law is a struct with
//   static constexpr std::string_view name;         used in logs, summary.json, checkpoints
//   Params                                          its coefficients for one material pair
//   static Params make(const PairProperties&, const ContactOptions&);   built once at set-up
// and a static, noexcept, pure evaluation function, described per concept below.
//
// Two ways to write a law (the force loop picks the path; see contact_model.hpp):
//   * over a value type (the built-in laws): `template <class T> struct ParamsOf` (fields T, or
//     bool for options), `using Params = ParamsOf<double>`, a per-contact `template <class T>
//     struct StateOf` where the law has state, and the evaluation function a template over T on
//     ContactGeometryOf<T>, NormalResultOf<T>, vec3_t<T>, using the vocabulary of simd/pack.hpp
//     (lanes::select, lanes::sqrt, ...) for what differs between one contact and a pack. The
//     force loop then evaluates four contacts at a time (the batched path): a model all of whose
//     laws are written so is a "lane model". The batched loops inline the law whatever it is marked;
//     DEMPACK_LANES_INLINE (as the built-in laws) keeps it inline in other callers too;
//   * for double only: `struct Params`, `struct State`, the function on ContactGeometry,
//     NormalResult, Vec3. It works everywhere, and its model takes the scalar path: one contact at
//     a time, 2.3-3.9x slower per contact (BENCHMARKS.md).
#include <concepts>
#include <string>
#include <string_view>
#include <type_traits>

#include <dempack/contact/geometry.hpp>
#include <dempack/contact/options.hpp>
#include <dempack/contact/result.hpp>
#include <dempack/core/pair_properties.hpp>
#include <dempack/simd/pack.hpp>

namespace dempack {

/// The lane form of a law that is written for double only (never instantiated with it).
struct NotLaneLaw {};

namespace detail {
/// A law's member type in its lane form (Lane<L, T>: L::ParamsOf<T>), or in its double-only form
/// (Plain<L>: L::Params) for a law written for double only; NotLaneLaw where the law has neither.
template <template <class, class> class Lane, template <class> class Plain, class L, class T>
struct LawMember {
  using type = NotLaneLaw;
};
template <template <class, class> class Lane, template <class> class Plain, class L, class T>
  requires requires { typename Lane<L, T>; }
struct LawMember<Lane, Plain, L, T> {
  using type = Lane<L, T>;
};
template <template <class, class> class Lane, template <class> class Plain, class L>
  requires(!requires { typename Lane<L, double>; } && requires { typename Plain<L>; })
struct LawMember<Lane, Plain, L, double> {
  using type = Plain<L>;
};
template <class L, class T>
using ParamsOf = typename L::template ParamsOf<T>;
template <class L>
using PlainParams = typename L::Params;
template <class L, class T>
using StateOf = typename L::template StateOf<T>;
template <class L>
using PlainState = typename L::State;
}  // namespace detail

/// A law's parameters for value type T: ParamsOf<T>, or Params for a law written for double only.
template <class L, class T>
using law_params_t = typename detail::LawMember<detail::ParamsOf, detail::PlainParams, L, T>::type;
/// A law's per-contact state for value type T: StateOf<T>, or State (double only).
template <class L, class T>
using law_state_t = typename detail::LawMember<detail::StateOf, detail::PlainState, L, T>::type;

namespace detail {
template <class L>
concept HasParams = requires(const PairProperties& pp, const ContactOptions& o) {
  typename L::Params;
  { L::name } -> std::convertible_to<std::string_view>;
  { L::make(pp, o) } -> std::same_as<typename L::Params>;
};

/// A normal law that declares a per-pair constant (Hooke's k_n, which depends on R* and m* only):
/// `static double pair_constant(const Params&, double radius_eff, double mass_eff)` and
/// evaluate(params, geometry, constant). The force loop computes it once per listed pair.
template <class L>
concept HasPairConstant = requires(const typename L::Params& p, double r) {
  { L::pair_constant(p, r, r) } -> std::same_as<double>;
};

template <class L, class T>
concept NormalEvaluates = requires(const law_params_t<L, T>& p, const ContactGeometryOf<T>& g, const T& c) {
  requires(HasPairConstant<L> && requires { { L::evaluate(p, g, c) } noexcept -> std::same_as<NormalResultOf<T>>; }) ||
              (!HasPairConstant<L> && requires { { L::evaluate(p, g) } noexcept -> std::same_as<NormalResultOf<T>>; });
};
template <class L, class T>
concept TangentialEvaluates = requires(const law_params_t<L, T>& p, const ContactGeometryOf<T>& g,
                                       const NormalResultOf<T>& nr, const T& limit, law_state_t<L, T>& s) {
  { L::evaluate(p, g, nr, limit, s) } noexcept -> std::same_as<vec3_t<T>>;
};
/// A cohesion law that defines the contact itself (JKR): it declares `defines_contact = true`
/// and, in place of force(), respond(params, geometry, state) -> ContactResponseOf<T, State>.
template <class L>
concept DefinesContact = requires { requires L::defines_contact; };

template <class L, class T>
concept CohesionEvaluates =
    (!DefinesContact<L> && requires(const law_params_t<L, T>& p, const ContactGeometryOf<T>& g) {
      { L::force(p, g) } noexcept -> std::same_as<T>;
    }) ||
    (DefinesContact<L> &&
     requires(const law_params_t<L, T>& p, const ContactGeometryOf<T>& g, const law_state_t<L, T>& s) {
       { L::respond(p, g, s) } noexcept -> std::same_as<ContactResponseOf<T, law_state_t<L, T>>>;
     });
template <class L, class T>
concept RollingEvaluates = requires(const law_params_t<L, T>& p, const ContactGeometryOf<T>& g,
                                    const NormalResultOf<T>& nr, law_state_t<L, T>& s) {
  { L::torque(p, g, nr, s) } noexcept -> std::same_as<vec3_t<T>>;
};
}  // namespace detail

/// NormalLaw
///   Description: the repulsive normal force of a touching contact (elastic + viscous damping) and
///   the stiffnesses the later laws need. Called only while the contact touches (in a pack, lanes
///   that do not touch are computed and discarded).
///   Valid expressions:
///     L::evaluate(params, geometry) noexcept -> NormalResult, or, for a law with a per-pair
///     constant (detail::HasPairConstant), L::evaluate(params, geometry, constant)
///   Models: Hertz, Hooke.
template <class L>
concept NormalLaw = detail::HasParams<L> && detail::NormalEvaluates<L, double>;

/// TangentialLaw
///   Description: the tangential force on i of a touching contact, with its per-contact state.
///   Associated types: L::State (default-constructed = fresh contact; NoState when stateless).
///   Valid expressions:
///     L::evaluate(params, geometry, normal_result, coulomb_limit, state&) noexcept -> Vec3
///       coulomb_limit = mu |F_n| in N, computed by ContactModel.
///   Models: TangentialHistory, NoTangential.
template <class L>
concept TangentialLaw = detail::HasParams<L> && std::regular<law_state_t<L, double>> &&
                        detail::TangentialEvaluates<L, double>;

/// CohesionLaw
///   Description: an attractive (or repulsive) force along n, possibly acting across a gap.
///   Valid expressions:
///     L::force(params, geometry) noexcept -> double   signed along n on i (< 0 attracts)
///     L::range(params, r_i, r_j) noexcept -> double   gap beyond touching where it still acts, m
///                                                     (0 for contact-only laws); the neighbour
///                                                     list includes it in its cut-off
///     L::adds_to_coulomb_limit -> bool                LIGGGHTS `tangential_reduce`
///   A law that defines the contact (detail::DefinesContact: JKR) has, in place of force(),
///     L::defines_contact == true, a per-contact State (as a tangential law's), and
///     L::respond(params, geometry, state) noexcept -> ContactResponseOf<T, State>
///   ContactModel then calls it instead of the normal law, and its `held` replaces touching.
///   Models: SimplifiedJkr, VanDerWaals, CohesionSum<...>, NoCohesion, Jkr.
template <class L>
concept CohesionLaw = detail::HasParams<L> && detail::CohesionEvaluates<L, double> &&
                      requires(const typename L::Params& p, double ri, double rj) {
                        { L::range(p, ri, rj) } noexcept -> std::same_as<double>;
                        { L::adds_to_coulomb_limit } -> std::convertible_to<bool>;
                      };

/// RollingLaw
///   Description: the rolling-resistance torque M of a touching contact, applied as
///   tau_i -= M, tau_j += M (walls: particle only).
///   Associated types: L::State.
///   Valid expressions:
///     L::torque(params, geometry, normal_result, state&) noexcept -> Vec3
///   Models: RollingCdt, NoRolling.
template <class L>
concept RollingLaw = detail::HasParams<L> && std::regular<law_state_t<L, double>> &&
                     detail::RollingEvaluates<L, double>;

#if defined(DEMPACK_HAVE_PACKS)
/// Whether this build has a pack type to try the lane checks below with.
inline constexpr bool lane_checks_available = true;
/// The pack the lane checks below try a law with (any pack type would do: the laws are generic).
using ProbePack = simd::Pack4<simd::Portable>;
/// Whether a law can be evaluated a pack of contacts at a time (written over a value type).
template <class L>
inline constexpr bool lane_normal_law = detail::NormalEvaluates<L, ProbePack>;
template <class L>
inline constexpr bool lane_tangential_law = detail::TangentialEvaluates<L, ProbePack>;
template <class L>
inline constexpr bool lane_cohesion_law = detail::CohesionEvaluates<L, ProbePack>;
template <class L>
inline constexpr bool lane_rolling_law = detail::RollingEvaluates<L, ProbePack>;
#else
// No pack type (another compiler, or DEMPACK_NO_SIMD): no law runs a pack at a time, and whether
// one could cannot be tried. The built-in laws assert their lane form only where it can.
inline constexpr bool lane_checks_available = false;
template <class L>
inline constexpr bool lane_normal_law = false;
template <class L>
inline constexpr bool lane_tangential_law = false;
template <class L>
inline constexpr bool lane_cohesion_law = false;
template <class L>
inline constexpr bool lane_rolling_law = false;
#endif

/// ContactLaw: a composed model the force loop can run (see contact_model.hpp).
///   Associated types: M::Params, M::History.
///   Valid expressions:
///     M::make(material_i, material_j, options) -> M::Params
///     M::evaluate(params, geometry, history&) noexcept -> PairForce
///     M::range(params, r_i, r_j) -> double
///     M::name() -> std::string
///     M::pair_constant(params, radius_eff, mass_eff) -> double   (0 when the normal law has none)
template <class M>
concept ContactLaw = requires(const typename M::Params& p, const ContactGeometry& g, typename M::History& h,
                              const Material& m, const ContactOptions& o, double r) {
  { M::make(m, m, o) } -> std::same_as<typename M::Params>;
  { M::evaluate(p, g, h) } noexcept -> std::same_as<PairForce>;
  { M::range(p, r, r) } -> std::same_as<double>;
  { M::name() } -> std::convertible_to<std::string>;
  { M::pair_constant(p, r, r) } -> std::same_as<double>;
};

// ---- readable diagnostics -------------------------------------------------------------------
// One static_assert per requirement (in the manner of ArborX), each naming the member that is
// missing or mistyped. ContactModel's constraint calls them, so a broken law plugged into it
// reports these lines rather than the compiler's concept trace. Each returns the concept's value.

namespace detail {
template <class L>
constexpr bool check_common() {
  static_assert(requires { typename L::Params; },
                "a contact law needs a nested type Params (or template <class T> struct ParamsOf with "
                "using Params = ParamsOf<double>)");
  static_assert(requires { { L::name } -> std::convertible_to<std::string_view>; },
                "a contact law needs `static constexpr std::string_view name`");
  static_assert(requires(const PairProperties& pp, const ContactOptions& o) {
                  { L::make(pp, o) } -> std::same_as<typename L::Params>; },
                "a contact law needs `static Params make(const PairProperties&, const ContactOptions&)`");
  return true;
}
}  // namespace detail

template <class L>
constexpr bool check_normal_law() {
  detail::check_common<L>();
  if constexpr (detail::HasPairConstant<L>) {
    static_assert(requires(const typename L::Params& p, const ContactGeometry& g, double c) { L::evaluate(p, g, c); },
                  "a NormalLaw with pair_constant() needs `static NormalResult evaluate(const Params&, "
                  "const ContactGeometry&, double constant) noexcept`");
  } else {
    static_assert(requires(const typename L::Params& p, const ContactGeometry& g) { L::evaluate(p, g); },
                  "a NormalLaw needs `static NormalResult evaluate(const Params&, const ContactGeometry&) "
                  "noexcept` (or a template over the value type)");
  }
  static_assert(detail::NormalEvaluates<L, double>,
                "a NormalLaw's evaluate() must be noexcept and return NormalResult (NormalResultOf<T>)");
  return NormalLaw<L>;
}

template <class L>
constexpr bool check_tangential_law() {
  detail::check_common<L>();
  static_assert(requires { typename law_state_t<L, double>; } && !std::is_same_v<law_state_t<L, double>, NotLaneLaw>,
                "a TangentialLaw needs a nested type State (NoState when it keeps none), or template "
                "<class T> struct StateOf");
  static_assert(std::regular<law_state_t<L, double>>,
                "a TangentialLaw's State must be regular: default-constructible (a fresh contact), "
                "copyable and equality-comparable");
  static_assert(requires(const typename L::Params& p, const ContactGeometry& g, const NormalResult& nr, double limit,
                         law_state_t<L, double>& s) { L::evaluate(p, g, nr, limit, s); },
                "a TangentialLaw needs `static Vec3 evaluate(const Params&, const ContactGeometry&, const "
                "NormalResult&, double coulomb_limit, State&) noexcept`");
  static_assert(detail::TangentialEvaluates<L, double>,
                "a TangentialLaw's evaluate() must be noexcept and return Vec3 (vec3_t<T>)");
  return TangentialLaw<L>;
}

template <class L>
constexpr bool check_cohesion_law() {
  detail::check_common<L>();
  if constexpr (detail::DefinesContact<L>) {
    static_assert(requires { typename law_state_t<L, double>; } && !std::is_same_v<law_state_t<L, double>, NotLaneLaw>,
                  "a CohesionLaw that defines the contact needs a nested type State, or template <class T> "
                  "struct StateOf");
    static_assert(std::regular<law_state_t<L, double>>,
                  "a CohesionLaw's State must be regular: default-constructible (no contact), copyable and "
                  "equality-comparable");
    static_assert(requires(const typename L::Params& p, const ContactGeometry& g, const law_state_t<L, double>& s) {
                    L::respond(p, g, s); },
                  "a CohesionLaw that defines the contact needs `static ContactResponseOf<double, State> "
                  "respond(const Params&, const ContactGeometry&, const State&) noexcept`");
    static_assert(detail::CohesionEvaluates<L, double>,
                  "a CohesionLaw's respond() must be noexcept and return ContactResponseOf<T, State>");
  } else {
    static_assert(requires(const typename L::Params& p, const ContactGeometry& g) { L::force(p, g); },
                  "a CohesionLaw needs `static double force(const Params&, const ContactGeometry&) noexcept`");
    static_assert(detail::CohesionEvaluates<L, double>,
                  "a CohesionLaw's force() must be noexcept and return double (T)");
  }
  static_assert(requires(const typename L::Params& p) { { L::range(p, 1.0, 1.0) } noexcept -> std::same_as<double>; },
                "a CohesionLaw needs `static double range(const Params&, double r_i, double r_j) noexcept`");
  static_assert(requires { { L::adds_to_coulomb_limit } -> std::convertible_to<bool>; },
                "a CohesionLaw needs `static constexpr bool adds_to_coulomb_limit`");
  return CohesionLaw<L>;
}

template <class L>
constexpr bool check_rolling_law() {
  detail::check_common<L>();
  static_assert(requires { typename law_state_t<L, double>; } && !std::is_same_v<law_state_t<L, double>, NotLaneLaw>,
                "a RollingLaw needs a nested type State (NoState when it keeps none), or template <class T> "
                "struct StateOf");
  static_assert(std::regular<law_state_t<L, double>>,
                "a RollingLaw's State must be regular: default-constructible, copyable and equality-comparable");
  static_assert(requires(const typename L::Params& p, const ContactGeometry& g, const NormalResult& nr,
                         law_state_t<L, double>& s) { L::torque(p, g, nr, s); },
                "a RollingLaw needs `static Vec3 torque(const Params&, const ContactGeometry&, const "
                "NormalResult&, State&) noexcept`");
  static_assert(detail::RollingEvaluates<L, double>,
                "a RollingLaw's torque() must be noexcept and return Vec3 (vec3_t<T>)");
  return RollingLaw<L>;
}

template <class M>
constexpr bool check_contact_law() {
  static_assert(requires { typename M::Params; typename M::History; },
                "a ContactLaw needs nested types Params and History");
  static_assert(requires(const Material& m, const ContactOptions& o) {
                  { M::make(m, m, o) } -> std::same_as<typename M::Params>; },
                "a ContactLaw needs `static Params make(const Material&, const Material&, const ContactOptions&)`");
  static_assert(requires(const typename M::Params& p, const ContactGeometry& g, typename M::History& h) {
                  { M::evaluate(p, g, h) } noexcept -> std::same_as<PairForce>; },
                "a ContactLaw needs `static PairForce evaluate(const Params&, const ContactGeometry&, History&) "
                "noexcept`");
  static_assert(requires(const typename M::Params& p) { { M::range(p, 1.0, 1.0) } -> std::same_as<double>; },
                "a ContactLaw needs `static double range(const Params&, double r_i, double r_j)`");
  static_assert(requires { { M::name() } -> std::convertible_to<std::string>; },
                "a ContactLaw needs `static std::string name()`");
  static_assert(requires(const typename M::Params& p) { { M::pair_constant(p, 1.0, 1.0) } -> std::same_as<double>; },
                "a ContactLaw needs `static double pair_constant(const Params&, double radius_eff, double mass_eff)`");
  return ContactLaw<M>;
}

}  // namespace dempack
