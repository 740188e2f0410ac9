// A sphere on a floor (the box's lower z wall) under gravity: Coulomb sliding turning into rolling,
// and rolling slowed by the CDT rolling-resistance torque, against rigid-body mechanics.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/solver/simulation.hpp>

#include "contact/theory.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

constexpr double g_accel = 9.81;   // m/s^2
constexpr double radius = 75e-6;   // m, the study's small sphere
constexpr double dt = 1e-8;        // s, the study's step

/// A sphere resting on the floor z = 0 at its static Hertz overlap (m g = 4/3 Y* sqrt(R) delta^(3/2)),
/// so the normal contact starts in equilibrium, moving at v along x and spinning at w about y.
template <class Model>
Simulation<Model> sphere_on_floor(const Material& m, double v, double w) {
  const double mass = sphere_mass(m.density, radius);
  const double y_eff = young_eff_same(m.young_modulus, m.poisson_ratio);
  const double overlap = std::pow(3.0 * mass * g_accel / (4.0 * y_eff * std::sqrt(radius)), 2.0 / 3.0);
  ParticleSystem ps;
  const double side = 1.0;   // m: the other five walls are far away
  ps.add(Vec3(0.5 * side, 0.5 * side, radius - overlap), radius, m, 0, Vec3(v, 0, 0), Vec3(0, w, 0));
  Box box;
  box.lo = Vec3::Zero();
  box.hi = Vec3(side, side, side);
  SimulationConfig cfg;
  cfg.dt = dt;
  cfg.gravity = Vec3(0, 0, -g_accel);
  return Simulation<Model>({m}, 0, std::move(ps), box, cfg);
}

/// Slip velocity of the contact point along x: v_x - c w_y, with the contact arm c = z (the centre
/// height, R - delta).
double slip(const ParticleSystem& p) { return p.velocity[0].x() - p.position[0].z() * p.omega[0].y(); }

}  // namespace

TEST_CASE("Coulomb friction: a sliding sphere starts rolling at 5/7 of its speed after t = 2 v0 / (7 mu g)") {
  // Sliding: m dv/dt = -mu m g, I dw/dt = mu m g R with I = 2/5 m R^2, so the slip v - R w falls
  // at 7/2 mu g and vanishes at t = 2 v0 / (7 mu g), when v = 5/7 v0. Rolling friction is off.
  // A wrong inertia (I = 1/2 m R^2 gives t = v0 / (3 mu g), 17% later) or torque arm fails this.
  Material m = Material::table1_iron();
  m.rolling_friction = 0.0;
  for (const double friction : {0.42, 0.1}) {
    m.friction = friction;
    const double v0 = 2e-3;   // m/s
    auto sim = sphere_on_floor<HertzModel>(m, v0, 0.0);
    const double t_roll = 2 * v0 / (7 * friction * g_accel);
    double prev_slip = slip(sim.particles()), prev_v = v0;
    double t_cross = -1, v_cross = 0;
    while (sim.time() < 1.5 * t_roll) {
      sim.step();
      const double s = slip(sim.particles());
      const double v = sim.particles().velocity[0].x();
      if (t_cross < 0 && s <= 0) {   // interpolate within the step
        const double f = prev_slip / (prev_slip - s);
        t_cross = sim.time() - dt + f * dt;
        v_cross = prev_v + f * (v - prev_v);
      }
      prev_slip = s;
      prev_v = v;
    }
    CAPTURE(friction);
    REQUIRE(t_cross > 0);
    CHECK(relative_error(t_cross, t_roll) < 1e-2);
    CHECK(relative_error(v_cross, 5.0 / 7.0 * v0) < 1e-2);
    // Then it rolls on without slip (no rolling resistance): the speed stays at 5/7 v0.
    CHECK(relative_error(sim.particles().velocity[0].x(), 5.0 / 7.0 * v0) < 1e-2);
    CHECK(std::abs(slip(sim.particles())) < 1e-3 * v0);
  }
}

TEST_CASE("CDT rolling friction: a rolling sphere on a wall decelerates at a = 5/7 mu_r g") {
  // Rolling without slip under the CDT torque M = mu_r (k_n delta) R* (R* = R at a wall,
  // k_n delta = m g at rest on a floor) and the friction force F at the contact:
  //   m dv/dt = F,  I dw/dt = -R F - M,  dv/dt = R dw/dt,  I = 2/5 m R^2
  //   => a = -M / (R (m + I/R^2)) = -mu_r m g R / (7/5 m R) = -5/7 mu_r g.
  // Taking R* = R/2 at the wall (a halved), or I = 1/2 m R^2 (a = 2/3 mu_r g), fails the 2% test.
  Material m = Material::table1_iron();
  for (const double mu_r : {2e-4, 1e-2}) {
    m.rolling_friction = mu_r;
    const double v0 = 1e-3;   // m/s
    auto sim = sphere_on_floor<HertzModel>(m, v0, v0 / radius);
    const double a_theory = 5.0 / 7.0 * mu_r * g_accel;
    // Skip the start (the tangential spring settles in ~1e-5 s), then fit v(t) by least squares
    // over a window in which the speed changes by about 1e-3 v0 (Table 1) or 4e-2 v0.
    sim.run(2000);
    const double t0 = sim.time();
    const int samples = mu_r < 1e-3 ? 50000 : 6000;
    double st = 0, sv = 0, stt = 0, stv = 0;
    for (int k = 0; k < samples; ++k) {
      sim.step();
      const double t = sim.time() - t0, v = sim.particles().velocity[0].x();
      st += t;
      sv += v;
      stt += t * t;
      stv += t * v;
    }
    const double n = samples;
    const double slope = (n * stv - st * sv) / (n * stt - st * st);
    CAPTURE(mu_r);
    CAPTURE(slope);
    CHECK(relative_error(-slope, a_theory) < 2e-2);
    CHECK(std::abs(slip(sim.particles())) < 1e-3 * v0);   // still rolling, not sliding
  }
}
