#pragma once
// The paper's stop rule: the bed is settled when the mean particle speed falls below a threshold
// (1e-8 m/s). It applies only after a minimum time (at t = 0 the particles are at rest and the rule
// would hold at once), and a time cap (0.2 s, the paper's final time) ends runs whose mean speed
// never gets that low: formulas.md section 6 shows that the CDT rolling torque keeps particles
// jittering near rest, so the reached mean speed is reported rather than assumed.
//
// Two rules that a settled bed does reach, both off unless set (docs/STOPPING.md):
// - the unbalanced-force ratio (Yade's unbalancedForce, its standard test of static equilibrium):
//   the mean over particles of |net force| (contacts + gravity) over the mean contact force;
// - the kinetic-energy ratio (as LAMMPS' fix halt on ke): the kinetic energy over sum m_i g d_i,
//   the work of lifting every particle by its own diameter, so one threshold fits every size.
#include <cmath>
#include <cstddef>
#include <string_view>

#include <dempack/core/particle_system.hpp>

namespace dempack {

enum class StopReason { none, mean_speed, time_cap, signal, unbalanced_force, kinetic_energy, unbalanced_force_and_kinetic_energy };

inline std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::mean_speed: return "mean_speed";
    case StopReason::time_cap: return "time_cap";
    case StopReason::signal: return "signal";
    case StopReason::unbalanced_force: return "unbalanced_force";
    case StopReason::kinetic_energy: return "kinetic_energy";
    case StopReason::unbalanced_force_and_kinetic_energy: return "unbalanced_force+kinetic_energy";
    default: return "none";
  }
}

/// How far a state is from static equilibrium (NaN when not measured).
struct Equilibrium {
  double unbalanced_force_ratio = NAN;   ///< mean_i |F_i| / mean over contacts |F_c|; inf without contacts
  double kinetic_energy_ratio = NAN;     ///< KE / sum_i m_i g d_i
};

struct StopRule {
  double mean_speed = 1e-8;   ///< m/s
  double min_time = 0.0;      ///< s; the rule is not tested before it
  double max_time = 0.2;      ///< s
  double unbalanced_force = 0;       ///< settled when the unbalanced-force ratio is below this; 0 = off
  double kinetic_energy_ratio = 0;   ///< settled when KE / sum m g d is below this; 0 = off
  /// The equilibrium rules must hold at this many consecutive checks: one instant below the
  /// threshold can be a bed passing through a quiet moment, not a settled one.
  std::uint64_t consecutive = 1;

  bool tests_equilibrium() const { return unbalanced_force > 0 || kinetic_energy_ratio > 0; }

  /// Which equilibrium rule holds for state `e` at `time` (none before min_time). Every rule that
  /// is on must hold: a bed with little net force can still be sliding, one with little kinetic
  /// energy can still be out of balance.
  StopReason equilibrium_holds(double time, const Equilibrium& e) const {
    if (time < min_time || !tests_equilibrium()) return StopReason::none;
    const bool force_ok = !(unbalanced_force > 0) || e.unbalanced_force_ratio < unbalanced_force;
    const bool energy_ok = !(kinetic_energy_ratio > 0) || e.kinetic_energy_ratio < kinetic_energy_ratio;
    if (!force_ok || !energy_ok) return StopReason::none;
    return equilibrium_reason();
  }

  /// What an equilibrium stop is called: the rules that are on (none if neither is).
  StopReason equilibrium_reason() const {
    if (!tests_equilibrium()) return StopReason::none;
    if (unbalanced_force > 0 && kinetic_energy_ratio > 0) return StopReason::unbalanced_force_and_kinetic_energy;
    return unbalanced_force > 0 ? StopReason::unbalanced_force : StopReason::kinetic_energy;
  }

  /// The equilibrium rules at one check: `streak` counts the consecutive checks at which they held
  /// (updated here; a checkpoint keeps it); the run stops when it reaches `consecutive`.
  StopReason check_equilibrium(double time, const Equilibrium& e, std::uint64_t& streak) const {
    const StopReason r = equilibrium_holds(time, e);
    streak = r == StopReason::none ? 0 : streak + 1;
    return streak >= consecutive ? r : StopReason::none;
  }

  StopReason check(double time, double mean_speed_now) const {
    if (time >= min_time && mean_speed_now < mean_speed) return StopReason::mean_speed;
    if (time >= max_time) return StopReason::time_cap;
    return StopReason::none;
  }
};

/// Free-fall time from height h (m) under gravity g (m/s^2): the default minimum time of the rule,
/// so that the top particles have had time to reach the bed.
inline double free_fall_time(double h, double g) { return std::sqrt(2.0 * h / g); }

struct MotionStats {
  double mean_speed = 0;       ///< m/s
  double max_speed = 0;        ///< m/s
  double kinetic_energy = 0;   ///< translation + rotation, J
};

/// Sums in array order; the arrays' order is fixed between rebuilds, so this is deterministic for a
/// given run (it reads no thread-dependent state).
inline MotionStats motion_stats(const ParticleSystem& p) {
  MotionStats s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.velocity[i].squaredNorm();
    const double v = std::sqrt(v2);
    s.mean_speed += v;
    s.max_speed = std::fmax(s.max_speed, v);
    s.kinetic_energy += 0.5 * p.mass[i] * v2 + 0.5 / p.inv_inertia[i] * p.omega[i].squaredNorm();
  }
  if (p.size() > 0) s.mean_speed /= static_cast<double>(p.size());
  return s;
}

/// The equilibrium measures of a simulation's current state under gravity g (m/s^2, magnitude).
/// The particles' forces are those of the last step (contacts + gravity); the mean contact force is
/// over the touching contacts of that step as Sim::for_each_contact reports them (walls included;
/// van der Waals across a gap is in the net forces but is not a contact).
/// Sums in a fixed order: the result does not depend on the thread count.
template <class Sim>
Equilibrium equilibrium(const Sim& sim, double g, const MotionStats& m) {
  const ParticleSystem& p = sim.particles();
  Equilibrium e;
  double net = 0, lift = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    net += p.force[i].norm();
    lift += p.mass[i] * g * 2.0 * p.radius[i];
  }
  double contact_sum = 0;
  std::size_t contacts = 0;
  sim.for_each_contact([&](std::size_t, long, const auto& f) {
    if (!f.touching) return;
    contact_sum += f.force.norm();
    ++contacts;
  });
  const double n = static_cast<double>(p.size());
  e.unbalanced_force_ratio = contacts == 0 || contact_sum == 0
                                 ? INFINITY
                                 : (net / n) / (contact_sum / static_cast<double>(contacts));
  e.kinetic_energy_ratio = lift > 0 ? m.kinetic_energy / lift : NAN;
  return e;
}

}  // namespace dempack
