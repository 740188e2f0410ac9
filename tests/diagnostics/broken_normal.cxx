// Deliberately broken (tests/CMakeLists.txt: "concept diagnostics" tests): a normal law whose
// evaluate() returns a bare force, plugged straight into ContactModel. The build must fail with
// the library's message saying what evaluate() must return.
#include <string_view>

#include <dempack/contact/cohesion/none.hpp>
#include <dempack/contact/contact_model.hpp>
#include <dempack/contact/rolling/cdt.hpp>
#include <dempack/contact/tangential/history.hpp>

struct NormalReturningDouble {
  static constexpr std::string_view name = "bare";
  struct Params {};
  static Params make(const dempack::PairProperties&, const dempack::ContactOptions&) { return {}; }
  static double evaluate(const Params&, const dempack::ContactGeometry&) noexcept { return 0; }
};

using Broken =
    dempack::ContactModel<NormalReturningDouble, dempack::TangentialHistory, dempack::NoCohesion, dempack::RollingCdt>;

int main() { return static_cast<int>(Broken::name().size()); }
