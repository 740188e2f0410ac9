#pragma once
// One binary impact, the basic validation experiment of a contact law: two equal spheres (or one
// sphere on a fixed plane) meet at a given relative speed and angle, with gravity off. The result
// carries what theory predicts: normal restitution, contact duration, peak overlap and force,
// tangential restitution and rebound spin.
//
// Set-up: the normal is the x axis. The spheres start `start_gap` apart (surface to surface)
// along their approach path, placed so that at first touch their line of centres is exactly the
// x axis. The relative velocity makes `angle` (rad) with the normal, in the x-z plane. For two
// spheres each moves at half the relative speed; against the wall (plane x = 0) the sphere moves
// at all of it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <dempack/contact/concepts.hpp>
#include <dempack/core/error.hpp>
#include <dempack/solver/simulation.hpp>

namespace dempack {

/// The most steps run_impact takes (it refuses a setup that needs more).
inline constexpr double max_impact_steps = 1e9;

struct ImpactSetup {
  Material material = Material::table1_iron();
  ContactOptions options{};
  double radius = 75e-6;      ///< m (sphere i, and j unless radius_j is set)
  double radius_j = 0.0;      ///< m, sphere j's radius in a pair; 0 = radius
  double speed = 0.1;         ///< relative approach speed, m/s
  double angle = 0.0;         ///< angle of the relative velocity from the normal, rad
  bool wall = false;          ///< sphere on a fixed plane instead of two spheres
  double dt = 1e-9;           ///< s
  double start_gap = 0.0;     ///< surface gap at the start, m; 0 = 1e-3 R, enlarged past the law's range
  /// Simulated time after which spheres still together count as captured, s; 0 = automatic (the
  /// approach, 50 Hertz contact times, and leaving the law's range at a tenth of the speed).
  double max_time = 0.0;

  void validate() const {
    material.validate();
    require(radius > 0 && std::isfinite(radius), "radius", radius, "must be > 0");
    require(radius_j >= 0 && std::isfinite(radius_j), "radius_j", radius_j, "must be >= 0 (0 = radius)");
    require(!(wall && radius_j > 0), "radius_j", radius_j, "is for a pair, not a sphere on a wall");
    require(speed > 0 && std::isfinite(speed), "speed", speed, "must be > 0");
    require(angle >= 0 && angle < 0.5 * pi, "angle", angle * 180 / pi, "must be in [0, 90) degrees");
    require(dt > 0 && std::isfinite(dt), "dt", dt, "must be > 0");
    require(start_gap >= 0, "start_gap", start_gap, "must be >= 0");
    require(max_time >= 0 && std::isfinite(max_time), "max_time", max_time, "must be >= 0 (0 = automatic)");
  }
};

struct ImpactResult {
  double restitution = 0;             ///< -v_n(after) / v_n(before), relative normal velocity
  double tangential_restitution = 0;  ///< -v_slip,t(after) / v_slip,t(before) at the contact point (NaN head-on)
  double contact_duration = 0;        ///< first to last touch, interpolated within the step, s
  double max_overlap = 0;             ///< m
  double max_normal_force = 0;        ///< peak normal force on i while touching, as the steps applied it, N
  /// largest tension of the contact (-min normal force, >= 0; vdW across a gap included), N
  double max_tensile_force = 0;
  double rebound_omega = 0;           ///< y-component of sphere i's angular velocity after, rad/s
  double energy_before = 0;           ///< kinetic (translation + rotation), J
  double energy_after = 0;            ///< J
  double time_of_max_overlap = 0;     ///< from first touch, s
  bool separated = false;             ///< false when cohesion kept them together (restitution is then 0)
  std::uint64_t steps = 0;
};

namespace detail {
inline double kinetic_energy(const ParticleSystem& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() + 0.5 / p.inv_inertia[i] * p.omega[i].squaredNorm();
  return e;
}
}  // namespace detail

template <ContactLaw Model>
ImpactResult run_impact(const ImpactSetup& s) {
  s.validate();
  const double r = s.radius, rj = s.radius_j > 0 ? s.radius_j : s.radius;
  const Vec3 dir(std::cos(s.angle), 0.0, std::sin(s.angle));   // direction of v_i - v_j
  const auto pp = Model::make(s.material, s.material, s.options);
  const double range = Model::range(pp, r, s.wall ? 0.0 : rj);
  const double gap = std::max(s.start_gap > 0 ? s.start_gap : 1e-3 * r, 2.0 * range);
  const double t_touch = gap / (s.speed * dir.x());   // time to first touch along the path

  ParticleSystem ps;
  Box box;
  const double far = 1e3 * r;
  if (s.wall) {
    // Plane x = 0 is the box's lower x wall; the other five are out of reach.
    const Vec3 v = -s.speed * dir;
    ps.add(Vec3(r, 0, 0) - v * t_touch, r, s.material, 0, v);
    box.lo = Vec3(0, -far, -far);
    box.hi = Vec3(far, far, far);
  } else {
    const Vec3 vi = -0.5 * s.speed * dir;   // i is on the +x side, moving towards j
    ps.add(Vec3(r, 0, 0) - vi * t_touch, r, s.material, 0, vi);
    ps.add(Vec3(-rj, 0, 0) + vi * t_touch, rj, s.material, 0, -vi);
    box.lo = Vec3(-far, -far, -far);
    box.hi = Vec3(far, far, far);
  }
  SimulationConfig cfg;
  cfg.dt = s.dt;
  cfg.gravity = Vec3::Zero();
  cfg.options = s.options;
  Simulation<Model> sim({s.material}, 0, std::move(ps), box, cfg);

  // Sphere i (id 0) and j (id 1) by id: the simulation orders its particles by cell, and with a
  // start gap of more than about one cell edge j (at lower x) comes first.
  const auto at = [](const ParticleSystem& p, std::uint32_t id) -> std::size_t {
    return p.size() > 1 && p.id[1] == id ? 1 : 0;
  };
  const auto overlap = [&](const ParticleSystem& p) {
    const std::size_t i = at(p, 0), j = at(p, 1);
    return s.wall ? r - p.position[i].x() : r + rj - (p.position[i] - p.position[j]).norm();
  };
  const auto rel_velocity = [&](const ParticleSystem& p) -> Vec3 {
    const std::size_t i = at(p, 0), j = at(p, 1);
    return s.wall ? Vec3(p.velocity[i]) : Vec3(p.velocity[i] - p.velocity[j]);
  };
  const auto normal_of = [&](const ParticleSystem& p) -> Vec3 {
    const std::size_t i = at(p, 0), j = at(p, 1);
    return s.wall ? Vec3(1, 0, 0) : Vec3((p.position[i] - p.position[j]).normalized());
  };
  // Slip velocity of the contact point, i relative to j (or the wall), along z, in the contact
  // plane of normal n: the impact's (the x axis by construction before it, the line of centres at
  // first touch after it), not the line of centres of the moment, which a long approach at an
  // angle tilts.
  const auto slip_z = [&](const ParticleSystem& p, const Vec3& n) {
    const std::size_t i = at(p, 0), j = at(p, 1);
    Vec3 w = s.wall ? Vec3(r * p.omega[i]) : Vec3(r * p.omega[i] + rj * p.omega[j]);
    const Vec3 vr = rel_velocity(p);
    return (vr - vr.dot(n) * n - w.cross(n)).z();
  };

  ImpactResult out;
  out.energy_before = detail::kinetic_energy(sim.particles());
  const double vn_before = rel_velocity(sim.particles()).dot(Vec3(1, 0, 0));
  const double slip_before = slip_z(sim.particles(), Vec3(1, 0, 0));

  // Upper bound on the run: the time to touch, many times a Hooke or Hertz contact, then the time
  // to leave the cohesion range at a tenth of the impact speed.
  const double mass = s.material.density * 4.0 / 3.0 * pi * r * r * r;
  const double mass_j = s.material.density * 4.0 / 3.0 * pi * rj * rj * rj;
  const double m_eff = s.wall ? mass : mass * mass_j / (mass + mass_j), r_eff = s.wall ? r : r * rj / (r + rj);
  const double y_eff = PairProperties::make(s.material, s.material).young_eff;
  // The contact's own m* and R*, or sphere i's mass and radius where that is longer (it is for
  // equal spheres, whose bound this has always been).
  const double t_hertz = 2.8682 * std::pow(std::max(m_eff * m_eff / r_eff, mass * mass / r) / (y_eff * y_eff * s.speed), 0.2);
  const double t_max = s.max_time > 0 ? s.max_time : 2 * t_touch + 50 * t_hertz + 20 * (gap + range) / s.speed;
  // Refused before stepping: a run that ends before the spheres meet would read as a capture
  // (restitution 0, not separated), and one of more than 1e9 steps as a hang.
  require(s.max_time == 0 || s.max_time > t_touch, "max_time", s.max_time,
          "ends before the spheres touch (the approach takes " + format_value(t_touch) + " s)");
  require(t_max / s.dt <= max_impact_steps, "dt", s.dt,
          "gives " + format_value(t_max / s.dt) + " steps to the end of the run at t = " + format_value(t_max) +
              " s (at most 1e9; a larger dt, a shorter max_time or a shorter cohesion range)");
  const auto max_steps = static_cast<std::uint64_t>(t_max / s.dt) + 10;

  double prev = overlap(sim.particles());
  double t_first = -1, t_last = -1;
  Vec3 impact_normal(1, 0, 0);   // line of centres at first touch: restitution is measured along it
  bool in_contact = false;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    sim.step();
    const auto& p = sim.particles();
    const double now = overlap(p);
    const double t = sim.time();
    if (!in_contact && now > 0 && t_first < 0) {
      t_first = t - s.dt * now / (now - prev);
      impact_normal = normal_of(p);
      in_contact = true;
    } else if (!in_contact && now > 0) {
      in_contact = true;
    } else if (in_contact && now <= 0) {
      t_last = t - s.dt * now / (now - prev);
      in_contact = false;
    }
    if (now > out.max_overlap) {
      out.max_overlap = now;
      out.time_of_max_overlap = t - t_first;
    }
    // Every step: an adhesive contact (JKR) pulls in tension after the surfaces part.
    sim.for_each_contact([&](std::size_t, long j, const PairForce& f) {
      if ((s.wall && j < 0) || (!s.wall && j >= 0)) {
        if (in_contact && f.touching) out.max_normal_force = std::max(out.max_normal_force, f.normal_force);
        out.max_tensile_force = std::max(out.max_tensile_force, -f.normal_force);
      }
    });
    prev = now;
    // Done once apart by more than the cohesion range (no force acts any more).
    if (t_last >= 0 && !in_contact && -now > range + 1e-6 * r) {
      out.separated = true;
      break;
    }
    out.steps = k + 1;
  }
  const auto& p = sim.particles();
  out.steps = sim.step_count();
  out.contact_duration = (t_first >= 0 && t_last >= 0) ? t_last - t_first : 0.0;
  out.energy_after = detail::kinetic_energy(p);
  const double vn_after = rel_velocity(p).dot(impact_normal);
  out.restitution = out.separated ? -vn_after / vn_before : 0.0;
  out.tangential_restitution = slip_before != 0 ? -slip_z(p, impact_normal) / slip_before : std::nan("");
  out.rebound_omega = p.omega[at(p, 0)].y();
  return out;
}

}  // namespace dempack
