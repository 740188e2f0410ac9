// analyze_and_write: the files a packing run and `dempack analyze` leave, and the JSON object.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <dempack/analysis/report.hpp>

#include "analysis/lattices.hpp"

using namespace dempack;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream is(p);
  std::ostringstream os;
  os << is.rdbuf();
  return os.str();
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST_CASE("report: analyze_and_write writes the tables and returns the analysis object") {
  analysis::Packing p = test::lattice(test::Lattice::face_centred, 4, 1e-3);
  // Made-up contact records so that the force tables appear, one tensile (held by cohesion) so
  // that the signed tables have both sides.
  p.contacts = std::vector<analysis::ContactRecord>{
      {0, 1, 2e-6, Vec3(0, 0, 2e-6)}, {2, 3, -5e-7, Vec3(0, 0, -5e-7)}, {0, -5, 1e-6, Vec3(0, 0, 1e-6)}};
  const std::filesystem::path dir = "report_test_out";
  std::filesystem::remove_all(dir);
  analysis::AnalysisOptions o;
  const json::Value v = analysis::analyze_and_write(p, o, dir);
  for (const char* f : {"coordination_distribution.csv", "solid_fraction_profile.csv", "rdf.csv", "particles.csv",
                        "force_distribution_pair.csv", "force_distribution_wall.csv", "net_force_distribution.csv",
                        "force_distribution_pair_signed.csv", "force_distribution_wall_signed.csv"}) {
    CAPTURE(std::string(f));
    CHECK(std::filesystem::exists(dir / f));
  }
  const std::string rdf = slurp(dir / "rdf.csv");
  CHECK(rdf.rfind("r_lo_m,r_hi_m,r_mid_m,r_over_d,g,g_ideal,pairs,g_centres\n", 0) == 0);
  CHECK(lines(rdf) == 1 + 250);   // 5 d in bins of 0.02 d
  CHECK(lines(slurp(dir / "particles.csv")) == 1 + p.size());
  CHECK(lines(slurp(dir / "force_distribution_pair.csv")) == 1 + o.force_bins);
  const std::string signed_pair = slurp(dir / "force_distribution_pair_signed.csv");
  CHECK(signed_pair.rfind("f_lo_N,f_hi_N,count,probability_density_per_N\n", 0) == 0);
  CHECK(lines(signed_pair) == 1 + o.force_bins);
  {   // a probability density: its integral over the bins is 1; both samples in it, split at 0
    std::istringstream rows(signed_pair);
    std::string row;
    std::getline(rows, row);
    double integral = 0, tensile = 0, compressive = 0;
    while (std::getline(rows, row)) {
      double lo, hi, count, density;
      char comma;
      std::istringstream cells(row);
      cells >> lo >> comma >> hi >> comma >> count >> comma >> density;
      integral += density * (hi - lo);
      (hi <= 0 ? tensile : compressive) += count;
      CHECK((hi <= 0 || lo >= 0));   // no bin straddles 0
    }
    CHECK(tensile == 1);
    CHECK(compressive == 1);
    CHECK(integral == doctest::Approx(1.0).epsilon(1e-9));   // the CSV's 12 digits
  }
  const json::Value* pair = v.find("forces") ? v.find("forces")->find("pair") : nullptr;
  REQUIRE(pair != nullptr);
  CHECK(pair->find("tensile")->number() == 1);
  CHECK(pair->find("min_signed_normal_force_N")->number() == -5e-7);
  CHECK(pair->find("max_signed_normal_force_N")->number() == 2e-6);
  CHECK(pair->find("mean_signed_normal_force_N")->number() == doctest::Approx(7.5e-7).epsilon(1e-12));
  // Every table written is one the programs know as the analysis's own (analysis::table_files).
  for (const json::Value& f : v.find("files")->array()) {
    CAPTURE(f.string());
    CHECK(std::count(std::begin(analysis::table_files), std::end(analysis::table_files), f.string()) == 1);
  }
  const std::string json = v.dump();
  for (const char* key : {"\"coordination\"", "\"porosity\"", "\"bulk\"", "\"bed\"", "\"h_bed_m\"", "\"rdf\"",
                          "\"forces\"", "\"paper_comparable\"", "\"mean_contact_force_N\"",
                          "\"mean_net_force_per_particle_N\"", "\"files\""}) {
    CAPTURE(std::string(key));
    CHECK(json.find(key) != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("report: without forces only the geometric tables are written") {
  const analysis::Packing p = test::lattice(test::Lattice::simple_cubic, 4, 1e-3);
  const std::filesystem::path dir = "report_test_geometry";
  std::filesystem::remove_all(dir);
  const json::Value v = analysis::analyze_and_write(p, {}, dir);
  CHECK_FALSE(std::filesystem::exists(dir / "force_distribution_pair.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "net_force_distribution.csv"));
  CHECK(v.dump().find("\"contact_records\": false") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("report: a table that cannot be written throws, naming it, and leaves no part of it") {
  // A folder where the table's temporary would go stands in for a full disk: the write fails, and
  // a run must not then write a summary that reads as finished.
  const analysis::Packing p = test::lattice(test::Lattice::simple_cubic, 4, 1e-3);
  const std::filesystem::path dir = "report_test_unwritable";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "rdf.csv.tmp");
  CHECK_THROWS_WITH_AS(analysis::analyze_and_write(p, {}, dir), doctest::Contains("analysis table"), std::runtime_error);
  CHECK_FALSE(std::filesystem::exists(dir / "rdf.csv"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("report: invalid options and packings are refused with the field named") {
  const analysis::Packing p = test::lattice(test::Lattice::simple_cubic, 3, 1.0);
  const auto field_of = [&](const analysis::AnalysisOptions& o) {
    try {
      analysis::analyze(p, o);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(none)");
  };
  analysis::AnalysisOptions o;
  o.margin_diameters = -1;
  CHECK(field_of(o) == "analysis.margin_diameters");
  o = {};
  o.rdf_bin_diameters = 0;
  CHECK(field_of(o) == "analysis.rdf_bin_diameters");
  o = {};
  o.contact_factor = 0.9;
  CHECK(field_of(o) == "analysis.contact_factor");
  o.contact_factor = 2.5;   // past any first neighbour shell
  CHECK(field_of(o) == "analysis.contact_factor");
  o = {};
  o.rdf_bin_diameters = o.rdf_max_diameters;
  CHECK(field_of(o) == "analysis.rdf_bin_diameters");
  // A front end names the options by its own keys.
  analysis::AnalysisOptionNames flags;
  flags.rdf_bin_diameters = "--rdf-bin";
  flags.rdf_max_diameters = "--rdf-max";
  CHECK_THROWS_WITH_AS(o.validate(flags), "--rdf-bin = 5: must be in (0, --rdf-max)", InputError);
  o.rdf_bin_diameters = 1e-6;
  CHECK_THROWS_WITH_AS(o.validate(flags), "--rdf-bin = 1e-06: gives more than 1e6 bins of g(r) up to --rdf-max = 5",
                       InputError);

  analysis::Packing bad = p;
  bad.radius[4] = -1;
  CHECK_THROWS_WITH_AS(analysis::analyze(bad, {}), doctest::Contains("radius"), InputError);
  bad = p;
  bad.position[2].x() = 7.0;   // outside [0, 3]
  CHECK_THROWS_WITH_AS(analysis::analyze(bad, {}), doctest::Contains("outside the box"), InputError);
}

// What the study's tables read: the paper_comparable numbers, checked by value on a lattice whose
// answers are known. A 4 x 4 x 4 simple-cubic block of touching spheres: the bed porosity is the
// lattice's 1 - pi/6 exactly (h_bed is the top face, porosity.hpp); 3 x 3 x 4 x 4 = 144 touching
// pairs over 64 spheres give Z = 4.5. Two made-up records: a pair force of 2e-6 N on sphere 0 (so
// -2e-6 N on sphere 1) and a floor force of 1e-6 N on sphere 0: mean |F| over pair contacts 2e-6 N,
// net forces 3e-6 N and 2e-6 N, the mean over the 64 spheres 5e-6 / 64 N.
TEST_CASE("report: paper_comparable holds the bed porosity, Z over all spheres and the force means, by value") {
  analysis::Packing p = test::lattice(test::Lattice::simple_cubic, 4, 1e-3);
  REQUIRE(p.size() == 64);
  p.contacts = std::vector<analysis::ContactRecord>{{0, 1, 2e-6, Vec3(0, 0, 2e-6)}, {0, -5, 1e-6, Vec3(0, 0, 1e-6)}};
  const std::filesystem::path dir = "report_test_values";
  std::filesystem::remove_all(dir);
  const json::Value v = analysis::analyze_and_write(p, {}, dir);
  const auto number = [&](std::initializer_list<std::string_view> path) {
    const json::Value* x = v.find_path(path);
    REQUIRE(x != nullptr);
    return x->number();
  };
  CHECK(number({"paper_comparable", "porosity"}) == doctest::Approx(1 - pi / 6).epsilon(1e-12));
  CHECK(number({"paper_comparable", "porosity"}) == number({"porosity", "bed", "porosity"}));
  CHECK(number({"paper_comparable", "coordination_number"}) == doctest::Approx(4.5).epsilon(1e-15));
  CHECK(number({"coordination", "pair_contacts"}) == 144);
  CHECK(number({"coordination", "rattlers"}) == 0);   // a corner sphere has 3 contacts
  CHECK(number({"paper_comparable", "mean_contact_force_N"}) == doctest::Approx(2e-6).epsilon(1e-15));
  CHECK(number({"paper_comparable", "mean_net_force_per_particle_N"}) == doctest::Approx(5e-6 / 64).epsilon(1e-15));
  std::filesystem::remove_all(dir);
}
