// The stop rules (the paper's mean-speed criterion with a minimum time and a cap; the
// unbalanced-force and kinetic-energy rules of a settled bed), the motion statistics and
// equilibrium measures they read, and the time-left estimate of the progress rows.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <dempack/contact/models.hpp>
#include <dempack/solver/progress.hpp>
#include <dempack/solver/simulation.hpp>
#include <dempack/solver/stop.hpp>

using namespace dempack;

TEST_CASE("stop rule: mean speed below the threshold only after the minimum time, else the cap") {
  const StopRule rule{1e-8, 0.01, 0.2};
  CHECK(rule.check(0.0, 0.0) == StopReason::none);          // at rest at the start: not settled
  CHECK(rule.check(0.009999, 1e-9) == StopReason::none);
  CHECK(rule.check(0.01, 1e-9) == StopReason::mean_speed);
  CHECK(rule.check(0.05, 1e-8) == StopReason::none);         // strictly below
  CHECK(rule.check(0.2, 1e-3) == StopReason::time_cap);
  CHECK(rule.check(0.2, 1e-9) == StopReason::mean_speed);    // settled at the cap: the rule, not the cap
  CHECK(to_string(StopReason::time_cap) == "time_cap");
  CHECK(free_fall_time(0.1, 9.81) == doctest::Approx(std::sqrt(0.2 / 9.81)).epsilon(1e-15));
}

TEST_CASE("motion statistics: mean and max speed, translational plus rotational kinetic energy") {
  ParticleSystem p;
  const Material m;
  p.add(Vec3::Zero(), 1e-4, m, 0, Vec3(3, 4, 0), Vec3(0, 0, 10));
  p.add(Vec3(1, 0, 0), 1e-4, m, 0, Vec3(0, 0, -1));
  const MotionStats s = motion_stats(p);
  CHECK(s.mean_speed == doctest::Approx(3.0).epsilon(1e-15));
  CHECK(s.max_speed == doctest::Approx(5.0).epsilon(1e-15));
  const double mass = p.mass[0], inertia = 0.4 * mass * 1e-8;
  CHECK(s.kinetic_energy == doctest::Approx(0.5 * mass * 25 + 0.5 * inertia * 100 + 0.5 * mass * 1).epsilon(1e-14));
}

TEST_CASE("time left: the cap, or the exponential decay of the mean speed to the threshold") {
  TimeLeftEstimator e(1e-8, 0.0, 0.2);
  CHECK(e.sim_time_left(0.01, 1e-2) == doctest::Approx(0.19));   // one row: only the cap is known
  // Speed falls by e every 0.01 s: from 1e-2/e to 1e-8 takes ln(1e6 / e) e-folds.
  const double left = e.sim_time_left(0.02, 1e-2 / std::exp(1.0));
  CHECK(left == doctest::Approx(0.01 * (std::log(1e6) - 1.0)).epsilon(1e-12));
  // Speed rising: back to the cap.
  CHECK(e.sim_time_left(0.03, 1.0) == doctest::Approx(0.17));
}

TEST_CASE("progress rows: thermo.csv has one value per header column") {
  ProgressRow r;
  r.step = 42;
  r.wall_seconds_left = std::nan("");
  const std::string line = thermo_line(r), header = thermo_header;
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  CHECK(commas(line) == commas(header));
  CHECK(line.rfind("42,", 0) == 0);
  CHECK(progress_line(r).find("time left unknown") != std::string::npos);
}

TEST_CASE("equilibrium rules: every rule that is on must hold, at enough consecutive checks") {
  StopRule rule{1e-8, 0.01, 0.2, 0.01, 0.0, 3};
  CHECK(rule.tests_equilibrium());
  std::uint64_t streak = 0;
  const Equilibrium settled{0.005, 1e-9}, loose{0.02, 1e-9};
  CHECK(rule.check_equilibrium(0.005, settled, streak) == StopReason::none);   // before min_time
  CHECK(streak == 0);
  CHECK(rule.check_equilibrium(0.02, settled, streak) == StopReason::none);
  CHECK(rule.check_equilibrium(0.03, settled, streak) == StopReason::none);
  CHECK(rule.check_equilibrium(0.04, loose, streak) == StopReason::none);      // the streak is broken
  CHECK(streak == 0);
  for (int k = 0; k < 2; ++k) CHECK(rule.check_equilibrium(0.05, settled, streak) == StopReason::none);
  CHECK(rule.check_equilibrium(0.06, settled, streak) == StopReason::unbalanced_force);
  CHECK(streak == 3);
  // Both rules on: a quiet bed out of balance, or a balanced one still moving, is not settled.
  const StopRule both{1e-8, 0.0, 0.2, 0.01, 1e-6, 1};
  CHECK(both.equilibrium_holds(1.0, {0.005, 1e-5}) == StopReason::none);
  CHECK(both.equilibrium_holds(1.0, {0.05, 1e-9}) == StopReason::none);
  CHECK(both.equilibrium_holds(1.0, {0.005, 1e-9}) == StopReason::unbalanced_force_and_kinetic_energy);
  CHECK(to_string(StopReason::unbalanced_force_and_kinetic_energy) == "unbalanced_force+kinetic_energy");
  const StopRule energy{1e-8, 0.0, 0.2, 0.0, 1e-6, 1};
  CHECK(energy.equilibrium_holds(1.0, {INFINITY, 1e-9}) == StopReason::kinetic_energy);
  CHECK_FALSE(StopRule{}.tests_equilibrium());
  CHECK(StopRule{}.equilibrium_holds(1.0, {0.0, 0.0}) == StopReason::none);
  CHECK(to_string(StopReason::unbalanced_force) == "unbalanced_force");
  CHECK(to_string(StopReason::kinetic_energy) == "kinetic_energy");
}

TEST_CASE("equilibrium measures: a sphere in free fall is unbalanced, one resting on the floor balanced") {
  Material m;
  m.young_modulus = 2e8;   // soft: the contact settles within the run
  m.restitution = 0.1;
  const double g = 9.81, r = 75e-6;
  const Box box{Vec3(-1e-3, -1e-3, 0), Vec3(1e-3, 1e-3, 2e-3)};
  SimulationConfig config;
  config.dt = 2e-7;
  config.gravity = Vec3(0, 0, -g);
  ParticleSystem falling, resting;
  falling.add(Vec3(0, 0, 1e-3), r, m);
  resting.add(Vec3(0, 0, r), r, m);
  Simulation<HertzModel> fall({m}, 0, falling, box, config), rest({m}, 0, resting, box, config);
  fall.run(10);
  rest.run(20000);   // 4 ms: the contact oscillation dies out
  const double lift = fall.particles().mass[0] * g * 2 * r;

  const MotionStats mf = motion_stats(fall.particles());
  const Equilibrium ef = equilibrium(fall, g, mf);
  CHECK(std::isinf(ef.unbalanced_force_ratio));   // no contact: nothing balances gravity
  CHECK(ef.kinetic_energy_ratio == doctest::Approx(mf.kinetic_energy / lift).epsilon(1e-12));

  const Equilibrium er = equilibrium(rest, g, motion_stats(rest.particles()));
  // The floor carries the weight: the net force is a tiny fraction of the contact force m g.
  CHECK(er.unbalanced_force_ratio < 1e-6);
  CHECK(er.kinetic_energy_ratio < 1e-12);
}
