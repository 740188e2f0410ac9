#pragma once
// No rolling resistance.
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct NoRolling {
  static constexpr std::string_view name = "norolling";
  template <class T>
  struct ParamsOf {};
  using Params = ParamsOf<double>;
  template <class T>
  using StateOf = NoState;
  using State = NoState;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  template <class T>
  DEMPACK_LANES_INLINE static vec3_t<T> torque(const ParamsOf<T>&, const ContactGeometryOf<T>&,
                                               const NormalResultOf<T>&, NoState&) noexcept {
    return vec3_t<T>::Zero();
  }
};

static_assert(check_rolling_law<NoRolling>() && (lane_rolling_law<NoRolling> || !lane_checks_available));

}  // namespace dempack
