// `dempack analyze`, run as a program from the build tree: it writes summary.json and the tables
// into --out and prints that path; malformed files and flags exit with status 2 naming the line or
// the flag.
#include <doctest/doctest.h>

#include "support/run_dempack.hpp"

#include <dempack/core/json.hpp>


#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Run = dempack::test::ProgramRun;

Run analyze(const std::vector<std::string>& args) { return dempack::test::run_dempack("analyze", args); }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// A 6 x 6 x 3 simple-cubic bed of spheres d = 150 um, as `x y z r` lines.
std::string small_bed() {
  std::string s;
  const double d = 150e-6;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        char line[128];
        std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g\n", (i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d, d / 2);
        s.append(line);
      }
  return s;
}

}  // namespace

TEST_CASE("dempack analyze: a text packing with --box writes summary.json and the tables") {
  write("cli_bed.txt", small_bed());
  std::filesystem::remove_all("cli_bed_out");
  const Run r = analyze({"cli_bed.txt", "--box", "0", "9e-4", "0", "9e-4", "0", "1e-3", "--out", "cli_bed_out"});
  CAPTURE(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out == "cli_bed_out/summary.json\n");
  CHECK(r.err.find("porosity: bed") != std::string::npos);
  std::ifstream f("cli_bed_out/summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string json = ss.str();
  CHECK(json.find("\"command\": \"analyze\"") != std::string::npos);
  CHECK(json.find("\"box_source\": \"option\"") != std::string::npos);
  CHECK(json.find("\"particles\": 108") != std::string::npos);
  // The bed's exact answers (spheres of d in cells of d, centres at (k + 1/2) d):
  //  - pairs: 6 x 6 x 2 vertical + 2 x 6 x 5 x 3 horizontal = 72 + 180 = 252, so
  //    Z = 504 / 108 = 14/3; walls: the floor's 36 and four sides' 18 each (not the raised lid), 108;
  //  - bed porosity 1 - pi/6 (the lattice's, h_bed at the top face 3 d);
  //  - bulk box z in [0.75 d, 2.25 d] (margins shrunk to a quarter of the bed), over whole cells
  //    across: phi(z) = pi (1/4 - u^2) at distance u from a layer's mid-plane, so its mean is
  //    (pi/6 + 2 pi int_{1/4}^{1/2} (1/4 - u^2) du) / 1.5 = 7 pi / 48.
  const auto v = dempack::json::parse(json);
  const auto number = [&](std::initializer_list<std::string_view> path) {
    const auto* x = v.find_path(path);
    REQUIRE(x != nullptr);
    return x->number();
  };
  CHECK(number({"analysis", "coordination", "pair_contacts"}) == 252);
  CHECK(number({"analysis", "coordination", "wall_contacts"}) == 108);
  CHECK(number({"analysis", "coordination", "mean"}) == doctest::Approx(14.0 / 3.0).epsilon(1e-14));
  CHECK(number({"analysis", "coordination", "mean_with_walls"}) == doctest::Approx(17.0 / 3.0).epsilon(1e-14));
  CHECK(number({"analysis", "coordination", "rattlers"}) == 0);
  const double pi = 3.14159265358979323846;
  CHECK(number({"analysis", "porosity", "bed", "porosity"}) == doctest::Approx(1 - pi / 6).epsilon(1e-12));
  CHECK(number({"analysis", "porosity", "bed", "h_bed_diameters"}) == doctest::Approx(3.0).epsilon(1e-12));
  CHECK(number({"analysis", "porosity", "bulk", "solid_fraction"}) == doctest::Approx(7 * pi / 48).epsilon(1e-12));
  CHECK(std::filesystem::exists("cli_bed_out/rdf.csv"));
  CHECK(std::filesystem::exists("cli_bed_out/solid_fraction_profile.csv"));
  std::filesystem::remove_all("cli_bed_out");
  std::filesystem::remove("cli_bed.txt");
}

TEST_CASE("dempack analyze: malformed files exit 2 naming the line, bad flags name the flag") {
  write("cli_bad.txt", "box 0 1 0 1 0 1\n0.5 0.5 0.5 0.1\n0.5 0.5 0.1\n");
  Run r = analyze({"cli_bad.txt", "--out", "cli_bad_out"});
  CHECK(r.status == 2);
  CHECK(r.err.find("cli_bad.txt line 3") != std::string::npos);
  CHECK(r.err.find("short line") != std::string::npos);
  CHECK(r.out.empty());
  CHECK_FALSE(std::filesystem::exists("cli_bad_out"));

  write("cli_bad.txt", "box 0 1 0 1 0 1\n0.5 0.5 0.5 -0.1\n");
  r = analyze({"cli_bad.txt"});
  CHECK(r.status == 2);
  CHECK(r.err.find("cli_bad.txt line 2 radius") != std::string::npos);

  write("cli_bad.txt", "0.5 0.5 0.5 0.1\n");
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "0"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--box") != std::string::npos);
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "1", "0"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--box") != std::string::npos);
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "0", "1", "--contact-factor", "0.5"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--contact-factor") != std::string::npos);
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "0", "1", "--rdf-max", "1e9"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--rdf-bin = 0.02: gives more than 1e6 bins of g(r) up to --rdf-max = 1000000000") != std::string::npos);   // the flags, not scenario keys
  CHECK(r.err.find("analysis.") == std::string::npos);
  r = analyze({"cli_bad.txt", "--frobnicate", "1"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--frobnicate") != std::string::npos);
  r = analyze({".", "--box", "0", "1", "0", "1", "0", "1"});
  CHECK(r.status == 2);
  CHECK(r.err.find("file = .: is a folder, not a packing file") != std::string::npos);
  // --density is only for --gravity's m g; a file without forces gets a warning that --gravity does nothing.
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "0", "1", "--density", "7870"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--density = 7870: only used with --gravity") != std::string::npos);
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "0", "1", "--gravity", "0", "0", "-9.81", "--out", "cli_g_out"});
  CHECK(r.status == 0);
  CHECK(r.err.find("holds no forces: --gravity changes nothing") != std::string::npos);
  // A pack run's folder holds its own analysis: not written over.
  std::filesystem::create_directories("cli_pack_run");
  write("cli_pack_run/scenario.toml", "name = \"x\"\n");
  r = analyze({"cli_bad.txt", "--box", "0", "1", "0", "1", "0", "1", "--out", "cli_pack_run"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--out = cli_pack_run: holds a dempack pack run (its scenario.toml)") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists("cli_pack_run/summary.json"));
  r = analyze({"no_such_file.txt", "--box", "0", "1", "0", "1", "0", "1"});
  CHECK(r.status == 2);
  CHECK(r.err.find("no_such_file.txt") != std::string::npos);
  std::filesystem::remove("cli_bad.txt");
}
