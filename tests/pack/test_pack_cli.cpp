// `dempack pack` end to end: input checking before any work, and checkpoints that let a run
// resume bitwise identically, also after SIGKILL.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support/run_dempack.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>


#include <dempack/analysis/report.hpp>
#include <dempack/core/json.hpp>
#include <dempack/io/checkpoint.hpp>
#include <dempack/io/scenario.hpp>

namespace fs = std::filesystem;

namespace {

const std::string dempack_bin = dempack::test::dempack_program();

struct Result {
  int status;
  std::string output;   // stdout and stderr
};

/// `dempack pack ARGS` (ARGS split at spaces: the tests pass no argument with a space).
Result run(const std::string& args) {
  std::vector<std::string> words;
  std::istringstream is(args);
  for (std::string w; is >> w;) words.push_back(w);
  const dempack::test::ProgramRun r = dempack::test::run_dempack("pack", words);
  return {r.status, r.out + r.err};
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string json_string_field(const std::string& json, const std::string& key) {
  std::string quoted = "\"";
  quoted.append(key).append("\": \"");
  const std::size_t at = json.find(quoted);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + quoted.size();
  return json.substr(begin, json.find('"', begin) - begin);
}

// A bed small enough for CI that still has contacts forming when it is interrupted: 40 spheres in
// a 0.6 mm box under strong gravity (they reach the floor after about 1.2 ms).
const std::string small_bed =
    "--set particles.count=40 --set box.x=0.6e-3 --set box.y=0.6e-3 --set run.gravity=2000 "
    "--set run.max_time=0.0016 --set output.progress_every_steps=40000 --set output.snapshot_every_steps=80000 "
    "--set model.cohesion=sjkr+vdw";

/// Softens a bed as --quick does (Young's modulus / 400, so that dt = 2e-7 s is stable): 20 times
/// fewer steps, for tests of how a run stops and resumes rather than of the contact law.
const std::string softened = " --set material.young_modulus=5e8 --set wall_material.young_modulus=5e8 --set run.dt=2e-7";

/// The thermo.csv rows at multiples of `every` steps (the progress interval), without the
/// wall-clock columns.
std::vector<std::string> progress_rows(const std::string& csv, std::uint64_t every = 40000) {
  std::vector<std::string> rows;
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);   // header
  while (std::getline(is, line)) {
    if (std::stoull(line.substr(0, line.find(','))) % every != 0) continue;
    std::size_t at = 0;
    for (int k = 0; k < 7; ++k) at = line.find(',', at) + 1;
    rows.push_back(line.substr(0, at));
  }
  return rows;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::current_path() / ("pack_" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST_CASE("pack: bad input is refused with the field and value, exit 2, nothing written") {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "precious";
  const struct {
    std::string args, expect;
  } cases[] = {
      {"--set particles.mean_radius=-1e-6", "particles.mean_radius"},
      {"--set particles.gaussian_sigma=-1e-6 --set particles.distribution=gaussian", "particles.gaussian_sigma"},
      {"--set particles.gaussian_sigma=-1e-6", "particles.gaussian_sigma"},
      {"--set particles.uniform_width=-1e-6", "particles.uniform_width"},
      {"--set box.initial_porosity=1.5", "box.initial_porosity"},
      {"--set model.normal=kelvin", "kelvin"},
      {"--set particles.distribution=lognormal", "lognormal"},
      {"--set run.dt=1e-7", "run.dt"},
      // Under Hooke a fast wall shortens the wall contacts below 10 steps (tests/setup/test_time_step.cpp).
      {"--set model.normal=hooke --set model.cohesion=sjkr --set wall_material.characteristic_velocity=1e5",
       "against a wall"},
      {"--set box.x=1e-4", "box.x"},
      {"--set particles.colour=3", "particles.colour"},
      {"--set model.cohesion=jkr --set model.limit_force=true", "model.limit_force = true: has no effect with model.cohesion = jkr"},
      // Above a TOML integer: its scenario.toml and checkpoint could not be read back.
      {"--set output.snapshot_every_steps=10000000000000000000", "output.snapshot_every_steps"},
      {"--bogus", "--bogus"},
      // A run folder given where a scenario file goes (an ifstream reads a folder as empty).
      {dir.string(), "scenario = " + dir.string() + ": is a folder, not a scenario file"},
      // The analysis's limits, refused before the run rather than at its first structure row or
      // its end (where the run would be lost).
      {"--set analysis.rdf_bin_diameters=1e-7",
       "analysis.rdf_bin_diameters = 1e-07: gives more than 1e6 bins of g(r) up to analysis.rdf_max_diameters = 5"},
      {"--set analysis.rdf_bin_diameters=5", "analysis.rdf_bin_diameters = 5: must be in (0, analysis.rdf_max_diameters)"},
      // A single-value flag given twice with two values (the same value twice is accepted).
      {"--threads 1 --threads 2", "--threads = 1, then 2: given twice with different values"},
      // A forgotten value: the next flag is not taken as it.
      {"--threads --force", "--threads = --force: this flag needs a value, and the next word is a flag"},
      {"--threads 99999999999999999999", "--threads = 99999999999999999999: out of range"},
      {"--threads 2 --set run.threads=3", "--threads = 2: and --set run.threads=3 both choose the threads"},
      {"--set output.out_dir=/tmp/elsewhere", "--out = "},   // with the --out every case gets
  };
  for (const auto& c : cases) {
    CAPTURE(c.args);
    const Result r = run(c.args + " --out " + dir.string());
    CHECK(r.status == 2);
    CHECK(r.output.find(c.expect) != std::string::npos);
  }
  // The folder holds exactly what it held before.
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  CHECK(n == 1);
  CHECK(slurp(dir / "keep.txt") == "precious");
}

TEST_CASE("pack: an empty --out, or one through a file, is refused as input (exit 2), not as a failure") {
  const fs::path dir = fresh_dir("out_through_file");
  fs::create_directories(dir);
  std::ofstream(dir / "a_file") << "x";
  const dempack::test::ProgramRun through =
      dempack::test::run_dempack("pack", {"--out", (dir / "a_file" / "sub").string(), "--threads", "1"});
  CAPTURE(through.err);
  CHECK(through.status == 2);
  CHECK(through.err.find("output.out_dir") != std::string::npos);
  const dempack::test::ProgramRun empty = dempack::test::run_dempack("pack", {"--out", "", "--threads", "1"});
  CAPTURE(empty.err);
  CHECK(empty.status == 2);
  CHECK(empty.err.find("--out") != std::string::npos);
}

TEST_CASE("pack: a malformed scenario file is refused with its line") {
  const fs::path dir = fresh_dir("malformed");
  fs::create_directories(dir);
  std::ofstream(dir / "s.toml") << "[particles]\ncount = 10\nmean_radius = = 3\n";
  const Result r = run((dir / "s.toml").string() + " --out " + (dir / "out").string());
  CHECK(r.status == 2);
  CHECK(r.output.find("line 3") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("pack: --print-config prints the full scenario, which reads back to the same scenario") {
  const Result r = run("--set particles.count=123 --print-config");
  REQUIRE(r.status == 0);
  dempack::Scenario expected = dempack::Scenario::reduced_default();
  expected.particles.count = 123;
  const dempack::Scenario back = dempack::Scenario::parse_toml(r.output, "printed");
  CHECK(back.to_toml() == expected.to_toml());
}

TEST_CASE("pack: --preset paper and a scenario file stop at the settled-bed rule of docs/STOPPING.md") {
  const fs::path dir = fresh_dir("paper_rule");
  fs::create_directories(dir);
  std::ofstream(dir / "s.toml") << "[particles]\ncount = 4000\n";
  for (const std::string& args : {std::string("--preset paper --print-config"), (dir / "s.toml").string() + " --print-config"}) {
    CAPTURE(args);
    const Result r = run(args);
    REQUIRE(r.status == 0);
    // Read back onto Scenario{}, which has no settled-bed rule: the printed values alone carry it.
    const dempack::Scenario s = dempack::Scenario::parse_toml(r.output, "printed", dempack::Scenario{});
    CHECK(s.run.stop_kinetic_energy_ratio == 1e-4);
    CHECK(s.run.stop_unbalanced_force == 1e-3);
    CHECK(s.run.stop_consecutive_checks == 3);
    CHECK(s.run.stop_mean_speed == 1e-8);   // the paper's own rule and cap stay
    CHECK(s.run.max_time == 0.2);
  }
  // Both off: the paper's rules alone.
  const Result off = run("--preset paper --set run.stop_kinetic_energy_ratio=0 --set run.stop_unbalanced_force=0 --print-config");
  REQUIRE(off.status == 0);
  const dempack::Scenario bare = dempack::Scenario::parse_toml(off.output, "printed", dempack::Scenario::paper());
  CHECK(bare.run.stop_kinetic_energy_ratio == 0);
  CHECK(bare.run.stop_unbalanced_force == 0);
}

TEST_CASE("pack: an interrupted and resumed run is bitwise identical to an uninterrupted one") {
  const fs::path a = fresh_dir("whole"), b = fresh_dir("split");
  // The small bed softened as --quick is (Young's modulus / 400, dt = 2e-7 s): 8000 steps instead
  // of 160000, with progress rows and snapshots at the same times as the small bed's.
  const std::string bed =
      small_bed + softened + " --set output.progress_every_steps=2000 --set output.snapshot_every_steps=4000";
  const Result whole = run(bed + " --out " + a.string());
  REQUIRE_MESSAGE(whole.status == 0, whole.output);
  const std::string reference = json_string_field(slurp(a / "summary.json"), "state_checksum");
  REQUIRE(reference.size() == 16);

  const Result first = run(bed + " --out " + b.string() + " --stop-after-steps 6500");
  REQUIRE_MESSAGE(first.status == 0, first.output);
  CHECK(json_string_field(slurp(b / "summary.json"), "stop_reason") == "signal");
  CHECK(dempack::read_checkpoint(b / "checkpoint.bin").step == 6500);
  // A new run into a folder with an unfinished run is refused.
  const Result again = run(bed + " --out " + b.string());
  CHECK(again.status == 2);
  CHECK(again.output.find("--resume") != std::string::npos);

  const Result rest = run("--resume " + b.string());
  REQUIRE_MESSAGE(rest.status == 0, rest.output);
  // From the checkpoint, not from the start (which would give the same bits too).
  CHECK(rest.output.find("resumed " + b.string() + " at step 6500") != std::string::npos);
  CHECK(rest.output.find("written by build") == std::string::npos);   // the same program both times
  const std::string summary = slurp(b / "summary.json");
  CHECK(json_string_field(summary, "state_checksum") == reference);
  CHECK(json_string_field(summary, "stop_reason") == "time_cap");
  // thermo.csv: the rows at the fixed progress steps (every 2000) are the same, once each, in both
  // runs (rows the 10 s wall-clock timer adds are not compared); wall-clock columns are left out.
  CHECK(progress_rows(slurp(a / "thermo.csv"), 2000) == progress_rows(slurp(b / "thermo.csv"), 2000));
  CHECK(progress_rows(slurp(a / "thermo.csv"), 2000).size() == 5);   // steps 0, 2000, ..., 8000
}

TEST_CASE("pack: a resume refuses a scenario.toml changed since the run started, and takes a moved folder") {
  const fs::path d = fresh_dir("edited");
  const std::string bed = small_bed + softened + " --set run.max_time=0.0004";
  REQUIRE(run(bed + " --out " + d.string() + " --stop-after-steps 1000").status == 0);
  const std::string original = slurp(d / "scenario.toml");
  // The folder moved (its scenario.toml names the old one): not a change of the run.
  const fs::path moved = fresh_dir("edited_moved");
  fs::rename(d, moved);
  // A changed cap: the run would go on to the checkpoint's, under a file that says otherwise.
  std::string edited = original;
  const std::size_t at = edited.find("max_time = ");
  REQUIRE(at != std::string::npos);
  edited.replace(at, edited.find('\n', at) - at, "max_time = 0.0008");
  std::ofstream(moved / "scenario.toml") << edited;
  const Result refused = run("--resume " + moved.string());
  CHECK(refused.status == 2);
  CHECK(refused.output.find("its scenario.toml was changed after the run started (it has 'max_time = 8e-04' where "
                            "the run has 'max_time = 4e-04')") != std::string::npos);
  std::ofstream(moved / "scenario.toml") << original;
  const Result resumed = run("--resume " + moved.string() + " --threads 1");
  CHECK_MESSAGE(resumed.status == 0, resumed.output);
  CHECK(json_string_field(slurp(moved / "summary.json"), "stop_reason") == "time_cap");
}

TEST_CASE("pack: a checkpoint names the programs that ran it, and a resume by another says so and lists both") {
  const fs::path d = fresh_dir("builds");
  const std::string bed = small_bed + softened + " --set output.progress_every_steps=2000";
  REQUIRE(run(bed + " --out " + d.string() + " --stop-after-steps 1000").status == 0);
  const dempack::test::ProgramRun version = dempack::test::run_dempack("version", {});
  const std::size_t at = version.out.find("build: ");
  REQUIRE(at != std::string::npos);
  const std::string self = version.out.substr(at + 7, version.out.find('\n', at) - at - 7);
  dempack::Checkpoint c = dempack::read_checkpoint(d / "checkpoint.bin");
  CHECK(c.builds == std::vector<std::string>{self});
  // As if an earlier program (another commit, say) had written it.
  const std::string other = "0123abc; GNU 11.0.0; -O2";
  c.builds = {other};
  dempack::write_checkpoint(d / "checkpoint.bin", c);
  const Result rest = run("--resume " + d.string());
  REQUIRE_MESSAGE(rest.status == 0, rest.output);
  CHECK(rest.output.find("note: the checkpoint was written by build " + other + "; this is build " + self) !=
        std::string::npos);
  const std::string summary = slurp(d / "summary.json");
  CHECK(json_string_field(summary, "build") == self);
  const dempack::json::Value parsed = dempack::json::parse(summary);
  const dempack::json::Value* builds = parsed.find("builds");
  REQUIRE(builds != nullptr);
  REQUIRE(builds->array().size() == 2);
  CHECK(builds->array()[0].string() == other);
  CHECK(builds->array()[1].string() == self);
  // The final checkpoint carries both on.
  CHECK(dempack::read_checkpoint(d / "checkpoint.bin").builds == std::vector<std::string>{other, self});
}

TEST_CASE("pack: a run killed with SIGKILL resumes from its last checkpoint to the same bits") {
  const fs::path a = fresh_dir("kill_ref"), b = fresh_dir("killed");
  const std::string bed = small_bed + " --set output.checkpoint_every_steps=20000";
  const Result whole = run(bed + " --out " + a.string());
  REQUIRE_MESSAGE(whole.status == 0, whole.output);
  const std::string reference = json_string_field(slurp(a / "summary.json"), "state_checksum");

  // Start in the background, wait for a checkpoint past step 0, then kill -9.
  const std::string pid_file = (fs::current_path() / "killed.pid").string();
  const std::string start = dempack_bin + " pack " + bed + " --out " + b.string() + " >/dev/null 2>&1 & echo $! > " + pid_file;
  REQUIRE(std::system(("sh -c '" + start + "'").c_str()) == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::string pid = [&] {
    std::string s = slurp(pid_file);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }();
  REQUIRE_FALSE(pid.empty());
  std::uint64_t step = 0;
  for (int k = 0; k < 600 && step < 40000; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      step = dempack::read_checkpoint(b / "checkpoint.bin").step;
    } catch (const dempack::CheckpointError&) {
      // not written yet, or being renamed
    }
  }
  std::system(("kill -9 " + pid + " 2>/dev/null").c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  REQUIRE(step >= 40000);
  if (fs::exists(b / "summary.json")) {
    WARN_MESSAGE(false, "the run finished before it could be killed; the kill path was not exercised");
    return;
  }
  const std::uint64_t left_at = dempack::read_checkpoint(b / "checkpoint.bin").step;
  CHECK(left_at >= step);
  const Result rest = run("--resume " + b.string());
  REQUIRE_MESSAGE(rest.status == 0, rest.output);
  // From the checkpoint the kill left: the one seen above, or a later one written before the kill.
  CHECK(rest.output.find("resumed " + b.string() + " at step " + std::to_string(left_at)) != std::string::npos);
  CHECK(json_string_field(slurp(b / "summary.json"), "state_checksum") == reference);
}

TEST_CASE("pack: a bed big enough for two threads, interrupted on one and resumed on two, ends in the same bits") {
  // 260 spheres: above the solver's 256, below which it runs on the calling thread alone whatever
  // --threads says. A wide box (0.46 mm high) and strong gravity bring them down in 0.21 ms, so that
  // the run is interrupted (at 0.24 ms) with contacts and their history in the state. Softened as
  // --quick is (Young's modulus / 400, dt = 2e-7 s): 2250 steps, not 45000.
  const std::string bed =
      "--set particles.count=260 --set box.x=2e-3 --set box.y=2e-3 --set run.gravity=20000 --set run.max_time=0.00045" +
      softened + " --set output.progress_every_steps=200 --set output.snapshot_every_steps=0 --set model.cohesion=sjkr+vdw";
  const fs::path a = fresh_dir("threads_whole"), b = fresh_dir("threads_split");
  const Result whole = run(bed + " --threads 2 --out " + a.string());
  REQUIRE_MESSAGE(whole.status == 0, whole.output);
  const std::string summary = slurp(a / "summary.json");
  CHECK(summary.find("\"contacts\": 0,") == std::string::npos);   // the bed has contacts at its end
  REQUIRE(run(bed + " --threads 1 --out " + b.string() + " --stop-after-steps 1200").status == 0);
  const Result rest = run("--resume " + b.string() + " --threads 2");
  REQUIRE_MESSAGE(rest.status == 0, rest.output);
  CHECK(rest.output.find("at step 1200") != std::string::npos);
  CHECK(json_string_field(slurp(b / "summary.json"), "state_checksum") == json_string_field(summary, "state_checksum"));
  const auto rows = progress_rows(slurp(a / "thermo.csv"), 200);
  CHECK(rows.size() == 12);   // steps 0, 200, ..., 2200
  CHECK(rows == progress_rows(slurp(b / "thermo.csv"), 200));
}

TEST_CASE("pack: damaged checkpoints and checkpoints of another model are refused") {
  const fs::path d = fresh_dir("refuse");
  const Result first = run(small_bed + " --out " + d.string() + " --stop-after-steps 1000");
  REQUIRE_MESSAGE(first.status == 0, first.output);
  const fs::path ck = d / "checkpoint.bin";
  dempack::Checkpoint c = dempack::read_checkpoint(ck);

  SUBCASE("another model") {
    c.model_name = "hooke/history/sjkr/cdt";
    dempack::write_checkpoint(ck, c);
    const Result r = run("--resume " + d.string());
    CHECK(r.status == 2);
    CHECK(r.output.find("hooke/history/sjkr/cdt") != std::string::npos);
  }
  SUBCASE("a flipped byte") {
    std::string bytes = slurp(ck);
    bytes[bytes.size() - 9] ^= 0x10;
    std::ofstream(ck, std::ios::binary | std::ios::trunc) << bytes;
    const Result r = run("--resume " + d.string());
    CHECK(r.status == 2);
    CHECK(r.output.find("damaged") != std::string::npos);
  }
  SUBCASE("truncated") {
    const std::string bytes = slurp(ck);
    std::ofstream(ck, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
    const Result r = run("--resume " + d.string());
    CHECK(r.status == 2);
    CHECK(r.output.find("truncated") != std::string::npos);
  }
  SUBCASE("not a checkpoint") {
    std::ofstream(ck, std::ios::binary | std::ios::trunc) << "hello";
    const Result r = run("--resume " + d.string());
    CHECK(r.status == 2);
    CHECK(r.output.find("not a dempack checkpoint") != std::string::npos);
  }
}

TEST_CASE("pack: the output folder has the summary, thermo rows, VTK series and analysis") {
  const fs::path d = fresh_dir("outputs");
  const Result r = run(small_bed + " --out " + d.string());
  REQUIRE_MESSAGE(r.status == 0, r.output);
  const std::string summary = slurp(d / "summary.json");
  // The program that made it: the commit (or "no git") and the compiler, as `dempack version` says.
  const std::string build = json_string_field(summary, "build");
  CHECK(build.find("; ") != std::string::npos);
  const dempack::test::ProgramRun version = dempack::test::run_dempack("version", {});
  CHECK(version.out.find("build: " + build) != std::string::npos);
  for (const char* key : {"\"scenario\"", "\"model\"", "\"particles\": 40", "\"steps\"", "\"wall_seconds_this_session\"",
                          "\"stop_reason\"", "\"analysis\"", "\"size_distribution\"", "\"time_step\""})
    CHECK_MESSAGE(summary.find(key) != std::string::npos, key);
  const std::string pvd = slurp(d / "particles.pvd");
  std::size_t datasets = 0;
  for (std::size_t at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1)) ++datasets;
  CHECK(datasets == 3);   // steps 0, 80000 and 160000 (the final state, at the cap), no duplicate
  CHECK(fs::exists(d / "particles_000000160000.vtp"));
  const std::string thermo = slurp(d / "thermo.csv");
  CHECK(thermo.rfind("step,time_s,mean_speed_m_s", 0) == 0);
  CHECK(fs::exists(d / "rdf.csv"));
  CHECK(fs::exists(d / "structure.csv"));   // rows at steps 0 and 160000 (the final state)
  // The figures beside the numbers, where Debian's matplotlib is installed.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    for (const char* f : {"rdf.png", "solid_fraction_profile.png", "coordination_distribution.png", "thermo.png"})
      CHECK_MESSAGE(fs::file_size(d / "figures" / f) > 10000, f);
  } else {
    MESSAGE("python3-matplotlib is not installed: the run's figures are not checked");
  }
}

TEST_CASE("pack: a run interrupted at a step where the stop rule holds stops there, as an uninterrupted one") {
  // stop_mean_speed = 1 m/s holds at once; the rule is first tested after min_time, at step 1100.
  const std::string rule = small_bed + " --set run.stop_mean_speed=1 --set run.min_time=1.05e-5";
  const fs::path a = fresh_dir("rule_whole"), b = fresh_dir("rule_split");
  REQUIRE(run(rule + " --out " + a.string()).status == 0);
  const std::string whole = slurp(a / "summary.json");
  CHECK(json_string_field(whole, "stop_reason") == "mean_speed");
  CHECK(whole.find("\"steps\": 1100,") != std::string::npos);
  REQUIRE(run(rule + " --out " + b.string() + " --stop-after-steps 1100").status == 0);
  const std::string split = slurp(b / "summary.json");
  CHECK(json_string_field(split, "stop_reason") == "mean_speed");
  CHECK(json_string_field(split, "state_checksum") == json_string_field(whole, "state_checksum"));
}

TEST_CASE("pack: the unbalanced-force rule ends a settled run, and a resumed run stops at the same step") {
  // Checked every 500 steps, twice in a row below 5%: the 40-sphere bed settles in about 2 ms.
  // Softened (Young's modulus / 400, dt = 2e-7 s, as --quick): 10000 steps, not 200000, for five
  // runs that check when and how a run stops, not the contact law.
  const std::uint64_t every = 500;
  const std::string rule = small_bed + softened +
                           " --set run.max_time=0.004 --set run.stop_unbalanced_force=0.05 --set run.stop_kinetic_energy_ratio=0 --set "
                           "run.stop_check_every_steps=" + std::to_string(every) + " --set run.stop_consecutive_checks=2 --set "
                           "output.structure_every_steps=1000";
  const fs::path a = fresh_dir("ufr_whole"), b = fresh_dir("ufr_split"), c = fresh_dir("ufr_at_stop");
  const Result whole = run(rule + " --out " + a.string());
  REQUIRE_MESSAGE(whole.status == 0, whole.output);
  const std::string summary = slurp(a / "summary.json");
  CHECK(json_string_field(summary, "stop_reason") == "unbalanced_force");
  const dempack::Checkpoint final_state = dempack::read_checkpoint(a / "checkpoint.bin");
  const std::uint64_t stop_step = final_state.step;
  CHECK(stop_step < 20000);
  CHECK(stop_step % every == 0);
  CHECK(final_state.equilibrium_streak == 2);
  const std::string structure = slurp(a / "structure.csv");
  CHECK(structure.rfind("step,time_s,mean_speed_m_s,kinetic_energy_J,kinetic_energy_ratio,unbalanced_force_ratio", 0) == 0);
  CHECK(summary.find("\"unbalanced_force_threshold\": 0.05") != std::string::npos);

  // Interrupted one check before the stop (one of the two checks counted) and resumed; a row cut
  // short at the end of thermo.csv (a full disk) is dropped, not kept.
  REQUIRE(run(rule + " --out " + b.string() + " --stop-after-steps " + std::to_string(stop_step - every)).status == 0);
  CHECK(dempack::read_checkpoint(b / "checkpoint.bin").equilibrium_streak == 1);
  std::ofstream(b / "thermo.csv", std::ios::app) << "10,0.0001\n";
  REQUIRE(run("--resume " + b.string()).status == 0);
  CHECK(slurp(b / "thermo.csv").find("\n10,0.0001\n") == std::string::npos);
  const std::string split = slurp(b / "summary.json");
  CHECK(json_string_field(split, "stop_reason") == "unbalanced_force");
  CHECK(json_string_field(split, "state_checksum") == json_string_field(summary, "state_checksum"));
  CHECK(slurp(b / "structure.csv") == structure);
  // Killed after the final checkpoint, before summary.json: the resumed run stops at the same
  // step for the same reason, without measuring the ratios again, and lists its last structure row
  // and snapshot once.
  const fs::path k = fresh_dir("ufr_killed_in_finish");
  fs::remove_all(k);
  fs::copy(a, k, fs::copy_options::recursive);
  fs::remove(k / "summary.json");
  fs::remove(k / ".dempack.lock");
  REQUIRE(run("--resume " + k.string()).status == 0);
  CHECK(json_string_field(slurp(k / "summary.json"), "stop_reason") == "unbalanced_force");
  CHECK(dempack::read_checkpoint(k / "checkpoint.bin").step == stop_step);
  CHECK(slurp(k / "structure.csv") == structure);
  CHECK(slurp(k / "particles.pvd") == slurp(a / "particles.pvd"));
  char last_snapshot[64];
  std::snprintf(last_snapshot, sizeof last_snapshot, "particles_%012llu.vtp", static_cast<unsigned long long>(stop_step));
  CHECK(slurp(k / last_snapshot) == slurp(a / last_snapshot));
  // Killed while finishing, every final file written but the summary (a fault the program injects
  // for tests), in a run that checkpoints every 500 steps, the stopping step's multiple: no
  // checkpoint of that step exists yet (it comes after the summary), so the resumed run starts from
  // the one before and steps to the stop again. Every final file then holds the stopping step's own
  // forces, not those of an evaluation after read_state.
  const fs::path f = fresh_dir("ufr_killed_finishing");
  ::setenv("DEMPACK_TEST_KILL_BEFORE_SUMMARY", "1", 1);
  const Result killed = run(rule + " --set output.checkpoint_every_steps=" + std::to_string(every) + " --out " + f.string());
  ::unsetenv("DEMPACK_TEST_KILL_BEFORE_SUMMARY");
  CHECK(killed.status != 0);
  REQUIRE_FALSE(fs::exists(f / "summary.json"));
  REQUIRE(fs::exists(f / "rdf.csv"));   // the final tables were written
  const std::uint64_t before = stop_step - every;
  CHECK(dempack::read_checkpoint(f / "checkpoint.bin").step == before);
  std::ofstream(f / "force_distribution_pair.csv") << "f_lo_N,f_hi";   // as if cut short by the kill
  const Result finishing = run("--resume " + f.string());
  CAPTURE(finishing.output);
  REQUIRE(finishing.status == 0);
  CHECK(finishing.output.find("resumed " + f.string() + " at step " + std::to_string(before)) != std::string::npos);
  std::vector<std::string> finals(std::begin(dempack::analysis::table_files), std::end(dempack::analysis::table_files));
  finals.insert(finals.end(), {"structure.csv", "particles.pvd"});
  for (const std::string& file : finals) {
    CAPTURE(file);
    REQUIRE(fs::exists(a / file));
    CHECK(slurp(f / file) == slurp(a / file));
  }
  const std::string finished = slurp(f / "summary.json");
  const auto from = [](const std::string& json, const std::string& key) { return json.substr(json.find(key)); };
  CHECK(from(finished, "\"analysis\"") == from(summary, "\"analysis\""));   // the last object of the summary
  CHECK(json_string_field(finished, "state_checksum") == json_string_field(summary, "state_checksum"));
  CHECK(dempack::read_checkpoint(f / "checkpoint.bin").step == stop_step);   // the final state, written last
  // Interrupted at the stop step itself: the rule, tested first, stops it there.
  REQUIRE(run(rule + " --out " + c.string() + " --stop-after-steps " + std::to_string(stop_step)).status == 0);
  CHECK(json_string_field(slurp(c / "summary.json"), "stop_reason") == "unbalanced_force");
  CHECK(json_string_field(slurp(c / "summary.json"), "state_checksum") == json_string_field(summary, "state_checksum"));
}

TEST_CASE("pack: the output folder policy protects earlier runs and other files") {
  const fs::path d = fresh_dir("policy");
  REQUIRE(run(small_bed + " --set run.max_time=1e-5 --out " + d.string()).status == 0);
  const Result again = run(small_bed + " --set run.max_time=1e-5 --out " + d.string());
  CHECK(again.status == 2);
  CHECK(again.output.find("--force") != std::string::npos);
  CHECK(run(small_bed + " --set run.max_time=1e-5 --force --out " + d.string()).status == 0);
  std::ofstream(d / "my_notes.csv") << "mine";
  const Result foreign = run(small_bed + " --set run.max_time=1e-5 --force --out " + d.string());
  CHECK(foreign.status == 2);
  CHECK(foreign.output.find("my_notes.csv") != std::string::npos);
  CHECK(slurp(d / "my_notes.csv") == "mine");
}

namespace {

/// Holds a folder's .dempack.lock as another dempack process would (flock, exclusive).
struct HeldLock {
  int fd;
  explicit HeldLock(const fs::path& dir) {
    fs::create_directories(dir);
    fd = ::open((dir / ".dempack.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    REQUIRE(::ftruncate(fd, 0) == 0);
    REQUIRE(::write(fd, "4242\n", 5) == 5);
  }
  ~HeldLock() { ::close(fd); }
};

}  // namespace

TEST_CASE("pack: a folder another process is running in is refused, before anything in it changes") {
  const fs::path d = fresh_dir("locked");
  {
    const HeldLock other(d);
    const Result fresh = run(small_bed + " --set run.max_time=1e-5 --force --out " + d.string());
    CHECK(fresh.status == 75);   // folder_in_use_status: a study tells it from a failure
    CHECK(fresh.output.find("output.out_dir") != std::string::npos);
    CHECK(fresh.output.find("in use by another dempack process (pid 4242)") != std::string::npos);
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(d)) files += e.path().filename() != ".dempack.lock";
    CHECK(files == 0);
  }
  // Released (the holder ended), the same command runs; then a resume is refused the same way.
  // A folder that holds only a lock is an empty folder: no --force needed.
  REQUIRE(run(small_bed + " --set run.max_time=2e-4 --stop-after-steps 100 --out " + d.string()).status == 0);
  REQUIRE(fs::exists(d / "checkpoint.bin"));
  const std::string checkpoint = slurp(d / "checkpoint.bin");
  {
    const HeldLock other(d);
    const Result resume = run("--resume " + d.string());
    CHECK(resume.status == 75);
    CHECK(resume.output.find("--resume") != std::string::npos);
    CHECK(resume.output.find("in use") != std::string::npos);
    CHECK(slurp(d / "checkpoint.bin") == checkpoint);
  }
  CHECK(run("--resume " + d.string()).status == 0);
  CHECK(fs::exists(d / "summary.json"));
}

namespace {

/// `dempack pack ARGS` started in the background, stdout and stderr to `out` (default /dev/null),
/// the signals as a shell leaves them; its pid.
/// `pending`: a signal blocked and raised in the child before its exec, as a study's signal that
/// reaches a run it is starting (pending, it waits for the run's handler).
pid_t start_pack(const std::vector<std::string>& args, int out = -1, int pending = 0) {
  std::vector<std::string> all = {dempack_bin, "pack"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int to = out >= 0 ? out : ::open("/dev/null", O_RDWR);
    ::dup2(to, 1);
    ::dup2(to, 2);
    ::signal(SIGHUP, SIG_DFL);   // as from a terminal, even where the tests run under nohup
    ::signal(SIGPIPE, SIG_DFL);
    if (pending != 0) {
      sigset_t set;
      ::sigemptyset(&set);
      ::sigaddset(&set, pending);
      ::sigprocmask(SIG_BLOCK, &set, nullptr);
      ::raise(pending);
    }
    ::execv(dempack_bin.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Whether another process holds `dir`'s lock now (EWOULDBLOCK from a non-blocking flock).
bool lock_held(const fs::path& dir) {
  const int fd = ::open((dir / ".dempack.lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

}  // namespace

TEST_CASE("pack: a running pack holds its folder's lock, fresh and over an earlier run with --force") {
  const fs::path d = fresh_dir("holds");
  for (int round = 0; round < 2; ++round) {
    INFO("round " << round << std::string(round ? " (--force over the interrupted run)" : " (fresh)"));
    // Long enough to be looked at: 0.05 s of the small bed, stopped with SIGTERM, then with
    // SIGHUP (a closed terminal), either of which writes a checkpoint and stops.
    const int stop = round ? SIGHUP : SIGTERM;
    std::vector<std::string> args;
    std::istringstream words(small_bed + " --set run.max_time=0.05 --out " + d.string() + (round ? " --force" : ""));
    for (std::string w; words >> w;) args.push_back(w);
    fs::remove(d / "thermo.csv");   // the earlier run's: its rows would say nothing of this one
    const pid_t pid = start_pack(args);
    // Started once its pid is in the lock file (written when the lock is taken) and thermo.csv has
    // a row (written after start_fresh cleared the folder, which must have kept the lock).
    const std::string mine = std::to_string(pid) + "\n";
    bool started = false;
    for (int k = 0; k < 1200 && !started; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::ifstream thermo(d / "thermo.csv");
      std::string header, row;
      started = slurp(d / ".dempack.lock") == mine && std::getline(thermo, header) && std::getline(thermo, row);
    }
    REQUIRE(started);
    CHECK(lock_held(d));
    CHECK(slurp(d / ".dempack.lock") == mine);
    ::kill(pid, stop);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + stop);
    CHECK(dempack::read_checkpoint(d / "checkpoint.bin").step > 0);   // the signal's, not step 0's
    CHECK(!lock_held(d));   // released when the process ended
  }
}

TEST_CASE("pack: a stop signal pending when it starts (blocked by the study that launched it) stops it") {
  // A study blocks the stop signals across its fork and the run's exec; one sent in between is
  // pending when pack starts. pack unblocks them first thing: the signal ends it then, before any
  // work (its default action), instead of waiting blocked while the run goes on to its cap.
  const fs::path d = fresh_dir("pending");
  std::vector<std::string> args;
  std::istringstream words(small_bed + " --set run.max_time=0.05 --out " + d.string());
  for (std::string w; words >> w;) args.push_back(w);
  const pid_t pid = start_pack(args, -1, SIGTERM);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK_FALSE(fs::exists(d / "summary.json"));
  // A signal that arrives once the run has begun still writes a checkpoint and stops it (the
  // test of the folder lock below sends one to a running pack).
}

TEST_CASE("pack: a broken pipe on its output (a `| tee` gone) does not kill the run, which finishes") {
  const fs::path d = fresh_dir("broken_pipe");
  int pipe_fd[2];
  REQUIRE(::pipe2(pipe_fd, O_CLOEXEC) == 0);   // the child keeps only the write end, as its output
  std::vector<std::string> args;
  std::istringstream words(small_bed + " --set run.max_time=0.0004 --out " + d.string());
  for (std::string w; words >> w;) args.push_back(w);
  const pid_t pid = start_pack(args, pipe_fd[1]);
  // The reader is gone before the first line: every write of the run meets a broken pipe.
  ::close(pipe_fd[0]);
  ::close(pipe_fd[1]);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  INFO("status " << status);
  CHECK_FALSE(WIFSIGNALED(status));
  CHECK(WIFEXITED(status));
  const std::string summary = slurp(d / "summary.json");
  CHECK(json_string_field(summary, "stop_reason") == "time_cap");
}

TEST_CASE("pack: killed after the checkpoint of its stopping step, a resumed run still writes its last thermo row") {
  // The state such a kill leaves, made from a finished run: the checkpoint of the stopping step
  // (0.0015 s: 150000 steps, not a multiple of the 40000-step rows), no summary, no final row.
  const fs::path d = fresh_dir("last_row");
  const std::string args = small_bed + " --set run.max_time=0.0015 --set output.snapshot_every_steps=0 --out " + d.string();
  REQUIRE(run(args).status == 0);
  const std::string whole = slurp(d / "thermo.csv");
  const auto last_row = [](const std::string& csv) {   // without the wall-clock columns
    std::string line = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    std::size_t at = 0;
    for (int k = 0; k < 7; ++k) at = line.find(',', at) + 1;
    return line.substr(0, at);
  };
  REQUIRE(last_row(whole).rfind("150000,", 0) == 0);
  fs::remove(d / "summary.json");
  std::ofstream(d / "thermo.csv") << whole.substr(0, whole.rfind('\n', whole.size() - 2) + 1);
  REQUIRE(last_row(slurp(d / "thermo.csv")).rfind("120000,", 0) == 0);
  const Result resumed = run("--resume " + d.string());
  CAPTURE(resumed.output);
  REQUIRE(resumed.status == 0);
  CHECK(last_row(slurp(d / "thermo.csv")) == last_row(whole));
  CHECK(json_string_field(slurp(d / "summary.json"), "stop_reason") == "time_cap");
}
