// Binary impacts with the Hertz law, integrated by the solver (run_impact), against impact theory.
#include <doctest/doctest.h>

#include <dempack/contact/models.hpp>
#include <dempack/solver/impact.hpp>

#include "contact/theory.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

struct HertzCase {
  double r_eff, m_eff, y_eff;
};

HertzCase hertz_case(const ImpactSetup& s) {
  const double m = sphere_mass(s.material.density, s.radius);
  const double y = young_eff_same(s.material.young_modulus, s.material.poisson_ratio);
  if (s.radius_j > 0) {   // an unequal pair: R* = R_i R_j / (R_i + R_j), m* likewise
    const double mj = sphere_mass(s.material.density, s.radius_j);
    return HertzCase{s.radius * s.radius_j / (s.radius + s.radius_j), m * mj / (m + mj), y};
  }
  return s.wall ? HertzCase{s.radius, m, y} : HertzCase{0.5 * s.radius, 0.5 * m, y};
}

/// A head-on impact resolved with about `steps` steps per contact and a start gap crossed in 1%
/// of the contact time.
ImpactSetup head_on(double speed, double restitution, bool wall, double steps = 1000) {
  ImpactSetup s;
  s.speed = speed;
  s.wall = wall;
  s.material.restitution = restitution;
  const HertzCase c = hertz_case(s);
  const double t = hertz_duration(c.r_eff, c.m_eff, c.y_eff, speed);
  s.dt = t / steps;
  s.start_gap = 0.01 * speed * t;
  return s;
}

}  // namespace

TEST_CASE("Hertz duration coefficient = 2 (15/16)^(2/5) int_0^1 (1 - x^(5/2))^(-1/2) dx = 2.868266") {
  // The constant the duration tests use, checked against its definition. The usual printed
  // 2.8682 truncates it (2.3e-5 relative, far inside the 0.2% duration tolerance).
  CHECK(relative_error(hertz_duration_coefficient(), hertz_duration_constant) < 1e-6);
}

TEST_CASE("Hertz with damping returns the input restitution at any impact speed (formulas.md 2)") {
  // LIGGGHTS' gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) makes the damped Hertz oscillator return
  // e exactly, independent of speed. A sqrt(5/3) (no factor 2) coefficient gives e(0.75) = 0.82.
  for (const bool wall : {false, true}) {
    for (const double e : {0.1, 0.3, 0.5, 0.75, 0.9}) {
      for (const double v : {0.01, 0.1, 1.0}) {
        // The strongly damped contact's error is first order in dt (velocity Verlet with a
        // velocity-dependent force): 2.1e-3 of e at e = 0.1 with 1000 steps, 5e-4 with 4000.
        const ImpactSetup s = head_on(v, e, wall, e < 0.2 ? 4000 : 1000);
        const ImpactResult r = run_impact<HertzModel>(s);
        CAPTURE(wall);
        CAPTURE(e);
        CAPTURE(v);
        CAPTURE(r.restitution);
        REQUIRE(r.separated);
        CHECK(relative_error(r.restitution, e) < 2e-3);
      }
    }
  }
}

TEST_CASE("Hertz elastic impact: duration, peak overlap and energy match Hertz theory") {
  // e = 1: t = 2.868 (m*^2/(R* Y*^2 v))^(1/5), delta_max = (15 m* v^2/(16 Y* sqrt(R*)))^(2/5), and
  // kinetic energy is conserved. Pairs use R* = R/2, m* = m/2; a wall uses R* = R, m* = m
  // (formulas.md 7). Swapping the pair and wall effective values moves delta_max by 15%.
  for (const bool wall : {false, true}) {
    for (const double v : {0.01, 0.1, 1.0}) {
      const ImpactSetup s = head_on(v, 1.0, wall);
      const HertzCase c = hertz_case(s);
      const ImpactResult r = run_impact<HertzModel>(s);
      CAPTURE(wall);
      CAPTURE(v);
      REQUIRE(r.separated);
      CHECK(relative_error(r.contact_duration, hertz_duration(c.r_eff, c.m_eff, c.y_eff, v)) < 2e-3);
      CHECK(relative_error(r.max_overlap, hertz_max_overlap(c.r_eff, c.m_eff, c.y_eff, v)) < 2e-3);
      CHECK(relative_error(r.energy_after, r.energy_before) < 1e-6);
      CHECK(relative_error(r.restitution, 1.0) < 1e-6);
    }
  }
}

TEST_CASE("formulas.md 12: elastic Hertz numbers of the Table 1 iron at 0.1 m/s, R = 75 um") {
  // Durations 7.319e-7 s (pair) and 8.407e-7 s (wall); peak overlaps 2.49e-8 m and 2.86e-8 m.
  const ImpactResult pair = run_impact<HertzModel>(head_on(0.1, 1.0, false));
  const ImpactResult wall = run_impact<HertzModel>(head_on(0.1, 1.0, true));
  CHECK(relative_error(pair.contact_duration, 7.319e-7) < 2e-3);
  CHECK(relative_error(wall.contact_duration, 8.407e-7) < 2e-3);
  CHECK(relative_error(pair.max_overlap, 2.49e-8) < 3e-3);
  CHECK(relative_error(wall.max_overlap, 2.86e-8) < 3e-3);
}

TEST_CASE("Chung & Ooi (2011) test 1: elastic impact of two glass spheres, peak force and overlap") {
  // R = 10 mm each, each at 10 m/s towards the other (relative 20 m/s), E = 48 GPa, nu = 0.2,
  // rho = 2800 kg/m^3, e = 1. Hertz: delta_max and F_max = 4/3 Y* sqrt(R*) delta_max^(3/2).
  ImpactSetup s;
  s.material.young_modulus = 48e9;
  s.material.poisson_ratio = 0.2;
  s.material.density = 2800;
  s.material.restitution = 1.0;
  s.material.friction = 0.0;
  s.material.rolling_friction = 0.0;
  s.radius = 0.010;
  s.speed = 20.0;
  const HertzCase c = hertz_case(s);
  const double t = hertz_duration(c.r_eff, c.m_eff, c.y_eff, s.speed);
  s.dt = t / 1000;
  s.start_gap = 0.01 * s.speed * t;
  const ImpactResult r = run_impact<HertzModel>(s);
  CAPTURE(r.max_normal_force);
  CAPTURE(r.max_overlap);
  CHECK(relative_error(r.max_normal_force, hertz_peak_force(c.r_eff, c.m_eff, c.y_eff, s.speed)) < 2e-3);
  CHECK(relative_error(r.max_overlap, hertz_max_overlap(c.r_eff, c.m_eff, c.y_eff, s.speed)) < 2e-3);
  CHECK(relative_error(r.contact_duration, t) < 2e-3);
}

TEST_CASE("Chung & Ooi (2011) test 2: elastic impact of an aluminium sphere on a plane, peak force and overlap") {
  // R = 0.1 m at 0.2 m/s, E = 70 GPa, nu = 0.3, rho = 2699 kg/m^3; the plane has the sphere's
  // elastic properties (as in Chung & Ooi), so Y* = E / (2 (1 - nu^2)), R* = R, m* = m.
  ImpactSetup s;
  s.material.young_modulus = 70e9;
  s.material.poisson_ratio = 0.3;
  s.material.density = 2699;
  s.material.restitution = 1.0;
  s.material.friction = 0.0;
  s.material.rolling_friction = 0.0;
  s.radius = 0.1;
  s.speed = 0.2;
  s.wall = true;
  const HertzCase c = hertz_case(s);
  const double t = hertz_duration(c.r_eff, c.m_eff, c.y_eff, s.speed);
  s.dt = t / 1000;
  s.start_gap = 0.01 * s.speed * t;
  const ImpactResult r = run_impact<HertzModel>(s);
  CAPTURE(r.max_normal_force);
  CAPTURE(r.max_overlap);
  CHECK(relative_error(r.max_normal_force, hertz_peak_force(c.r_eff, c.m_eff, c.y_eff, s.speed)) < 2e-3);
  CHECK(relative_error(r.max_overlap, hertz_max_overlap(c.r_eff, c.m_eff, c.y_eff, s.speed)) < 2e-3);
  CHECK(relative_error(r.contact_duration, t) < 2e-3);
}

TEST_CASE("Hertz impact of unequal spheres, 75 and 120 um: R* and m* of the pair (formulas.md 12: t_H = 8.49e-7 s at 0.1 m/s)") {
  // The solver's pair R* = R_i R_j / (R_i + R_j) and m* = m_i m_j / (m_i + m_j), integrated: the
  // values of an equal pair of either size (half of one sphere's) would move the duration by 16%
  // (75 um) or 38% (120 um).
  for (const double e : {1.0, 0.75}) {
    CAPTURE(e);
    ImpactSetup s = head_on(0.1, e, false);
    s.radius_j = 120e-6;
    const HertzCase c = hertz_case(s);
    const double t = hertz_duration(c.r_eff, c.m_eff, c.y_eff, s.speed);
    s.dt = t / 1000;
    s.start_gap = 0.01 * s.speed * t;
    const ImpactResult r = run_impact<HertzModel>(s);
    REQUIRE(r.separated);
    CHECK(relative_error(r.restitution, e) < 2e-3);
    if (e == 1.0) {
      CHECK(relative_error(t, 8.49e-7) < 1e-3);   // the theory helper against formulas.md's value
      CHECK(relative_error(r.contact_duration, t) < 2e-3);
      CHECK(relative_error(r.max_overlap, hertz_max_overlap(c.r_eff, c.m_eff, c.y_eff, s.speed)) < 2e-3);
      CHECK(relative_error(r.energy_after, r.energy_before) < 1e-6);
    }
  }
}

TEST_CASE("an impact's results do not depend on the start gap (the spheres are followed by id, whatever their order)") {
  // A gap of 3 R makes the set-up span more than two cells: the solver then stores j (at lower x)
  // first. Restitution, rebound spin and tangential restitution must be those of a short gap, up
  // to the time step's resolution of the contact (the two start at other phases of a step).
  const double steps = 1000, resolution = 1 / steps;
  for (const double angle : {0.0, 0.5}) {
    CAPTURE(angle);
    ImpactSetup near = head_on(0.1, 0.75, false, steps);
    near.angle = angle;
    ImpactSetup far = near;
    far.start_gap = 3 * near.radius;
    const ImpactResult a = run_impact<HertzModel>(near), b = run_impact<HertzModel>(far);
    REQUIRE(a.separated);
    REQUIRE(b.separated);
    CHECK(a.restitution == doctest::Approx(0.75).epsilon(0.01));
    CHECK(b.restitution == doctest::Approx(a.restitution).epsilon(resolution));
    CHECK(b.contact_duration == doctest::Approx(a.contact_duration).epsilon(resolution));
    if (angle > 0) {
      CHECK(a.rebound_omega != 0);
      CHECK(b.rebound_omega == doctest::Approx(a.rebound_omega).epsilon(resolution));
      CHECK(b.tangential_restitution == doctest::Approx(a.tangential_restitution).epsilon(resolution));
    }
  }
}
