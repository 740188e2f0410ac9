// The study's parts without running anything: Student t quantiles against the t distribution
// itself, replicate estimates, the paper's tables, the grid and its TOML form, the JSON reader.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <dempack/analysis/analysis_version.hpp>
#include <dempack/core/text.hpp>
#include <dempack/io/json.hpp>
#include <dempack/io/study.hpp>
#include <dempack/study/paper_tables.hpp>
#include <dempack/study/report.hpp>
#include <dempack/study/statistics.hpp>
#include <dempack/study/time_left.hpp>

using dempack::InputError;
using dempack::Study;
using dempack::Scenario;

namespace {

/// P(T <= t) for Student's t with n degrees of freedom, by Simpson integration of its density
/// (an independent check of the tabulated quantiles).
double t_cdf(double t, double n) {
  const double c = std::exp(std::lgamma((n + 1) / 2) - std::lgamma(n / 2)) / std::sqrt(n * M_PI);
  const auto pdf = [&](double x) { return c * std::pow(1 + x * x / n, -(n + 1) / 2); };
  const int steps = 200000;
  const double h = t / steps;
  double s = pdf(0) + pdf(t);
  for (int k = 1; k < steps; ++k) s += (k % 2 ? 4 : 2) * pdf(k * h);
  return 0.5 + s * h / 3;
}

std::string error_of(const std::string& toml) {
  try {
    Study::parse_toml(toml, "test.toml", ".").runs();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("student_t_975 is the 0.975 quantile of Student's t") {
  for (std::size_t dof : {1, 2, 3, 5, 10, 29, 30, 31, 40, 100}) {
    CAPTURE(dof);
    const double t = dempack::study::student_t_975(dof);
    CHECK(t_cdf(t, static_cast<double>(dof)) == doctest::Approx(0.975).epsilon(2e-6));
  }
  CHECK(std::isnan(dempack::study::student_t_975(0)));
}

TEST_CASE("estimate: mean, sample standard deviation and the t interval, NaN left out") {
  const auto e = dempack::study::estimate({1.0, 2.0, NAN, 3.0});
  CHECK(e.count == 3);
  CHECK(e.mean == doctest::Approx(2.0));
  CHECK(e.std_dev == doctest::Approx(1.0));
  CHECK(e.half_width == doctest::Approx(4.302652730 / std::sqrt(3.0)));
  const auto one = dempack::study::estimate({0.5});
  CHECK(one.mean == 0.5);
  CHECK(std::isnan(one.half_width));
  CHECK(dempack::study::estimate({}).count == 0);
}

TEST_CASE("estimate: replicates that agree exactly are tied, with no interval and no difference in CIs") {
  // Two coordination numbers of 1000-sphere beds that repeat (Z moves in steps of 2/N), and three
  // RDF peaks in the same bin whose mean rounds (a spread of 1.3e-16, from results.csv).
  const auto z = dempack::study::estimate({4.76, 4.76});
  CHECK(z.tied());
  CHECK(z.std_dev == 0);
  CHECK(std::isnan(z.half_width));
  CHECK(std::isnan(dempack::study::detail::diff_over_ci(z, 5.12)));
  const auto peak = dempack::study::estimate({1.01, 1.01, 1.0100000000000002});
  CHECK(peak.tied());
  CHECK(std::isnan(peak.half_width));
  CHECK(peak.mean == doctest::Approx(1.01));
  const auto spread = dempack::study::estimate({4.4, 4.5, 4.6});
  CHECK_FALSE(spread.tied());
  CHECK(dempack::study::detail::diff_over_ci(spread, 4.0) ==
        doctest::Approx(0.5 / (4.302652730 * 0.1 / std::sqrt(3.0))));   // (mean - paper) / half-width
  CHECK_FALSE(dempack::study::estimate({0.5}).tied());   // one run: no interval, but nothing tied
  using dempack::study::detail::md_cell;
  CHECK(md_cell(z, 5.12, 3, 3) == "4.76 (n = 2/3) (2 seeds tied: no CI) (paper 5.12)");
}

TEST_CASE("differences in CIs: two significant digits below 10, whole numbers from 10 up") {
  using dempack::study::detail::ci_units;
  CHECK(ci_units(-0.537) == "-0.54");
  CHECK(ci_units(9.94) == "9.9");
  CHECK(ci_units(-10.3) == "-10");
  CHECK(ci_units(-240.4) == "-240");
  CHECK(ci_units(73012.0) == "73012");
}

TEST_CASE("the report names the finished runs analysed by an older dempack") {
  const auto runs = Study::paper_grid().runs();
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  records[0] = dempack::study::RunRecord{};   // no "version" in its analysis: version 1
  records[1] = dempack::study::RunRecord{};
  records[1]->analysis_version = dempack::analysis::analysis_version;
  const std::string warning = dempack::study::detail::older_analyses(runs, records);
  CHECK(warning.find("1 finished run(s)") == 0);
  CHECK(warning.find(runs[0].folder) != std::string::npos);
  CHECK(warning.find(runs[1].folder) == std::string::npos);
  records[0].reset();   // unfinished runs are not records
  CHECK(dempack::study::detail::older_analyses(runs, records).empty());
}

TEST_CASE("the report says which contact factor the coordination numbers used") {
  using dempack::study::RunRecord;
  using dempack::study::detail::contact_factor_used;
  std::vector<std::optional<RunRecord>> records(4);
  CHECK(contact_factor_used(records) == "no finished run records it (the default is 1.01)");
  records[0] = RunRecord{};   // an older summary without analysis.options.contact_factor
  records[1] = RunRecord{};
  records[1]->contact_factor = 1.01;
  records[2] = RunRecord{};
  records[2]->contact_factor = 1.01;
  CHECK(contact_factor_used(records) == "1.01 in every finished run that records it");
  records[3] = RunRecord{};
  records[3]->contact_factor = 1.05;
  CHECK(contact_factor_used(records) == "not the same in every run (1.01, 1.05): results.csv gives each run's");
}

TEST_CASE("the older-analyses warning names five runs and counts the rest") {
  const auto runs = Study::paper_grid().runs();
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  for (std::size_t k = 0; k < 7; ++k) records[k] = dempack::study::RunRecord{};   // version 1
  const std::string warning = dempack::study::detail::older_analyses(runs, records);
  CHECK(warning.find("7 finished run(s)") == 0);
  CHECK(warning.find(runs[4].folder + ", and 2 more") != std::string::npos);
  CHECK(warning.find(runs[5].folder) == std::string::npos);
}

TEST_CASE("the older-analyses warning says a value is left out only where the cells leave one out") {
  const auto runs = Study::paper_grid().runs();
  const auto find = [&](const std::string& cohesion) {
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (runs[k].scenario.model.cohesion == cohesion) return k;
    FAIL("no run with cohesion " << cohesion);
    return runs.size();
  };
  const std::size_t vdw = find("sjkr+vdw"), none = find("none"), sjkr = find("sjkr");
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  records[none] = dempack::study::RunRecord{};   // version 1, no van der Waals: nothing left out
  records[sjkr] = dempack::study::RunRecord{};
  std::string warning = dempack::study::detail::older_analyses(runs, records);
  CHECK(warning.find("2 finished run(s)") == 0);
  CHECK(warning.find("None of these is in such a cell: every value of theirs is in the tables") != std::string::npos);
  records[vdw] = dempack::study::RunRecord{};   // version 1 with van der Waals: its net force is left out
  warning = dempack::study::detail::older_analyses(runs, records);
  CHECK(warning.find("3 finished run(s)") == 0);
  CHECK(warning.find("1 of them is: the tables leave that value of theirs out") != std::string::npos);
  // A record of another version that older_meaning() keeps whole: named, nothing said left out.
  records[none].reset();
  records[sjkr].reset();
  records[vdw]->analysis_version = dempack::analysis::analysis_version + 1;
  warning = dempack::study::detail::older_analyses(runs, records);
  CHECK(warning.find("1 finished run(s)") == 0);
  CHECK(warning.find("None of these is in such a cell") != std::string::npos);
}

TEST_CASE("a cell leaves out the net force of older analyses where van der Waals acts, and nothing else") {
  using dempack::study::detail::quantity_index;
  Study study = Study::paper_grid();
  study.replicates = 2;
  const auto runs = study.runs();
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  const auto fill = [&](std::size_t k, int version) {
    records[k] = dempack::study::RunRecord{};
    records[k]->analysis_version = version;
    records[k]->values.assign(dempack::study::quantities().size(), 0.5 + 0.01 * double(k));
  };
  // Runs 0, 1: a Hertz + sJKR + vdW cell; the first found in a grid cell without vdW.
  REQUIRE(runs[0].scenario.model.cohesion == "sjkr+vdw");
  std::size_t plain = 0;
  while (runs[plain].scenario.model.cohesion.find("vdw") != std::string::npos) ++plain;
  fill(0, 1);
  fill(1, dempack::analysis::analysis_version);
  fill(plain, 1);
  fill(plain + 1, 1);
  const auto cells = dempack::study::make_cells(study, runs, records);
  const std::size_t net = quantity_index("mean_net_force_N"), porosity = quantity_index("porosity");
  CHECK(cells[0].estimate[porosity].count == 2);
  CHECK(cells[0].estimate[net].count == 1);
  CHECK(cells[0].estimate[net].mean == doctest::Approx(0.51));
  CHECK(cells[0].left_out[net] == 1);
  const auto& other = cells[plain / 2];
  CHECK(other.estimate[net].count == 2);
  CHECK(other.left_out[net] == 0);
}

TEST_CASE("the report counts how the runs stopped and names those at the time cap") {
  const auto runs = Study::paper_grid().runs();
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  CHECK(dempack::study::detail::stop_reasons(runs, records).empty());   // nothing finished
  for (std::size_t k = 0; k < 4; ++k) {
    records[k] = dempack::study::RunRecord{};
    records[k]->stop_reason = k == 2 ? "time_cap" : "unbalanced_force+kinetic_energy";
  }
  const std::string text = dempack::study::detail::stop_reasons(runs, records);
  CHECK(text.find("unbalanced_force+kinetic_energy: 3, time_cap: 1.") != std::string::npos);
  CHECK(text.find("not met: " + runs[2].folder + " (") != std::string::npos);
  CHECK(text.find(runs[0].folder) == std::string::npos);
}

TEST_CASE("join_first: the first items, then a count of the rest") {
  using dempack::join_first;
  CHECK(join_first({}, ", ", 5).empty());
  CHECK(join_first({"a"}, ", ", 5) == "a");
  CHECK(join_first({"a", "b", "c"}, "; ", 3) == "a; b; c");
  CHECK(join_first({"a", "b", "c", "d"}, "; ", 2) == "a; b; and 2 more");
  CHECK(join_first({"a", "b"}, ", ", 0) == "and 2 more");
}

TEST_CASE("time left: from the mean of the finished runs, shared among the jobs") {
  using dempack::study::estimate_time_left;
  using dempack::study::RunningRun;
  // 4 runs took 400 s: 100 s each. One running for 30 s (60 s to its cap: the cap does not bind),
  // 3 waiting: (70 + 300) / 1 job.
  auto t = estimate_time_left(4, 400.0, {RunningRun{30.0, 60.0 * 10}}, 3, 1);
  CHECK_FALSE(t.upper_bound);
  CHECK(t.seconds == doctest::Approx(370.0));
  // Two jobs: a run past the mean has 0 left, one whose cap is near has the time to its cap; the
  // two waiting runs go to the job free first, then to the other: max(0 + 100, 20 + 100).
  t = estimate_time_left(4, 400.0, {RunningRun{150.0, 500.0}, RunningRun{10.0, 20.0}}, 2, 2);
  CHECK(t.seconds == doctest::Approx(120.0));
  // Fewer runs than jobs: as long as the longest, not the sum shared among the jobs.
  CHECK(estimate_time_left(4, 400.0, {RunningRun{10.0, 1e4}}, 0, 4).seconds == doctest::Approx(90.0));
  CHECK(estimate_time_left(0, 0.0, {RunningRun{100.0, 3600.0, 3700.0}}, 0, 4).seconds == doctest::Approx(3600.0));
  // Nothing left: zero, not unknown.
  CHECK(estimate_time_left(4, 400.0, {}, 0, 1).seconds == 0.0);
  CHECK(dempack::study::time_left_text(estimate_time_left(4, 400.0, {}, 54, 1)) == "about 1.5 h left");
}

TEST_CASE("time left: before any run finishes, an upper bound from the runs' time to their caps") {
  using dempack::study::estimate_time_left;
  using dempack::study::RunningRun;
  // Two runs, 900 and 1100 s from their caps, whole runs at their paces 1000 and 1200 s: a run
  // not started takes 1100 s at most, one after each running run; 2 jobs: max(900, 1100) + 1100.
  const auto t = estimate_time_left(0, 0.0, {RunningRun{100.0, 900.0, 1000.0}, RunningRun{100.0, 1100.0, 1200.0}}, 2, 2);
  CHECK(t.upper_bound);
  CHECK(t.seconds == doctest::Approx(2200.0));
  CHECK(dempack::study::time_left_text(t) == "at most 37 min left (to the time cap)");
  // A run resumed near its end (10 s in, 100 s to go) does not make the fresh runs short: each
  // takes a whole run, 1000 s.
  CHECK(estimate_time_left(0, 0.0, {RunningRun{10.0, 100.0, 1000.0}}, 5, 1).seconds == doctest::Approx(5100.0));
  // A run that has not reported yet, or no run at all: unknown, and said so.
  const auto unknown = estimate_time_left(0, 0.0, {RunningRun{5.0, NAN, NAN}}, 5, 1);
  CHECK(std::isnan(unknown.seconds));
  CHECK(dempack::study::time_left_text(unknown) == "time left unknown until a run reports");
  CHECK(std::isnan(estimate_time_left(0, 0.0, {}, 5, 1).seconds));
}

TEST_CASE("md_cell: a cell short of its replicates says how many it has") {
  using dempack::study::detail::md_cell;
  const auto two = dempack::study::estimate({0.44, 0.45});
  CHECK(md_cell(two, 0.454, 3, 3).find("(n = 2/3)") != std::string::npos);
  CHECK(md_cell(two, 0.454, 3, 2).find("(n = ") == std::string::npos);
  CHECK(md_cell(dempack::study::estimate({}), 0.454, 3, 3).find("no finished run") == 0);
  CHECK(md_cell(dempack::study::estimate({}), 0.454, 3, 3, "not run").find("not run (paper 0.454)") == 0);
}

TEST_CASE("md_cell: numbers keep their trailing zeros, as the paper prints them") {
  using dempack::study::detail::md_cell;
  using dempack::study::detail::short_num;
  CHECK(short_num(4.0) == "4.00");
  CHECK(short_num(0.66) == "0.660");
  CHECK(short_num(1e-6) == "1.00e-06");
  CHECK(short_num(240.0) == "240");
  CHECK(short_num(0.5, 2) == "0.50");
  CHECK(md_cell(dempack::study::estimate({3.9, 4.1}), 4.0, 3, 2).find("4.00 ± 1.3 (paper 4.00; ") == 0);
}

TEST_CASE("a table says which of its cells the study does not run, and which have no value") {
  Study study = Study::paper_grid();
  study.set_cohesion_reading("surface-energy");   // full JKR has no Hooke form: those cells are skipped
  const auto runs = study.runs();
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  std::size_t hooke = 0;
  while (runs[hooke].scenario.model.normal != "hooke") ++hooke;
  REQUIRE(runs[hooke].scenario.model.cohesion == "none");
  records[hooke] = dempack::study::RunRecord{};
  records[hooke]->values.assign(dempack::study::quantities().size(), 0.4);
  records[hooke]->values[dempack::study::detail::quantity_index("mean_net_force_N")] = NAN;
  const std::filesystem::path dir = "report_skipped_cells";
  std::filesystem::remove_all(dir);
  dempack::study::write_report(study, runs, records, dir);
  std::ifstream in(dir / "tables.md");
  const std::string tables((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(tables.find("not run (not in this study's grid)") != std::string::npos);   // Hooke + JKR
  CHECK(tables.find("n/a (not measured in its runs)") != std::string::npos);       // the NaN net force
  CHECK(tables.find("no finished run") != std::string::npos);                      // the row's other cells
  std::filesystem::remove_all(dir);
}

TEST_CASE("the embedded paper tables are data/paper_tables.csv, 180 values") {
  std::ifstream in(std::string(DEMPACK_SOURCE_DIR) + "/data/paper_tables.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string file = ss.str();
  while (!file.empty() && file.back() == '\n') file.pop_back();
  CHECK(file == dempack::study::paper_tables_csv);
  CHECK(dempack::study::paper_values().size() == 180);
  // Spot values as printed: Table 3 (Hooke, cohesion) 100 um Gaussian, Table 4, Table 7.
  CHECK(dempack::study::paper_value("hooke", "cohesion", "100", "gaussian", "porosity").value == 0.476);
  CHECK(dempack::study::paper_value("hertz", "none", "120", "uniform", "coordination_number").value == 5.50);
  CHECK(dempack::study::paper_value("hooke", "none", "85", "uniform", "mean_net_contact_force_N").value == 5.46e-7);
  CHECK(std::isnan(dempack::study::paper_value("hertz", "jkr", "75", "monosized", "porosity").value));
}

TEST_CASE("the paper's grid: 60 scenarios with the paper's cohesion per model") {
  const Study s = Study::paper_grid();
  const auto runs = s.runs();
  REQUIRE(runs.size() == 60);
  std::set<std::string> folders;
  for (const auto& r : runs) folders.insert(r.folder);
  CHECK(folders.size() == 60);
  CHECK(runs.front().folder == "radius75_monosized_hertz_cohesion_rep1");
  CHECK(runs.back().folder == "radius120_gaussian_hooke_none_rep1");
  for (const auto& r : runs) {
    CAPTURE(r.folder);
    CHECK(r.scenario.particles.count == 4500);
    CHECK(r.scenario.name == r.folder);
    const std::string& normal = r.scenario.model.normal;
    const std::string& cohesion = r.scenario.model.cohesion;
    if (r.folder.find("_none_") != std::string::npos) CHECK(cohesion == "none");
    else CHECK(cohesion == (normal == "hooke" ? "sjkr" : "sjkr+vdw"));
  }
  CHECK(runs[12].scenario.particles.mean_radius == 85e-6);   // 2nd radius after 3 x 2 x 2 runs
  CHECK(std::string(to_string(runs[4].scenario.particles.distribution)) == "uniform");
}

TEST_CASE("replicates: K seeds per grid point, innermost") {
  Study s = Study::paper_grid();
  s.replicates = 3;
  const auto runs = s.runs();
  REQUIRE(runs.size() == 180);
  CHECK(runs[0].folder == "radius75_monosized_hertz_cohesion_rep1");
  CHECK(runs[2].folder == "radius75_monosized_hertz_cohesion_rep3");
  CHECK(runs[2].scenario.particles.seed == runs[0].scenario.particles.seed + 2);
  CHECK(runs[3].value != runs[2].value);
}

TEST_CASE("a study's TOML form reads back to the same study") {
  for (bool quick : {false, true}) {
    Study s = Study::paper_grid();
    if (quick) s.make_quick();
    s.replicates = 2;
    const std::string text = s.to_toml();
    const Study back = Study::parse_toml(text, "round trip", ".");
    CHECK(back.to_toml() == text);
    const auto a = s.runs(), b = back.runs();
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k].scenario.to_toml() == b[k].scenario.to_toml());
  }
}

TEST_CASE("--reading: the surface-energy reading is Hertz + full JKR at 0.28 J/m^2, with no Hooke cells, and both runs the two") {
  Study s = Study::paper_grid();
  s.set_cohesion_reading("surface-energy");
  CHECK(s.name == "paper-surface-energy");
  const auto runs = s.runs();
  // 5 radii x 3 distributions x (hertz: jkr, none; hooke: none).
  REQUIRE(runs.size() == 45);
  std::size_t jkr = 0;
  for (const auto& r : runs) {
    CAPTURE(r.folder);
    if (r.scenario.model.cohesion == "jkr") {
      ++jkr;
      CHECK(r.scenario.model.normal == "hertz");
      CHECK(r.scenario.material.surface_energy == 0.28);
      CHECK(r.folder.find("_hertz_jkr_") != std::string::npos);
    } else {
      CHECK(r.scenario.model.cohesion == "none");
    }
  }
  CHECK(jkr == 15);
  // The skip survives the TOML round trip.
  const std::string text = s.to_toml();
  CHECK(text.find("skip = [\"model=hooke\"]") != std::string::npos);
  CHECK(Study::parse_toml(text, "round trip", ".").runs().size() == 45);

  Study both = Study::paper_grid();
  both.set_cohesion_reading("both");
  CHECK(both.runs().size() == 75);
  Study liggghts = Study::paper_grid();
  liggghts.set_cohesion_reading("liggghts");
  CHECK(liggghts.to_toml() == Study::paper_grid().to_toml());
  CHECK_THROWS_AS(Study::paper_grid().set_cohesion_reading("dmt"), InputError);
}

TEST_CASE("grid points whose labels join to the same folder name are refused") {
  // Labels may hold '_', the folders' separator: x_y + z and x + y_z both give x_y_z.
  const char* text = R"(name = "clash"
[[axis]]
name = "a"
[[axis.condition]]
label = "x_y"
set = []
[[axis.condition]]
label = "x"
set = []
[[axis]]
name = "b"
[[axis.condition]]
label = "z"
set = []
[[axis.condition]]
label = "y_z"
set = []
)";
  const Study s = Study::parse_toml(text, "clash.toml", ".");
  CHECK_THROWS_WITH_AS(s.runs(), doctest::Contains("x_y_z_rep1"), InputError);
}

TEST_CASE("axis_setting names the condition that sets a key, in its set or its when") {
  const Study s = Study::paper_grid();
  for (const auto& r : s.runs()) {
    CHECK(s.axis_setting("model.normal", r.value).find("model=") == 0);
    CHECK(s.axis_setting("model.cohesion", r.value).find("cohesion=") == 0);   // "none" in its set, "cohesion" in its when
    CHECK(s.axis_setting("run.dt", r.value).empty());
  }
  Study jkr = Study::paper_grid();
  jkr.set_cohesion_reading("surface-energy");
  // At a grid point, only what applies there: the JKR condition's surface energy is set at its
  // own points, not at the no-cohesion ones.
  bool at_jkr = false, at_none = false;
  for (const auto& r : jkr.runs()) {
    const bool set_here = !jkr.axis_setting("material.surface_energy", r.value).empty();
    (r.scenario.model.cohesion == "jkr" ? at_jkr : at_none) |= set_here;
  }
  CHECK(at_jkr);
  CHECK_FALSE(at_none);
}

TEST_CASE("a condition's override written with blanks around '=' sets, and is found setting, its key") {
  const std::string text = R"(name = "blanks"
base = "paper"
[[axis]]
name = "cohesion"
[[axis.condition]]
label = "weak"
set = [" model.cohesion = sjkr "]
[[axis]]
name = "radius"
key = " particles.mean_radius "
values = [8e-5]
)";
  const Study s = Study::parse_toml(text, "blanks.toml", ".");
  CHECK(Scenario::override_key(" model.cohesion = sjkr ") == "model.cohesion");
  CHECK(Scenario::override_key("run.dt") == "run.dt");   // no '=': the whole text is the key
  CHECK(s.axes.back().key == "particles.mean_radius");
  const auto runs = s.runs();
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].scenario.model.cohesion == "sjkr");
  CHECK(runs[0].scenario.particles.mean_radius == 8e-5);
  CHECK(s.axis_setting("model.cohesion", runs[0].value) == "cohesion=weak");
}

TEST_CASE("a skip naming no axis or value is refused, naming the condition") {
  Study s = Study::paper_grid();
  s.axes.back().values.front().skip = {"model=hook"};
  CHECK_THROWS_WITH_AS(s.runs(), doctest::Contains("skip"), InputError);
  s.axes.back().values.front().skip = {"shape=cube"};
  CHECK_THROWS_WITH_AS(s.runs(), doctest::Contains("names no axis"), InputError);
}

TEST_CASE("--quick keeps the bed depth: the box shrinks with the square root of the count") {
  Study s = Study::paper_grid();
  s.make_quick();
  const auto runs = s.runs();
  const auto& sc = runs.front().scenario;
  CHECK(sc.particles.count == 200);
  CHECK(sc.box.x == doctest::Approx(6e-3 * std::sqrt(200.0 / 4500.0)));
  CHECK(sc.material.young_modulus == doctest::Approx(dempack::Scenario::paper().material.young_modulus / 400));
  CHECK(sc.wall_material.young_modulus == sc.material.young_modulus);
  CHECK(s.physics_note.find("not the paper's physics") != std::string::npos);
}

TEST_CASE("bad study files are refused, naming the key") {
  const std::string axis = "[[axis]]\nname = \"r\"\nkey = \"particles.mean_radius\"\nvalues = [75e-6]\n";
  CHECK(error_of("nmae = \"x\"\n" + axis).find("nmae") != std::string::npos);
  CHECK(error_of("name = \"x\"\n").find("axis") != std::string::npos);
  CHECK(error_of("[[axis]]\nname = \"r\"\nkey = \"particles.mean_radus\"\nvalues = [1.0]\n").find("particles.mean_radus") !=
        std::string::npos);
  CHECK(error_of("[[axis]]\nname = \"r\"\nkey = \"particles.mean_radius\"\nvalues = [-1.0]\n").find("particles.mean_radius") !=
        std::string::npos);
  CHECK(error_of(axis + "labels = [\"a\", \"b\"]\n").find("labels") != std::string::npos);
  CHECK(error_of("[[axis]]\nname = \"c\"\n[[axis.condition]]\nlabel = \"x\"\nset = [\"model.cohesion=none\"]\nwhen = { \"modle=hooke\" = [] }\n")
            .find("modle=hooke") != std::string::npos);
  CHECK(error_of("[[axis]]\nname = \"c\"\n[[axis.condition]]\nlabel = \"x y\"\n").find("x y") != std::string::npos);
  CHECK(error_of(axis + axis).find("names two axes") != std::string::npos);
  CHECK(error_of("replicates = 0\n" + axis).find("replicates") != std::string::npos);
  CHECK(error_of("name = \"x\"\n[[axis\n").find("malformed TOML") != std::string::npos);
  // Keys the study sets in every run itself (the override would be undone), in each place an
  // override can be written; and a seed axis under replicates, which would repeat runs.
  CHECK(error_of("set = [\"name=foo\"]\n" + axis).find("set = name=foo: is set by the study") != std::string::npos);
  CHECK(error_of("[[axis]]\nname = \"t\"\nkey = \"run.threads\"\nvalues = [1, 2]\n")
            .find("axis[1].key run.threads = run.threads=1: is set by the study") != std::string::npos);
  CHECK(error_of("[[axis]]\nname = \"c\"\n[[axis.condition]]\nlabel = \"x\"\nset = [\"output.out_dir=/tmp/y\"]\n")
            .find("axis[1].condition x.set = output.out_dir=/tmp/y: is set by the study") != std::string::npos);
  const std::string seeds = "[[axis]]\nname = \"s\"\nkey = \"particles.seed\"\nvalues = [1, 2]\n";
  CHECK(error_of("replicates = 2\n" + seeds).find("would repeat runs") != std::string::npos);
  CHECK(error_of(seeds) == "(no error)");   // one replicate: the axis is the seeds
}

TEST_CASE("json::parse reads what the writer writes") {
  namespace json = dempack::json;
  json::Value v{json::Object{}};
  v.set("a", 1.0 / 3.0);
  v.set("n", 42);
  v.set("s", "quote \" and \\ and \n");
  v.set("nan", std::nan(""));
  v.set("list", json::Array{1.5, "x", true, nullptr});
  v.set("obj", json::Object{{"k", -2e-300}});
  const json::Value back = json::parse(v.dump());
  CHECK(back.dump() == v.dump());
  CHECK(back.find("a")->number() == 1.0 / 3.0);
  CHECK(back.find("s")->string() == "quote \" and \\ and \n");
  CHECK(std::isnan(back.find("nan")->number()));
  CHECK(back.find_path({"obj", "k"})->number() == -2e-300);
  CHECK(back.find("missing") == nullptr);
  CHECK_THROWS_WITH_AS(json::parse("{\"a\": }"), doctest::Contains("byte 6"), std::runtime_error);
  CHECK_THROWS_AS(json::parse("[1, 2"), std::runtime_error);
  CHECK_THROWS_AS(json::parse("{} x"), std::runtime_error);
}

TEST_CASE("the paper's tables: each of the 180 positions holds its own cell's value and the paper's beside it") {
  // Records of the full paper grid whose every value names its cell: 1 + 1000 radius + 100
  // distribution + 10 model + cohesion (axis indices), plus 10000 per quantity. Each table CSV
  // position must decode to the cell its row (radius) and column (quantity, condition,
  // distribution) name, in the table's model, and carry that cell's printed paper value: a swapped
  // row, column, condition half or model would show here.
  const Study study = Study::paper_grid();
  const auto runs = study.runs();
  const auto axis = [&](std::string_view name) {
    for (std::size_t a = 0; a < study.axes.size(); ++a)
      if (study.axes[a].name == name) return a;
    FAIL("no axis " << name);
    return std::size_t{0};
  };
  const std::size_t ir = axis("radius"), id = axis("distribution"), im = axis("model"), ic = axis("cohesion");
  const auto& qs = dempack::study::quantities();
  const auto code = [&](const std::vector<std::size_t>& v, std::size_t q) {
    return 1.0 + 1000.0 * v[ir] + 100.0 * v[id] + 10.0 * v[im] + v[ic] + 10000.0 * q;
  };
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    records[k] = dempack::study::RunRecord{};
    records[k]->analysis_version = dempack::analysis::analysis_version;
    for (std::size_t q = 0; q < qs.size(); ++q) records[k]->values.push_back(code(runs[k].value, q));
  }
  const std::filesystem::path dir = "report_all_positions";
  std::filesystem::remove_all(dir);
  dempack::study::write_report(study, runs, records, dir);
  const auto index_of = [&](std::size_t a, std::string_view label) {
    const auto& vals = study.axes[a].values;
    for (std::size_t k = 0; k < vals.size(); ++k)
      if (vals[k].label == label) return k;
    FAIL("no value " << label);
    return std::size_t{0};
  };
  struct Table {
    const char* file;
    const char* model;
    std::vector<std::string> conditions;
    std::vector<std::string> quantities;
  };
  const std::vector<Table> tables = {
      {"table_2.csv", "hertz", {"cohesion"}, {"porosity", "coordination_number"}},
      {"table_3.csv", "hooke", {"cohesion"}, {"porosity", "coordination_number"}},
      {"table_4.csv", "hertz", {"none"}, {"porosity", "coordination_number"}},
      {"table_5.csv", "hooke", {"none"}, {"porosity", "coordination_number"}},
      {"table_6.csv", "hertz", {"cohesion", "none"}, {"mean_net_force_N"}},
      {"table_7.csv", "hooke", {"cohesion", "none"}, {"mean_net_force_N"}},
      {"table_6_per_contact.csv", "hertz", {"cohesion", "none"}, {"mean_contact_force_N"}},
      {"table_7_per_contact.csv", "hooke", {"cohesion", "none"}, {"mean_contact_force_N"}},
  };
  std::size_t positions = 0;
  for (const Table& t : tables) {
    CAPTURE(t.file);
    const auto csv = dempack::study::detail::read_csv(dir / t.file);
    REQUIRE(csv.rows.size() == 5);
    for (const auto& row : csv.rows) {
      const std::string radius = row[csv.column("radius", t.file)];
      for (const std::string& q : t.quantities)
        for (const std::string& c : t.conditions)
          for (const char* d : {"monosized", "uniform", "gaussian"}) {
            const std::string col = q + "_" + c + "_" + d;
            CAPTURE(radius);
            CAPTURE(col);
            std::vector<std::size_t> v(study.axes.size(), 0);
            v[ir] = index_of(ir, radius);
            v[id] = index_of(id, d);
            v[im] = index_of(im, t.model);
            v[ic] = index_of(ic, c);
            CHECK(std::stod(row[csv.column(col, t.file)]) == code(v, dempack::study::detail::quantity_index(q)));
            const std::string paper_q = q.rfind("mean_", 0) == 0 ? "mean_net_contact_force_N" : q;
            const double paper = dempack::study::paper_value(t.model, c, radius, d, paper_q).value;
            REQUIRE(!std::isnan(paper));
            CHECK(std::stod(row[csv.column(col + "_paper", t.file)]) == paper);
            CHECK(row[csv.column(col + "_n", t.file)] == "1");
            ++positions;
          }
    }
  }
  CHECK(positions == 5 * 3 * (4 * 2 + 4 * 2));   // 120 porosity and Z positions, 60 + 60 force readings
  std::filesystem::remove_all(dir);
}

TEST_CASE("two model values read as one paper model get a table file each") {
  // A Hertz variant beside the Hertz model: both are "hertz" to the paper's tables, so each has its
  // own Table 2 (and 4, 6), named by its label; one file would hold only the last written.
  Study study = Study::paper_grid();
  dempack::StudyValue* hertz = nullptr;
  for (auto& a : study.axes)
    if (a.name == "model")
      for (auto& v : a.values)
        if (v.label == "hertz") hertz = &v;
  REQUIRE(hertz != nullptr);
  dempack::StudyValue soft = *hertz;
  soft.label = "hertz-soft";
  soft.set.push_back("material.young_modulus=2e9");
  for (auto& a : study.axes)
    if (a.name == "model") a.values.push_back(soft);
  const auto runs = study.runs();
  std::vector<std::optional<dempack::study::RunRecord>> records(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    records[k] = dempack::study::RunRecord{};
    records[k]->analysis_version = dempack::analysis::analysis_version;
    records[k]->values.assign(dempack::study::quantities().size(), 0.5 + 0.01 * static_cast<double>(k));
  }
  const std::filesystem::path dir = "report_two_hertz";
  std::filesystem::remove_all(dir);
  dempack::study::write_report(study, runs, records, dir);
  CHECK(std::filesystem::exists(dir / "table_2_hertz.csv"));
  CHECK(std::filesystem::exists(dir / "table_2_hertz-soft.csv"));
  CHECK(std::filesystem::exists(dir / "table_6_hertz-soft_per_contact.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "table_2.csv"));
  CHECK(std::filesystem::exists(dir / "table_3.csv"));   // Hooke is alone
  std::filesystem::remove_all(dir);
}

TEST_CASE("a key set twice, in one list or by two axes at one grid point, is refused, naming both") {
  const std::string radius = "[[axis]]\nname = \"r\"\nkey = \"particles.mean_radius\"\nvalues = [75e-6, 85e-6]\n";
  // Two axes of one key: every run would be the second's, under the first's label.
  CHECK(error_of(radius + "[[axis]]\nname = \"r2\"\nkey = \"particles.mean_radius\"\nvalues = [1e-4]\n") ==
        "axis r2 = 1e-04: sets particles.mean_radius, which r=7.5e-05 sets too, in run r7.5e-05_r21e-04_rep1: one of "
        "them would be silently undone; set each key in one axis");
  // A condition of one axis setting another axis's key, only where its `when` holds.
  const std::string dt = "[[axis]]\nname = \"dt\"\nkey = \"run.dt\"\nvalues = [1e-8]\n";
  const std::string fine = "[[axis]]\nname = \"x\"\n[[axis.condition]]\nlabel = \"fine\"\nset = []\n"
                           "when = { \"dt=1e-08\" = [\"run.dt=2e-9\"] }\n";
  CHECK(error_of(dt + fine).find("axis x = fine: sets run.dt, which dt=1e-08 sets too") != std::string::npos);
  const std::string elsewhere = "[[axis]]\nname = \"x\"\n[[axis.condition]]\nlabel = \"fine\"\nset = []\n"
                                "when = { \"r=8.5e-05\" = [\"run.dt=2e-9\"] }\n";
  CHECK(error_of(radius + elsewhere) == "(no error)");   // no other axis sets run.dt
  // A condition's `when` refines its own `set`: the paper grid's Hooke cohesion is allowed.
  CHECK_NOTHROW(Study::paper_grid().runs());
  // The study's own set applies in order (what --quick, --reduced and --set append to it): a key
  // named again there is the later value, and the study.toml a study writes reads back.
  const Study repeated = Study::parse_toml("set = [\"run.dt=5e-9\", \"particles.count=120\", \"run.dt=2e-9\"]\n" + radius,
                                           "test.toml", ".");
  CHECK(repeated.runs().front().scenario.run.dt == 2e-9);
  Study quick = Study::paper_grid();
  quick.make_quick();
  quick.set.push_back("run.max_time=0.1");   // as --set after --quick
  CHECK(Study::parse_toml(quick.to_toml(), "study.toml", ".").runs().front().scenario.run.max_time == 0.1);
  // An axis value's list naming a key twice.
  CHECK(error_of("[[axis]]\nname = \"c\"\n[[axis.condition]]\nlabel = \"x\"\nset = [\"particles.count=120\", "
                 "\"particles.count=100\"]\n")
            .find("axis[1].condition x.set = particles.count=100: sets particles.count a second time") !=
        std::string::npos);
  CHECK(error_of(radius + "[[axis]]\nname = \"c\"\n[[axis.condition]]\nlabel = \"x\"\nset = []\n"
                          "when = { \"r=7.5e-05\" = [\"run.dt=5e-9\", \"run.dt=2e-9\"] }\n")
            .find("when.r=7.5e-05 = run.dt=2e-9: sets run.dt a second time") != std::string::npos);
}
