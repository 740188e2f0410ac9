// Scenario: the paper's values as defaults, the TOML form (exact round trip, unknown keys and
// malformed files refused with the key or the line), --set overrides, and validation naming the
// field of every bad value.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <dempack/core/error.hpp>
#include <dempack/io/scenario.hpp>
#include <dempack/setup/insertion.hpp>
#include <dempack/setup/size_distribution.hpp>

using namespace dempack;

namespace {

/// The InputError's field and what(), or "(accepted)".
struct Refusal {
  std::string field, what;
};

template <class F>
Refusal refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  return {"(accepted)", ""};
}

Refusal validation_of(const std::string& toml) {
  return refusal([&] { Scenario::parse_toml(toml).validate(); });
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("Scenario defaults are the paper's values (Tayeb et al. 2015, section Simulation and Table 1)") {
  const Scenario s = Scenario::paper();
  CHECK(s.particles.count == 4500);
  CHECK(s.particles.distribution == SizeDistributionKind::monosized);
  CHECK(s.particles.mean_radius == 75e-6);
  CHECK(s.particles.uniform_width == 40e-6);        // "kept at a constant of 40 um"
  CHECK_FALSE(s.particles.uniform_random);           // "sizes ... linearly increase"
  CHECK(s.particles.gaussian_sigma == 13.33e-6);
  CHECK(s.particles.gaussian_truncation_sigmas == 3.0);
  CHECK(s.particles.weighting == SizeWeighting::number);
  CHECK(s.box.x == 0.006);
  CHECK(s.box.y == 0.006);
  CHECK(s.box.initial_porosity == 0.75);
  CHECK(s.box.min_gap_fraction == 0.01);
  for (const Material* m : {&s.material, &s.wall_material}) {   // Table 1, walls of the same iron
    CHECK(m->density == 7870);
    CHECK(m->young_modulus == 200e9);
    CHECK(m->restitution == 0.75);
    CHECK(m->friction == 0.42);
    CHECK(m->rolling_friction == 2e-4);
    CHECK(m->poisson_ratio == 0.29);
    CHECK(m->hamaker_constant == 21.1e-20);
    CHECK(m->min_separation == 1e-10);
  }
  CHECK(s.model.normal == "hertz");
  CHECK(s.model.cohesion == "sjkr+vdw");
  CHECK(s.run.dt == 1e-8);
  CHECK(s.run.gravity == 9.81);
  CHECK(s.run.stop_mean_speed == 1e-8);
  CHECK(s.run.max_time == 0.2);
  // ... plus the settled-bed rule docs/STOPPING.md validates on this case, which Scenario{} lacks.
  CHECK(s.run.stop_kinetic_energy_ratio == 1e-4);
  CHECK(s.run.stop_unbalanced_force == 1e-3);
  CHECK(s.run.stop_check_every_steps == 100000);
  CHECK(s.run.stop_consecutive_checks == 3);
  const Scenario bare{};
  CHECK(bare.run.stop_kinetic_energy_ratio == 0);
  CHECK(bare.run.stop_unbalanced_force == 0);
  CHECK(bare.run.stop_mean_speed == 1e-8);
  CHECK(bare.run.max_time == 0.2);
  CHECK_FALSE(s.run.allow_large_dt);
  CHECK(s.analysis.contact_factor == 1.01);
  CHECK(s.name == "paper");
  CHECK(s.effective_out_dir() == "runs/paper");
  CHECK_NOTHROW(s.validate());
}

TEST_CASE("reduced_default: 1000 particles, same porosity and same bed depth as the paper's 4500") {
  const Scenario paper = Scenario::paper(), red = Scenario::reduced_default();
  CHECK(red.name == "default");
  CHECK(red.particles.count == 1000);
  CHECK(red.box.x == doctest::Approx(0.006 * std::sqrt(1000.0 / 4500.0)).epsilon(1e-15));
  CHECK(red.box.y == red.box.x);
  CHECK(red.box.initial_porosity == paper.box.initial_porosity);
  // Same number of particles per base area -> the same height H, hence bed depth in diameters.
  const auto h = [](const Scenario& s) {
    return box_height(draw_radii(s.particles, s.particles.count, s.particles.seed), s.box);
  };
  CHECK(h(red) == doctest::Approx(h(paper)).epsilon(1e-12));
  CHECK_NOTHROW(red.validate());
  CHECK(red.effective_out_dir() == "runs/default");
}

TEST_CASE("to_toml round-trips through parse_toml exactly") {
  Scenario s = Scenario::reduced_default();
  CHECK(Scenario::parse_toml(s.to_toml()).to_toml() == s.to_toml());
  // Awkward values: not short decimals, extreme exponents, every type of key.
  s.name = "odd-name_1.0";
  s.particles.count = 12345;
  s.particles.seed = (std::uint64_t{1} << 62) + 12345;
  s.particles.distribution = SizeDistributionKind::gaussian;
  s.particles.weighting = SizeWeighting::mass;
  s.particles.uniform_random = true;
  s.particles.mean_radius = 0.1 + 0.2;   // 0.30000000000000004
  s.particles.gaussian_sigma = 1.0 / 3.0 * 1e-5;
  s.material.hamaker_constant = 4.9406564584124654e-324;   // a subnormal
  s.wall_material.young_modulus = 1.7976931348623157e308;
  s.model.cohesion = "sjkr";
  s.model.limit_force = true;
  s.run.dt = 3e-9;
  s.run.threads = 3;
  s.output.out_dir = "out \"quoted\" \\ dir";
  s.output.checkpoint_seconds = 1234567.0;   // an integral double
  const Scenario back = Scenario::parse_toml(s.to_toml());
  CHECK(back.to_toml() == s.to_toml());
  CHECK(back.name == s.name);
  CHECK(back.particles.seed == s.particles.seed);
  CHECK(back.particles.mean_radius == s.particles.mean_radius);
  CHECK(back.particles.gaussian_sigma == s.particles.gaussian_sigma);
  CHECK(back.material.hamaker_constant == s.material.hamaker_constant);
  CHECK(back.wall_material.young_modulus == s.wall_material.young_modulus);
  CHECK(back.output.out_dir == s.output.out_dir);
  CHECK(back.output.checkpoint_seconds == s.output.checkpoint_seconds);
  CHECK(back.particles.distribution == SizeDistributionKind::gaussian);
  CHECK(back.particles.weighting == SizeWeighting::mass);
  CHECK(back.model.limit_force);
  // Parsed on top of a different base, the full text still sets every key.
  CHECK(Scenario::parse_toml(s.to_toml(), "x", Scenario::paper()).to_toml() == s.to_toml());
}

TEST_CASE("result_differences: every parameter that changes a run, not its name, threads or output") {
  const Scenario expected = Scenario::reduced_default();
  Scenario found = expected;
  found.name = "another";
  found.run.threads = 7;
  found.output.out_dir = "elsewhere";
  found.output.checkpoint_every_steps = 12345;
  CHECK(result_differences(expected, found).empty());
  found.material.friction = 0.5;
  found.run.stop_check_every_steps = 50000;
  found.analysis.contact_factor = 1.02;
  const auto d = result_differences(expected, found);
  REQUIRE(d.size() == 3);
  CHECK(d[0] == "material.friction = 0.5 (expected 0.42)");
  CHECK(contains(d[1], "run.stop_check_every_steps = 50000"));
  CHECK(contains(d[2], "analysis.contact_factor = 1.02"));
  // Below the printed digits, too: the comparison is of the exact round-trip text.
  found = expected;
  found.particles.mean_radius = std::nextafter(expected.particles.mean_radius, 1.0);
  CHECK(result_differences(expected, found).size() == 1);
}

TEST_CASE("parse_toml: omitted keys keep the base's values, integers are accepted for floats") {
  const Scenario s = Scenario::parse_toml("name = \"mine\"\n[particles]\ncount = 200\n[run]\ngravity = 10\n",
                                          "f", Scenario::reduced_default());
  CHECK(s.name == "mine");
  CHECK(s.particles.count == 200);
  CHECK(s.run.gravity == 10.0);
  CHECK(s.box.x == Scenario::reduced_default().box.x);
  CHECK(s.run.dt == 1e-8);
}

TEST_CASE("parse_toml rejects unknown keys and sections, naming them") {
  Refusal r = validation_of("[particles]\ncount = 10\ncont = 5\n");
  CHECK(r.field == "particles.cont");
  CHECK(contains(r.what, "unknown key"));
  CHECK(contains(r.what, "line 3"));
  CHECK(contains(r.what, "count"));   // the valid keys are listed
  r = validation_of("[partcles]\ncount = 10\n");
  CHECK(r.field == "partcles");
  r = validation_of("seed = 3\n");
  CHECK(r.field == "seed");
  r = validation_of("particles = 3\n");
  CHECK(r.field == "particles");
  r = validation_of("[run.dt]\nx = 1\n");   // a table where a value belongs
  CHECK(r.field == "run.dt");
}

TEST_CASE("parse_toml reports malformed TOML with its line and column") {
  Refusal r = refusal([] { Scenario::parse_toml("[particles]\ncount = 10\nmean_radius = = 3\n", "bad.toml"); });
  CHECK(r.field == "bad.toml");
  CHECK(contains(r.what, "line 3"));
  CHECK(contains(r.what, "column"));
  CHECK(contains(r.what, "malformed TOML"));
  r = refusal([] { Scenario::parse_toml("[particles\ncount = 1\n"); });
  CHECK(contains(r.what, "line 1"));
  r = refusal([] { Scenario::parse_toml("[run]\ndt = 1e-8\ndt = 2e-8\n"); });   // duplicate key
  CHECK(contains(r.what, "line 3"));
}

TEST_CASE("parse_toml_file: the file name in errors, and a missing file is refused") {
  const std::filesystem::path path = "scenario_test_malformed.toml";
  {
    std::ofstream(path) << "[box]\nx = 0.006\ny = \"six\"\n";
  }
  Refusal r = refusal([&] { Scenario::parse_toml_file(path); });
  CHECK(r.field == "box.y");
  CHECK(contains(r.what, "must be a number"));
  CHECK(contains(r.what, "line 3"));
  {
    std::ofstream(path) << "[box]\nx = 0.006\ny = \n";
  }
  r = refusal([&] { Scenario::parse_toml_file(path); });
  CHECK(contains(r.field, "scenario_test_malformed.toml"));
  CHECK(contains(r.what, "line 3"));
  std::filesystem::remove(path);
  r = refusal([&] { Scenario::parse_toml_file("no/such/file.toml"); });
  CHECK(r.field == "scenario");
  CHECK(r.what.find("no/such/file.toml") != std::string::npos);
}

TEST_CASE("wrong value types are refused naming the field") {
  CHECK(validation_of("[particles]\ncount = 10.5\n").field == "particles.count");
  CHECK(validation_of("[particles]\ncount = -10\n").field == "particles.count");
  CHECK(validation_of("[particles]\ncount = \"ten\"\n").field == "particles.count");
  CHECK(validation_of("[particles]\nuniform_random = 1\n").field == "particles.uniform_random");
  CHECK(validation_of("[model]\nnormal = 3\n").field == "model.normal");
  CHECK(validation_of("name = 7\n").field == "name");
}

TEST_CASE("validate names the field of every bad value the issue lists") {
  CHECK(validation_of("[particles]\nmean_radius = -75e-6\n").field == "particles.mean_radius");
  CHECK(validation_of("[particles]\nmean_radius = 0.0\n").field == "particles.mean_radius");
  CHECK(validation_of("[particles]\ndistribution = \"gaussian\"\ngaussian_sigma = -1e-6\n").field ==
        "particles.gaussian_sigma");
  CHECK(validation_of("[particles]\ncount = 0\n").field == "particles.count");
  CHECK(validation_of("[box]\ninitial_porosity = 0.0\n").field == "box.initial_porosity");
  CHECK(validation_of("[box]\ninitial_porosity = 1.0\n").field == "box.initial_porosity");
  CHECK(validation_of("[box]\ninitial_porosity = 1.5\n").field == "box.initial_porosity");
  // An impossible placement with no bound on its tries would run for hours before failing.
  CHECK(validation_of("[box]\nmax_attempts = 9223372036854775807\n").field == "box.max_attempts");
  CHECK(validation_of("[box]\nmax_attempts = 100000001\n").field == "box.max_attempts");
  CHECK(validation_of("[box]\nmax_attempts = 100000000\n").field == "(accepted)");
  CHECK(validation_of("[box]\nx = 1e-4\n").field == "box.x");   // box too small for the 75 um particle
  CHECK(validation_of("[particles]\ndistribution = \"gaussian\"\n[box]\ny = 2.2e-4\n").field == "box.y");   // r_max 115 um
  CHECK(validation_of("[model]\nnormal = \"herz\"\n").field == "model.normal");
  CHECK(validation_of("[model]\ncohesion = \"dmt\"\n").field == "model.cohesion");
  CHECK(validation_of("[model]\ncohesion = \"jkr+vdw\"\n").field == "model.cohesion");
  CHECK(validation_of("[model]\nnormal = \"hooke\"\ncohesion = \"jkr\"\n").field == "model.cohesion");
  // LIGGGHTS 3.8's history rule would break JKR bonds in tension at rebuilds.
  CHECK(validation_of("[model]\ncohesion = \"jkr\"\nkeep_history_until_rebuild = true\n").field ==
        "model.keep_history_until_rebuild");
  CHECK(validation_of("[model]\ncohesion = \"sjkr\"\nkeep_history_until_rebuild = true\n").field == "(accepted)");
  // LIGGGHTS' limitForce clamp has nothing to act on under full JKR, whose normal force is its own.
  CHECK(validation_of("[model]\ncohesion = \"jkr\"\nlimit_force = true\n").field == "model.limit_force");
  CHECK(validation_of("[model]\ncohesion = \"sjkr\"\nlimit_force = true\n").field == "(accepted)");
  CHECK(validation_of("[material]\nsurface_energy = 0.0\n").field == "material.surface_energy");
  Refusal r = validation_of("[particles]\ndistribution = \"lognormal\"\n");
  CHECK(r.field == "particles.distribution");
  CHECK(contains(r.what, "gaussian"));   // lists the valid names
  CHECK(validation_of("[particles]\nweighting = \"volume\"\n").field == "particles.weighting");
  CHECK(validation_of("[material]\ndensity = -1.0\n").field == "material.density");
  CHECK(validation_of("[wall_material]\nrestitution = 1.5\n").field == "wall_material.restitution");
  CHECK(validation_of("[run]\ndt = 0.0\n").field == "run.dt");
  CHECK(validation_of("[run]\ndt = nan\n").field == "run.dt");
  CHECK(validation_of("[run]\nmax_time = inf\n").field == "run.max_time");
  // Infinite material constants in a file (--set refuses inf itself): infinite stiffness or force.
  CHECK(validation_of("[material]\nhamaker_constant = inf\n").field == "material.hamaker_constant");
  CHECK(validation_of("[material]\ncharacteristic_velocity = inf\n").field == "material.characteristic_velocity");
  CHECK(validation_of("[wall_material]\nmin_separation = inf\n").field == "wall_material.min_separation");
  CHECK(validation_of("[material]\ncohesion_energy_density = inf\n").field == "material.cohesion_energy_density");
  CHECK(validation_of("[run]\nmax_time = 1e9\n").field == "run.max_time");   // 1e17 steps of 1e-8 s
  CHECK(validation_of("[run]\nmin_time = 0.5\n").field == "run.min_time");   // beyond max_time
  CHECK(validation_of("[run]\nstop_mean_speed = 0.0\n").field == "run.stop_mean_speed");
  CHECK(validation_of("[model]\nvdw_cutoff_factor = 0.5\n").field == "model.vdw_cutoff_factor");
  CHECK(validation_of("[analysis]\ncontact_factor = 0.9\n").field == "analysis.contact_factor");
  CHECK(validation_of("name = \"../escape\"\n").field == "name");
  CHECK(validation_of("name = \"\"\n").field == "name");
  CHECK(validation_of("[particles]\nseed = 9223372036854775807\n").field == "(accepted)");
}

TEST_CASE("apply_override: --set section.key=value with the key's type") {
  Scenario s = Scenario::reduced_default();
  s.apply_override("particles.count=2000");
  s.apply_override("run.dt = 5e-9");
  s.apply_override("model.cohesion=sjkr");
  s.apply_override("particles.distribution=gaussian");
  s.apply_override("run.allow_large_dt=true");
  s.apply_override("name=\"other\"");
  s.apply_override("output.out_dir=/tmp/x=y");   // only the first '=' splits
  CHECK(s.particles.count == 2000);
  CHECK(s.run.dt == 5e-9);
  CHECK(s.model.cohesion == "sjkr");
  CHECK(s.particles.distribution == SizeDistributionKind::gaussian);
  CHECK(s.run.allow_large_dt);
  CHECK(s.name == "other");
  CHECK(s.output.out_dir == "/tmp/x=y");
  CHECK_NOTHROW(s.validate());

  CHECK(refusal([&] { s.apply_override("particles.cont=5"); }).field == "particles.cont");
  CHECK(contains(refusal([&] { s.apply_override("particles.cont=5"); }).what, "mean_radius"));
  CHECK(refusal([&] { s.apply_override("count=5"); }).field == "count");
  CHECK(refusal([&] { s.apply_override("particles.count=abc"); }).field == "particles.count");
  CHECK(refusal([&] { s.apply_override("particles.count=-5"); }).field == "particles.count");
  CHECK(refusal([&] { s.apply_override("particles.count=5.5"); }).field == "particles.count");
  CHECK(refusal([&] { s.apply_override("run.dt=1e-8x"); }).field == "run.dt");
  CHECK(refusal([&] { s.apply_override("run.allow_large_dt=yes"); }).field == "run.allow_large_dt");
  CHECK(refusal([&] { s.apply_override("particles.distribution=flat"); }).field == "particles.distribution");
  CHECK(refusal([&] { s.apply_override("particles.count"); }).field == "--set");
  CHECK(refusal([&] { s.apply_override("=5"); }).what == "--set = =5: names no key before '=' (expected section.key=value)");
  // A magnitude below the doubles' normal range is not "not finite": the message says what it is.
  CHECK(refusal([&] { s.apply_override("run.dt=1e-310"); }).what ==
        "run.dt = 1e-310: is too small for a double (nonzero, below 2.2e-308 in magnitude)");
  CHECK(refusal([&] { s.apply_override("run.dt=1e400"); }).what == "run.dt = 1e400: must be a finite number");
  // A bad but well-typed value passes the override and is caught by validate.
  s.apply_override("box.initial_porosity=1.2");
  CHECK(refusal([&] { s.validate(); }).field == "box.initial_porosity");
}

TEST_CASE("every key printed by to_toml is accepted by --set with its printed value") {
  const Scenario base = Scenario::reduced_default();
  const std::string text = base.to_toml();
  std::size_t keys = 0;
  std::string section;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    if (const auto hash = line.find("  #"); hash != std::string::npos) line.resize(hash);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    Scenario s = base;
    CHECK_NOTHROW(s.apply_override((section.empty() ? "" : section + ".") + line));
    CHECK(s.to_toml() == text);
    ++keys;
  }
  CHECK(keys == 68);   // name + 9 particles + 5 box + 2 x 11 material + 7 model + 12 run + 7 output + 5 analysis
}

TEST_CASE("initial_state and time_step_report of a scenario: the reduced default passes the dt check") {
  Scenario s = Scenario::reduced_default();
  const Insertion start = initial_state(s);
  CHECK(start.particles.size() == 1000);
  CHECK(start.porosity == doctest::Approx(0.75).epsilon(1e-14));
  const TimeStepReport t = time_step_report(s, start);
  CHECK(t.min_radius == 75e-6);
  CHECK(t.impact_speed == doctest::Approx(std::sqrt(2 * 9.81 * start.box.hi.z())).epsilon(1e-15));
  CHECK(t.rayleigh_time == doctest::Approx(8.126e-8).epsilon(0.6e-4));
  CHECK_NOTHROW(check_time_step(t, s.run.allow_large_dt));
  // The stop rule's default minimum time: free fall from the box top, sqrt(2 H / g).
  CHECK(s.stop_min_time(start.box.hi.z()) == doctest::Approx(std::sqrt(2 * start.box.hi.z() / 9.81)).epsilon(1e-15));
  s.run.min_time = 0.05;
  CHECK(s.stop_min_time(start.box.hi.z()) == 0.05);
  CHECK(s.skin(t.min_radius) == doctest::Approx(0.2 * 75e-6).epsilon(1e-15));
  // A dt of 0.35 t_R is refused for this bed, and accepted with allow_large_dt.
  s.run.dt = 0.35 * t.rayleigh_time;
  CHECK(refusal([&] { check_time_step(time_step_report(s, start), s.run.allow_large_dt); }).field == "run.dt");
  s.apply_override("run.allow_large_dt=true");
  CHECK_NOTHROW(check_time_step(time_step_report(s, start), s.run.allow_large_dt));
}

TEST_CASE("every normal model name has its time-step check, and Hooke's adds the collision-time check") {
  for (std::string_view n : normal_model_names) CHECK_NOTHROW(normal_model_kind(n));
  CHECK(normal_model_kind("hooke") == NormalModelKind::hooke);
  CHECK(normal_model_kind("hertz") == NormalModelKind::hertz);
  const Refusal r = refusal([] { normal_model_kind("hertzz"); });
  CHECK(r.field == "model.normal");
  CHECK(r.what.find("hertzz") != std::string::npos);
  Scenario s = Scenario::reduced_default();
  const Insertion start = initial_state(s);
  CHECK_FALSE(time_step_report(s, start).hooke);
  s.apply_override("model.normal=hooke");
  CHECK(time_step_report(s, start).hooke);
}
