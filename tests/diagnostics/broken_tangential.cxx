// Deliberately broken (tests/CMakeLists.txt: "concept diagnostics" tests): a tangential law with
// no State type, plugged straight into ContactModel. The build must fail naming the missing member.
#include <string_view>

#include <dempack/contact/cohesion/none.hpp>
#include <dempack/contact/contact_model.hpp>
#include <dempack/contact/normal/hertz.hpp>
#include <dempack/contact/rolling/cdt.hpp>

struct TangentialWithoutState {
  static constexpr std::string_view name = "nostate";
  struct Params {};
  static Params make(const dempack::PairProperties&, const dempack::ContactOptions&) { return {}; }
  static dempack::Vec3 evaluate(const Params&, const dempack::ContactGeometry&, const dempack::NormalResult&, double,
                                dempack::NoState&) noexcept {
    return dempack::Vec3::Zero();
  }
};

using Broken =
    dempack::ContactModel<dempack::Hertz, TangentialWithoutState, dempack::NoCohesion, dempack::RollingCdt>;

int main() { return static_cast<int>(Broken::name().size()); }
