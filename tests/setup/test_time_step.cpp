// Time-step numbers against formulas.md section 12 (Table 1 iron): the Rayleigh time, the Hertz
// elastic collision time (t ~ v^-1/5) and the Hooke collision time, and the 0.3 t_R rule.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <dempack/core/error.hpp>
#include <dempack/core/material.hpp>
#include <dempack/core/pair_properties.hpp>
#include <dempack/setup/time_step.hpp>

using namespace dempack;

namespace {
double sphere_mass(double r) { return 7870.0 * 4.0 / 3.0 * pi * r * r * r; }
const double y_eff = 200e9 / (2 * (1 - 0.29 * 0.29));   // Y* of two iron spheres, 1.0918e11 Pa
}  // namespace

TEST_CASE("Rayleigh time of Table 1 iron: 8.126e-8 s at 75 um, 1.300e-7 s at 120 um") {
  const Material iron;
  // formulas.md prints four digits: relative tolerance half a unit of the last one.
  CHECK(rayleigh_time(75e-6, iron) == doctest::Approx(8.126e-8).epsilon(0.6e-4));
  CHECK(rayleigh_time(120e-6, iron) == doctest::Approx(1.300e-7).epsilon(0.4e-3));
  // dt = 1e-8 is 0.123 t_R for the smallest paper radius.
  CHECK(1e-8 / rayleigh_time(75e-6, iron) == doctest::Approx(0.123).epsilon(0.5e-3 / 0.123));
}

TEST_CASE("Hertz elastic collision time, pair and wall, at 0.1 m/s (formulas.md 12)") {
  CHECK(PairProperties::make(Material{}, Material{}).young_eff == doctest::Approx(1.0918e11).epsilon(1e-4));
  const double m75 = sphere_mass(75e-6), m120 = sphere_mass(120e-6);
  CHECK(m75 == doctest::Approx(1.3907e-8).epsilon(1e-4));
  // pp: m* = m/2, R* = R/2.
  CHECK(hertz_collision_time(m75 / 2, 37.5e-6, y_eff, 0.1) == doctest::Approx(7.319e-7).epsilon(1e-4));
  CHECK(hertz_collision_time(m120 / 2, 60e-6, y_eff, 0.1) == doctest::Approx(1.171e-6).epsilon(1e-3));
  // wall: m* = m, R* = R.
  CHECK(hertz_collision_time(m75, 75e-6, y_eff, 0.1) == doctest::Approx(8.407e-7).epsilon(1e-4));
  // mixed 75 / 120 um pair: 8.49e-7 s.
  CHECK(hertz_collision_time(m75 * m120 / (m75 + m120), 75e-6 * 120e-6 / 195e-6, y_eff, 0.1) ==
        doctest::Approx(8.49e-7).epsilon(1e-3));
  // t ~ v^(-1/5): doubling the speed multiplies the time by 2^(-1/5) = 0.871.
  CHECK(hertz_collision_time(m75 / 2, 37.5e-6, y_eff, 0.2) / hertz_collision_time(m75 / 2, 37.5e-6, y_eff, 0.1) ==
        doctest::Approx(std::pow(2.0, -0.2)).epsilon(1e-12));
  CHECK(std::isinf(hertz_collision_time(m75 / 2, 37.5e-6, y_eff, 0.0)));
}

TEST_CASE("Hooke collision time, V = 1 m/s: 4.95e-7 s for a 75 um pair, 5.69e-7 s on a wall") {
  const double m75 = sphere_mass(75e-6);
  CHECK(hooke_collision_time(m75 / 2, 37.5e-6, y_eff, 1.0, 0.75) == doctest::Approx(4.95e-7).epsilon(1.2e-3));
  CHECK(hooke_collision_time(m75, 75e-6, y_eff, 1.0, 0.75) == doctest::Approx(5.69e-7).epsilon(1.2e-3));
  CHECK(hooke_collision_time(sphere_mass(120e-6) / 2, 60e-6, y_eff, 1.0, 0.75) ==
        doctest::Approx(7.92e-7).epsilon(1.2e-3));
}

TEST_CASE("time_step_report: the smallest pair at the fall speed sqrt(2 g H)") {
  const Material iron;
  const double h = 0.8836e-3, g = 9.81;
  const TimeStepReport t = time_step_report(1e-8, 75e-6, iron, h, g, NormalModelKind::hertz);
  CHECK(t.impact_speed == doctest::Approx(std::sqrt(2 * g * h)).epsilon(1e-15));
  CHECK(t.rayleigh_time == doctest::Approx(8.126e-8).epsilon(0.6e-4));
  // 7.319e-7 s at 0.1 m/s, scaled by (v / 0.1)^(-1/5).
  CHECK(t.hertz_time == doctest::Approx(7.319e-7 * std::pow(t.impact_speed / 0.1, -0.2)).epsilon(1e-4));
  CHECK(t.hooke_time == doctest::Approx(4.95e-7).epsilon(1.2e-3));
  CHECK(t.rayleigh_fraction() == doctest::Approx(1e-8 / 8.126e-8).epsilon(1e-4));
  CHECK(t.hertz_fraction() == doctest::Approx(1e-8 / t.hertz_time).epsilon(1e-15));
  // The Gaussian's smallest particle (75 - 3 x 13.33 = 35 um) sets a shorter t_R, ~ R.
  const TimeStepReport small = time_step_report(1e-8, 35.01e-6, iron, h, g, NormalModelKind::hertz);
  CHECK(small.rayleigh_time == doctest::Approx(8.126e-8 * 35.01 / 75).epsilon(1e-4));
}

TEST_CASE("check_time_step refuses dt > 0.3 t_R unless allowed, naming run.dt") {
  const Material iron;
  const double t_r = rayleigh_time(75e-6, iron);
  CHECK_NOTHROW(check_time_step(time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hertz), false));
  CHECK_NOTHROW(check_time_step(time_step_report(0.3 * t_r, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hertz), false));
  const TimeStepReport big = time_step_report(0.31 * t_r, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hertz);
  try {
    check_time_step(big, false);
    FAIL("dt = 0.31 t_R was accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "run.dt");
    CHECK(std::string(e.what()).find("allow-large-dt") != std::string::npos);
  }
  CHECK_NOTHROW(check_time_step(big, true));
  CHECK_THROWS_AS(check_time_step(time_step_report(-1e-9, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hertz), true), InputError);
}

TEST_CASE("check_time_step under Hooke: at least 10 steps per collision, naming run.dt") {
  Material iron;
  const TimeStepReport paper = time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hooke);
  CHECK(paper.hooke);
  CHECK(paper.hooke_time / paper.dt == doctest::Approx(49.5).epsilon(2e-3));   // 4.95e-7 s: the paper's dt
  CHECK_NOTHROW(check_time_step(paper, false));
  // k_n grows as V^0.4, so t_c falls as V^-0.2: V = 1e6 m/s gives t_c = 3.1e-8 s,
  // three steps of 1e-8 s per collision, which the Rayleigh test alone lets through.
  iron.characteristic_velocity = 1e6;
  const TimeStepReport fast_hertz = time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hertz);
  CHECK(fast_hertz.hooke_time == doctest::Approx(4.95e-7 * std::pow(1e6, -0.2)).epsilon(3e-3));
  CHECK_NOTHROW(check_time_step(fast_hertz, false));   // a Hertz run: Hooke's time does not apply
  TimeStepReport fast = time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hooke);
  try {
    check_time_step(fast, false);
    FAIL("3 steps per Hooke collision were accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "run.dt");
    CHECK(std::string(e.what()).find("steps per Hooke collision") != std::string::npos);
  }
  CHECK_NOTHROW(check_time_step(fast, true));
  fast.dt = fast.hooke_time / min_steps_per_hooke_collision;   // exactly 10 steps: accepted
  CHECK_NOTHROW(check_time_step(fast, false));
}

TEST_CASE("check_time_step under Hooke: the smallest particle's wall contact binds where the wall is faster") {
  Material iron;
  const TimeStepReport pair_only = time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hooke);
  // Walls of the particles' material: m* = m and R* = R instead of m/2 and R/2 give a k_n 2^0.6 times
  // the pair's over twice the mass, a contact 2^0.2 times longer; the pair binds.
  const TimeStepReport same = time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hooke, &iron);
  CHECK_FALSE(same.wall_binds);
  CHECK(same.hooke_time == pair_only.hooke_time);
  // A wall of characteristic velocity 1e5 m/s: the contact's V is the mean, 50000.5 m/s, and its
  // time 4.95e-7 s x 2^0.2 x 50000.5^-0.2 = 6.5e-8 s, 6.5 steps of 1e-8 s: refused, naming the wall.
  Material fast_wall = iron;
  fast_wall.characteristic_velocity = 1e5;
  const TimeStepReport wall = time_step_report(1e-8, 75e-6, iron, 1e-3, 9.81, NormalModelKind::hooke, &fast_wall);
  CHECK(wall.wall_binds);
  CHECK(wall.hooke_time == doctest::Approx(4.95e-7 * std::pow(2.0, 0.2) * std::pow(50000.5, -0.2)).epsilon(3e-3));
  try {
    check_time_step(wall, false);
    FAIL("6.5 steps per wall collision were accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "run.dt");
    CHECK(std::string(e.what()).find("for the smallest particle against a wall") != std::string::npos);
  }
  CHECK_NOTHROW(check_time_step(pair_only, false));   // the particles alone would pass
}
