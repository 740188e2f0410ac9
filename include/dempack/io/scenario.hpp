#pragma once
// A packing scenario: every parameter of a run, with the paper's values as defaults
// (Tayeb et al. 2015: 4500 iron spheres, R = 75 um, 6 mm x 6 mm box, initial porosity 0.75,
// dt = 1e-8 s, settled when the mean speed is below 1e-8 m/s, at most 0.2 s; the modified
// Gran-Hertz-History model with sJKR + vdW cohesion). Scenario::paper() adds the settled-bed rule
// of docs/STOPPING.md to these (Scenario{} has the paper's rules only).
//
// The TOML form (parse_toml, to_toml, apply_override) has one section per member struct below and
// the same snake_case key names; `name` is a top-level key. Unknown keys are rejected, naming them.
#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include <dempack/analysis/options.hpp>
#include <dempack/contact/dispatch.hpp>
#include <dempack/contact/options.hpp>
#include <dempack/core/error.hpp>
#include <dempack/core/material.hpp>
#include <dempack/core/vec3.hpp>
#include <dempack/setup/insertion.hpp>
#include <dempack/setup/size_distribution.hpp>
#include <dempack/setup/time_step.hpp>
#include <dempack/io/input_file.hpp>

namespace dempack {

/// [particles]: how many, which sizes (the SizeDistribution fields), and the seed of the radii
/// and of the insertion.
struct ParticleSettings : SizeDistribution {
  std::uint64_t count = 4500;
  std::uint64_t seed = 1;    ///< 0 .. 2^63 - 1 (a TOML integer)
};

/// [model]: the contact model by name (a row of ModelTable, contact/models.hpp) and its switches (ContactOptions).
struct ModelSettings {
  std::string normal = "hertz";        ///< a normal name of ModelTable (normal_model_names)
  std::string cohesion = "sjkr+vdw";   ///< a cohesion name of ModelTable (cohesion_names)
  bool limit_force = false;
  bool tangential_damping = true;
  bool keep_history_until_rebuild = false;
  bool sjkr2_area = false;
  double vdw_cutoff_factor = 100.0;    ///< h_max / h_min

  ContactOptions contact_options() const {
    ContactOptions o;
    o.limit_force = limit_force;
    o.tangential_damping = tangential_damping;
    o.keep_history_until_rebuild = keep_history_until_rebuild;
    o.sjkr2_area = sjkr2_area;
    o.vdw_cutoff_factor = vdw_cutoff_factor;
    return o;
  }
};

/// [run]: integration and the stop rule.
struct RunSettings {
  double dt = 1e-8;                ///< s
  double gravity = 9.81;           ///< m/s^2, magnitude, acting along -z
  double stop_mean_speed = 1e-8;   ///< m/s: settled when the mean particle speed is below this
  double min_time = 0.0;           ///< s, before which the stop rule is not tested; 0 = the free-fall
                                   ///< time sqrt(2 H / g) from the box top
  double max_time = 0.2;           ///< s, the cap (the paper's final time)
  double stop_unbalanced_force = 0;       ///< settled when mean |net force| / mean |contact force| is
                                          ///< below this (Yade's unbalanced force); 0 = off
  double stop_kinetic_energy_ratio = 0;   ///< settled when KE / sum m g d is below this; 0 = off
  std::uint64_t stop_check_every_steps = 100000;  ///< the two rules above are tested at these step multiples
  std::uint64_t stop_consecutive_checks = 1;      ///< ... and must hold at this many checks in a row
  bool allow_large_dt = false;     ///< accept dt > 0.3 Rayleigh times
  double skin_fraction = 0.2;      ///< neighbour skin = skin_fraction * the smallest radius (as
                                   ///< SimulationConfig's automatic skin, default_skin_fraction)
  std::uint64_t threads = 0;       ///< OpenMP threads; 0 = the OpenMP default

  Vec3 gravity_vector() const { return Vec3(0, 0, -gravity); }
};

/// [output]: where and how often.
struct OutputSettings {
  std::string out_dir;                             ///< "" = runs/<name>
  std::uint64_t progress_every_steps = 100000;
  double progress_seconds = 10.0;                  ///< a progress line at least this often (wall s)
  std::uint64_t snapshot_every_steps = 1000000;    ///< VTK snapshots; 0 = the final state only
  std::uint64_t checkpoint_every_steps = 1000000;  ///< 0 = no step-based checkpoints
  double checkpoint_seconds = 600.0;               ///< wall s between checkpoints; 0 = none by time
  std::uint64_t structure_every_steps = 1000000;   ///< a structure.csv row (porosity, Z, RDF peak,
                                                   ///< equilibrium ratios); 0 = off
};

/// [analysis]: the packing analysis of the final state (issue 5).
struct AnalysisSettings {
  double contact_factor = 1.01;               ///< contact when distance < f (r_i + r_j) (the paper)
  double porosity_margin_diameters = 2.0;     ///< bulk-porosity box margin, mean diameters
  double rdf_max_diameters = 5.0;             ///< RDF range, mean diameters
  double rdf_bin_diameters = 0.02;            ///< RDF bin width, mean diameters
  std::uint64_t force_bins = 50;              ///< histogram bins of the force distributions
};

struct Scenario {
  std::string name = "paper";   ///< also the default output folder runs/<name>; [A-Za-z0-9._-]
  ParticleSettings particles;
  BoxSpec box;
  Material material = Material::table1_iron();
  Material wall_material = Material::table1_iron();
  ModelSettings model;
  RunSettings run;
  OutputSettings output;
  AnalysisSettings analysis;

  /// The paper's full case: 4500 monosized 75 um particles in the 6 mm x 6 mm box, stopped when
  /// the bed has settled by the rule docs/STOPPING.md validates on this case as well as on the
  /// default one (at about t = 0.035-0.04 s, where porosity, coordination number and RDF peak equal
  /// those at 0.2 s within the seed-to-seed spread), by the paper's mean speed below 1e-8 m/s,
  /// or at the paper's 0.2 s. Scenario{} keeps the paper's two rules alone (speed and cap), which
  /// a settled bed does not reach before the cap.
  static Scenario paper() {
    Scenario s;
    apply_settled_rule(s);
    return s;
  }

  /// `dempack pack` without arguments: 1000 particles, the box side scaled by sqrt(1000 / 4500) so
  /// that the number per base area, hence the bed depth in diameters (same initial porosity),
  /// matches the paper's. It stops when the bed has settled by the rule docs/STOPPING.md validates
  /// on this scenario (kinetic energy below 1e-4 of sum m g d and unbalanced-force ratio below
  /// 1e-3, at 3 checks 1 ms apart: about t = 0.03-0.045 s, where porosity, coordination number
  /// and RDF peak equal those at 0.2 s within the seed-to-seed spread), or at the paper's 0.2 s.
  static Scenario reduced_default() {
    Scenario s;
    s.name = "default";
    s.particles.count = 1000;
    apply_settled_rule(s);
    const double scale = std::sqrt(1000.0 / 4500.0);
    s.box.x *= scale;
    s.box.y *= scale;
    return s;
  }

  /// The stop rule validated in docs/STOPPING.md: KE / sum m g d < 1e-4 and unbalanced-force ratio
  /// < 1e-3 at 3 consecutive checks 1e5 steps apart, the paper's 0.2 s as the cap.
  static void apply_settled_rule(Scenario& s) {
    s.run.stop_kinetic_energy_ratio = 1e-4;
    s.run.stop_unbalanced_force = 1e-3;
    s.run.stop_check_every_steps = 100000;
    s.run.stop_consecutive_checks = 3;
    s.run.max_time = 0.2;
  }

  /// Parses a scenario file's text. Keys not given keep their value in `base`; an unknown key or
  /// section, a value of the wrong type, or malformed TOML (reported with line and column) throws
  /// InputError. Does not call validate(): do that after the --set overrides.
  static Scenario parse_toml(std::string_view text, std::string_view source = "scenario",
                             const Scenario& base = paper());
  /// parse_toml on the contents of a file (InputError "scenario" when it cannot be read).
  static Scenario parse_toml_file(const std::filesystem::path& path, const Scenario& base = paper());
  /// Applies one `--set section.key=value` (`name=value` for the top-level name). The value is
  /// read as the key's type: a number, a non-negative integer, true / false, or a string (quotes
  /// optional).
  void apply_override(std::string_view assignment);
  /// The key an override `section.key=value` sets, as apply_override reads it: blanks around it
  /// removed, so that "model.cohesion = jkr" names "model.cohesion" wherever keys are compared.
  static std::string_view override_key(std::string_view assignment);
  /// The full effective scenario as TOML, every key, with units in comments. parse_toml of this
  /// text gives back exactly this scenario (doubles are printed in their shortest exact form).
  std::string to_toml() const;

  /// Neighbour skin, m, for a bed whose smallest radius is `smallest_radius` (m):
  /// run.skin_fraction * smallest_radius (SimulationConfig::skin).
  double skin(double smallest_radius) const { return run.skin_fraction * smallest_radius; }

  /// The stop rule's minimum time, s: run.min_time, or when that is 0 the free-fall time
  /// sqrt(2 H / g) from the top of a box of height H (0 without gravity).
  double stop_min_time(double box_height) const {
    if (run.min_time > 0 || !(run.gravity > 0)) return run.min_time;
    return std::sqrt(2.0 * box_height / run.gravity);
  }

  /// The output folder: output.out_dir, or runs/<name> when that is empty.
  std::string effective_out_dir() const { return output.out_dir.empty() ? "runs/" + name : output.out_dir; }

  /// The options of the final analysis and of the structure rows (the library's defaults for what
  /// the scenario does not set).
  analysis::AnalysisOptions analysis_options() const {
    analysis::AnalysisOptions o;
    o.contact_factor = analysis.contact_factor;
    o.margin_diameters = analysis.porosity_margin_diameters;
    o.rdf_max_diameters = analysis.rdf_max_diameters;
    o.rdf_bin_diameters = analysis.rdf_bin_diameters;
    o.force_bins = static_cast<std::size_t>(analysis.force_bins);
    return o;
  }

  /// Throws InputError(field, value, why) for the first bad value. Geometry that depends on the
  /// drawn radii (the box height) is checked again by insert_particles, the time step by
  /// check_time_step.
  void validate() const {
    validate_name();
    require(particles.count >= 1 && particles.count <= 100'000'000, "particles.count",
            static_cast<double>(particles.count), "must be in [1, 1e8]");
    if (particles.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw InputError("particles.seed", std::to_string(particles.seed), "must be < 2^63 (a TOML integer)");
    particles.validate("particles");
    box.validate("box");
    box.require_fits(particles.max_radius(), "box");
    material.validate("material");
    wall_material.validate("wall_material");
    validate_model();
    validate_run();
    validate_output();
    validate_analysis();
  }

 private:
  void validate_name() const {
    bool ok = !name.empty() && name != "." && name != "..";
    for (char c : name)
      ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                  c == '_' || c == '-');
    if (!ok) throw InputError("name", name, "must be non-empty and use only A-Z a-z 0-9 . _ - (it names a folder)");
  }

  void validate_model() const {
    // The names and their combinations come from the model table (contact/models.hpp).
    check_model_names(model.normal, model.cohesion, "model.normal", "model.cohesion");
    // LIGGGHTS 3.8's rule keeps, at a rebuild, the state of the pairs that overlap; a JKR bond holds
    // beyond contact (to -delta_c, jkr.hpp), so under that rule a rebuild would break the bonds in
    // tension at whatever step it fell. LIGGGHTS 3.8 has no JKR to be matched.
    if (model.cohesion == "jkr" && model.keep_history_until_rebuild)
      throw InputError("model.keep_history_until_rebuild", "true",
                       "cannot be combined with model.cohesion = jkr: the LIGGGHTS 3.8 rule would break JKR bonds in "
                       "tension at every neighbour rebuild");
    // Full JKR's normal force is its own law, tension included: LIGGGHTS' clamp has nothing to act on.
    if (model.cohesion == "jkr" && model.limit_force)
      throw InputError("model.limit_force", "true",
                       "has no effect with model.cohesion = jkr (its normal force, tension included, is JKR's own)");
    require(model.vdw_cutoff_factor > 1 && std::isfinite(model.vdw_cutoff_factor), "model.vdw_cutoff_factor",
            model.vdw_cutoff_factor, "must be > 1 (h_max = factor h_min)");
  }

  void validate_run() const {
    require(run.dt > 0 && std::isfinite(run.dt), "run.dt", run.dt, "must be > 0");
    require(run.gravity >= 0 && std::isfinite(run.gravity), "run.gravity", run.gravity, "must be >= 0");
    require(run.stop_mean_speed > 0 && std::isfinite(run.stop_mean_speed), "run.stop_mean_speed",
            run.stop_mean_speed, "must be > 0");
    require(run.max_time > 0 && std::isfinite(run.max_time), "run.max_time", run.max_time, "must be > 0");
    require(run.max_time >= run.dt, "run.max_time", run.max_time, "must be >= run.dt");
    // Steps are counted in 64 bits; 1e15 steps is decades of any machine's time.
    require(run.max_time / run.dt <= 1e15, "run.max_time", run.max_time, "must be at most 1e15 time steps (run.dt)");
    require(run.min_time >= 0 && run.min_time <= run.max_time, "run.min_time", run.min_time,
            "must be in [0, run.max_time]");
    require(run.skin_fraction > 0 && run.skin_fraction <= 10, "run.skin_fraction", run.skin_fraction,
            "must be in (0, 10]");
    require(run.threads <= 4096, "run.threads", static_cast<double>(run.threads), "must be <= 4096 (0 = default)");
    require(run.stop_unbalanced_force >= 0 && std::isfinite(run.stop_unbalanced_force), "run.stop_unbalanced_force",
            run.stop_unbalanced_force, "must be >= 0 (0 = off)");
    require(run.stop_kinetic_energy_ratio >= 0 && std::isfinite(run.stop_kinetic_energy_ratio),
            "run.stop_kinetic_energy_ratio", run.stop_kinetic_energy_ratio, "must be >= 0 (0 = off)");
    require(run.stop_check_every_steps >= 1, "run.stop_check_every_steps",
            static_cast<double>(run.stop_check_every_steps), "must be >= 1");
    require(run.stop_consecutive_checks >= 1, "run.stop_consecutive_checks",
            static_cast<double>(run.stop_consecutive_checks), "must be >= 1");
    require(!(run.stop_kinetic_energy_ratio > 0) || run.gravity > 0, "run.stop_kinetic_energy_ratio",
            run.stop_kinetic_energy_ratio, "needs gravity (the ratio is KE / sum m g d)");
  }

  void validate_output() const {
    require(output.progress_every_steps >= 1, "output.progress_every_steps",
            static_cast<double>(output.progress_every_steps), "must be >= 1");
    require(output.progress_seconds > 0 && std::isfinite(output.progress_seconds), "output.progress_seconds",
            output.progress_seconds, "must be > 0");
    require(output.checkpoint_seconds >= 0 && std::isfinite(output.checkpoint_seconds), "output.checkpoint_seconds",
            output.checkpoint_seconds, "must be >= 0 (0 = off)");
  }

  // The analysis's own limits, checked here so that a run is refused before it starts, not when
  // its first structure row or its final analysis is due.
  void validate_analysis() const {
    analysis::AnalysisOptionNames keys;
    keys.margin_diameters = "analysis.porosity_margin_diameters";
    analysis_options().validate(keys);
  }
};

namespace detail {

/// Calls f(section, key, field&, note) for every scenario parameter, in the order to_toml prints
/// them. The one table that parse_toml, apply_override and to_toml share, so they cannot disagree.
template <class MaterialRef, class F>
void visit_material_fields(std::string_view sec, MaterialRef& m, F&& f) {
  f(sec, "density", m.density, "kg/m^3");
  f(sec, "young_modulus", m.young_modulus, "Pa");
  f(sec, "poisson_ratio", m.poisson_ratio, "");
  f(sec, "restitution", m.restitution, "normal coefficient of restitution");
  f(sec, "friction", m.friction, "sliding friction coefficient");
  f(sec, "rolling_friction", m.rolling_friction, "CDT rolling friction coefficient");
  f(sec, "hamaker_constant", m.hamaker_constant, "J");
  f(sec, "min_separation", m.min_separation, "m, h_min of the vdW law");
  f(sec, "cohesion_energy_density", m.cohesion_energy_density, "J/m^3, k of sJKR (as LIGGGHTS takes it)");
  f(sec, "surface_energy", m.surface_energy, "J/m^2, gamma of full JKR (W = 2 gamma)");
  f(sec, "characteristic_velocity", m.characteristic_velocity, "m/s, V of the Hooke stiffness");
}

template <class S, class F>
void visit_scenario_fields(S& s, F&& f) {
  f("", "name", s.name, "output folder runs/<name> unless output.out_dir is set");
  auto& p = s.particles;
  f("particles", "count", p.count, "");
  f("particles", "distribution", p.distribution, "monosized | uniform | gaussian");
  f("particles", "mean_radius", p.mean_radius, "m");
  f("particles", "uniform_width", p.uniform_width, "m, uniform radii in [R - w/2, R + w/2]");
  f("particles", "uniform_random", p.uniform_random, "false: evenly spaced radii; true: random uniform");
  f("particles", "gaussian_sigma", p.gaussian_sigma, "m");
  f("particles", "gaussian_truncation_sigmas", p.gaussian_truncation_sigmas, "redraw beyond this many sigma");
  f("particles", "weighting", p.weighting, "number | mass: what the stated law distributes");
  f("particles", "seed", p.seed, "radii and insertion");
  auto& b = s.box;
  f("box", "x", b.x, "m");
  f("box", "y", b.y, "m");
  f("box", "initial_porosity", b.initial_porosity, "sets the height H = V_solid / ((1 - porosity) x y)");
  f("box", "min_gap_fraction", b.min_gap_fraction, "initial gap / smaller diameter");
  f("box", "max_attempts", b.max_attempts, "random placement tries per particle");
  visit_material_fields("material", s.material, f);
  visit_material_fields("wall_material", s.wall_material, f);
  auto& m = s.model;
  f("model", "normal", m.normal, dempack::join_names(normal_model_names, " | "));
  f("model", "cohesion", m.cohesion, dempack::join_names(cohesion_names, " | "));
  f("model", "limit_force", m.limit_force, "LIGGGHTS limitForce");
  f("model", "tangential_damping", m.tangential_damping, "");
  f("model", "keep_history_until_rebuild", m.keep_history_until_rebuild, "LIGGGHTS 3.8 behaviour");
  f("model", "sjkr2_area", m.sjkr2_area, "sJKR contact area 4 pi R* delta (LIGGGHTS sjkr2)");
  f("model", "vdw_cutoff_factor", m.vdw_cutoff_factor, "vdW cut-off h_max / h_min");
  auto& r = s.run;
  f("run", "dt", r.dt, "s");
  f("run", "gravity", r.gravity, "m/s^2, along -z");
  f("run", "stop_mean_speed", r.stop_mean_speed, "m/s, settled below this mean speed");
  f("run", "min_time", r.min_time, "s, stop rule not tested before; 0 = free-fall time from the box top");
  f("run", "max_time", r.max_time, "s, cap");
  f("run", "stop_unbalanced_force", r.stop_unbalanced_force, "settled below this mean |net F| / mean |contact F|; 0 = off");
  f("run", "stop_kinetic_energy_ratio", r.stop_kinetic_energy_ratio, "settled below this KE / sum m g d; 0 = off");
  f("run", "stop_check_every_steps", r.stop_check_every_steps, "the two rules above are tested every this many steps");
  f("run", "stop_consecutive_checks", r.stop_consecutive_checks, "and must hold at this many checks in a row");
  f("run", "allow_large_dt", r.allow_large_dt, "accept dt > 0.3 Rayleigh times");
  f("run", "skin_fraction", r.skin_fraction, "neighbour skin / smallest radius");
  f("run", "threads", r.threads, "0 = OpenMP default");
  auto& o = s.output;
  f("output", "out_dir", o.out_dir, "\"\" = runs/<name>");
  f("output", "progress_every_steps", o.progress_every_steps, "");
  f("output", "progress_seconds", o.progress_seconds, "s of wall time");
  f("output", "snapshot_every_steps", o.snapshot_every_steps, "0 = final state only");
  f("output", "checkpoint_every_steps", o.checkpoint_every_steps, "0 = off");
  f("output", "checkpoint_seconds", o.checkpoint_seconds, "s of wall time, 0 = off");
  f("output", "structure_every_steps", o.structure_every_steps, "structure.csv rows; 0 = off");
  auto& a = s.analysis;
  f("analysis", "contact_factor", a.contact_factor, "contact when distance < factor (r_i + r_j)");
  f("analysis", "porosity_margin_diameters", a.porosity_margin_diameters, "mean diameters");
  f("analysis", "rdf_max_diameters", a.rdf_max_diameters, "mean diameters");
  f("analysis", "rdf_bin_diameters", a.rdf_bin_diameters, "mean diameters");
  f("analysis", "force_bins", a.force_bins, "");
}

inline std::string scenario_key_name(std::string_view section, std::string_view key) {
  return section.empty() ? std::string(key) : std::string(section) + "." + std::string(key);
}

/// Shortest decimal text that reads back as exactly v, always with a '.' or an exponent (TOML
/// needs one to see a float).
inline std::string toml_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

inline std::string toml_string(std::string_view v) {
  std::string s = "\"";
  for (char c : v) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"') s += "\\\"";
    else if (c == '\\') s += "\\\\";
    else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", u);
      s += esc;
    } else s += c;
  }
  return s + "\"";
}

template <class T>
std::string toml_value(const T& v) {
  if constexpr (std::is_same_v<T, std::string>) return toml_string(v);
  else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, double>) return toml_double(v);
  else if constexpr (std::is_same_v<T, std::uint64_t>) return std::to_string(v);
  else return toml_string(to_string(v));   // enums
}

inline std::string toml_where(const toml::node& n) {
  const auto& b = n.source().begin;
  return "line " + std::to_string(b.line) + ", column " + std::to_string(b.column);
}

inline std::string toml_node_text(const toml::node& n) {
  if (n.is_table()) return "(table)";
  if (n.is_array()) return "(array)";
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

/// Reads a TOML value into a field of type T; InputError naming the field otherwise.
template <class T>
void scenario_read_node(const toml::node& n, const std::string& field, T& out) {
  const auto bad = [&](std::string_view why) { throw InputError(field, toml_node_text(n), std::string(why) + " (" + toml_where(n) + ")"); };
  if constexpr (std::is_same_v<T, std::string>) {
    if (!n.is_string()) bad("must be a string");
    out = *n.value<std::string>();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!n.is_boolean()) bad("must be true or false");
    out = *n.value<bool>();
  } else if constexpr (std::is_same_v<T, double>) {
    if (n.is_floating_point()) out = *n.value_exact<double>();
    else if (n.is_integer()) out = static_cast<double>(*n.value_exact<std::int64_t>());
    else bad("must be a number");
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    if (!n.is_integer()) bad("must be an integer");
    const std::int64_t v = *n.value_exact<std::int64_t>();
    if (v < 0) bad("must be >= 0");
    out = static_cast<std::uint64_t>(v);
  } else if constexpr (std::is_same_v<T, SizeDistributionKind>) {
    if (!n.is_string()) bad("must be a string");
    out = parse_size_distribution(*n.value<std::string>(), field);
  } else {
    static_assert(std::is_same_v<T, SizeWeighting>);
    if (!n.is_string()) bad("must be a string");
    out = parse_size_weighting(*n.value<std::string>(), field);
  }
}

/// Reads the text of a --set value into a field of type T.
template <class T>
void scenario_read_text(std::string_view text, const std::string& field, T& out) {
  const std::string raw(text);
  // Quotes are optional around strings and names (the shell usually strips them anyway).
  const bool quoted = raw.size() >= 2 && ((raw.front() == '"' && raw.back() == '"') ||
                                          (raw.front() == '\'' && raw.back() == '\''));
  const std::string s = quoted ? raw.substr(1, raw.size() - 2) : raw;
  if constexpr (std::is_same_v<T, std::string>) {
    out = s;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (s == "true") out = true;
    else if (s == "false") out = false;
    else throw InputError(field, s, "must be true or false");
  } else if constexpr (std::is_same_v<T, double>) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) throw InputError(field, s, "must be a finite number");
    // Finite with ERANGE: below the smallest normal double (an overflow is infinite, refused above).
    if (errno == ERANGE) throw InputError(field, s, "is too small for a double (nonzero, below 2.2e-308 in magnitude)");
    out = v;
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    std::uint64_t v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc{} || res.ptr != s.data() + s.size())
      throw InputError(field, s, "must be a non-negative integer");
    // TOML integers are signed 64-bit: a larger value would be written into the run's
    // scenario.toml and checkpoint, and neither could be read back (no resume).
    if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw InputError(field, s, "must be at most 9223372036854775807 (2^63 - 1)");
    out = v;
  } else if constexpr (std::is_same_v<T, SizeDistributionKind>) {
    out = parse_size_distribution(s, field);
  } else {
    static_assert(std::is_same_v<T, SizeWeighting>);
    out = parse_size_weighting(s, field);
  }
}

inline std::vector<std::string> scenario_keys(std::string_view section) {
  std::vector<std::string> keys;
  Scenario s;
  visit_scenario_fields(s, [&](std::string_view sec, std::string_view key, auto&, std::string_view) {
    if (sec == section) keys.emplace_back(key);
  });
  return keys;
}

inline std::string join_keys(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s.append(s.empty() ? "" : ", ").append(n);
  return s;
}

inline std::vector<std::string> scenario_sections() {
  std::vector<std::string> sections;
  Scenario s;
  visit_scenario_fields(s, [&](std::string_view sec, std::string_view, auto&, std::string_view) {
    if (!sec.empty() && (sections.empty() || sections.back() != sec)) sections.emplace_back(sec);
  });
  return sections;
}

}  // namespace detail

namespace detail {

/// Parses TOML text; malformed text throws InputError naming the source, line and column.
inline toml::table parse_toml_table(std::string_view text, std::string_view source) {
#if TOML_EXCEPTIONS
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(std::string(source), "line " + std::to_string(b.line) + ", column " + std::to_string(b.column),
                     "malformed TOML: " + std::string(e.description()));
  }
#else
  toml::parse_result parsed = toml::parse(text, source);
  if (!parsed) {
    const auto& b = parsed.error().source().begin;
    throw InputError(std::string(source), "line " + std::to_string(b.line) + ", column " + std::to_string(b.column),
                     "malformed TOML: " + std::string(parsed.error().description()));
  }
  return std::move(parsed).table();
#endif
}

}  // namespace detail

inline Scenario Scenario::parse_toml(std::string_view text, std::string_view source, const Scenario& base) {
  const toml::table table = detail::parse_toml_table(text, source);

  Scenario s = base;
  const auto sections = detail::scenario_sections();
  const auto is_section = [&](std::string_view k) {
    for (const auto& sec : sections)
      if (sec == k) return true;
    return false;
  };
  // Unknown keys first, so that a typo is named even when another value is also wrong.
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (is_section(k)) {
      if (!node.is_table())
        throw InputError(k, detail::toml_node_text(node), "must be a [" + k + "] section (" + detail::toml_where(node) + ")");
      const auto valid = detail::scenario_keys(k);
      for (const auto& [sub, subnode] : *node.as_table()) {
        bool found = false;
        for (const auto& v : valid) found = found || v == sub.str();
        if (!found)
          throw InputError(k + "." + std::string(sub.str()), detail::toml_node_text(subnode),
                           "unknown key (" + detail::toml_where(subnode) + "); valid keys in [" + k + "]: " +
                               detail::join_keys(valid));
      }
    } else if (k != "name") {
      throw InputError(k, detail::toml_node_text(node),
                       "unknown key or section (" + detail::toml_where(node) + "); valid: name, [" +
                           detail::join_keys(sections) + "]");
    }
  }
  detail::visit_scenario_fields(s, [&](std::string_view sec, std::string_view key, auto& field, std::string_view) {
    const toml::node* n = sec.empty() ? table.get(key) : nullptr;
    if (!sec.empty())
      if (const toml::table* t = table[sec].as_table()) n = t->get(key);
    if (n) detail::scenario_read_node(*n, detail::scenario_key_name(sec, key), field);
  });
  return s;
}

inline Scenario Scenario::parse_toml_file(const std::filesystem::path& path, const Scenario& base) {
  std::ifstream in = io::open_input_file("scenario", path, "scenario file", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("scenario", path.string(), "cannot read the scenario file");
  return parse_toml(text.str(), path.string(), base);
}

namespace detail {
inline std::string_view trim_blanks(std::string_view v) {
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  return v;
}
}  // namespace detail

inline std::string_view Scenario::override_key(std::string_view assignment) {
  return detail::trim_blanks(assignment.substr(0, assignment.find('=')));
}

inline void Scenario::apply_override(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw InputError("--set", assignment, "expected section.key=value (for example run.dt=5e-9)");
  const std::string_view key = override_key(assignment);
  if (key.empty()) throw InputError("--set", assignment, "names no key before '=' (expected section.key=value)");
  const std::string_view value = detail::trim_blanks(assignment.substr(eq + 1));
  bool found = false;
  detail::visit_scenario_fields(*this, [&](std::string_view sec, std::string_view k, auto& field, std::string_view) {
    const std::string full_key = detail::scenario_key_name(sec, k);
    if (full_key != key) return;
    found = true;
    detail::scenario_read_text(value, full_key, field);
  });
  if (!found) {
    std::string why = "unknown scenario key";
    if (const auto dot = key.find('.'); dot != std::string_view::npos) {
      const auto valid = detail::scenario_keys(key.substr(0, dot));
      if (!valid.empty()) why += "; valid keys in [" + std::string(key.substr(0, dot)) + "]: " + detail::join_keys(valid);
    } else {
      why += " (keys are section.key, e.g. particles.count; see --print-config)";
    }
    throw InputError(key, value, why);
  }
}

inline std::string Scenario::to_toml() const {
  std::string out = "# dempack scenario (SI units). Every parameter; omitted keys take the paper's values.\n";
  std::string_view current = "";
  detail::visit_scenario_fields(*this, [&](std::string_view sec, std::string_view key, const auto& field,
                                           std::string_view note) {
    if (sec != current) {
      out.append("\n[").append(sec).append("]\n");
      current = sec;
    }
    std::string line = std::string(key) + " = " + detail::toml_value(field);
    if (!note.empty()) {
      if (line.size() < 40) line.resize(40, ' ');
      line.append("  # ").append(note);
    }
    out.append(line).append("\n");
  });
  return out;
}

/// The parameters that change a run's result in which `found` differs from `expected`, each as
/// "section.key = <found> (expected <expected>)", in to_toml's order. Left out, because a run's
/// numbers do not depend on them: the name, run.threads (the same bits on any count) and [output]
/// (what is written and when). A study uses it to tell a record of another definition from its own.
inline std::vector<std::string> result_differences(const Scenario& expected, const Scenario& found) {
  auto parameters = [](const Scenario& s) {
    std::vector<std::pair<std::string, std::string>> out;
    detail::visit_scenario_fields(s, [&](std::string_view sec, std::string_view key, const auto& field, std::string_view) {
      if (sec.empty() || sec == "output" || (sec == "run" && key == "threads")) return;
      out.emplace_back(std::string(sec) + "." + std::string(key), detail::toml_value(field));
    });
    return out;
  };
  const auto e = parameters(expected), f = parameters(found);
  std::vector<std::string> diffs;
  for (std::size_t k = 0; k < e.size(); ++k)
    if (e[k].second != f[k].second) diffs.push_back(e[k].first + " = " + f[k].second + " (expected " + e[k].second + ")");
  return diffs;
}

/// The initial state of a scenario: radii drawn from [particles] with particles.seed, placed
/// contact-free in the [box] (InputError when impossible), of `material`, at rest.
inline Insertion initial_state(const Scenario& s) {
  const std::vector<double> radii = draw_radii(s.particles, s.particles.count, s.particles.seed);
  return insert_particles(radii, s.box, s.material, s.particles.seed);
}

/// The time-step check's kind of a normal model name: every name of normal_model_names has its
/// case here, so that a third law cannot be checked as another without a line added.
inline NormalModelKind normal_model_kind(std::string_view normal) {
  if (normal == "hertz") return NormalModelKind::hertz;
  if (normal == "hooke") return NormalModelKind::hooke;
  throw InputError("model.normal", normal, "has no time-step check; valid: " + join_names(normal_model_names));
}

/// The time-step times for a scenario's initial state: its smallest particle, falling at most the
/// box height. Pass the result to check_time_step(report, s.run.allow_large_dt).
inline TimeStepReport time_step_report(const Scenario& s, const Insertion& start) {
  const auto& r = start.particles.radius;
  const double r_min = r.empty() ? s.particles.min_radius() : *std::min_element(r.begin(), r.end());
  return time_step_report(s.run.dt, r_min, s.material, start.box.extent().z(), s.run.gravity,
                          normal_model_kind(s.model.normal), &s.wall_material);
}

}  // namespace dempack
