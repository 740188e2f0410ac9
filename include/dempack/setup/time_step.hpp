#pragma once
// Time-step checks (formulas.md section 12), for the smallest particle, which has the shortest
// times of all:
//   Rayleigh time, as LIGGGHTS fix check/timestep/gran computes it,
//     t_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766),  G = Y / (2 (1 + nu));
//   Hertz elastic collision time of two smallest particles (m* = m/2, R* = R/2, Y* of the pair) at
//   the largest relative normal speed the fall can give, v = sqrt(2 g H) (a particle dropped from
//   the box top onto one at rest),
//     t_H = 2.8682 (m*^2 / (R* Y*^2 v))^(1/5);
//   Hooke (damped) collision time of the same pair, pi / (omega_0 sqrt(1 - beta^2)),
//   omega_0 = sqrt(k_n / m*), which does not depend on the impact speed.
// The particle-wall times (m* = m, R* = R) are longer for walls of the particles' material; a stiffer
// wall (or one of a higher characteristic velocity) can shorten them below the pair's, so where the
// wall material is given its contact with the smallest particle is checked as well.
// dt above 0.3 t_R is refused unless explicitly allowed (the usual guideline is 0.2; the paper's
// dt = 1e-8 s is 0.123 t_R at R = 75 um). Under Hooke, whose contact time does not grow at low
// impact speeds as Hertz's does and shrinks as the characteristic velocity grows, a collision must
// also span at least 10 steps (the paper's Hooke: 50 at R = 75 um).
#include <cmath>
#include <limits>
#include <string>

#include <dempack/core/error.hpp>
#include <dempack/core/material.hpp>
#include <dempack/core/pair_properties.hpp>
#include <dempack/core/vec3.hpp>

namespace dempack {

/// Largest dt / t_R accepted without allow_large_dt.
inline constexpr double max_rayleigh_fraction = 0.3;
/// Fewest steps per Hooke collision (of the two smallest particles) accepted without allow_large_dt.
inline constexpr double min_steps_per_hooke_collision = 10;

/// Rayleigh wave time of a sphere of radius r (m), s.
inline double rayleigh_time(double radius, const Material& m) {
  return pi * radius * std::sqrt(m.density / m.shear_modulus()) / (0.1631 * m.poisson_ratio + 0.8766);
}

/// Hertz elastic contact duration, s, for effective mass (kg), effective radius (m), effective
/// Young modulus (Pa) and relative normal impact speed (m/s). Infinite at zero speed.
inline double hertz_collision_time(double mass_eff, double radius_eff, double young_eff, double impact_speed) {
  if (!(impact_speed > 0)) return std::numeric_limits<double>::infinity();
  return 2.8682 * std::pow(mass_eff * mass_eff / (radius_eff * young_eff * young_eff * impact_speed), 0.2);
}

/// Peak overlap of an elastic Hertz impact, m: (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5), for effective
/// mass (kg), radius (m), Young modulus (Pa) and relative normal impact speed (m/s). Damping and
/// cohesion change it little at the speeds where it matters, so it bounds how deep an impact goes.
inline double hertz_peak_overlap(double mass_eff, double radius_eff, double young_eff, double impact_speed) {
  return std::pow(15.0 * mass_eff * impact_speed * impact_speed / (16.0 * young_eff * std::sqrt(radius_eff)), 0.4);
}

/// Hooke (LIGGGHTS normal_model_hooke) damped contact duration, s; V the characteristic velocity.
inline double hooke_collision_time(double mass_eff, double radius_eff, double young_eff, double characteristic_velocity,
                                   double restitution) {
  const double kn = std::pow(16.0 / 15.0, 0.8) * std::pow(young_eff * std::sqrt(radius_eff), 0.8) *
                    std::pow(mass_eff * characteristic_velocity * characteristic_velocity, 0.2);
  const double beta = damping_beta(restitution);
  return pi / (std::sqrt(kn / mass_eff) * std::sqrt(1.0 - beta * beta));
}

/// The normal law whose collisions the time step must resolve: Hooke's contact duration is checked
/// besides the Rayleigh time (Hertz's shrinks with impact speed and is reported only).
enum class NormalModelKind { hertz, hooke };

struct TimeStepReport {
  double dt = 0;               ///< s
  double min_radius = 0;       ///< m, the particle the times are for
  double impact_speed = 0;     ///< sqrt(2 g H), m/s
  double rayleigh_time = 0;    ///< s
  double hertz_time = 0;       ///< s, pair of smallest particles at impact_speed (elastic)
  double hooke_time = 0;       ///< s, pair of smallest particles (damped), or its wall contact where shorter
  bool hooke = false;          ///< the normal law is Hooke: its collision time is checked too
  bool wall_binds = false;     ///< hooke_time (and hertz_time) are of the smallest particle against a wall

  double rayleigh_fraction() const { return dt / rayleigh_time; }
  double hertz_fraction() const { return dt / hertz_time; }
  double hooke_fraction() const { return dt / hooke_time; }
};

/// The times of the smallest particle (radius min_radius, m) of `material` falling at most
/// `fall_height` (m, the box height) under `gravity` (m/s^2, magnitude), contacts under `law`;
/// with `wall_material`, the shorter of its pair contact and its contact with such a wall.
inline TimeStepReport time_step_report(double dt, double min_radius, const Material& material, double fall_height,
                                       double gravity, NormalModelKind law, const Material* wall_material = nullptr) {
  TimeStepReport t;
  t.dt = dt;
  t.hooke = law == NormalModelKind::hooke;
  t.min_radius = min_radius;
  t.impact_speed = std::sqrt(2.0 * std::fmax(gravity, 0.0) * std::fmax(fall_height, 0.0));
  t.rayleigh_time = rayleigh_time(min_radius, material);
  const double mass = material.density * 4.0 / 3.0 * pi * min_radius * min_radius * min_radius;
  const PairProperties pp = PairProperties::make(material, material);
  t.hertz_time = hertz_collision_time(0.5 * mass, 0.5 * min_radius, pp.young_eff, t.impact_speed);
  t.hooke_time =
      hooke_collision_time(0.5 * mass, 0.5 * min_radius, pp.young_eff, pp.characteristic_velocity, pp.restitution);
  if (wall_material != nullptr) {
    const PairProperties pw = PairProperties::make(material, *wall_material);
    const double hooke_wall =
        hooke_collision_time(mass, min_radius, pw.young_eff, pw.characteristic_velocity, pw.restitution);
    const double hertz_wall = hertz_collision_time(mass, min_radius, pw.young_eff, t.impact_speed);
    // The law in use decides which contact binds; the other time follows the same contact.
    if (t.hooke ? hooke_wall < t.hooke_time : hertz_wall < t.hertz_time) {
      t.hooke_time = hooke_wall;
      t.hertz_time = hertz_wall;
      t.wall_binds = true;
    }
  }
  return t;
}

/// Throws InputError("run.dt", ...) when dt > max_fraction t_R, or under Hooke (t.hooke) when a
/// collision spans fewer than min_steps_per_hooke_collision steps, unless allow_large_dt.
inline void check_time_step(const TimeStepReport& t, bool allow_large_dt,
                            double max_fraction = max_rayleigh_fraction) {
  require(t.dt > 0 && std::isfinite(t.dt), "run.dt", t.dt, "must be > 0");
  if (allow_large_dt) return;
  if (t.hooke && t.dt * min_steps_per_hooke_collision > t.hooke_time)
    throw InputError("run.dt", format_value(t.dt),
                     "gives " + format_value(t.hooke_time / t.dt) + " steps per Hooke collision (t_c = " +
                         format_value(t.hooke_time) + " s for " +
                         (t.wall_binds ? "the smallest particle against a wall" : "two of the smallest particles") +
                         ", R = " + format_value(t.min_radius) +
                         " m; it shrinks as material.characteristic_velocity grows); "
                         "at least " + format_value(min_steps_per_hooke_collision) +
                         " are needed. Use a smaller dt, or allow it with --allow-large-dt (run.allow_large_dt = true)");
  if (t.dt <= max_fraction * t.rayleigh_time) return;
  throw InputError("run.dt", format_value(t.dt),
                   "is " + format_value(t.rayleigh_fraction()) + " of the Rayleigh time t_R = " +
                       format_value(t.rayleigh_time) + " s of the smallest particle (R = " +
                       format_value(t.min_radius) + " m); the limit is " + format_value(max_fraction) +
                       " t_R. Use a smaller dt, or allow it with --allow-large-dt (run.allow_large_dt = true)");
}

}  // namespace dempack
