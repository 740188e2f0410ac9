// Compile-time checks of the law concepts (contact/concepts.hpp): every library law models its
// concept, and archetypes that each break one requirement do not. The static_asserts are the
// test; the TEST_CASEs repeat them at run time so that the suite reports them.
#include <doctest/doctest.h>

#include <string_view>

#include <dempack/contact/cohesion/none.hpp>
#include <dempack/contact/cohesion/sjkr.hpp>
#include <dempack/contact/cohesion/sum.hpp>
#include <dempack/contact/cohesion/vdw.hpp>
#include <dempack/contact/models.hpp>
#include <dempack/contact/normal/hertz.hpp>
#include <dempack/contact/normal/hooke.hpp>
#include <dempack/contact/rolling/cdt.hpp>
#include <dempack/contact/rolling/none.hpp>
#include <dempack/contact/tangential/history.hpp>
#include <dempack/contact/tangential/none.hpp>

using namespace dempack;

namespace archetype {

// ---- cohesion: one complete archetype, then one requirement missing (or wrong) at a time ----
struct GoodCohesion {
  static constexpr std::string_view name = "good";
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double force(const Params&, const ContactGeometry&) noexcept { return 0; }
  static double range(const Params&, double, double) noexcept { return 0; }
};
struct CohesionMissingRange {
  static constexpr std::string_view name = "x";
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double force(const Params&, const ContactGeometry&) noexcept { return 0; }
};
struct CohesionMissingName {
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double force(const Params&, const ContactGeometry&) noexcept { return 0; }
  static double range(const Params&, double, double) noexcept { return 0; }
};
struct CohesionMissingParams {
  static constexpr std::string_view name = "x";
  static constexpr bool adds_to_coulomb_limit = false;
  static int make(const PairProperties&, const ContactOptions&) { return 0; }
  static double force(int, const ContactGeometry&) noexcept { return 0; }
  static double range(int, double, double) noexcept { return 0; }
};
struct CohesionMakeWrongType {
  static constexpr std::string_view name = "x";
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static int make(const PairProperties&, const ContactOptions&) { return 0; }
  static double force(const Params&, const ContactGeometry&) noexcept { return 0; }
  static double range(const Params&, double, double) noexcept { return 0; }
};
struct CohesionForceNotNoexcept {
  static constexpr std::string_view name = "x";
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double force(const Params&, const ContactGeometry&) { return 0; }
  static double range(const Params&, double, double) noexcept { return 0; }
};
struct CohesionForceVector {   // a force must be a scalar along n
  static constexpr std::string_view name = "x";
  static constexpr bool adds_to_coulomb_limit = false;
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 force(const Params&, const ContactGeometry&) noexcept { return Vec3::Zero(); }
  static double range(const Params&, double, double) noexcept { return 0; }
};
struct CohesionMissingCoulombFlag {
  static constexpr std::string_view name = "x";
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double force(const Params&, const ContactGeometry&) noexcept { return 0; }
  static double range(const Params&, double, double) noexcept { return 0; }
};

// ---- normal ----
struct GoodNormal {
  static constexpr std::string_view name = "good";
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static NormalResult evaluate(const Params&, const ContactGeometry&) noexcept { return {}; }
};
struct NormalNotNoexcept {
  static constexpr std::string_view name = "x";
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static NormalResult evaluate(const Params&, const ContactGeometry&) { return {}; }
};
struct NormalReturnsDouble {   // the later laws need kn, kt, gamma_t: a bare force is not enough
  static constexpr std::string_view name = "x";
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double evaluate(const Params&, const ContactGeometry&) noexcept { return 0; }
};
struct NormalMissingMake {
  static constexpr std::string_view name = "x";
  struct Params {};
  static NormalResult evaluate(const Params&, const ContactGeometry&) noexcept { return {}; }
};

// ---- tangential ----
struct GoodTangential {
  static constexpr std::string_view name = "good";
  struct Params {};
  using State = NoState;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 evaluate(const Params&, const ContactGeometry&, const NormalResult&, double, State&) noexcept {
    return Vec3::Zero();
  }
};
struct TangentialMissingState {
  static constexpr std::string_view name = "x";
  struct Params {};
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 evaluate(const Params&, const ContactGeometry&, const NormalResult&, double, NoState&) noexcept {
    return Vec3::Zero();
  }
};
struct TangentialStateNotRegular {   // a state must be copyable and comparable (carry-over, restarts)
  static constexpr std::string_view name = "x";
  struct Params {};
  struct State {
    double xi = 0;
  };
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 evaluate(const Params&, const ContactGeometry&, const NormalResult&, double, State&) noexcept {
    return Vec3::Zero();
  }
};
struct TangentialConstState {   // history must be updated in place
  static constexpr std::string_view name = "x";
  struct Params {};
  struct State {
    double xi = 0;
    friend bool operator==(const State&, const State&) = default;
  };
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 evaluate(const Params&, const ContactGeometry&, const NormalResult&, double, State&&) noexcept {
    return Vec3::Zero();
  }
};

// ---- rolling ----
struct GoodRolling {
  static constexpr std::string_view name = "good";
  struct Params {};
  using State = NoState;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 torque(const Params&, const ContactGeometry&, const NormalResult&, State&) noexcept {
    return Vec3::Zero();
  }
};
struct RollingScalarTorque {
  static constexpr std::string_view name = "x";
  struct Params {};
  using State = NoState;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static double torque(const Params&, const ContactGeometry&, const NormalResult&, State&) noexcept { return 0; }
};
struct RollingMissingName {
  struct Params {};
  using State = NoState;
  static Params make(const PairProperties&, const ContactOptions&) { return {}; }
  static Vec3 torque(const Params&, const ContactGeometry&, const NormalResult&, State&) noexcept {
    return Vec3::Zero();
  }
};

// ---- composed model: a type that is not a ContactModel ----
struct NotAModel {
  struct Params {};
  struct History {};
  static Params make(const Material&, const Material&, const ContactOptions&) { return {}; }
  static PairForce evaluate(const Params&, const ContactGeometry&, History&) noexcept { return {}; }
  // no range(), no name()
};

}  // namespace archetype

using namespace archetype;

// Library laws model their concepts.
static_assert(NormalLaw<Hertz> && NormalLaw<Hooke>);
static_assert(TangentialLaw<TangentialHistory> && TangentialLaw<NoTangential>);
static_assert(CohesionLaw<NoCohesion> && CohesionLaw<SimplifiedJkr> && CohesionLaw<VanDerWaals>);
static_assert(CohesionLaw<CohesionSum<SimplifiedJkr, VanDerWaals>> && CohesionLaw<CohesionSum<>>);
static_assert(RollingLaw<RollingCdt> && RollingLaw<NoRolling>);
static_assert(ContactLaw<HertzModel> && ContactLaw<HertzSjkrModel> && ContactLaw<HertzVdwModel> &&
              ContactLaw<HertzSjkrVdwModel> && ContactLaw<HookeModel> && ContactLaw<HookeSjkrModel> &&
              ContactLaw<HookeVdwModel> && ContactLaw<HookeSjkrVdwModel>);
static_assert(check_cohesion_law<SimplifiedJkr>() && check_cohesion_law<VanDerWaals>());

// Complete archetypes are accepted, so each rejection below is due to its one defect.
static_assert(CohesionLaw<GoodCohesion> && NormalLaw<GoodNormal> && TangentialLaw<GoodTangential> &&
              RollingLaw<GoodRolling>);
static_assert(ContactLaw<ContactModel<GoodNormal, GoodTangential, GoodCohesion, GoodRolling>>);
static_assert(CohesionLaw<CohesionSum<GoodCohesion, SimplifiedJkr>>);

static_assert(!CohesionLaw<CohesionMissingRange>);
static_assert(!CohesionLaw<CohesionMissingName>);
static_assert(!CohesionLaw<CohesionMissingParams>);
static_assert(!CohesionLaw<CohesionMakeWrongType>);
static_assert(!CohesionLaw<CohesionForceNotNoexcept>);
static_assert(!CohesionLaw<CohesionForceVector>);
static_assert(!CohesionLaw<CohesionMissingCoulombFlag>);
static_assert(!NormalLaw<NormalNotNoexcept>);
static_assert(!NormalLaw<NormalReturnsDouble>);
static_assert(!NormalLaw<NormalMissingMake>);
static_assert(!TangentialLaw<TangentialMissingState>);
static_assert(!TangentialLaw<TangentialStateNotRegular>);
static_assert(!TangentialLaw<TangentialConstState>);
static_assert(!RollingLaw<RollingScalarTorque>);
static_assert(!RollingLaw<RollingMissingName>);
// Laws are not interchangeable: each models its own concept only.
static_assert(!CohesionLaw<Hertz> && !NormalLaw<SimplifiedJkr> && !RollingLaw<TangentialHistory> &&
              !TangentialLaw<RollingCdt>);
static_assert(!ContactLaw<NotAModel> && !ContactLaw<Hertz>);

TEST_CASE("Every library law models its concept, and ContactModel of them is a ContactLaw") {
  CHECK(NormalLaw<Hertz>);
  CHECK(NormalLaw<Hooke>);
  CHECK(TangentialLaw<TangentialHistory>);
  CHECK(TangentialLaw<NoTangential>);
  CHECK(CohesionLaw<SimplifiedJkr>);
  CHECK(CohesionLaw<VanDerWaals>);
  CHECK(CohesionLaw<NoCohesion>);
  CHECK(CohesionLaw<CohesionSum<SimplifiedJkr, VanDerWaals>>);
  CHECK(RollingLaw<RollingCdt>);
  CHECK(RollingLaw<NoRolling>);
  CHECK(ContactLaw<HertzSjkrVdwModel>);
  CHECK(ContactLaw<HookeSjkrModel>);
}

TEST_CASE("Archetypes that break one requirement each are rejected") {
  CHECK(CohesionLaw<GoodCohesion>);
  CHECK_FALSE(CohesionLaw<CohesionMissingRange>);
  CHECK_FALSE(CohesionLaw<CohesionMissingName>);
  CHECK_FALSE(CohesionLaw<CohesionMissingParams>);
  CHECK_FALSE(CohesionLaw<CohesionMakeWrongType>);
  CHECK_FALSE(CohesionLaw<CohesionForceNotNoexcept>);
  CHECK_FALSE(CohesionLaw<CohesionForceVector>);
  CHECK_FALSE(CohesionLaw<CohesionMissingCoulombFlag>);
  CHECK(NormalLaw<GoodNormal>);
  CHECK_FALSE(NormalLaw<NormalNotNoexcept>);
  CHECK_FALSE(NormalLaw<NormalReturnsDouble>);
  CHECK_FALSE(NormalLaw<NormalMissingMake>);
  CHECK(TangentialLaw<GoodTangential>);
  CHECK_FALSE(TangentialLaw<TangentialMissingState>);
  CHECK_FALSE(TangentialLaw<TangentialStateNotRegular>);
  CHECK_FALSE(TangentialLaw<TangentialConstState>);
  CHECK(RollingLaw<GoodRolling>);
  CHECK_FALSE(RollingLaw<RollingScalarTorque>);
  CHECK_FALSE(RollingLaw<RollingMissingName>);
  CHECK_FALSE(ContactLaw<NotAModel>);
}

TEST_CASE("CohesionSum of laws joins names with '+' and ORs adds_to_coulomb_limit") {
  CHECK(CohesionSum<SimplifiedJkr, VanDerWaals>::name == "sjkr+vdw");
  CHECK(CohesionSum<VanDerWaals>::name == "vdw");
  CHECK(CohesionSum<GoodCohesion, SimplifiedJkr, VanDerWaals>::name == "good+sjkr+vdw");
  CHECK_FALSE(CohesionSum<SimplifiedJkr, VanDerWaals>::adds_to_coulomb_limit);
}
