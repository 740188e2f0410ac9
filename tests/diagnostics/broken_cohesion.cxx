// Deliberately broken (tests/CMakeLists.txt: "concept diagnostics" tests): a cohesion law without
// range(), plugged straight into ContactModel. Its build must fail with the library's message
// naming the missing member, not with the compiler's concept trace alone.
#include <string_view>

#include <dempack/contact/contact_model.hpp>
#include <dempack/contact/normal/hertz.hpp>
#include <dempack/contact/rolling/cdt.hpp>
#include <dempack/contact/tangential/history.hpp>

struct CohesionWithoutRange {
  static constexpr std::string_view name = "norange";
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static Params make(const dempack::PairProperties&, const dempack::ContactOptions&) { return {}; }
  static double force(const Params&, const dempack::ContactGeometry&) noexcept { return 0; }
};

using Broken =
    dempack::ContactModel<dempack::Hertz, dempack::TangentialHistory, CohesionWithoutRange, dempack::RollingCdt>;

int main() { return static_cast<int>(Broken::name().size()); }
