// Example 2: a cohesion law written in your own code and plugged into ContactModel, without
// touching the library.
//
// The law here is a pendular liquid bridge (capillary force) between wetted spheres, in the
// Derjaguin form for a bridge of fixed volume V (Pitois, Moucheront & Chateau 2000):
//   F(h) = -4 pi gamma cos(theta) R* [1 - 1 / sqrt(1 + V / (pi R* h^2))]     (on i, along n)
// which tends to -4 pi gamma cos(theta) R* at contact, with the bridge rupturing at the gap
//   h_rupture = (1 + theta/2) V^(1/3)                                          (Lian et al. 1993).
// It is deliberately simple: the bridge acts whenever the gap is below h_rupture, also on
// approach (a CohesionLaw has no per-contact state, so formation/rupture hysteresis is not
// modelled), and V is the same for every contact.
//
// A cohesion law is a struct with a name, its parameters built once per material pair by make(),
// a noexcept force() and a noexcept range() (the gap up to which it acts; the solver widens its
// contact search by it). Its parameters that are not Material fields come in as a "liquid"
// traits type, so one law serves any liquid.
//
// It is written as the library's own laws are: its parameters a template ParamsOf<T>, its force a
// template over the value type T, with the vocabulary of dempack/simd/pack.hpp (lanes::select,
// lanes::sqrt, ...) where one contact and a pack of contacts differ. The force loop then evaluates
// it four contacts at a time, as fast as the built-in laws (a law written for double only works
// too, one contact at a time: 2.3-3.9x slower per contact, BENCHMARKS.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include <dempack/contact/concepts.hpp>
#include <dempack/contact/contact_model.hpp>
#include <dempack/contact/dispatch.hpp>
#include <dempack/solver/impact.hpp>

namespace user {

/// Water wetting iron completely, with bridges of 1e-18 m^3 (a 1 um droplet).
struct Water {
  static constexpr double surface_tension = 0.072;   // gamma, N/m
  static constexpr double contact_angle = 0.0;       // theta, rad
  static constexpr double bridge_volume = 1e-18;     // V, m^3
};

template <class Liquid>
struct CapillaryBridge {
  static constexpr std::string_view name = "capillary";
  static constexpr bool adds_to_coulomb_limit = false;   // friction sees the normal law only

  template <class T>
  struct ParamsOf {
    T pull_per_radius;   ///< 4 pi gamma cos(theta), N/m
    T volume;            ///< V, m^3
    T rupture_gap;       ///< m
  };
  using Params = ParamsOf<double>;

  static Params make(const dempack::PairProperties&, const dempack::ContactOptions&) {
    const double theta = Liquid::contact_angle;
    return {4.0 * dempack::pi * Liquid::surface_tension * std::cos(theta), Liquid::bridge_volume,
            (1.0 + 0.5 * theta) * std::cbrt(Liquid::bridge_volume)};
  }

  template <class T>
  DEMPACK_LANES_INLINE static T force(const ParamsOf<T>& p, const dempack::ContactGeometryOf<T>& g) noexcept {
    namespace lanes = dempack::lanes;
    const T h = lanes::max(g.gap(), T(0.0));   // in contact the bridge pulls with its full force
    const auto ruptured = h > p.rupture_gap;
    if (lanes::all(ruptured)) return T(0.0);
    const T r = g.radius_eff;                  // R_i at a wall (a sphere-plane bridge)
    // At h = 0 the root is infinite and the fade 1: the contact value, with no test for it.
    const T fade = 1.0 - 1.0 / lanes::sqrt(1.0 + p.volume / (dempack::pi * r * h * h));
    return lanes::select(ruptured, T(0.0), T(-p.pull_per_radius * r * fade));
  }

  static double range(const Params& p, double, double) noexcept { return p.rupture_gap; }
};

// The library's concept check, with one readable message per missing requirement.
static_assert(dempack::check_cohesion_law<CapillaryBridge<Water>>());

/// The paper's Hertz contact, plus the user's law in the cohesion slot.
using WetHertz = dempack::ContactModel<dempack::Hertz, dempack::TangentialHistory, CapillaryBridge<Water>,
                                       dempack::RollingCdt>;
// Several cohesion laws can also be summed: van der Waals and the bridge together.
using WetHertzVdw = dempack::ContactModel<dempack::Hertz, dempack::TangentialHistory,
                                          dempack::CohesionSum<dempack::VanDerWaals, CapillaryBridge<Water>>,
                                          dempack::RollingCdt>;
// Every law of these models is written over the value type: the force loop runs them batched.
static_assert(WetHertz::lane_model && WetHertzVdw::lane_model);

}  // namespace user

int main() {
  using namespace dempack;
  std::printf("head-on impacts of two Table 1 iron spheres, R = 75 um, dt = 1e-8 s\n");
  std::printf("%-10s %-28s %-28s %s\n", "speed m/s", "dry (hertz)", user::WetHertz::name().c_str(),
              user::WetHertzVdw::name().c_str());
  for (const double speed : {0.02, 0.05, 0.1, 0.3, 1.0}) {
    ImpactSetup s;
    s.speed = speed;
    s.dt = 1e-8;   // s, the study's step (about 75 steps per contact)
    const ImpactResult dry = run_impact<HertzModel>(s);
    const ImpactResult wet = run_impact<user::WetHertz>(s);
    const ImpactResult both = run_impact<user::WetHertzVdw>(s);
    const auto show = [](const ImpactResult& r) {
      char buf[64];
      if (r.separated) std::snprintf(buf, sizeof buf, "e = %.4f", r.restitution);
      else std::snprintf(buf, sizeof buf, "stuck together");
      return std::string(buf);
    };
    std::printf("%-10.2f %-28s %-28s %s\n", speed, show(dry).c_str(), show(wet).c_str(), show(both).c_str());
  }
  return 0;
}
