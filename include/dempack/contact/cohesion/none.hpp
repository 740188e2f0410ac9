#pragma once
// No cohesion.
#include <string_view>

#include <dempack/contact/concepts.hpp>

namespace dempack {

struct NoCohesion {
  static constexpr std::string_view name = "nocohesion";
  static constexpr bool adds_to_coulomb_limit = false;
  template <class T>
  struct ParamsOf {};
  using Params = ParamsOf<double>;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  template <class T>
  DEMPACK_LANES_INLINE static T force(const ParamsOf<T>&, const ContactGeometryOf<T>&) noexcept {
    return T(0.0);
  }
  static double range(const Params&, double, double) noexcept { return 0.0; }
  static double pull_off_force(const Params&, double, double) noexcept { return 0.0; }
};

static_assert(check_cohesion_law<NoCohesion>() && (lane_cohesion_law<NoCohesion> || !lane_checks_available));

}  // namespace dempack
