// `dempack collide`, run as a program from the build tree: its JSON against impact theory, and
// its refusal of bad input (exit status 2, a message naming the flag and the value, no JSON).
#include <doctest/doctest.h>

#include "support/run_dempack.hpp"


#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Run = dempack::test::ProgramRun;

Run collide(const std::vector<std::string>& args) { return dempack::test::run_dempack("collide", args); }

/// The part of the JSON before "inputs" (measured values) or after it (the inputs echoed).
std::string outputs_of(const std::string& json) { return json.substr(0, json.find("\"inputs\"")); }
std::string inputs_of(const std::string& json) {
  const auto k = json.find("\"inputs\"");
  return k == std::string::npos ? std::string() : json.substr(k);
}

/// The number after "key": in `json` (NaN when absent or null).
/// Where the value of "key" starts in `json` (npos when the key is absent). A plain search, not
/// std::regex, which makes GCC 12 warn falsely under the sanitizers.
std::size_t value_start(const std::string& json, const std::string& key) {
  std::string quoted = "\"";
  quoted.append(key).append("\":");
  std::size_t k = json.find(quoted);
  if (k == std::string::npos) return k;
  k += quoted.size();
  while (k < json.size() && json[k] == ' ') ++k;
  return k;
}

/// The number after "key": in `json` (NaN when absent or not a number, e.g. null).
double number(const std::string& json, const std::string& key) {
  const std::size_t k = value_start(json, key);
  if (k == std::string::npos) return std::nan("");
  const char* begin = json.c_str() + k;
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  return end == begin ? std::nan("") : v;
}

/// The raw text of the value of "key" up to the next ',' or end of line ("\"hertz\"", "true", "null").
std::string text(const std::string& json, const std::string& key) {
  const std::size_t k = value_start(json, key);
  if (k == std::string::npos) return {};
  const std::size_t e = json.find_first_of(",\n}", k);
  return json.substr(k, e - k);
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

constexpr double pi = 3.14159265358979323846;

}  // namespace

TEST_CASE("collide defaults: Table 1 pair at 0.1 m/s returns e = 0.75 and the damped contact time of formulas.md 12") {
  const Run r = collide({});
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const std::string out = outputs_of(r.out), in = inputs_of(r.out);
  REQUIRE(!in.empty());
  CHECK(r.out.front() == '{');
  for (const char* key : {"restitution", "contact_duration", "max_overlap", "tangential_restitution", "rebound_omega"})
    CHECK(value_start(out, key) != std::string::npos);
  CHECK(rel(number(out, "restitution"), 0.75) < 2e-3);
  CHECK(rel(number(out, "contact_duration"), 7.56e-7) < 2e-3);   // printed to 3 digits
  CHECK(text(out, "tangential_restitution") == "null");           // head-on: undefined
  CHECK(number(out, "rebound_omega") == 0.0);
  // Every input is echoed, with the documented defaults.
  CHECK(text(in, "model") == "\"hertz\"");
  CHECK(text(in, "cohesion") == "\"none\"");
  CHECK(text(in, "wall") == "false");
  CHECK(number(in, "radius") == 75e-6);
  CHECK(number(in, "speed") == 0.1);
  CHECK(number(in, "dt") == 1e-9);
  CHECK(number(in, "restitution") == 0.75);
  CHECK(number(in, "friction") == 0.42);
  CHECK(number(in, "rolling_friction") == 2e-4);
  CHECK(number(in, "young") == 200e9);
  CHECK(number(in, "poisson") == 0.29);
  CHECK(number(in, "density") == 7870);
}

TEST_CASE("collide --wall --restitution 1: Hertz peak overlap (15 m v^2 / (16 Y* sqrt(R)))^(2/5), energy conserved") {
  const Run r = collide({"--wall", "--restitution", "1", "--speed", "0.2", "--radius", "1e-4"});
  REQUIRE(r.status == 0);
  const std::string out = outputs_of(r.out);
  const double m = 7870 * 4.0 / 3.0 * pi * 1e-12, y = 200e9 / (2 * (1 - 0.29 * 0.29));
  const double delta = std::pow(15 * m * 0.2 * 0.2 / (16 * y * std::sqrt(1e-4)), 0.4);
  CHECK(rel(number(out, "max_overlap"), delta) < 5e-3);
  CHECK(rel(number(out, "energy_after"), number(out, "energy_before")) < 1e-6);
  CHECK(rel(number(out, "energy_before"), 0.5 * m * 0.2 * 0.2) < 1e-12);   // --speed: the sphere moves at all of it
  CHECK(text(inputs_of(r.out), "wall") == "true");
}

TEST_CASE("collide --angle 60, gross sliding: spin (5/2) mu (1+e) v_n / R at a wall, (5/4) for each of two spheres, slip ratio 1 - 7/2 mu (1+e) v_n / v_t") {
  // Coulomb sliding throughout the contact (v_t > 7/2 mu (1+e) v_n): the tangential impulse is
  // mu times the normal impulse m* (1+e) v_n, m* = m at a wall, m/2 between two equal spheres, so
  // each sphere of a pair spins at half the wall's rate while the relative slip (the spheres'
  // spins and their relative velocity) changes as at the wall. Elastic (e = 1) so the normal force
  // never pulls. The pair case checks the arms and the j-side torque's sign in a dynamic run.
  const double v = 0.1, mu = 0.1, angle = 60 * pi / 180, radius = 75e-6;
  for (const bool wall : {true, false}) {
    CAPTURE(wall);
    std::vector<std::string> args = {"--angle", "60", "--friction", "0.1", "--restitution", "1", "--speed", "0.1",
                                     "--rolling-friction", "0"};
    if (wall) args.push_back("--wall");
    const Run r = collide(args);
    REQUIRE(r.status == 0);
    const std::string out = outputs_of(r.out);
    const double vn = v * std::cos(angle), vt = v * std::sin(angle), spin = wall ? 2.5 : 1.25;
    CHECK(rel(std::abs(number(out, "rebound_omega")), spin * mu * 2 * vn / radius) < 3e-3);
    CHECK(rel(std::abs(number(out, "tangential_restitution")), 1 - 3.5 * mu * 2 * vn / vt) < 3e-3);
    CHECK(rel(number(out, "restitution"), 1.0) < 1e-3);
  }
}

TEST_CASE("collide --limit-force: the damped Hertz impact without tension returns e_out 0.7626 for 0.75, 0.5503 for 0.5") {
  // formulas.md 2: F_n clamped at 0 cuts the damping's pull at the end of the contact. The values
  // are an RK4 integration (step 1e-5 of the contact time) of m* d'' = -max(0, k_n d - gamma_n d'),
  // which does not depend on the impact speed; velocity Verlet at dt = 1e-9 s gives it to 1e-4.
  const struct {
    const char* e_in;
    double e_out;
  } cases[] = {{"0.75", 0.7626}, {"0.5", 0.5503}};
  for (const auto& c : cases) {
    CAPTURE(c.e_in);
    const Run r = collide({"--limit-force", "--restitution", c.e_in});
    REQUIRE(r.status == 0);
    CHECK(rel(number(outputs_of(r.out), "restitution"), c.e_out) < 5e-4);
    const Run plain = collide({"--restitution", c.e_in});
    REQUIRE(plain.status == 0);
    CHECK(rel(number(outputs_of(plain.out), "restitution"), std::stod(c.e_in)) < 1e-3);
  }
}

TEST_CASE("collide --model hooke --cohesion sjkr runs the chosen model and names it") {
  const Run r = collide({"--model", "hooke", "--cohesion", "sjkr"});
  REQUIRE(r.status == 0);
  CHECK(text(inputs_of(r.out), "contact_model") == "\"hooke/history/sjkr/cdt\"");
  // Hooke duration pi / (omega_0 sqrt(1 - beta^2)) = 4.95e-7 s for this pair (formulas.md 3).
  CHECK(rel(number(outputs_of(r.out), "contact_duration"), 4.95e-7) < 2e-3);
}

TEST_CASE("collide's --help and its refusal of an unknown law list the names of the model table") {
  const Run help = collide({"--help"});
  REQUIRE(help.status == 0);
  CHECK(help.out.find("(default hertz): hertz|hooke\n") != std::string::npos);
  CHECK(help.out.find("(default none): none|sjkr|vdw|sjkr+vdw|jkr\n") != std::string::npos);
  const Run bad_model = collide({"--model", "jkr"});
  CHECK(bad_model.status == 2);
  CHECK(bad_model.err.find("--model = jkr") != std::string::npos);
  CHECK(bad_model.err.find("valid: hertz, hooke") != std::string::npos);
  const Run bad_cohesion = collide({"--cohesion", "glue"});
  CHECK(bad_cohesion.status == 2);
  CHECK(bad_cohesion.err.find("--cohesion = glue") != std::string::npos);
  CHECK(bad_cohesion.err.find("valid: none, sjkr, vdw, sjkr+vdw, jkr") != std::string::npos);
}

TEST_CASE("collide --cohesion jkr: the pull-off force 3/2 pi W R*, capture below the sticking velocity, rebound above") {
  // 75 um iron, W = 2 gamma: F_c = 1.5 pi (2 gamma) R/2; e = 1 (damping off). The sticking
  // velocity for gamma = 0.28 J/m^2 is 6.53 mm/s (tests/contact/test_jkr.cpp); doubling gamma
  // raises it by 2^(5/6).
  const double radius = 75e-6, gamma = 0.56;
  const double fc = 1.5 * 3.14159265358979323846 * 2 * gamma * radius / 2;
  const double vs = 6.53016e-3 * std::pow(2.0, 5.0 / 6.0);
  auto run = [&](double speed) {
    return collide({"--cohesion", "jkr", "--surface-energy", "0.56", "--restitution", "1", "--dt", "4e-11", "--max-time", "2e-5",
                    "--speed", std::to_string(speed)});
  };
  const Run stick = run(0.7 * vs);
  REQUIRE(stick.status == 0);
  CHECK(text(outputs_of(stick.out), "separated") == "false");
  CHECK(rel(number(outputs_of(stick.out), "pull_off_force"), fc) < 1e-12);
  CHECK(text(inputs_of(stick.out), "contact_model") == "\"hertz/history/jkr/cdt\"");
  CHECK(number(inputs_of(stick.out), "surface_energy") == 0.56);
  const Run rebound = run(2 * vs);
  REQUIRE(rebound.status == 0);
  CHECK(text(outputs_of(rebound.out), "separated") == "true");
  CHECK(rel(number(outputs_of(rebound.out), "restitution"), std::sqrt(0.75)) < 0.01);
  CHECK(rel(number(outputs_of(rebound.out), "max_tensile_force"), fc) < 0.005);
}

TEST_CASE("collide reports the pull-off force of vdW (its plateau at h_min) and 0 without cohesion") {
  const Run vdw = collide({"--cohesion", "vdw"});
  REQUIRE(vdw.status == 0);
  // A_H R* / (6 h_min^2) to O(h_min / R): 21.1e-20 * 37.5e-6 / 6e-20 = 1.319e-4 N.
  CHECK(rel(number(outputs_of(vdw.out), "pull_off_force"), 21.1e-20 * 37.5e-6 / 6e-20) < 1e-5);
  const Run none = collide({});
  CHECK(number(outputs_of(none.out), "pull_off_force") == 0.0);
}

TEST_CASE("collide --cohesion vdw --restitution 1: the attraction is conservative (e = 1, energy kept) and pulls at most its plateau") {
  // The vdW force depends on the gap alone (clamped at h_min, cut at 100 h_min): what it gives on
  // approach it takes back on the way out. The largest tension, where the Hertz force has fallen
  // to zero inside the plateau, is F_vdW(h_min) = the pull-off force, twice as large at a wall (R* = R).
  for (const bool wall : {false, true}) {
    CAPTURE(wall);
    std::vector<std::string> args = {"--cohesion", "vdw", "--restitution", "1"};
    if (wall) args.push_back("--wall");
    const Run r = collide(args);
    REQUIRE(r.status == 0);
    const std::string out = outputs_of(r.out);
    CHECK(text(out, "separated") == "true");
    CHECK(std::abs(number(out, "restitution") - 1) < 2e-4);
    CHECK(rel(number(out, "energy_after"), number(out, "energy_before")) < 2e-4);
    const double pull_off = 21.1e-20 * (wall ? 75e-6 : 37.5e-6) / 6e-20;
    CHECK(rel(number(out, "max_tensile_force"), pull_off) < 1e-3);
    CHECK(rel(number(out, "max_tensile_force"), number(out, "pull_off_force")) < 1e-9);
  }
}

TEST_CASE("collide --radius-j 120e-6: the elastic 75/120 um Hertz pair lasts t_H = 8.49e-7 s at 0.1 m/s (formulas.md 12)") {
  const Run r = collide({"--radius-j", "120e-6", "--restitution", "1"});
  REQUIRE(r.status == 0);
  CHECK(rel(number(outputs_of(r.out), "contact_duration"), 8.49e-7) < 2e-3);
  CHECK(number(inputs_of(r.out), "radius_j") == 120e-6);
  const Run wall = collide({"--radius-j", "120e-6", "--wall"});
  CHECK(wall.status == 2);
  CHECK(wall.err.find("--radius-j") != std::string::npos);
}

TEST_CASE("collide --wall: the damped Hertz sphere-wall contact lasts 8.68e-7 s and returns e = 0.75 (formulas.md 12)") {
  const Run r = collide({"--wall"});
  REQUIRE(r.status == 0);
  const std::string out = outputs_of(r.out);
  CHECK(rel(number(out, "restitution"), 0.75) < 2e-3);
  CHECK(rel(number(out, "contact_duration"), 8.68e-7) < 2e-3);   // printed to 3 digits (RK4: 8.683e-7)
}

TEST_CASE("collide refuses bad input: exit status 2, the flag and the value in the message, nothing on stdout") {
  struct Bad {
    std::vector<std::string> args;
    std::string flag, value;
  };
  const std::vector<Bad> cases = {
      {{"--radius", "-1"}, "--radius", "-1"},
      {{"--radius", "0"}, "--radius", "0"},
      {{"--speed", "abc"}, "--speed", "abc"},
      {{"--speed", "-0.1"}, "--speed", "-0.1"},
      {{"--restitution", "1.5"}, "--restitution", "1.5"},
      {{"--restitution", "0"}, "--restitution", "0"},
      {{"--angle", "95"}, "--angle", "95"},
      {{"--dt", "0"}, "--dt", "0"},
      {{"--dt", "1e-3"}, "--dt", "1e-3"},   // 1e4 Rayleigh times: refused as by pack
      {{"--max-time", "1e-9"}, "--max-time", "1e-9"},   // ends before the spheres touch: not a capture
      {{"--dt", "1e-16"}, "--dt", "1e-16"},             // 2e11 steps: refused, not a hang
      // An impact beyond the laws (peak overlap 264 R*: the spheres went through each other and the
      // run "diverged"), also at a wall and under Hooke; and a Hertz collision of under 10 steps.
      {{"--speed", "1e6"}, "--speed", "drives the spheres 263.98"},
      {{"--speed", "150", "--wall"}, "--speed", "150"},
      {{"--speed", "200", "--model", "hooke"}, "--speed", "200"},
      {{"--speed", "50", "--dt", "2.4e-8"}, "--dt", "steps per Hertz collision"},
      {{"--poisson", "0.7"}, "--poisson", "0.7"},
      {{"--young", "-2e11"}, "--young", "-2e11"},
      {{"--density", "nan"}, "--density", "nan"},
      {{"--friction", "-1"}, "--friction", "-1"},
      {{"--rolling-friction", "-1e-4"}, "--rolling-friction", "-1e-4"},
      {{"--model", "jkr"}, "--model", "jkr"},
      {{"--cohesion", "glue"}, "--cohesion", "glue"},
      {{"--cohesion", "jkr+vdw"}, "--cohesion", "jkr+vdw"},
      {{"--model", "hooke", "--cohesion", "jkr"}, "--cohesion", "jkr"},
      {{"--cohesion", "jkr", "--surface-energy", "0"}, "--surface-energy", "0"},
      // A law's parameter where the run has not that law (it was echoed as if used).
      {{"--cohesion-energy-density", "1e9"}, "--cohesion-energy-density", "1e9"},
      {{"--cohesion", "jkr", "--hamaker", "1e-19"}, "--hamaker", "1e-19"},
      {{"--cohesion", "sjkr", "--surface-energy", "0.5"}, "--surface-energy", "0.5"},
      {{"--cohesion", "jkr", "--limit-force"}, "--limit-force", "has no effect with --cohesion jkr"},
      {{"--bogus", "3"}, "--bogus", ""},
      {{"--radius"}, "--radius", ""},
      {{"--wall=yes"}, "--wall", "yes"},
      {{"extra"}, "extra", ""},
  };
  for (const Bad& b : cases) {
    CAPTURE(b.flag);
    CAPTURE(b.value);
    const Run r = collide(b.args);
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(b.flag) != std::string::npos);
    CHECK(r.err.find(b.value) != std::string::npos);
  }
}
