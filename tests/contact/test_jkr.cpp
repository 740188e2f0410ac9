// Full JKR (contact/cohesion/jkr.hpp) against the theory of Johnson, Kendall and Roberts: the
// force-overlap curve, recomputed here in long double from its parametric form in the contact
// radius a (delta(a), F(a)), the pull-off force, the zero-load radius, the separation limit and its
// hysteresis; then cohesive impacts: with damping off the energy lost is the area of the JKR loop,
// so impacts slower than the sticking velocity stay together and faster ones rebound with
// e = sqrt(1 - V_s^2 / V^2) (Thornton and Ning 1998, elastic spheres).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <dempack/contact/dispatch.hpp>
#include <dempack/contact/models.hpp>
#include <dempack/solver/impact.hpp>

using namespace dempack;

namespace {

using ld = long double;
constexpr ld pi_ld = std::numbers::pi_v<long double>;

/// The theory for one pair: E* (Pa), R* (m), W (J/m^2).
struct JkrTheory {
  ld e, r, w;
  ld delta(ld a) const { return a * a / r - std::sqrt(2 * pi_ld * w * a / e); }
  ld force(ld a) const { return 4 * e * a * a * a / (3 * r) - std::sqrt(8 * pi_ld * w * e * a * a * a); }
  ld d_delta(ld a) const { return 2 * a / r - 0.5L * std::sqrt(2 * pi_ld * w / (e * a)); }
  ld pull_off() const { return 1.5L * pi_ld * w * r; }
  ld zero_load_radius() const { return std::cbrt(9 * pi_ld * w * r * r / (2 * e)); }
  /// The contact radius where delta(a) is smallest: d delta / da = 0.
  ld limit_radius() const { return std::cbrt(pi_ld * w * r * r / (8 * e)); }
  /// The contact radius at delta = 0 (where a contact forms on approach).
  ld touch_radius() const { return std::cbrt(2 * pi_ld * w * r * r / e); }
  /// Work done against the contact from delta = 0 to the separation limit: the loop's area, J.
  /// Gauss-Legendre in a on [a_c, a_0touch], 20 points per panel, 50 panels.
  ld loop_energy() const {
    static constexpr ld x[10] = {0.0765265211334973L, 0.2277858511416451L, 0.3737060887154195L, 0.5108670019508271L,
                                 0.6360536807265150L, 0.7463319064601508L, 0.8391169718222188L, 0.9122344282513259L,
                                 0.9639719272779138L, 0.9931285991850949L};
    static constexpr ld wt[10] = {0.1527533871307258L, 0.1491729864726037L, 0.1420961093183820L, 0.1316886384491766L,
                                  0.1181945319615184L, 0.1019301198172404L, 0.0832767415767048L, 0.0626720483341091L,
                                  0.0406014298003869L, 0.0176140071391521L};
    const ld lo = limit_radius(), hi = touch_radius();
    const int panels = 50;
    ld sum = 0;
    for (int k = 0; k < panels; ++k) {
      const ld a = lo + (hi - lo) * k / panels, b = lo + (hi - lo) * (k + 1) / panels;
      const ld mid = 0.5L * (a + b), half = 0.5L * (b - a);
      for (int q = 0; q < 10; ++q)
        for (int sgn : {-1, 1}) {
          const ld t = mid + sgn * half * x[q];
          sum += wt[q] * half * (-force(t)) * d_delta(t);
        }
    }
    return sum;
  }
};

Material iron(double restitution = 0.75) {
  Material m = Material::table1_iron();
  m.restitution = restitution;
  return m;
}

Jkr::Params params_of(const Material& m) { return Jkr::make(PairProperties::make(m, m), ContactOptions{}); }

JkrTheory theory_of(const Material& m, double radius_eff) {
  const PairProperties pp = PairProperties::make(m, m);
  return {pp.young_eff, radius_eff, pp.work_of_adhesion};
}

/// A pair of radius-R spheres at rest at overlap delta (R* = R/2).
ContactGeometry pair_at_overlap(double radius, double delta) {
  const double r = 2 * radius - delta;
  return pair_geometry(Vec3(r, 0, 0), r, radius, radius, 1e-8, 1e-8, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                       Vec3::Zero(), 1e-9);
}

/// The law's elastic force at overlap delta for a held contact, N.
double law_force(const Jkr::Params& p, double radius, double delta) {
  const auto out = Jkr::respond(p, pair_at_overlap(radius, delta), Jkr::State{true});
  return out.normal.fn_elastic;
}

constexpr double radius = 75e-6;   // m

}  // namespace

TEST_CASE("jkr: the work of adhesion is twice Table 1's surface energy for like surfaces") {
  const PairProperties pp = PairProperties::make(iron(), iron());
  CHECK(pp.work_of_adhesion == doctest::Approx(0.56).epsilon(1e-15));
}

TEST_CASE("jkr: the force-overlap curve is JKR's at contact radii from the separation limit to 10 a0") {
  const Material m = iron();
  const Jkr::Params p = params_of(m);
  const JkrTheory t = theory_of(m, radius / 2);
  const ld a0 = t.zero_load_radius();
  // a_c = a0 / 36^(1/3) = 0.3029 a0 is the stable branch's end.
  for (ld a : {t.limit_radius() * 1.001L, 0.35L * a0, 0.5L * a0, 0.63L * a0, a0, 2 * a0, 10 * a0}) {
    CAPTURE(static_cast<double>(a / a0));
    const double delta = static_cast<double>(t.delta(a));
    const double expected = static_cast<double>(t.force(a));
    // Tolerance: 1e-11 of |F| + F_c (the two terms of F(a) are each of order F_c and cancel near
    // a0). Near the limit the contact radius is ill-conditioned in delta (d a / d delta grows as
    // 1 / sqrt(delta - delta_c), for any method of solving), so the point 1.001 a_c keeps fewer
    // digits: 1e-7 there.
    const bool near_limit = a < 1.01L * t.limit_radius();
    const double tolerance = (near_limit ? 1e-7 : 1e-11) * (std::abs(expected) + static_cast<double>(t.pull_off()));
    CHECK(std::abs(law_force(p, radius, delta) - expected) < tolerance);
    const double x = Jkr::root_of_contact_radius(p.adhesion_root, radius / 2, delta);
    const double a_tolerance = (near_limit ? 1e-7 : 1e-11) * static_cast<double>(a);
    CHECK(std::abs(x * x - static_cast<double>(a)) < a_tolerance);
  }
}

TEST_CASE("jkr: the pull-off force is 3/2 pi W R* and the largest tension a held contact gives") {
  const Material m = iron();
  const Jkr::Params p = params_of(m);
  const JkrTheory t = theory_of(m, radius / 2);
  const double fc = Jkr::pull_off_force(p, radius / 2);
  CHECK(fc == doctest::Approx(static_cast<double>(t.pull_off())).epsilon(1e-14));
  // At a = a0 / 4^(1/3) the force is -F_c (dF/da = 0 there).
  const ld a_max = t.zero_load_radius() / std::cbrt(4.0L);
  CHECK(law_force(p, radius, static_cast<double>(t.delta(a_max))) == doctest::Approx(-fc).epsilon(1e-9));
  // A fine scan of overlaps from delta_c to delta(a0) finds no larger tension, and one within 1e-6.
  const double lo = Jkr::separation_limit(p, radius / 2), hi = static_cast<double>(t.delta(t.zero_load_radius()));
  double most = 0;
  for (int k = 0; k <= 20000; ++k) most = std::min(most, law_force(p, radius, lo + (hi - lo) * k / 20000.0));
  CHECK(most >= -fc * (1 + 1e-12));
  CHECK(most <= -fc * (1 - 1e-6));
}

TEST_CASE("jkr: zero load at the contact radius a0 = (9 pi W R*^2 / (2 E*))^(1/3)") {
  const Material m = iron();
  const Jkr::Params p = params_of(m);
  const JkrTheory t = theory_of(m, radius / 2);
  CHECK(Jkr::zero_load_radius(p, radius / 2) == doctest::Approx(static_cast<double>(t.zero_load_radius())).epsilon(1e-14));
  const double delta0 = static_cast<double>(t.delta(t.zero_load_radius()));
  CHECK(delta0 > 0);
  CHECK(std::abs(law_force(p, radius, delta0)) < 1e-9 * Jkr::pull_off_force(p, radius / 2));
  // Force of the contact as it forms (delta = 0): -8/9 F_c.
  CHECK(law_force(p, radius, 0.0) == doctest::Approx(-8.0 / 9.0 * Jkr::pull_off_force(p, radius / 2)).epsilon(1e-9));
}

TEST_CASE("jkr: a held contact breaks at delta_c = -3 a_c^2 / R*, where F = -5/6 pi W R*") {
  const Material m = iron();
  const Jkr::Params p = params_of(m);
  const JkrTheory t = theory_of(m, radius / 2);
  const ld ac = t.limit_radius();
  const double delta_c = Jkr::separation_limit(p, radius / 2);
  CHECK(delta_c == doctest::Approx(static_cast<double>(-3 * ac * ac / t.r)).epsilon(1e-13));
  CHECK(delta_c == doctest::Approx(static_cast<double>(t.delta(ac))).epsilon(1e-12));
  // The limit is where delta(a) is smallest: no radius reaches below it.
  for (ld f : {0.9L, 0.99L, 1.01L, 1.1L}) CHECK(t.delta(ac * f) > t.delta(ac));
  CHECK(law_force(p, radius, delta_c * (1 - 1e-9)) ==
        doctest::Approx(static_cast<double>(-5.0L / 6.0L * pi_ld * t.w * t.r)).epsilon(1e-4));

  SUBCASE("hysteresis: held inside the limit, released beyond it, not formed across a gap") {
    const auto inside = Jkr::respond(p, pair_at_overlap(radius, delta_c * (1 - 1e-6)), Jkr::State{true});
    CHECK(inside.held);
    CHECK(inside.state.bonded);
    const auto beyond = Jkr::respond(p, pair_at_overlap(radius, delta_c * (1 + 1e-6)), Jkr::State{true});
    CHECK_FALSE(beyond.held);
    CHECK_FALSE(beyond.state.bonded);
    const auto approach = Jkr::respond(p, pair_at_overlap(radius, 0.5 * delta_c), Jkr::State{false});
    CHECK_FALSE(approach.held);
    const auto touch = Jkr::respond(p, pair_at_overlap(radius, 1e-3 * -delta_c), Jkr::State{false});
    CHECK(touch.held);
  }
  SUBCASE("the model's range covers the limit, for pairs and for walls (R* = R_i)") {
    CHECK(HertzJkrModel::range(HertzJkrModel::make(m, m), radius, radius) >= -delta_c);
    CHECK(HertzJkrModel::range(HertzJkrModel::make(m, m), radius, radius) < -delta_c * 1.001);
    CHECK(Jkr::range(p, radius, 0.0) >= -Jkr::separation_limit(p, radius));
  }
}

TEST_CASE("jkr: the model holds a contact in tension and releases it, through ContactModel") {
  const Material m = iron();
  const auto p = HertzJkrModel::make(m, m);
  const double delta_c = Jkr::separation_limit(p.cohesion, radius / 2);
  HertzJkrModel::History h{};
  PairForce f = HertzJkrModel::evaluate(p, pair_at_overlap(radius, 0.5 * delta_c), h);
  CHECK_FALSE(f.touching);
  CHECK(f.normal_force == 0.0);
  f = HertzJkrModel::evaluate(p, pair_at_overlap(radius, 1e-10), h);
  CHECK(f.touching);
  CHECK(f.normal_force < 0);   // just formed: -8/9 F_c
  f = HertzJkrModel::evaluate(p, pair_at_overlap(radius, 0.5 * delta_c), h);
  CHECK(f.touching);
  CHECK(f.normal_force == doctest::Approx(law_force(p.cohesion, radius, 0.5 * delta_c)).epsilon(1e-15));
  f = HertzJkrModel::evaluate(p, pair_at_overlap(radius, 1.01 * delta_c), h);
  CHECK_FALSE(f.touching);
  CHECK(f.normal_force == 0.0);
  CHECK_FALSE(h.cohesion.bonded);
}

TEST_CASE("jkr: refused with vdw, and with hooke, naming the field and why") {
  auto message = [](const char* normal, const char* cohesion) {
    try {
      (void)select_model(normal, cohesion, "model.normal", "model.cohesion");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string with_vdw = message("hertz", "jkr+vdw");
  CHECK(with_vdw.find("model.cohesion") != std::string::npos);
  CHECK(with_vdw.find("jkr+vdw") != std::string::npos);
  CHECK(with_vdw.find("h_min") != std::string::npos);
  // Any order is refused, for the same reason.
  CHECK(message("hertz", "vdw+jkr").find("jkr + vdw would count it twice") != std::string::npos);
  const std::string with_hooke = message("hooke", "jkr");
  CHECK(with_hooke.find("hertz") != std::string::npos);
  CHECK(message("hertz", "jkr").empty());
}

namespace {
/// Head-on impact of two iron spheres (or one on a wall) with damping off (e = 1).
/// dt: the tension phase lasts |delta_c| / V, a few ns; 2e-11 s resolves it with hundreds of
/// steps (energies to 1%), 1e-10 s with tens (enough where the outcome is far from the threshold).
ImpactResult jkr_impact(double speed, bool wall, double restitution = 1.0, double dt = 2e-11) {
  ImpactSetup s;
  s.material = iron(restitution);
  s.radius = radius;
  s.speed = speed;
  s.wall = wall;
  s.dt = dt;
  s.start_gap = 1e-12;   // the harness starts them 2 |delta_c| apart, free of contact
  // Near the sticking velocity (mm/s) a contact lasts a few us, and a rebound leaves the range
  // within about one more: spheres still together after 20 us are captured.
  s.max_time = 20e-6;
  return run_impact<HertzJkrModel>(s);
}

/// Sticking velocity of the elastic JKR impact: 1/2 m* V_s^2 = the loop's energy.
double sticking_velocity(bool wall) {
  const Material m = iron();
  const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double m_eff = wall ? mass : mass / 2, r_eff = wall ? radius : radius / 2;
  return std::sqrt(2 * static_cast<double>(theory_of(m, r_eff).loop_energy()) / m_eff);
}
}  // namespace

TEST_CASE("jkr: the loop energy is 7.09 (W^5 R*^4 / E*^2)^(1/3) (Johnson and Pollock's constant)") {
  const JkrTheory t = theory_of(iron(), radius / 2);
  const ld scale = std::cbrt(std::pow(t.w, 5.0L) * std::pow(t.r, 4.0L) / (t.e * t.e));
  CHECK(static_cast<double>(t.loop_energy() / scale) == doctest::Approx(7.092196).epsilon(1e-6));
}

TEST_CASE("jkr impacts, damping off: the energy lost is the JKR loop, and the sticking velocity divides capture from rebound") {
  const double vs = sticking_velocity(false);
  CAPTURE(vs);
  SUBCASE("energy lost in a rebound equals the loop's area") {
    const ImpactResult r = jkr_impact(2 * vs, false);
    REQUIRE(r.separated);
    const Material m = iron();
    const double loss = r.energy_before - r.energy_after;
    CHECK(loss == doctest::Approx(static_cast<double>(theory_of(m, radius / 2).loop_energy())).epsilon(0.005));
    CHECK(r.max_tensile_force == doctest::Approx(Jkr::pull_off_force(params_of(m), radius / 2)).epsilon(0.002));
  }
  SUBCASE("below V_s the spheres stay together") {
    for (double f : {0.5, 0.95}) {
      CAPTURE(f);
      const ImpactResult r = jkr_impact(f * vs, false, 1.0, f < 0.9 ? 1e-10 : 2e-11);
      CHECK_FALSE(r.separated);
      CHECK(r.restitution == 0.0);
    }
  }
  SUBCASE("above V_s they rebound with e = sqrt(1 - (V_s / V)^2)") {
    for (double f : {1.05, 1.5, 3.0}) {
      CAPTURE(f);
      const ImpactResult r = jkr_impact(f * vs, false);
      REQUIRE(r.separated);
      CHECK(r.restitution == doctest::Approx(std::sqrt(1 - 1 / (f * f))).epsilon(0.01));
    }
  }
}

TEST_CASE("jkr impacts on a wall: capture below the sphere-wall sticking velocity, rebound above") {
  const double vs = sticking_velocity(true);
  CAPTURE(vs);
  CHECK_FALSE(jkr_impact(0.9 * vs, true, 1.0, 1e-10).separated);
  const ImpactResult r = jkr_impact(2 * vs, true);
  REQUIRE(r.separated);
  CHECK(r.restitution == doctest::Approx(std::sqrt(1 - 0.25)).epsilon(0.01));
  // The wall's pull-off force 3/2 pi W R*, with R* = R: twice the pair's.
  CHECK(r.max_tensile_force == doctest::Approx(Jkr::pull_off_force(params_of(iron()), radius)).epsilon(0.002));
  CHECK(r.max_tensile_force == doctest::Approx(1.5 * std::numbers::pi * 2 * 0.28 * radius).epsilon(0.002));
}

TEST_CASE("jkr impacts with damping: less rebound than the elastic JKR impact, and capture at a speed the elastic one survives") {
  const double vs = sticking_velocity(false);
  const ImpactResult elastic = jkr_impact(3 * vs, false, 1.0, 1e-10);
  const ImpactResult damped = jkr_impact(3 * vs, false, 0.75, 1e-10);
  REQUIRE(elastic.separated);
  REQUIRE(damped.separated);   // at 3 V_s with e = 0.75 the spheres still part (e about 0.44)
  CHECK(damped.restitution < elastic.restitution - 0.05);
  CHECK_FALSE(jkr_impact(1.1 * vs, false, 0.5, 1e-10).separated);
  // Far above V_s the adhesion's share of the contact fades (its overlap sqrt(2 pi W a / E*), 8 nm,
  // against a peak overlap growing as V^0.8) and a -> sqrt(R* delta): the law tends to the damped
  // Hertz law, which returns e exactly (formulas.md 2). Measured: e_in - e = 0.013, 0.0031, 0.0008
  // at 100, 1000, 10^4 V_s for e_in = 0.75. A damping coefficient off by a factor of 2, or built on
  // the wrong contact radius, would not converge to e_in.
  for (double e_in : {0.75, 0.5}) {
    CAPTURE(e_in);
    double shortfall[3];
    int n = 0;
    for (double f : {100.0, 1000.0, 10000.0}) {
      const ImpactResult fast = jkr_impact(f * vs, false, e_in, 1e-10 * 100 / f);   // ~1000 steps in contact
      REQUIRE(fast.separated);
      shortfall[n++] = e_in - fast.restitution;
    }
    CAPTURE(shortfall[0]);
    CAPTURE(shortfall[1]);
    CAPTURE(shortfall[2]);
    CHECK(shortfall[2] > 0);
    CHECK(shortfall[2] < 5e-3 * e_in);
    CHECK(shortfall[0] > 3 * shortfall[1]);   // converging, by about V^-0.6
    CHECK(shortfall[1] > 3 * shortfall[2]);
  }
}
