#pragma once
// No tangential force: frictionless contacts (for tests and for users who want them).
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

/// Frictionless contacts.
struct NoTangential {
  static constexpr std::string_view name = "notangential";
  template <class T>
  struct ParamsOf {};
  using Params = ParamsOf<double>;
  template <class T>
  using StateOf = NoState;
  using State = NoState;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  template <class T>
  DEMPACK_LANES_INLINE static vec3_t<T> evaluate(const ParamsOf<T>&, const ContactGeometryOf<T>&,
                                                 const NormalResultOf<T>&, const T&, NoState&) noexcept {
    return vec3_t<T>::Zero();
  }
};

static_assert(check_tangential_law<NoTangential>() && (lane_tangential_law<NoTangential> || !lane_checks_available));

}  // namespace dempack
