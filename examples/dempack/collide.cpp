// dempack collide: one impact of two equal spheres, or of a sphere on a wall plane, with the
// chosen contact law. Prints one JSON object with the measured quantities and every input used.
#include <cmath>
#include <iostream>
#include <string>
#include <string_view>
#include <variant>

#include <dempack/contact/dispatch.hpp>
#include <dempack/contact/normal/hooke.hpp>
#include <dempack/io/json.hpp>
#include <dempack/io/scenario.hpp>
#include <dempack/solver/impact.hpp>

#include "cli.hpp"
#include "commands.hpp"

namespace dempack::cli {

namespace {

void collide_help() {
  std::cout << "usage: dempack collide [flags]   (defaults: Table 1 iron, R = 75e-6 m, 0.1 m/s, dt = 1e-9 s)\n"
               "  --model NAME                 normal law (default hertz): " << join_names(normal_model_names, "|") << "\n"
               "  --cohesion NAME              cohesion law (default none): " << join_names(cohesion_names, "|") << "\n"
               "  --radius R                   sphere radius, m\n"
               "  --radius-j R                 the second sphere's radius, m (default: --radius; not with --wall)\n"
               "  --speed V                    relative approach speed, m/s (each sphere moves at V/2;\n"
               "                               against the wall the sphere moves at V)\n"
               "  --angle DEG                  angle of the relative velocity from the normal, degrees\n"
               "  --wall                       one sphere on a fixed plane instead of two spheres\n"
               "  --dt S                       time step, s (refused above 0.3 Rayleigh times unless\n"
               "                               --allow-large-dt)\n"
               "  --max-time S                 simulated time after which spheres still together count as\n"
               "                               captured, s (default: long enough for any rebound)\n"
               "  --restitution E --friction MU --rolling-friction MUR\n"
               "  --young Y --poisson NU --density RHO\n"
               "  --cohesion-energy-density K  sJKR k, J/m^3\n"
               "  --hamaker A --min-separation H   van der Waals A_H (J) and h_min (m)\n"
               "  --surface-energy G           full JKR surface energy gamma, J/m^2 (W = 2 gamma)\n"
               "  --limit-force                clamp elastic + damping normal force at 0 (LIGGGHTS limitForce)\n"
               "  --allow-large-dt             accept a --dt above the stable limit, on purpose\n";
}

/// Refuses an impact that --speed makes too violent for the model or the step: here the impact
/// speed is known (a packing only bounds it), so the Hertz collision can be checked as Hooke's is,
/// and the peak overlap too. At --speed 1e6 the spheres went through each other and the run ended
/// as "diverged".
void refuse_unresolved_impact(const Args& a, const ImpactSetup& s, const Material& m, NormalModelKind law) {
  const double normal_speed = s.speed * std::cos(s.angle);
  const auto mass = [&](double r) { return m.density * 4.0 / 3.0 * pi * r * r * r; };
  const double mi = mass(s.radius), mj = s.wall ? 0.0 : mass(s.radius_j);
  const double mass_eff = s.wall ? mi : mi * mj / (mi + mj);
  const double radius_eff = s.wall ? s.radius : s.radius * s.radius_j / (s.radius + s.radius_j);
  const PairProperties pp = PairProperties::make(m, m);
  const double young_eff = pp.young_eff;
  const std::string speed = a.text("--speed", format_value(s.speed));
  // The deepest overlap the laws are meant for (Hertz's theory holds for overlaps small against R).
  constexpr double max_overlap_fraction = 0.1;
  // Hooke, undamped: v sqrt(m* / k_n), with the law's own k_n.
  const auto hooke_overlap = [&] {
    return normal_speed * std::sqrt(mass_eff / Hooke::stiffness(Hooke::make(pp, s.options), radius_eff, mass_eff));
  };
  const double overlap = law == NormalModelKind::hertz ? hertz_peak_overlap(mass_eff, radius_eff, young_eff, normal_speed)
                                                       : hooke_overlap();
  if (overlap > max_overlap_fraction * radius_eff)
    throw InputError("--speed", speed,
                     "drives the spheres " + format_value(overlap / radius_eff) + " R* into each other (elastic peak " +
                         "overlap " + format_value(overlap) + " m, R* = " + format_value(radius_eff) +
                         " m); the contact laws hold to " + format_value(max_overlap_fraction) +
                         " R*. Use a lower speed, or allow it with --allow-large-dt");
  if (law != NormalModelKind::hertz) return;   // Hooke's collision time is checked with the Rayleigh time
  const double t_c = hertz_collision_time(mass_eff, radius_eff, young_eff, normal_speed);
  if (s.dt * min_steps_per_hooke_collision > t_c)
    throw InputError("--dt", a.text("--dt", format_value(s.dt)),
                     "gives " + format_value(t_c / s.dt) + " steps per Hertz collision (t_c = " + format_value(t_c) +
                         " s at --speed " + speed + "); at least " + format_value(min_steps_per_hooke_collision) +
                         " are needed. Use a smaller dt, or allow it with --allow-large-dt");
}

}  // namespace

int run_collide(const std::vector<std::string>& argv) {
  const Args a(argv,
               {"--model", "--cohesion", "--radius", "--radius-j", "--speed", "--angle", "--dt", "--max-time", "--restitution", "--friction",
                "--rolling-friction", "--young", "--poisson", "--density", "--cohesion-energy-density",
                "--hamaker", "--min-separation", "--surface-energy"},
               {"--wall", "--limit-force", "--allow-large-dt", "--help"});
  if (a.has("--help")) {
    collide_help();
    return 0;
  }
  if (!a.positional().empty()) throw InputError("argument", a.positional().front(), "unexpected positional argument");

  ImpactSetup s;
  Material& m = s.material;
  m.restitution = a.number("--restitution", m.restitution);
  m.friction = a.number("--friction", m.friction);
  m.rolling_friction = a.number("--rolling-friction", m.rolling_friction);
  m.young_modulus = a.number("--young", m.young_modulus);
  m.poisson_ratio = a.number("--poisson", m.poisson_ratio);
  m.density = a.number("--density", m.density);
  m.cohesion_energy_density = a.number("--cohesion-energy-density", m.cohesion_energy_density);
  m.hamaker_constant = a.number("--hamaker", m.hamaker_constant);
  m.min_separation = a.number("--min-separation", m.min_separation);
  m.surface_energy = a.number("--surface-energy", m.surface_energy);
  s.radius = a.number("--radius", s.radius);
  s.radius_j = a.number("--radius-j", s.radius);
  s.speed = a.number("--speed", s.speed);
  const double angle_deg = a.number("--angle", 0.0);
  s.angle = angle_deg * pi / 180.0;
  s.dt = a.number("--dt", s.dt);
  s.max_time = a.number("--max-time", s.max_time);
  s.wall = a.has("--wall");
  s.options.limit_force = a.has("--limit-force");
  const std::string model = a.text("--model", "hertz");
  const std::string cohesion = a.text("--cohesion", "none");

  // Checks name the flag and the value exactly as the user typed them ("-2e11", not "-2e+11").
  const auto require = [&](bool ok, const std::string& flag, double value, std::string_view why) {
    if (!ok) throw InputError(flag, a.has(flag) ? a.text(flag, "") : format_value(value), why);
  };
  require(s.radius > 0, "--radius", s.radius, "must be > 0");
  require(s.radius_j > 0, "--radius-j", s.radius_j, "must be > 0");
  require(!(s.wall && a.has("--radius-j")), "--radius-j", s.radius_j, "is for two spheres, not with --wall");
  if (s.wall) s.radius_j = 0;
  require(s.speed > 0, "--speed", s.speed, "must be > 0");
  require(angle_deg >= 0 && angle_deg < 90, "--angle", angle_deg, "must be in [0, 90) degrees");
  require(s.dt > 0, "--dt", s.dt, "must be > 0");
  require(s.max_time >= 0 && std::isfinite(s.max_time), "--max-time", s.max_time, "must be >= 0 (0 = automatic)");
  require(m.restitution > 0 && m.restitution <= 1, "--restitution", m.restitution, "must be in (0, 1]");
  require(m.friction >= 0, "--friction", m.friction, "must be >= 0");
  require(m.rolling_friction >= 0, "--rolling-friction", m.rolling_friction, "must be >= 0");
  require(m.young_modulus > 0, "--young", m.young_modulus, "must be > 0");
  require(m.poisson_ratio >= 0 && m.poisson_ratio <= 0.5, "--poisson", m.poisson_ratio, "must be in [0, 0.5]");
  require(m.density > 0, "--density", m.density, "must be > 0");
  require(m.cohesion_energy_density >= 0, "--cohesion-energy-density", m.cohesion_energy_density, "must be >= 0");
  require(m.hamaker_constant >= 0, "--hamaker", m.hamaker_constant, "must be >= 0");
  require(m.min_separation > 0, "--min-separation", m.min_separation, "must be > 0");
  require(m.surface_energy > 0 && std::isfinite(m.surface_energy), "--surface-energy", m.surface_energy, "must be > 0");
  const AnyModel chosen = select_model(model, cohesion, "--model", "--cohesion");
  // A material flag of a law the run does not use would be echoed in `inputs` as if it acted.
  const bool sjkr = cohesion.find("sjkr") != std::string::npos, vdw = cohesion.find("vdw") != std::string::npos;
  const struct {
    const char* flag;
    bool used;
    const char* law;
  } cohesion_flags[] = {{"--cohesion-energy-density", sjkr, "sjkr"},
                        {"--hamaker", vdw, "vdw"},
                        {"--min-separation", vdw, "vdw"},
                        {"--surface-energy", cohesion == "jkr", "jkr"}};
  if (cohesion == "jkr" && s.options.limit_force)
    throw InputError("--limit-force", "(given)", "has no effect with --cohesion jkr (its normal force, tension included, is JKR's own)");
  for (const auto& c : cohesion_flags)
    if (a.has(c.flag) && !c.used)
      throw InputError(c.flag, a.text(c.flag, ""),
                       "not used by --cohesion " + cohesion + " (only by a cohesion with " + c.law + ")");
  // The stability check of `dempack pack` for this sphere and material (a dt far above it gives
  // numbers, not physics: restitution 1e22 at dt = 1e-3).
  try {
    check_time_step(time_step_report(s.dt, s.wall ? s.radius : std::min(s.radius, s.radius_j), m, 0.0, 0.0, normal_model_kind(model)), a.has("--allow-large-dt"));
  } catch (const InputError& e) {
    throw InputError("--dt", a.text("--dt", format_value(s.dt)), e.why());
  }
  if (!a.has("--allow-large-dt")) refuse_unresolved_impact(a, s, m, normal_model_kind(model));

  std::string model_name;
  double pull_off = 0;
  const auto impact = [&]() {
    try {
      return std::visit(
          [&](auto tag) {
            using M = typename decltype(tag)::type;
            model_name = M::name();
            pull_off = M::pull_off_force(M::make(m, m, s.options), s.radius, s.wall ? 0.0 : s.radius_j);
            return run_impact<M>(s);
          },
          chosen);
    } catch (const InputError& e) {
      // run_impact's refusals (before its first step) under the flags that set the field.
      if (e.field() == "max_time") throw InputError("--max-time", a.text("--max-time", e.value()), e.why());
      if (e.field() == "dt") throw InputError("--dt", a.text("--dt", e.value()), e.why());
      throw;
    }
  };
  const ImpactResult r = impact();

  json::Value out{json::Object{}};
  out.set("restitution", r.restitution);
  out.set("contact_duration", r.contact_duration);
  out.set("max_overlap", r.max_overlap);
  out.set("max_normal_force", r.max_normal_force);
  out.set("max_tensile_force", r.max_tensile_force);
  out.set("pull_off_force", pull_off);
  out.set("tangential_restitution", r.tangential_restitution);
  out.set("rebound_omega", r.rebound_omega);
  out.set("energy_before", r.energy_before);
  out.set("energy_after", r.energy_after);
  out.set("separated", r.separated);
  out.set("steps", r.steps);
  json::Value in{json::Object{}};
  in.set("model", model);
  in.set("cohesion", cohesion);
  in.set("contact_model", model_name);
  in.set("wall", s.wall);
  in.set("radius", s.radius);
  if (!s.wall) in.set("radius_j", s.radius_j);
  in.set("speed", s.speed);
  in.set("angle_degrees", angle_deg);
  in.set("dt", s.dt);
  in.set("max_time", s.max_time);
  in.set("restitution", m.restitution);
  in.set("friction", m.friction);
  in.set("rolling_friction", m.rolling_friction);
  in.set("young", m.young_modulus);
  in.set("poisson", m.poisson_ratio);
  in.set("density", m.density);
  in.set("cohesion_energy_density", m.cohesion_energy_density);
  in.set("hamaker", m.hamaker_constant);
  in.set("min_separation", m.min_separation);
  in.set("surface_energy", m.surface_energy);
  in.set("limit_force", s.options.limit_force);
  in.set("gravity", 0.0);
  out.set("inputs", std::move(in));
  out.write(std::cout);
  std::cout << "\n";
  return 0;
}

}  // namespace dempack::cli
