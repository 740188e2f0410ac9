// dempack study: a grid of packing scenarios (the paper's 60 by default), each an ordinary
// `dempack pack` run in its own folder, then the report (Tables 2-7 beside the paper's, CSVs,
// figures).
//
//   study file (or the embedded paper grid) [--quick | --reduced] [--set ...] [--replicates K]
//   -> every run's scenario built and validated, before any work
//   -> the selected runs (--only, --shard) not yet finished: K at a time (--jobs), each a child
//      `dempack pack` process with its share of the cores; unfinished runs resume from their
//      checkpoints, finished ones are skipped; one whose scenario.toml says it was made otherwise
//      than the study defines it now is refused before any work (and left out of a report)
//   -> the report of every finished run in the folder; --merge builds it from several folders
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <cstdlib>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include <dempack/core/text.hpp>
#include <dempack/io/atomic_file.hpp>
#include <dempack/io/checkpoint.hpp>
#include <dempack/io/study.hpp>
#include <dempack/setup/time_step.hpp>
#include <dempack/study/report.hpp>
#include <dempack/study/time_left.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "figures.hpp"
#include "folder_lock.hpp"
#include "stop_signals.hpp"

namespace dempack::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_study_signal = 0;
extern "C" void on_study_signal(int s) { g_study_signal = s; }

void study_help() {
  std::cout <<
      "usage: dempack study [STUDY.toml] [flags]      run a grid of packing scenarios and report it\n"
      "       dempack study --merge DIR... [--out D]  one report from the folders of several shards\n"
      "  (no study file)        the paper's grid: radius 75 85 100 110 120 um x monosized, uniform, gaussian\n"
      "                         x hertz, hooke x cohesion (Hertz: sjkr+vdw, Hooke: sjkr), none; 4500 particles\n"
      "  --reading R            the cohesive condition(s) of the embedded grid: liggghts (default; Table 1's\n"
      "                         0.28 as LIGGGHTS takes it: Hertz sjkr+vdw, Hooke sjkr), surface-energy (0.28 J/m^2\n"
      "                         as a surface energy: Hertz + full JKR; no Hooke cells), or both\n"
      "  --quick                the grid at reduced cost (200 particles, E/400, dt 2e-7 s): NOT the paper's physics\n"
      "  --reduced              the paper's physics on the default scenario's box: 1000 particles, stopped when\n"
      "                         settled (docs/STOPPING.md) or at 0.2 s\n"
      "  --set section.key=V    override a value of every scenario (repeatable; after --quick/--reduced)\n"
      "  --allow-large-dt       accept a dt above the stable limit in every run (--set run.allow_large_dt=true)\n"
      "  --replicates K         K seeds per grid point (particles.seed, +1, ...); reports mean and 95% CI\n"
      "  --out DIR              study folder (default runs/study-<name>)\n"
      "  --only key=value       only the runs with that value (repeatable: the same key ORs, different keys AND);\n"
      "                         key: an axis name (radius=75, model=hooke), replicate, or a scenario key\n"
      "  --shard i/n            only the i-th of n disjoint shares of the runs (i = 1..n; for a cluster)\n"
      "  --jobs K               K runs side by side (default 1), the cores split between them\n"
      "  --threads N            OpenMP threads per run (default: cores / jobs)\n"
      "  --print                list the selected runs with their folders and exit (after the checks of a run)\n"
      "  --status               the selected runs' state (finished, started, not started) and the cells that\n"
      "                         lack replicates, read from DIR without writing; safe while the study runs\n"
      "  --report               write the report from every finished run (whatever --only selects), run nothing\n"
      "  --no-plots             no figures (otherwise drawn by dempack_plot.py when matplotlib is present)\n"
      "Each run is DIR/scenarios/<folder>/ (inspect it, or rerun it alone: dempack pack its scenario.toml\n"
      "with --out elsewhere); its log is DIR/logs/<folder>.log. Interrupted (Ctrl-C) or killed, the same\n"
      "command continues where it stopped.\n"
      "A run folder whose scenario.toml differs from the study's definition of that run (another dempack,\n"
      "or edited) is refused before any work, and left out of a report.\n"
      "Report: DIR/tables.md, table_*.csv, cells.csv, results.csv, curves_*.csv, figures/.\n";
}

struct Selection {
  std::map<std::string, std::vector<std::string>> only;   ///< key -> accepted values
  std::size_t shard = 1, shards = 1;
};

/// Whether run r has `value` for `key` (an axis name, "replicate" or a scenario key).
bool run_has(const Study& study, const StudyRun& r, const std::string& key, const std::string& value) {
  for (std::size_t a = 0; a < study.axes.size(); ++a)
    if (study.axes[a].name == key) {
      if (!study.axes[a].find(value)) {
        std::string valid;
        for (const auto& v : study.axes[a].values) valid.append(valid.empty() ? "" : ", ").append(v.label);
        throw InputError("--only", key + "=" + value, "axis '" + key + "' has no value '" + value + "'; valid: " + valid);
      }
      return study.axes[a].values[r.value[a]].label == value;
    }
  if (key == "replicate") {
    char* end = nullptr;
    const long k = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || k < 1 || static_cast<std::uint64_t>(k) > study.replicates)
      throw InputError("--only", key + "=" + value,
                       "this study's replicates are 1 to " + std::to_string(study.replicates));
    return r.replicate == static_cast<std::uint64_t>(k);
  }
  Scenario s = r.scenario;
  try {
    s.apply_override(key + "=" + value);
  } catch (const InputError& e) {
    std::string axes;
    for (const auto& axis : study.axes) axes.append(axes.empty() ? "" : ", ").append(axis.name);
    throw InputError("--only", key + "=" + value,
                     "'" + key + "' is not an axis of this study (" + axes + "), 'replicate' or a scenario key that " +
                         "takes that value: " + e.what());
  }
  return s.to_toml() == r.scenario.to_toml();
}

std::vector<const StudyRun*> select(const Study& study, const std::vector<StudyRun>& runs, const Selection& sel) {
  std::vector<const StudyRun*> kept;
  std::set<std::string> matched;   // the key=value of --only that some run of the study has
  for (const StudyRun& r : runs) {
    bool ok = true;
    for (const auto& [key, values] : sel.only) {
      bool any = false;
      for (const auto& v : values)
        if (run_has(study, r, key, v)) {
          any = true;
          matched.insert(key + "=" + v);
        }
      ok = ok && any;
    }
    if (ok) kept.push_back(&r);
  }
  // A value that no run has is a typo or a misunderstanding, not an empty study to report.
  for (const auto& [key, values] : sel.only)
    for (const auto& v : values)
      if (!matched.count(key + "=" + v))
        throw InputError("--only", key + "=" + v, "no run of this study has that value");
  std::vector<const StudyRun*> share;
  for (std::size_t k = 0; k < kept.size(); ++k)
    if (k % sel.shards == sel.shard - 1) share.push_back(kept[k]);
  // More shards than runs: a cluster task with nothing to do is a mistake in the array's size.
  if (share.empty())
    throw InputError("--shard", std::to_string(sel.shard) + "/" + std::to_string(sel.shards),
                     "selects none of the " + std::to_string(kept.size()) + " runs (use at most " +
                         std::to_string(kept.size()) + " shards)");
  return share;
}

Selection parse_selection(const Args& a) {
  Selection sel;
  for (const std::string& o : a.all("--only")) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--only", o, "expected key=value (e.g. radius=75 or model=hooke)");
    sel.only[o.substr(0, eq)].push_back(o.substr(eq + 1));
  }
  if (a.has("--shard")) {
    const std::string s = a.text("--shard", "");
    const auto slash = s.find('/');
    char *end = nullptr, *n_end = nullptr;
    const long i = slash == std::string::npos ? 0 : std::strtol(s.c_str(), &end, 10);
    const long n = slash == std::string::npos ? 0 : std::strtol(s.c_str() + slash + 1, &n_end, 10);
    if (slash == std::string::npos || end != s.c_str() + slash || n_end == s.c_str() + slash + 1 || *n_end != '\0' ||
        n < 1 || i < 1 || i > n)
      throw InputError("--shard", s, "expected i/n with 1 <= i <= n (e.g. 2/8)");
    sel.shard = static_cast<std::size_t>(i);
    sel.shards = static_cast<std::size_t>(n);
  }
  return sel;
}

/// The study from the file or the paper's grid, with the flags applied (not yet expanded).
Study build_study(const Args& a) {
  if (a.positional().size() > 1) throw InputError("argument", a.positional()[1], "only one study file is accepted");
  Study study = a.positional().empty() ? Study::paper_grid() : Study::parse_toml_file(a.positional().front());
  if (a.has("--reading")) {
    if (!a.positional().empty())
      throw InputError("--reading", a.text("--reading", ""),
                       "applies to the embedded grid; a study file names its cohesion conditions itself");
    study.set_cohesion_reading(a.text("--reading", "liggghts"));
  }
  if (a.has("--quick") && a.has("--reduced")) throw InputError("--quick", "--reduced", "choose one of them");
  if (a.has("--quick")) study.make_quick();
  if (a.has("--reduced")) study.make_reduced();
  // For checking each --set as it is read (built only when there is one).
  const Scenario base = a.has("--set") ? study.base_scenario() : Scenario{};
  for (const std::string& s : a.all("--set")) {
    // The axes are applied after --set: an override of a key that an axis sets would be silently
    // undone in the runs of that axis value.
    const std::string key(Scenario::override_key(s));
    if (const std::string why = detail::study_owned_key(key); !why.empty()) throw InputError("--set", s, why);
    for (const auto& axis : study.axes)
      if (!axis.key.empty() && axis.key == key)
        throw InputError("--set", s, "sets the key of axis '" + axis.name + "', which each run sets itself; use --only " +
                                         axis.name + "=<label> to choose its values");
    // A malformed or unknown --set is named by the flag here, before the study's list holds it.
    Scenario probe = base;
    probe.apply_override(s);
    study.set.push_back(s);
  }
  // As `dempack pack --allow-large-dt`, for every run (what the time-step refusal advises).
  if (a.has("--allow-large-dt")) study.set.push_back("run.allow_large_dt=true");
  if (a.has("--replicates")) {
    const long k = a.integer("--replicates", 1);
    require(k >= 1 && k <= 1000, "--replicates", static_cast<double>(k), "must be in [1, 1000]");
    study.replicates = static_cast<std::uint64_t>(k);
  }
  return study;
}

/// Refuses a --set of a key that an axis value of a selected run sets itself: the axes are applied
/// after --set, so the override would be silently undone in that run.
void refuse_undone_sets(const Args& a, const Study& study, const std::vector<const StudyRun*>& chosen) {
  for (const std::string& s : a.all("--set")) {
    const std::string key(Scenario::override_key(s));
    for (const StudyRun* r : chosen)
      if (const std::string by = study.axis_setting(key, r->value); !by.empty())
        throw InputError("--set", s, "sets a key that the study's condition " + by + " sets itself in run " + r->folder +
                                         ", after --set: it would be undone there; leave that condition out (--only), "
                                         "or change it in a study file's axis");
  }
}

/// Refuses, before any run, what `dempack pack` would refuse: the time step of each scenario
/// (its drawn smallest particle) and a box the particles do not fit.
void check_runs(const std::vector<const StudyRun*>& runs) {
  for (const StudyRun* r : runs) {
    try {
      const Insertion start = initial_state(r->scenario);
      check_time_step(time_step_report(r->scenario, start), r->scenario.run.allow_large_dt);
    } catch (const InputError& e) {
      throw e.within("scenario " + r->folder + ": ");
    }
  }
}

/// The study folder holds this study (study.toml written at its first run), or is new. Its
/// scenarios/ and logs/ are made either way: a folder restored from kept records has no logs/.
void claim_folder(const Study& study, const fs::path& dir) {
  const fs::path file = dir / "study.toml";
  const std::string text = study.to_toml();
  const bool claimed = fs::exists(file);
  // An unclaimed folder must be new, or hold no more than what a study makes before its
  // study.toml (another process of the same study, started at the same moment): a study's
  // dozens of files are not written among someone else's.
  if (!claimed && fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw InputError("--out", dir.string(), "exists and is not a folder");
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name != "scenarios" && name != "logs" && name.rfind("study.toml.", 0) != 0)
        throw InputError("--out", dir.string(),
                         "holds '" + name + "' but no study.toml: not a study folder; choose another --out");
    }
  }
  if (claimed && study::detail::read_file(file) != text) {
    // A base scenario file is kept by its absolute path: a study folder copied to another machine,
    // or a checkout moved, names a file that is not there any more.
    std::string moved;
    try {
      const Study there = Study::parse_toml_file(file);
      if (there.base != study.base && there.base_is_file() && !fs::exists(there.base))
        moved = "; its base scenario " + there.base + " does not exist (moved?): if " + study.base +
                " is that file, write its path on the base line of " + file.string();
    } catch (const std::exception&) {
    }
    throw InputError("--out", dir.string(),
                     "holds a different study (its study.toml differs from this one's)" + moved +
                         ": choose another --out, or run the study as it was defined there");
  }
  make_output_folder(dir / "scenarios", "--out");
  make_output_folder(dir / "logs", "--out");
  if (claimed) return;
  // Atomically: a study killed while writing it, or a second shard reading it, never sees half;
  // through a temporary of this process's own, as shards started together both write it.
  io::write_file_atomically(file, text, "study", io::process_tmp_suffix());
}

enum class RunState { finished, resumable, fresh };

RunState state_of(const fs::path& folder) {
  if (study::read_run(folder)) return RunState::finished;
  if (fs::exists(folder / "checkpoint.bin")) return RunState::resumable;
  return RunState::fresh;
}

/// How the run in `folder` was made otherwise than the study defines it now ("" when it matches,
/// or the folder holds no run yet): the parameters that differ (result_differences), or why its
/// scenario cannot be read. A record made by another dempack (whose defaults or presets have
/// changed since) or edited by hand would otherwise be reported as this study's. The scenario
/// compared is the one the run goes on with: a started run's checkpoint (a resume reads nothing
/// else), a finished run's scenario.toml; both are read as `dempack pack` reads them, omitted keys
/// taking the paper's values.
std::string made_otherwise(const StudyRun& r, const fs::path& folder) {
  const RunState state = state_of(folder);
  if (state == RunState::fresh) return "";
  const fs::path file = folder / (state == RunState::resumable ? "checkpoint.bin" : "scenario.toml");
  std::vector<std::string> diffs;
  try {
    const Scenario found = state == RunState::resumable
                               ? Scenario::parse_toml(read_checkpoint(file).scenario, file.string(), Scenario::paper())
                               : Scenario::parse_toml_file(file, Scenario::paper());
    diffs = result_differences(r.scenario, found);
  } catch (const std::exception& e) {
    return "its scenario cannot be read (" + std::string(e.what()) + ")";
  }
  if (diffs.empty()) return "";
  return "was run with " + join_first(diffs, "; ", 5) + " (" + file.filename().string() + ")";
}

/// Refuses, before any run, the finished or started runs that were made otherwise than the study
/// defines them: resuming or reusing one would mix two definitions in one cell. The error names
/// the first folder and why, and the other such runs.
void check_records(const std::vector<const StudyRun*>& runs, const fs::path& dir) {
  std::string first_folder, first_why;
  std::vector<std::string> others;
  for (const StudyRun* r : runs) {
    const fs::path folder = dir / "scenarios" / r->folder;
    const std::string why = made_otherwise(*r, folder);
    if (why.empty()) continue;
    if (first_folder.empty()) {
      first_folder = folder.string();
      first_why = why;
    } else {
      others.push_back(r->folder);
    }
  }
  if (first_folder.empty()) return;
  const std::string also =
      others.empty() ? "" : "; so were " + std::to_string(others.size()) + " other run(s): " + join_first(others, ", ", 5);
  // A file that cannot be read is damaged, or of another dempack's format: not a run of another
  // definition, and a started run keeps its other files if only its checkpoint goes.
  if (first_why.rfind("its scenario cannot be read", 0) == 0)
    throw InputError("scenario", first_folder,
                     first_why + also + ". The file is damaged or of another dempack version: remove the folder to " +
                         "run it again (a started run: its checkpoint.bin alone, to start it from its beginning), or " +
                         "choose another --out");
  throw InputError("scenario", first_folder,
                   first_why + ", not as this study defines it (another dempack version, or an edited scenario)" + also +
                       ". Remove such a folder to run it again, or choose another --out");
}

/// The cells of the last row of `folder`'s thermo.csv (none without the file or a row).
std::vector<std::string> last_thermo_row(const fs::path& folder) {
  std::ifstream in(folder / "thermo.csv");
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return study::detail::split_csv_line(last);
}

/// The last row's simulated time (s) in `folder`'s thermo.csv, NaN without one, and the seconds
/// since the file was last written, NaN without the file.
std::pair<double, double> last_thermo(const fs::path& folder) {
  const fs::path file = folder / "thermo.csv";
  std::error_code ec;
  const auto written = fs::last_write_time(file, ec);
  if (ec) return {NAN, NAN};
  const double age = std::chrono::duration<double>(fs::file_time_type::clock::now() - written).count();
  const auto cells = last_thermo_row(folder);
  const double time = cells.size() > 1 ? study::detail::cell_number(cells[1]) : NAN;
  return {std::isfinite(time) ? time : NAN, age};
}

/// --status: what each selected run's folder holds, read only (no lock taken, nothing written, so
/// that it can be asked while the study runs): finished (how and when it stopped, its wall time),
/// started (its last simulated time, and how long ago its thermo.csv was written: seconds for a run
/// going now), or not started; a run made otherwise than the study defines it says so. Then the
/// counts, and the cells that lack some of their selected replicates.
void print_status(const Study& study, const std::vector<const StudyRun*>& chosen, const fs::path& dir) {
  const fs::path file = dir / "study.toml";
  if (fs::exists(file) && study::detail::read_file(file) != study.to_toml())
    throw InputError("--out", dir.string(), "holds a different study (its study.toml differs from this one's)");
  std::cout << "# study '" << study.name << "': " << chosen.size() << " of " << study.runs().size()
            << " runs selected, folder " << dir.string() << "/scenarios/\n";
  std::size_t finished = 0, started = 0;
  // Per cell, in grid order: its name, the replicates selected, those finished.
  std::vector<std::tuple<std::string, std::size_t, std::vector<std::string>>> cells;
  const auto whole = [](double seconds) { return std::isfinite(seconds) ? std::to_string(std::llround(seconds)) : "?"; };
  for (const StudyRun* r : chosen) {
    const fs::path folder = dir / "scenarios" / r->folder;
    const std::string cell = r->folder.substr(0, r->folder.rfind("_rep"));
    if (cells.empty() || std::get<0>(cells.back()) != cell) cells.emplace_back(cell, 0, std::vector<std::string>{});
    ++std::get<1>(cells.back());
    std::cout << r->index + 1 << " " << r->folder << " ";
    if (const auto record = study::read_run(folder)) {
      ++finished;
      std::get<2>(cells.back()).push_back("rep" + std::to_string(r->replicate));
      std::cout << "finished: " << record->stop_reason << " at t = " << format_value(record->simulated_time) << " s, "
                << whole(record->wall_seconds) << " s wall";
    } else if (fs::exists(folder / "checkpoint.bin") || fs::exists(folder / "thermo.csv")) {
      ++started;
      const auto [time, age] = last_thermo(folder);
      std::cout << "started: t = " << (std::isfinite(time) ? format_value(time) + " s" : "?");
      if (std::isfinite(age)) std::cout << ", thermo.csv written " << whole(age) << " s ago";
    } else {
      std::cout << "not started";
    }
    if (const std::string why = made_otherwise(*r, folder); !why.empty())
      std::cout << " (refused: " << why << ", not as this study defines it)";
    std::cout << "\n";
  }
  std::cout << "# " << finished << " finished, " << started << " started, " << chosen.size() - finished - started
            << " not started\n";
  std::size_t complete = 0;
  for (const auto& [cell, selected, done] : cells) complete += done.size() == selected;
  std::cout << "# cells: " << complete << " of " << cells.size() << " with all their selected replicates finished\n";
  for (const auto& [cell, selected, done] : cells)
    if (done.size() != selected)
      std::cout << "# cell " << cell << ": " << done.size() << " of " << selected << " finished"
                << (done.empty() ? "" : " (" + join_first(done, ", ", 1000) + ")") << "\n";
}

struct Child {
  const StudyRun* run;
  pid_t pid;
  Clock::time_point started;
};

/// Starts `dempack pack` for one run, stdout and stderr to its log. `state`: the folder's, seen with
/// its lock free (a finished run is never launched: --force would replace its results).
pid_t launch(const StudyRun& r, const fs::path& dir, std::uint64_t threads, RunState state) {
  const fs::path folder = dir / "scenarios" / r.folder;
  if (state == RunState::finished) throw std::logic_error("launch: " + folder.string() + " holds a finished run");
  std::vector<std::string> args = {"dempack", "pack"};
  if (state == RunState::resumable) {
    args.insert(args.end(), {"--resume", folder.string()});
  } else {
    fs::create_directories(folder);
    Scenario s = r.scenario;
    s.output.out_dir = folder.string();
    // Atomically: a second study started on this folder may be reading it; through a temporary of
    // this process's own, as two studies may write it at once.
    io::write_file_atomically(folder / "scenario.toml", s.to_toml(), "scenario", io::process_tmp_suffix());
    // --force: the folder holds only the scenario.toml written here (or the remains of a run
    // killed before its first checkpoint).
    args.insert(args.end(), {(folder / "scenario.toml").string(), "--out", folder.string(), "--force"});
  }
  args.insert(args.end(), {"--threads", std::to_string(threads), "--no-plots"});
  const std::string exe = (program_dir() / "dempack").string();
  const std::string log = (dir / "logs" / (r.folder + ".log")).string();
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  // The stop signals are blocked from before the fork to the start of the run's main()
  // (unblock_stop_signals): a mask and pending signals survive exec, so a signal that reaches the
  // child in between (forwarded once by the study, or a Ctrl-C to the process group) waits for the
  // run to take it, instead of setting the study's flag in the child and being lost with it.
  const sigset_t stops = stop_signal_set();
  sigset_t before;
  ::pthread_sigmask(SIG_BLOCK, &stops, &before);
  const pid_t pid = ::fork();
  if (pid != 0) ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  if (pid < 0) throw std::runtime_error("cannot start a run: fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (fd < 0 || null < 0) ::_exit(126);
    ::dup2(null, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Wall seconds a running run would need to reach its time cap at its present pace, from the last
/// row of its thermo.csv, and a whole run to its cap at that pace (NaN, NaN before the first row).
/// Not the row's own wall_time_left_s, which is sooner where the mean speed is extrapolated to
/// the paper's threshold: the study's "at most" needs a bound.
std::pair<double, double> seconds_to_cap(const fs::path& folder, const Scenario& s) {
  const auto cells = last_thermo_row(folder);
  if (cells.size() < 10) return {NAN, NAN};
  const double time = study::detail::cell_number(cells[1]), rate = study::detail::cell_number(cells[7]);
  if (!(rate > 0)) return {NAN, NAN};
  const double seconds_per_sim_second = static_cast<double>(s.particles.count) / (s.run.dt * rate);
  return {std::max(0.0, s.run.max_time - time) * seconds_per_sim_second, s.run.max_time * seconds_per_sim_second};
}

class Runner {
 public:
  /// `already`: the selected runs that had finished before this session; `earlier_seconds` /
  /// `earlier_runs`: the wall time of those of them whose summaries give it, which the time-left
  /// estimate starts from.
  Runner(const Study& study, fs::path dir, std::vector<const StudyRun*> todo, std::size_t jobs, std::uint64_t threads,
         std::size_t already, double earlier_seconds, std::size_t earlier_runs)
      : study_(study), dir_(std::move(dir)), todo_(std::move(todo)), jobs_(jobs), threads_(threads),
        already_(already), earlier_seconds_(earlier_seconds), earlier_runs_(earlier_runs) {}

  /// Runs everything in todo_; returns the number of runs that failed. Should the study itself
  /// fail meanwhile (a launch, a record it cannot read), the running scenarios are stopped first:
  /// each writes its checkpoint, and none is left going without its study.
  std::size_t run() {
    try {
      return run_all();
    } catch (...) {
      stop_children();
      throw;
    }
  }

  bool interrupted() const { return g_study_signal != 0; }
  /// The runs not started because another process held their folder.
  std::size_t busy() const { return busy_; }

 private:
  std::size_t run_all() {
    std::size_t next = 0;
    auto last_line = Clock::now();
    while (next < todo_.size() || !running_.empty()) {
      const bool ended = reap();
      while (g_study_signal == 0 && running_.size() < jobs_ && next < todo_.size()) {
        const StudyRun* r = todo_[next++];
        const fs::path folder = dir_ / "scenarios" / r->folder;
        // The lock before the state: a run that another process finishes between a look at its
        // state and a look at its lock would be seen unfinished and free, and started afresh over
        // its results. Once the lock is free, no process is writing the folder.
        if (held_elsewhere(folder)) {   // another study, or a run a killed study left going
          note_busy(*r);
          continue;
        }
        // Finished since this study started, by another study on the same folder.
        const RunState state = state_of(folder);
        if (state == RunState::finished) {
          note_finished_elsewhere(*r);
          continue;
        }
        running_.push_back({r, launch(*r, dir_, threads_, state), Clock::now()});
      }
      if (g_study_signal != 0 && !forwarded_) forward_signal();
      if (g_study_signal != 0) next = todo_.size();
      // A line when a run ends, and every 10 s: enough to follow, not one per launch.
      if (ended || Clock::now() - last_line >= std::chrono::seconds(10)) {
        progress(todo_.size() - next);
        last_line = Clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (tty_) std::fputc('\n', stderr);
    return failed_;
  }

  void stop_children() noexcept {
    for (const Child& c : running_) ::kill(c.pid, SIGTERM);
    for (const Child& c : running_) {
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    running_.clear();
  }

  void forward_signal() {
    for (const Child& c : running_) ::kill(c.pid, SIGTERM);   // each writes a checkpoint and stops
    forwarded_ = true;
    std::cerr << "dempack study: stopping: the running scenarios write their checkpoints\n";
  }

  static bool held_elsewhere(const fs::path& folder) {
    try {
      return FolderLock::held_elsewhere(folder);
    } catch (const std::exception&) {
      return false;   // cannot tell: the run's own lock decides
    }
  }

  void note_finished_elsewhere(const StudyRun& r) {
    ++finished_elsewhere_;   // done, but not timed here: not in the time-left estimate
    std::cerr << (tty_ ? "\n" : "") << "dempack study: " << r.folder
              << " was finished by another process meanwhile; its results are kept\n";
  }

  void note_busy(const StudyRun& r) {
    ++busy_;
    const std::string pid = FolderLock::holder(dir_ / "scenarios" / r.folder);
    std::cerr << (tty_ ? "\n" : "") << "dempack study: " << r.folder << " is being run by another process"
              << (pid.empty() ? std::string() : " (pid " + pid + ")") << "; skipped\n";
  }

  /// Collects the runs that ended; true when any did.
  bool reap() {
    bool any = false;
    for (auto it = running_.begin(); it != running_.end();) {
      int status = 0;
      if (::waitpid(it->pid, &status, WNOHANG) != it->pid) {
        ++it;
        continue;
      }
      any = true;
      // Reaped: out of running_ at once, so that nothing below (which may throw) leaves a pid
      // that is no longer ours to be signalled by stop_children().
      const Child c = *it;
      it = running_.erase(it);
      const double seconds = std::chrono::duration<double>(Clock::now() - c.started).count();
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      const fs::path folder = dir_ / "scenarios" / c.run->folder;
      const bool in_use = WIFEXITED(status) && WEXITSTATUS(status) == folder_in_use_status;
      std::string unreadable;
      std::optional<study::RunRecord> record;
      try {
        if (ok) record = study::read_run(folder);
      } catch (const std::exception& e) {   // a summary that cannot be read: that run failed
        unreadable = e.what();
      }
      const bool finished = record.has_value();
      if (finished) {
        ++done_;
        // The run's whole wall time, as for the runs finished before this session: a resumed run
        // took more than this session's part of it, and the estimate would otherwise be too low.
        finished_seconds_ += std::isfinite(record->wall_seconds) ? record->wall_seconds : seconds;
      } else if (in_use || (!ok && held_elsewhere(folder))) {
        // Another process took the folder between our look and the run's lock; or, starting there,
        // changed it under our run before that found the lock held: the run is that process's.
        note_busy(*c.run);
      } else if (!interrupted() || !unreadable.empty()) {
        ++failed_;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        const fs::path log = dir_ / "logs" / (c.run->folder + ".log");
        std::cerr << (tty_ ? "\n" : "") << "dempack study: " << c.run->folder << " failed (exit status " << code
                  << "); "
                  << (!unreadable.empty() ? "its summary cannot be read: " + unreadable
                      : code == 126       ? "its log " + log.string() + " could not be opened"
                      : code == 127       ? "the program " + (program_dir() / "dempack").string() + " could not be started"
                                          : "see " + log.string())
                  << "\n";
      }
    }
    return any;
  }

  /// One line for the whole study: done (with the runs finished before this session) / running /
  /// left, and the time left (study/time_left.hpp).
  void progress(std::size_t left) const {
    std::vector<study::RunningRun> running;
    for (const Child& c : running_) {
      const auto [to_cap, whole] = seconds_to_cap(dir_ / "scenarios" / c.run->folder, c.run->scenario);
      running.push_back({std::chrono::duration<double>(Clock::now() - c.started).count(), to_cap, whole});
    }
    const study::TimeLeft t = study::estimate_time_left(done_ + earlier_runs_, finished_seconds_ + earlier_seconds_,
                                                        running, left, jobs_);
    // On a terminal the line is rewritten in place; in a log each update is a line of its own.
    std::fprintf(stderr, "%sstudy '%s': %zu of %zu done, %zu running, %zu left%s; %s%s", tty_ ? "\r\033[K" : "",
                 study_.name.c_str(), done_ + already_ + finished_elsewhere_, already_ + todo_.size(), running_.size(), left,
                 failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "", study::time_left_text(t).c_str(),
                 tty_ ? "" : "\n");
  }

  const Study& study_;
  fs::path dir_;
  std::vector<const StudyRun*> todo_;
  std::size_t jobs_;
  std::uint64_t threads_;
  std::vector<Child> running_;
  std::size_t done_ = 0, failed_ = 0, busy_ = 0, finished_elsewhere_ = 0;
  double finished_seconds_ = 0;
  std::size_t already_ = 0;
  double earlier_seconds_ = 0;
  std::size_t earlier_runs_ = 0;
  bool forwarded_ = false;
  bool tty_ = ::isatty(2) != 0;
};

/// The records of all the study's runs found in `dirs` (the first folder that has a run wins).
std::vector<std::optional<study::RunRecord>> gather(const std::vector<StudyRun>& runs, const std::vector<fs::path>& dirs) {
  std::vector<std::optional<study::RunRecord>> records(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const fs::path& d : dirs) {
      const fs::path folder = d / "scenarios" / runs[k].folder;
      auto r = study::read_run(folder);
      if (!r) continue;
      if (const std::string why = made_otherwise(runs[k], folder); !why.empty()) {
        std::cerr << "dempack study: warning: " << folder.string() << " " << why
                  << ", not as this study defines it; it is left out of the report\n";
        continue;
      }
      if (records[k] && records[k]->state_checksum != r->state_checksum)
        std::cerr << "dempack study: warning: " << runs[k].folder << " differs between folders (state checksum "
                  << records[k]->state_checksum << " vs " << r->state_checksum << "); the first is reported\n";
      if (!records[k]) records[k] = std::move(r);
    }
  return records;
}

void report(const Study& study, const std::vector<StudyRun>& runs, const std::vector<fs::path>& sources,
            const fs::path& out, bool plots) {
  const auto records = gather(runs, sources);
  const std::string older = study::write_report(study, runs, records, out);
  std::size_t finished = 0;
  for (const auto& r : records) finished += r.has_value();
  std::cerr << "dempack study: report of " << finished << " of " << runs.size() << " runs in " << out.string() << "/\n";
  if (!older.empty())
    std::cerr << "dempack study: warning: " << older << "\n";
  const bool drawn = plots && finished > 0 && make_figures("study", out);
  if (!drawn) warn_if_figures_older("study", out);
  std::cout << (out / "tables.md").string() << "\n";
}

int run_merge(const Args& a) {
  if (a.positional().empty()) throw InputError("--merge", "(no folders)", "give the study folders to merge");
  std::vector<fs::path> dirs;
  std::optional<Study> study;
  std::string text;
  for (const std::string& d : a.positional()) {
    const fs::path file = fs::path(d) / "study.toml";
    if (!fs::exists(file)) throw InputError("--merge", d, "is not a study folder (no study.toml)");
    const std::string t = study::detail::read_file(file);
    if (study && t != text) throw InputError("--merge", d, "holds a different study than " + dirs.front().string());
    if (!study) study = Study::parse_toml(t, file.string(), fs::path(d)), text = t;
    dirs.emplace_back(d);
  }
  const std::vector<StudyRun> runs = study->runs();
  const fs::path out = a.folder("--out", "runs/study-" + study->name + "-merged");
  make_output_folder(out, "--out");
  report(*study, runs, dirs, out, !a.has("--no-plots"));
  return 0;
}

}  // namespace

int run_study(const std::vector<std::string>& argv) {
  const Args a(argv, {"--set", "--replicates", "--out", "--only", "--shard", "--jobs", "--threads", "--reading"},
               {"--quick", "--reduced", "--print", "--status", "--report", "--merge", "--no-plots", "--allow-large-dt",
                "--help"});
  if (a.has("--help")) {
    study_help();
    return 0;
  }
  if (a.has("--merge")) {
    for (const char* f : {"--set", "--replicates", "--only", "--shard", "--jobs", "--threads", "--reading", "--quick",
                          "--reduced", "--print", "--status", "--report", "--allow-large-dt"})
      if (a.has(f)) throw InputError(f, a.shown(f), "cannot be combined with --merge (it reads the shards' own study)");
    return run_merge(a);
  }
  const Study study = build_study(a);
  const Selection sel = parse_selection(a);
  const std::vector<StudyRun> runs = study.runs();
  const std::vector<const StudyRun*> chosen = select(study, runs, sel);
  refuse_undone_sets(a, study, chosen);
  const fs::path dir = a.folder("--out", "runs/study-" + study.name);
  // The job and thread counts are checked with --print too: a command line that prints is one
  // that runs.
  const long jobs = a.integer("--jobs", 1);
  require(jobs >= 1 && jobs <= 4096, "--jobs", static_cast<double>(jobs), "must be in [1, 4096]");
  const long cores = std::max(1u, std::thread::hardware_concurrency());
  const long threads = a.integer("--threads", std::max(1L, cores / jobs));
  require(threads >= 1 && threads <= 4096, "--threads", static_cast<double>(threads), "must be in [1, 4096]");
  if (a.has("--status") && (a.has("--print") || a.has("--report")))
    throw InputError("--status", a.has("--print") ? "--print" : "--report", "cannot be combined: choose one");
  if (a.has("--print") && a.has("--report")) throw InputError("--print", "--report", "cannot be combined: choose one");
  // The report covers every finished run of the study, whatever is selected to run: the same
  // command line plus --report is accepted, and says so.
  if (a.has("--report") && (a.has("--only") || a.has("--shard")))
    std::cerr << "dempack study: --report covers every finished run of the study; --only and --shard choose the "
                 "runs to run, not those reported\n";
  if (a.has("--status")) {
    print_status(study, chosen, dir);
    return 0;
  }
  if (!a.has("--report")) check_runs(chosen);
  if (a.has("--print")) {
    std::cout << "# study '" << study.name << "': " << chosen.size() << " of " << runs.size() << " runs, folder "
              << dir.string() << "/scenarios/\n";
    for (const StudyRun* r : chosen)
      std::cout << r->index + 1 << " " << r->folder << " seed " << r->scenario.particles.seed << "\n";
    return 0;
  }
  claim_folder(study, dir);
  if (!a.has("--report")) check_records(chosen, dir);

  std::vector<const StudyRun*> todo;
  std::size_t already = 0, timed = 0;
  double already_seconds = 0;
  for (const StudyRun* r : chosen) {
    if (const auto record = study::read_run(dir / "scenarios" / r->folder)) {
      ++already;
      if (std::isfinite(record->wall_seconds)) {
        already_seconds += record->wall_seconds;
        ++timed;
      }
    } else {
      todo.push_back(r);
    }
  }
  std::size_t failed = 0;
  bool interrupted = false;
  if (!a.has("--report")) {
    std::cerr << "dempack study: '" << study.name << "': " << chosen.size() << " of " << runs.size() << " runs selected, "
              << already << " already finished, " << todo.size() << " to run, " << jobs << " at a time x " << threads
              << " thread(s); folder " << dir.string() << "/\n";
    if (!study.physics_note.empty()) std::cerr << "dempack study: " << study.physics_note << "\n";
    on_stop_signals(on_study_signal);
    Runner runner(study, dir, todo, static_cast<std::size_t>(jobs), static_cast<std::uint64_t>(threads),
                  already, already_seconds, timed);
    failed = runner.run();
    interrupted = runner.interrupted();
    if (runner.busy())
      std::cerr << "dempack study: " << runner.busy()
                << " run(s) skipped: another process is running them; the report leaves them out until they finish\n";
  }
  report(study, runs, {dir}, dir, !a.has("--no-plots") && !interrupted);
  if (interrupted) {
    std::cerr << "dempack study: interrupted; the same command continues where it stopped\n";
    return 128 + static_cast<int>(g_study_signal);
  }
  if (failed) {
    std::cerr << "dempack study: " << failed << " run(s) failed (see logs/)\n";
    return 1;
  }
  return 0;
}

}  // namespace dempack::cli
