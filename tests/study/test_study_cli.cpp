// `dempack study` end to end: the run list, bad input refused before any work, a --quick subset
// with every table and figure, shards plus a merge equal to one run, and an interrupted study
// that continues to the same bits.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <sys/file.h>
#include <unistd.h>

#include "support/run_dempack.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using dempack::test::read_text;
using dempack::test::run_dempack;

namespace {

/// 2 models x 2 cohesion conditions x 2 replicates of a 40-sphere bed that lands in 1.2 ms. Softened
/// as --quick is (Young's modulus / 400, so that dt = 2e-7 s is stable): 8000 steps a run, not
/// 160000. These tests check how a study runs, resumes and reports, not the physics, and under the
/// sanitizers the stiff bed cost CI minutes.
const char* tiny_study = R"(name = "tiny"
base = "default"
set = ["particles.count=40", "box.x=0.6e-3", "box.y=0.6e-3", "run.gravity=2000", "run.max_time=0.0016",
       "material.young_modulus=5e8", "wall_material.young_modulus=5e8", "run.dt=2e-7",
       "output.snapshot_every_steps=0", "output.progress_every_steps=2000"]
replicates = 2

[[axis]]
name = "model"
key = "model.normal"
values = ["hertz", "hooke"]

[[axis]]
name = "cohesion"
[[axis.condition]]
label = "cohesion"
set = ["model.cohesion=sjkr+vdw"]
when = { "model=hooke" = ["model.cohesion=sjkr"] }
[[axis.condition]]
label = "none"
set = ["model.cohesion=none"]
)";

std::string write_tiny(const std::string& name) {
  const std::string file = name + ".toml";
  std::ofstream(file) << tiny_study;
  return file;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// A CSV file as rows of column name -> cell.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  const auto all = lines(read_text(p.string()));
  std::vector<std::map<std::string, std::string>> rows;
  if (all.empty()) return rows;
  const auto header = cells(all[0]);
  for (std::size_t k = 1; k < all.size(); ++k) {
    const auto c = cells(all[k]);
    std::map<std::string, std::string> row;
    for (std::size_t j = 0; j < header.size(); ++j) row[header[j]] = j < c.size() ? c[j] : "";
    rows.push_back(row);
  }
  return rows;
}

/// results.csv without the columns that measure wall time.
std::string results_without_timing(const fs::path& dir) {
  std::string out;
  for (auto row : read_csv(dir / "results.csv")) {
    row.erase("wall_seconds");
    for (const auto& [k, v] : row) out += k + "=" + v + ";";
    out += "\n";
  }
  return out;
}

/// As the program looks for it (examples/dempack/figures.hpp): Debian's python3 first.
bool matplotlib_present() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

bool is_png(const fs::path& p) {
  const std::string t = read_text(p.string());
  return t.size() > 10000 && t.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

}  // namespace

TEST_CASE("study --print lists the paper's 60 runs, and --only and --shard select disjoint shares") {
  const auto all = run_dempack("study", {"--print"});
  REQUIRE(all.status == 0);
  const auto rows = lines(all.out);
  REQUIRE(rows.size() == 61);   // a header line and 60 runs
  CHECK(rows[1] == "1 radius75_monosized_hertz_cohesion_rep1 seed 1");

  const auto hooke = run_dempack("study", {"--print", "--only", "model=hooke", "--only", "radius=75", "--only", "radius=120"});
  REQUIRE(hooke.status == 0);
  CHECK(lines(hooke.out).size() == 1 + 12);
  const auto by_key = run_dempack("study", {"--print", "--only", "particles.mean_radius=7.5e-5", "--replicates", "2"});
  REQUIRE(by_key.status == 0);
  CHECK(lines(by_key.out).size() == 1 + 24);

  std::map<std::string, int> seen;
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const auto r = run_dempack("study", {"--print", "--shard", shard});
    REQUIRE(r.status == 0);
    const auto l = lines(r.out);
    CHECK(l.size() == 1 + 20);
    for (std::size_t k = 1; k < l.size(); ++k) ++seen[l[k]];
  }
  CHECK(seen.size() == 60);
  for (const auto& [run, count] : seen) CHECK(count == 1);
}

TEST_CASE("examples/slurm/study_array.sbatch runs the task's shard, of the array's size or of SHARDS") {
  const std::string script = std::string(DEMPACK_SOURCE_DIR) + "/examples/slurm/study_array.sbatch";
  // What a task of `sbatch --array=...` sees, with --print so that nothing runs.
  const auto task = [&](const std::string& env) {
    const std::string cmd = env + " DEMPACK=" + dempack::test::shell_quote(dempack::test::dempack_program()) + " bash " +
                            dempack::test::shell_quote(script) + " --print >slurm_task.out 2>&1";
    const int status = std::system(cmd.c_str());
    return std::make_pair(status, read_text("slurm_task.out"));
  };
  const auto reference = run_dempack("study", {"--print", "--shard", "2/3"});
  REQUIRE(reference.status == 0);
  const auto share = [](const std::string& text) {   // the runs listed, without the header line
    auto l = lines(text);
    l.erase(l.begin());
    return l;
  };
  // Task 2 of --array=1-3.
  const auto [whole, whole_out] = task("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=3");
  CAPTURE(whole_out);
  REQUIRE(whole == 0);
  CHECK(whole_out.find("runs/study-shards/shard2/") != std::string::npos);
  CHECK(share(whole_out) == share(reference.out));
  // Task 2 submitted again alone (--array=2): the same share only when SHARDS gives the size.
  const auto [again, again_out] = task("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=1 SHARDS=3");
  CAPTURE(again_out);
  REQUIRE(again == 0);
  CHECK(share(again_out) == share(reference.out));
  const auto [alone, alone_out] = task("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=1");
  CHECK(alone != 0);   // --shard 2/1: refused, not a wrong share
  CHECK(alone_out.find("--shard") != std::string::npos);
}

TEST_CASE("study: bad input is refused before any work, naming the flag or field") {
  const auto check = [](std::vector<std::string> args, const std::string& names) {
    args.push_back("--out");
    args.push_back("study_refused");
    const auto r = run_dempack("study", args);
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(names) != std::string::npos);
    CHECK_FALSE(fs::exists("study_refused"));
  };
  check({"--shard", "0/3"}, "--shard");
  check({"--shard", "4/3"}, "--shard");
  check({"--only", "model=hoke"}, "hoke");
  check({"--only", "particles.colour=red"}, "particles.colour");
  // A selection that matches nothing is refused, not run as an empty study.
  check({"--only", "replicate=2"}, "replicate=2");            // K = 1
  check({"--only", "replicate=abc"}, "replicate=abc");
  check({"--only", "particles.count=5"}, "particles.count=5");   // a key no run has at that value
  check({"--shard", "2/3/4"}, "--shard");
  check({"--shard", "1/2x"}, "--shard");
  check({"--shard", "1/"}, "--shard");
  // A single-value flag given twice with two values: which one was meant is not guessed.
  check({"--shard", "1/3", "--shard", "2/3"}, "--shard = 1/3, then 2/3: given twice with different values");
  check({"--print", "--out", "elsewhere"}, "--out = elsewhere, then study_refused: given twice");
  check({"--print", "--jobs", "-1"}, "--jobs");                // --print checks what a run would
  check({"--print", "--threads", "1x"}, "--threads");
  check({"--replicates", "0"}, "--replicates");
  check({"."}, "study = .: is a folder, not a study file");
  check({"--print", "--report"}, "--print = --report: cannot be combined");
  // Keys the study sets in each run itself: an override would be silently undone.
  check({"--print", "--set", "name=foo"}, "--set = name=foo: is set by the study for each run");
  check({"--print", "--set", "output.out_dir=/tmp/x"}, "--set = output.out_dir=/tmp/x: is set by the study");
  check({"--print", "--set", "run.threads=7"}, "--set = run.threads=7: is set by the study for each run (its --threads");
  check({"--print", "--shard", "61/100"}, "--shard = 61/100: selects none of the 60 runs");
  check({"--print", "--set", "run.dt=1e-6"}, "run.dt");   // --print checks what a run would
  check({"--print", "--set", "run.dt=1e-6", "--allow-large-dt", "--merge"}, "cannot be combined with --merge");
  {
    // A folder of someone else's files is not made a study folder.
    fs::create_directories("study_foreign");
    std::ofstream("study_foreign/notes.txt") << "mine";
    const auto r = run_dempack("study", {"--quick", "--only", "radius=75", "--out", "study_foreign"});
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("--out = study_foreign: holds 'notes.txt' but no study.toml") != std::string::npos);
    CHECK_FALSE(fs::exists("study_foreign/study.toml"));
    CHECK_FALSE(fs::exists("study_foreign/scenarios"));
  }
  {
    // The way out that the time-step refusal names.
    const auto allowed = run_dempack("study", {"--print", "--set", "run.dt=1e-6", "--allow-large-dt"});
    CAPTURE(allowed.err);
    CHECK(allowed.status == 0);
  }
  check({"--set", "run.dt=1e-6"}, "dt");
  check({"--set", "particles.count=0"}, "particles.count");
  check({"--set", "particles.mean_radius=1e-4"}, "--only radius");   // an axis key: each run sets it
  // Keys a condition sets, in its `set` or its `when`: the override would be undone there.
  check({"--set", "model.cohesion=vdw"}, "condition cohesion=");
  // Blanks around '=' are read as `dempack pack --set` reads them: the same key, the same refusal.
  check({"--set", "model.cohesion = vdw"}, "condition cohesion=");
  check({"--set", " particles.mean_radius =1e-4"}, "--only radius");
  check({"--only", "cohesion=none", "--set", "model.cohesion=vdw"}, "condition cohesion=none");
  check({"--reading", "surface-energy", "--set", "material.surface_energy=0.5"}, "material.surface_energy=0.5");
  check({"--quick", "--reduced"}, "--quick");
  // A malformed or unknown override: named by the flag on the command line, by `set` in a file.
  check({"--print", "--set", "run.dt"}, "--set = run.dt: expected section.key=value");
  check({"--print", "--set", "run.bogus=1"}, "run.bogus = 1: unknown scenario key");
  for (const auto& [entry, message] : std::vector<std::pair<std::string, std::string>>{
           {"run.dt", "error: set = run.dt: expected section.key=value"},
           {"run.bogus=1", "error: set: run.bogus = 1: unknown scenario key"}}) {
    std::ofstream("bad_set_study.toml") << "name = \"b\"\nbase = \"default\"\nset = [\"" << entry
                                        << "\"]\n[[axis]]\nname = \"r\"\nkey = \"particles.mean_radius\"\nvalues = [1e-4]\n";
    check({"bad_set_study.toml", "--print"}, message);
  }
  check({"no_such_study.toml"}, "no_such_study.toml");
  std::ofstream("broken_study.toml") << "name = \"b\"\n[[axis]]\nname = \"r\"\nkey = \"particles.mean_radius\"\nvalues = [1e-4, \n";
  check({"broken_study.toml"}, "broken_study.toml");
}

TEST_CASE("study --quick on a 12-scenario subset writes every table and figure") {
  const fs::path dir = "study_quick";
  fs::remove_all(dir);
  // The 75 and 120 um rows of Hertz, both cohesion conditions; the cap is cut to 10 ms so that the
  // test also runs under the sanitizers (the tables and figures are the point, not the physics).
  const std::vector<std::string> args = {"--quick", "--only", "radius=75", "--only", "radius=120", "--only", "model=hertz",
                                         "--set", "run.max_time=0.01", "--jobs", "2", "--threads", "1", "--out", dir.string()};
  const auto r = run_dempack("study", args);
  CAPTURE(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("12 of 60 runs selected") != std::string::npos);
  CHECK(r.err.find("older dempack") == std::string::npos);   // new runs carry the current analysis version

  const std::string tables = read_text((dir / "tables.md").string());
  CHECK(tables.find("not the paper's physics") != std::string::npos);
  CHECK(tables.find("Table 2:") != std::string::npos);
  CHECK(tables.find("Table 4:") != std::string::npos);
  CHECK(tables.find("Table 6:") != std::string::npos);
  CHECK(tables.find("read as the mean force per contact") != std::string::npos);   // Table 6's second reading
  CHECK(tables.find("Table 3:") == std::string::npos);   // no Hooke run: no Hooke table
  CHECK(tables.find("(paper 0.615)") != std::string::npos);   // Table 2, 75 um monosized

  for (const char* t : {"table_2.csv", "table_4.csv", "table_6.csv", "table_6_per_contact.csv"}) {
    CAPTURE(t);
    const auto rows = read_csv(dir / t);
    REQUIRE(rows.size() == 2);   // the radii that were run
    CHECK(rows[0].at("radius") == "75");
    CHECK(rows[1].at("radius") == "120");
  }
  const auto t2 = read_csv(dir / "table_2.csv");
  const double phi = std::stod(t2[0].at("porosity_cohesion_monosized"));
  CHECK(phi > 0.2);
  CHECK(phi < 0.95);
  CHECK(t2[0].at("porosity_cohesion_monosized_paper") == "0.615");
  CHECK(t2[0].at("porosity_cohesion_monosized_n") == "1");   // the replicates behind the cell (K = 1)
  CHECK(std::stod(t2[1].at("coordination_number_cohesion_gaussian")) >= 0);
  // Both readings of Table 6 stand beside the paper's same printed value (75 um monosized, Hertz,
  // cohesion: 1.91e-7 N).
  for (const char* t : {"table_6.csv", "table_6_per_contact.csv"}) {
    CAPTURE(t);
    const auto t6 = read_csv(dir / t);
    const std::string col = std::string(t) == "table_6.csv" ? "mean_net_force_N" : "mean_contact_force_N";
    CHECK(t6[0].at(col + "_cohesion_monosized_paper") == "1.91e-07");
    CHECK(std::stod(t6[0].at(col + "_cohesion_monosized")) > 0);
  }

  const auto cells_csv = read_csv(dir / "cells.csv");
  CHECK(cells_csv.size() == 12 * 9);
  const auto results = read_csv(dir / "results.csv");
  CHECK(results.size() == 60);
  int finished = 0;
  for (const auto& row : results) {
    finished += row.at("status") == "finished";
    // Each run's coordination criterion, from its summary.json (the default f = 1.01).
    CHECK(row.at("contact_factor") == (row.at("status") == "finished" ? "1.01" : ""));
  }
  CHECK(finished == 12);
  CHECK(read_text((dir / "definitions.csv").string()).find("1.01 in every finished run") != std::string::npos);
  CHECK(read_text((dir / "tables.md").string()).find("Contact factor f of the coordination numbers: 1.01") !=
        std::string::npos);
  CHECK(read_csv(dir / "curves_rdf.csv").size() > 12 * 100);
  CHECK(read_csv(dir / "curves_force.csv").size() > 12);
  CHECK(read_text((dir / "study_info.csv").string()).find("not the paper's physics") != std::string::npos);
  CHECK(fs::exists(dir / "scenarios" / "radius75_monosized_hertz_cohesion_rep1" / "scenario.toml"));
  CHECK(fs::exists(dir / "logs" / "radius75_monosized_hertz_cohesion_rep1.log"));

  if (!matplotlib_present()) {
    MESSAGE("python3-matplotlib is not installed: the figure files are not checked");
  } else {
    for (const char* f : {"fig05_porosity", "fig06_coordination", "fig07_rdf_75um", "fig11_rdf_120um",
                          "fig12_force_75um_gaussian", "fig13_force_75um_monosized", "fig14_force_75um_uniform"}) {
      CAPTURE(f);
      CHECK(is_png(dir / "figures" / (std::string(f) + ".png")));
      CHECK(fs::exists(dir / "figures" / (std::string(f) + ".svg")));
    }
  }

  // The same command again finds everything finished and runs nothing.
  const auto again = run_dempack("study", args);
  REQUIRE(again.status == 0);
  CHECK(again.err.find("12 already finished, 0 to run") != std::string::npos);

  // A report written without drawing keeps the figures of the last one, and says that they are
  // older than its numbers (where there are figures at all).
  std::vector<std::string> report_args = args;
  report_args.insert(report_args.end(), {"--report", "--no-plots"});
  const auto report = run_dempack("study", report_args);
  CAPTURE(report.err);
  REQUIRE(report.status == 0);
  CHECK(report.err.find("--report covers every finished run of the study") != std::string::npos);   // args has --only
  const bool warned = report.err.find("figure files drawn for an earlier report") != std::string::npos;
  CHECK(warned == matplotlib_present());
  if (matplotlib_present()) CHECK(is_png(dir / "figures" / "fig05_porosity.png"));
}

TEST_CASE("study: 3 shards and a merge give the report of the study run in one go") {
  const std::string file = write_tiny("tiny_study");
  for (const char* d : {"tiny_one", "tiny_s1", "tiny_s2", "tiny_s3", "tiny_merged"}) fs::remove_all(d);
  const auto one = run_dempack("study", {file, "--out", "tiny_one", "--jobs", "2", "--threads", "1", "--no-plots"});
  CAPTURE(one.err);
  REQUIRE(one.status == 0);
  for (int i = 1; i <= 3; ++i) {
    const auto s = run_dempack("study", {file, "--shard", std::to_string(i) + "/3", "--out", "tiny_s" + std::to_string(i),
                                         "--threads", "1", "--no-plots"});
    CAPTURE(s.err);
    REQUIRE(s.status == 0);
  }
  const auto m = run_dempack("study", {"--merge", "tiny_s1", "tiny_s2", "tiny_s3", "--out", "tiny_merged", "--no-plots"});
  CAPTURE(m.err);
  REQUIRE(m.status == 0);
  for (const char* f : {"cells.csv", "curves_rdf.csv", "curves_force.csv", "tables.md", "axes.csv", "study_info.csv"}) {
    CAPTURE(f);
    CHECK(read_text((fs::path("tiny_merged") / f).string()) == read_text((fs::path("tiny_one") / f).string()));
  }
  CHECK(results_without_timing("tiny_merged") == results_without_timing("tiny_one"));
  const auto cells_csv = read_csv(fs::path("tiny_one") / "cells.csv");
  REQUIRE(!cells_csv.empty());
  CHECK(cells_csv[0].at("replicates") == "2");
  CHECK(!cells_csv[0].at("ci95_half").empty());

  // A shard alone reports only its own runs; merging two studies that differ is refused.
  // results.csv lists every run of the study; shard 1/3 finished runs 1, 4 and 7 of the 8 (round robin).
  const auto one_rows = read_csv(fs::path("tiny_one") / "results.csv");
  const auto s1_rows = read_csv(fs::path("tiny_s1") / "results.csv");
  REQUIRE(one_rows.size() == 8);
  REQUIRE(s1_rows.size() == 8);
  std::vector<std::string> s1_finished;
  for (const auto& r : s1_rows)
    if (r.at("status") == "finished") s1_finished.push_back(r.at("folder"));
  CHECK(s1_finished == std::vector<std::string>{one_rows[0].at("folder"), one_rows[3].at("folder"), one_rows[6].at("folder")});
  std::ofstream("other_study.toml") << std::string(tiny_study).replace(std::string(tiny_study).find("replicates = 2"), 14, "replicates = 1");
  const auto other = run_dempack("study", {"other_study.toml", "--out", "tiny_other", "--print"});
  REQUIRE(other.status == 0);
  fs::remove_all("tiny_other");
  fs::create_directories("tiny_other");
  std::ofstream("tiny_other/study.toml") << "name = \"tiny\"\n";
  const auto refused = run_dempack("study", {"--merge", "tiny_s1", "tiny_other", "--out", "tiny_refused"});
  CHECK(refused.status == 2);
  CHECK(refused.err.find("tiny_other") != std::string::npos);
  // A study folder holds one study: a different definition is refused there.
  const auto clash = run_dempack("study", {"other_study.toml", "--out", "tiny_one", "--no-plots"});
  CHECK(clash.status == 2);
  CHECK(clash.err.find("different study") != std::string::npos);
}

TEST_CASE("study: interrupted and started again, it finishes with the same bits") {
  const std::string file = write_tiny("tiny_study_int");
  for (const char* d : {"tiny_int", "tiny_ref"}) fs::remove_all(d);
  // The Hertz half of the tiny study, one run at a time, at dt = 1e-8 s and 2.5 times longer
  // (400000 steps a run): several seconds in all, so that a SIGINT after one second lands while a
  // run is going. Under the sanitizers the program is some ten times slower: 40000 steps a run are
  // enough.
#if defined(__SANITIZE_ADDRESS__)
  const char* max_time = "run.max_time=0.0004";
#else
  const char* max_time = "run.max_time=0.004";
#endif
  const std::vector<std::string> args = {file,   "--only", "model=hertz", "--set",      max_time, "--set", "run.dt=1e-8",
                                         "--jobs", "1",      "--threads",   "1", "--no-plots", "--out"};
  auto with_out = [&](const std::string& out) {
    auto a = args;
    a.push_back(out);
    return a;
  };
  const auto ref = run_dempack("study", with_out("tiny_ref"));
  REQUIRE(ref.status == 0);
  std::string cmd = "timeout -s INT 1 " + dempack::test::shell_quote(dempack::test::dempack_program()) + " study";
  for (const auto& a : with_out("tiny_int")) cmd.append(" ").append(dempack::test::shell_quote(a));
  cmd.append(" >/dev/null 2>tiny_int.err");
  const int st = std::system(cmd.c_str());
  CAPTURE(read_text("tiny_int.err"));
  CHECK(st != 0);   // interrupted, not finished
  // --status reads the folder: every run in one of its three states, and the counts add up.
  const auto status = [&](const std::string& out) {
    auto a = with_out(out);
    a.push_back("--status");
    return run_dempack("study", a);
  };
  const auto mid = status("tiny_int");
  CAPTURE(mid.out);
  REQUIRE(mid.status == 0);
  std::size_t finished = 0, started = 0, fresh = 0;
  for (const auto& l : lines(mid.out)) {
    if (l.front() == '#') continue;
    finished += l.find(" finished: ") != std::string::npos;
    started += l.find(" started: t = ") != std::string::npos;
    fresh += l.size() > 12 && l.compare(l.size() - 12, 12, " not started") == 0;
  }
  CHECK(finished + started + fresh == 4);
  CHECK(mid.out.find("# " + std::to_string(finished) + " finished, " + std::to_string(started) + " started, " +
                     std::to_string(fresh) + " not started\n") != std::string::npos);
  const auto again = run_dempack("study", with_out("tiny_int"));
  CAPTURE(again.err);
  REQUIRE(again.status == 0);
  CHECK(results_without_timing("tiny_int") == results_without_timing("tiny_ref"));
  const auto end = status("tiny_int");
  CHECK(end.out.find("# 4 finished, 0 started, 0 not started\n# cells: 2 of 2 with all their selected replicates "
                     "finished\n") != std::string::npos);
  // Asked of a folder that holds no study, it says so and makes nothing.
  fs::remove_all("tiny_none");
  const auto none = status("tiny_none");
  CHECK(none.out.find("# 0 finished, 0 started, 4 not started\n") != std::string::npos);
  CHECK_FALSE(fs::exists("tiny_none"));
}

TEST_CASE("study: a base scenario file relative to the study file is found again by --merge") {
  // The shards' study.toml is read again from their own folders; a base path taken relative to
  // the working directory would point nowhere from there.
  for (const char* d : {"rel_study", "rel_s1", "rel_s2", "rel_merged"}) fs::remove_all(d);
  fs::create_directories("rel_study");
  std::ofstream("rel_study/base.toml") << "[particles]\ncount = 40\n[box]\nx = 0.6e-3\ny = 0.6e-3\n";
  std::ofstream("rel_study/study.toml")
      << "name = \"rel\"\nbase = \"base.toml\"\n"
         "set = [\"run.gravity=2000\", \"run.max_time=0.0016\", \"material.young_modulus=5e8\", "
         "\"wall_material.young_modulus=5e8\", \"run.dt=2e-7\", \"output.snapshot_every_steps=0\", "
         "\"output.progress_every_steps=2000\"]\n"
         "[[axis]]\nname = \"model\"\nkey = \"model.normal\"\nvalues = [\"hertz\", \"hooke\"]\n";
  for (int i = 1; i <= 2; ++i) {
    const auto s = run_dempack("study", {"rel_study/study.toml", "--shard", std::to_string(i) + "/2", "--out",
                                         "rel_s" + std::to_string(i), "--threads", "1", "--no-plots"});
    CAPTURE(s.err);
    REQUIRE(s.status == 0);
  }
  const std::string written = read_text("rel_s1/study.toml");
  CHECK(written.find("base = \"" + fs::absolute("rel_study/base.toml").lexically_normal().string() + "\"") !=
        std::string::npos);
  const auto m = run_dempack("study", {"--merge", "rel_s1", "rel_s2", "--out", "rel_merged", "--no-plots"});
  CAPTURE(m.err);
  REQUIRE(m.status == 0);
  const auto results = read_csv(fs::path("rel_merged") / "results.csv");
  REQUIRE(results.size() == 2);
  for (const auto& row : results) CHECK(row.at("status") == "finished");

  // The study file and its base moved (a checkout moved, records restored elsewhere): the folder's
  // study.toml names the old place, and the refusal says so and how to mend it.
  fs::remove_all("rel_moved");
  fs::rename("rel_study", "rel_moved");
  const auto moved = run_dempack("study", {"rel_moved/study.toml", "--out", "rel_s1", "--threads", "1", "--no-plots"});
  CAPTURE(moved.err);
  CHECK(moved.status == 2);
  CHECK(moved.err.find("holds a different study") != std::string::npos);
  CHECK(moved.err.find("does not exist (moved?)") != std::string::npos);
  CHECK(moved.err.find(fs::absolute("rel_moved/base.toml").lexically_normal().string()) != std::string::npos);
}

TEST_CASE("study: a record made otherwise than the study defines it is refused, and left out of a report") {
  const std::string file = write_tiny("tiny_study_other");
  fs::remove_all("tiny_other");
  const std::vector<std::string> args = {file, "--only", "model=hertz", "--only", "cohesion=none", "--replicates", "1",
                                         "--threads", "1", "--no-plots", "--out", "tiny_other"};
  const auto first = run_dempack("study", args);
  CAPTURE(first.err);
  REQUIRE(first.status == 0);
  // Started again, the finished record (written with --threads 1 and its own out_dir) is its own.
  const auto again = run_dempack("study", args);
  CAPTURE(again.err);
  REQUIRE(again.status == 0);
  CHECK(again.err.find("1 already finished, 0 to run") != std::string::npos);

  // The record as another dempack might have made it: another friction coefficient.
  const fs::path scenario = fs::path("tiny_other") / "scenarios" / "hertz_none_rep1" / "scenario.toml";
  std::string text = read_text(scenario.string());
  const auto at = text.find("friction = 0.42");
  REQUIRE(at != std::string::npos);
  text.replace(at, 15, "friction = 0.30");
  std::ofstream(scenario) << text;
  // Refused before any work: the other selected run, not yet made, is not started either.
  auto both = args;
  both.erase(both.begin() + 3, both.begin() + 5);   // no --only cohesion=none: both Hertz runs
  REQUIRE(both[3] == "--replicates");
  const auto refused = run_dempack("study", both);
  CAPTURE(refused.err);
  CHECK(refused.status == 2);
  CHECK(refused.err.find("hertz_none_rep1") != std::string::npos);
  CHECK(refused.err.find("material.friction = 0.3 (expected 0.42)") != std::string::npos);
  CHECK(refused.err.find("Remove such a folder") != std::string::npos);
  CHECK(!fs::exists(fs::path("tiny_other") / "scenarios" / "hertz_cohesion_rep1"));
  // A file that cannot be read is called damaged, not another definition.
  std::ofstream(scenario) << "[run\n";
  const auto damaged = run_dempack("study", both);
  CAPTURE(damaged.err);
  CHECK(damaged.status == 2);
  CHECK(damaged.err.find("its scenario cannot be read") != std::string::npos);
  CHECK(damaged.err.find("The file is damaged or of another dempack version") != std::string::npos);
  CHECK(damaged.err.find("not as this study defines it") == std::string::npos);
  std::ofstream(scenario) << text;

  auto report_args = args;
  report_args.push_back("--report");
  const auto report = run_dempack("study", report_args);
  CAPTURE(report.err);
  REQUIRE(report.status == 0);
  CHECK(report.err.find("--report covers every finished run of the study") != std::string::npos);   // args has --only
  CHECK(report.err.find("left out of the report") != std::string::npos);
  const auto results = read_csv(fs::path("tiny_other") / "results.csv");
  bool seen = false;
  for (const auto& row : results)
    if (row.at("folder") == "hertz_none_rep1") {
      seen = true;
      CHECK(row.at("status") == "missing");
    }
  CHECK(seen);
}

TEST_CASE("scripts/embed-study-tables.py puts a report's tables between a document's markers, and refuses one without") {
  const std::string script = std::string(DEMPACK_SOURCE_DIR) + "/scripts/embed-study-tables.py";
  const auto embed = [&](const std::string& doc) {
    const std::string cmd = "/usr/bin/python3 " + dempack::test::shell_quote(script) + " " + doc +
                            " k embed_tables.md >embed.out 2>&1";
    return std::system(cmd.c_str());
  };
  std::ofstream("embed_tables.md") << "# Study 'x'\n\n2 of 4 runs finished\n\n### Table 2\n| a |\n|---|\n| 0.5 |\n";
  std::ofstream("embed_doc.md") << "intro\n<!-- begin tables: k -->\nold numbers\n<!-- end tables: k -->\noutro\n";
  const std::string expected = "intro\n<!-- begin tables: k -->\n\n2 of 4 runs finished\n\n### Table 2\n| a |\n|---|\n"
                               "| 0.5 |\n\n<!-- end tables: k -->\noutro\n";
  REQUIRE(embed("embed_doc.md") == 0);
  CHECK(read_text("embed_doc.md") == expected);
  REQUIRE(embed("embed_doc.md") == 0);   // again: the same document
  CHECK(read_text("embed_doc.md") == expected);
  const std::string without = "intro\n<!-- begin tables: other -->\n<!-- end tables: other -->\n";
  std::ofstream("embed_other.md") << without;
  CHECK(embed("embed_other.md") != 0);
  CHECK(read_text("embed.out").find("needs one '<!-- begin tables: k -->'") != std::string::npos);
  CHECK(read_text("embed_other.md") == without);
}

TEST_CASE("scripts/keep-study-records.sh keeps what a study needs to resume and report, and nothing of an unfinished run") {
  const std::string file = write_tiny("tiny_study_keep");
  for (const char* d : {"keep_src", "keep_archive", "keep_restored"}) fs::remove_all(d);
  const std::vector<std::string> args = {file, "--only", "model=hertz", "--threads", "1", "--no-plots"};
  auto with_out = [&](const std::string& out) {
    auto a = args;
    a.insert(a.end(), {"--out", out});
    return a;
  };
  const auto study = run_dempack("study", with_out("keep_src"));
  CAPTURE(study.err);
  REQUIRE(study.status == 0);
  // An interrupted run leaves a summary too, with stop_reason "signal": it must not be kept.
  const fs::path unfinished = fs::path("keep_src") / "scenarios" / "hertz_none_rep2";
  const std::string summary = read_text((unfinished / "summary.json").string());
  const auto at = summary.find("\"stop_reason\"");
  REQUIRE(at != std::string::npos);
  const auto value = summary.find('"', summary.find(':', at) + 1);
  const auto value_end = summary.find('"', value + 1);
  std::ofstream(unfinished / "summary.json") << summary.substr(0, value) << "\"signal\"" << summary.substr(value_end + 1);

  const std::string script = std::string(DEMPACK_SOURCE_DIR) + "/scripts/keep-study-records.sh";
  const std::string keep = "bash " + dempack::test::shell_quote(script) + " keep_src keep_archive >keep.out 2>&1";
  CAPTURE(read_text("keep.out"));
  REQUIRE(std::system(keep.c_str()) == 0);
  CHECK(read_text("keep.out").find("3 new or changed run(s)") != std::string::npos);
  CHECK(fs::exists("keep_archive/study.toml"));
  CHECK(!fs::exists("keep_archive/scenarios/hertz_none_rep2"));
  for (const auto& e : fs::recursive_directory_iterator("keep_archive")) {
    const std::string name = e.path().filename().string();
    CHECK_MESSAGE(name != "checkpoint.bin", e.path().string());
    CHECK_MESSAGE(e.path().extension() != ".vtp", e.path().string());
  }
  // Kept again with nothing new: nothing copied.
  REQUIRE(std::system(keep.c_str()) == 0);
  CHECK(read_text("keep.out").find("0 new or changed run(s)") != std::string::npos);
  // A kept run without its summary (a copy stopped before its end, summary.json being copied last)
  // is not kept yet: the next call copies it whole.
  const fs::path half = fs::path("keep_archive") / "scenarios" / "hertz_none_rep1";
  fs::remove(half / "summary.json");
  fs::remove(half / "rdf.csv");
  REQUIRE(std::system(keep.c_str()) == 0);
  CHECK(read_text("keep.out").find("1 new or changed run(s)") != std::string::npos);
  CHECK(fs::exists(half / "rdf.csv"));
  CHECK(fs::exists(half / "summary.json"));
  // An archive of another study is refused, and left as it was: the quick, reduced and full
  // studies name their runs alike.
  fs::remove_all("keep_other");
  fs::create_directories("keep_other");
  std::ofstream("keep_other/study.toml") << read_text("keep_src/study.toml") << "# another study\n";
  const std::string keep_other =
      "bash " + dempack::test::shell_quote(script) + " keep_src keep_other >keep_other.out 2>&1";
  CHECK(std::system(keep_other.c_str()) != 0);
  CHECK(read_text("keep_other.out").find("holds the records of another study") != std::string::npos);
  CHECK(!fs::exists("keep_other/scenarios"));
  CHECK(read_text("keep_other/study.toml").find("# another study") != std::string::npos);

  // Restored on its own, the archive gives the same report, and the study runs only the run left.
  fs::copy("keep_archive", "keep_restored", fs::copy_options::recursive);
  auto report_args = with_out("keep_restored");
  report_args.push_back("--report");
  const auto report = run_dempack("study", report_args);
  CAPTURE(report.err);
  REQUIRE(report.status == 0);
  CHECK(report.err.find("--report covers every finished run of the study") != std::string::npos);   // args has --only
  const auto source_rows = read_csv(fs::path("keep_src") / "results.csv");
  const auto restored_rows = read_csv(fs::path("keep_restored") / "results.csv");
  REQUIRE(source_rows.size() == restored_rows.size());
  for (std::size_t k = 0; k < source_rows.size(); ++k) {
    INFO(source_rows[k].at("folder"));
    if (source_rows[k].at("folder") == "hertz_none_rep2") {
      CHECK(restored_rows[k].at("status") == "missing");
      continue;
    }
    CHECK(restored_rows[k] == source_rows[k]);
  }
  const auto resumed = run_dempack("study", with_out("keep_restored"));
  CAPTURE(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK(resumed.err.find("3 already finished, 1 to run") != std::string::npos);
  CHECK(results_without_timing("keep_restored") == results_without_timing("keep_src"));
}

TEST_CASE("study: a run another process is running is skipped, and run once that process has ended") {
  const std::string file = write_tiny("tiny_study_busy");
  fs::remove_all("tiny_busy");
  const std::vector<std::string> args = {file, "--only", "model=hertz", "--replicates", "1", "--threads", "1",
                                         "--no-plots", "--out", "tiny_busy"};
  const fs::path busy = fs::path("tiny_busy") / "scenarios" / "hertz_cohesion_rep1";
  fs::create_directories(busy);
  {
    // As a `dempack pack` left going by an earlier, killed study would hold it.
    const int fd = ::open((busy / ".dempack.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    const auto study = run_dempack("study", args);
    ::close(fd);
    CAPTURE(study.err);
    REQUIRE(study.status == 0);
    CHECK(study.err.find("hertz_cohesion_rep1 is being run by another process") != std::string::npos);
    CHECK(study.err.find("1 run(s) skipped") != std::string::npos);
    CHECK(!fs::exists(busy / "scenario.toml"));   // the study wrote nothing there
    for (const auto& row : read_csv(fs::path("tiny_busy") / "results.csv"))
      if (row.at("folder") == "hertz_none_rep1" || row.at("folder") == "hertz_cohesion_rep1")
        CHECK(row.at("status") == (row.at("folder") == "hertz_none_rep1" ? "finished" : "missing"));
  }
  const auto again = run_dempack("study", args);
  CAPTURE(again.err);
  REQUIRE(again.status == 0);
  CHECK(again.err.find("1 already finished, 1 to run") != std::string::npos);
  CHECK(again.err.find("skipped") == std::string::npos);
}

TEST_CASE("study: a run that another process finished meanwhile is kept, not started again") {
  const std::string file = write_tiny("tiny_study_race");
  const fs::path dir = "tiny_race";
  fs::remove_all(dir);
  const std::vector<std::string> args = {file, "--replicates", "1", "--jobs", "1", "--threads", "1", "--no-plots",
                                         "--out", dir.string()};
  // The first study: started, and held still (SIGSTOP) as soon as it has launched its first run,
  // so that its list of runs to do is made and three of them are still ahead of it.
  std::vector<std::string> words = {dempack::test::dempack_program(), "study"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&io, 2, "tiny_race_first.err", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t first = -1;
  REQUIRE(::posix_spawn(&first, argv[0], &io, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&io);
  // A failed REQUIRE below must not leave the first study stopped behind the test.
  struct Reaper {
    pid_t& pid;
    ~Reaper() {
      if (pid <= 0) return;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  } reaper{first};
  const fs::path first_log = dir / "logs" / "hertz_cohesion_rep1.log";
  for (int k = 0; k < 60000 && !fs::exists(first_log); ++k) ::usleep(1000);
  REQUIRE(fs::exists(first_log));
  REQUIRE(::kill(first, SIGSTOP) == 0);

  // The second study, on the same folder, does the rest meanwhile (the first run is the first
  // study's: running, so skipped, or finished by then).
  const auto second = run_dempack("study", args);
  CAPTURE(second.err);
  CHECK(second.status == 0);
  const std::vector<std::string> others = {"hertz_none_rep1", "hooke_cohesion_rep1", "hooke_none_rep1"};
  std::map<std::string, std::string> summaries;
  for (const auto& f : others) {
    summaries[f] = read_text((dir / "scenarios" / f / "summary.json").string());
    CHECK(!summaries[f].empty());
  }

  REQUIRE(::kill(first, SIGCONT) == 0);
  int status = 0;
  REQUIRE(::waitpid(first, &status, 0) == first);
  first = -1;   // reaped
  const std::string err = read_text("tiny_race_first.err");
  CAPTURE(err);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  std::size_t kept = 0;
  for (std::size_t at = err.find("was finished by another process meanwhile"); at != std::string::npos;
       at = err.find("was finished by another process meanwhile", at + 1))
    ++kept;
  CHECK(kept == others.size());
  for (const auto& f : others) {
    CAPTURE(f);
    CHECK(read_text((dir / "scenarios" / f / "summary.json").string()) == summaries[f]);   // not run again
  }
  CHECK(err.find("4 of 4 done") != std::string::npos);
}
