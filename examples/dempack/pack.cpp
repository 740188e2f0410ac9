// dempack pack: the paper's packing process for one scenario, to a settled bed on disk.
//
//   scenario (embedded default, --preset paper, or a TOML file; --set key=value overrides)
//   -> validation of every value, the time step and the output folder, before any work
//   -> radii drawn, contact-free insertion at the initial porosity
//   -> settling under gravity until the mean speed is below the threshold (or the time cap, or a signal)
//      with progress on stderr and thermo.csv, VTK snapshots, periodic checkpoints
//   -> the packing analysis of the final state, summary.json
//
// `dempack pack --resume DIR` continues from DIR/checkpoint.bin, bitwise identical to a run that was
// never interrupted. One process at a time per folder: a run holds the folder's lock
// (folder_lock.hpp) while it lives, and a second one on the same folder is refused.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>
#include <utility>
#include <variant>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <dempack/analysis/from_simulation.hpp>
#include <dempack/analysis/report.hpp>
#include <dempack/contact/dispatch.hpp>
#include <dempack/io/atomic_file.hpp>
#include <dempack/io/checkpoint.hpp>
#include <dempack/io/json.hpp>
#include <dempack/io/scenario.hpp>
#include <dempack/io/vtk.hpp>
#include <dempack/solver/progress.hpp>
#include <dempack/solver/simulation.hpp>
#include <dempack/solver/stop.hpp>
#include <dempack/study/report.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "figures.hpp"
#include "folder_lock.hpp"
#include "stop_signals.hpp"

namespace dempack::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) { g_signal = s; }

/// The stop rule is tested every this many steps: at fixed step numbers, so that an interrupted
/// and resumed run stops at exactly the step of an uninterrupted one.
constexpr std::uint64_t stop_check_interval = 100;

constexpr const char* checkpoint_file = "checkpoint.bin";
/// A run's build where its checkpoint does not say (written before checkpoint format 3).
constexpr const char* unknown_build = "unknown (a dempack before checkpoint format 3)";

void pack_help() {
  std::cout <<
      "usage: dempack pack [SCENARIO.toml] [flags]\n"
      "  (no scenario)          the embedded default: 1000 particles, the paper's bed depth and porosity\n"
      "  --preset default|paper base scenario (default without a file; a file is read over 'paper')\n"
      "  --set section.key=V    override any scenario value (repeatable, in order: a later one of the same\n"
      "                         key wins), e.g. --set particles.count=500\n"
      "  --out DIR              output folder (default runs/<scenario name>)\n"
      "  --print-config         print the full effective scenario as TOML and exit\n"
      "  --resume DIR           continue the run in DIR from its last checkpoint\n"
      "  --allow-large-dt       accept dt above 0.3 Rayleigh times\n"
      "  --threads N            OpenMP threads (results do not depend on it)\n"
      "  --force                reuse an output folder that holds an earlier run, finished or not: its\n"
      "                         results are replaced\n"
      "  --no-plots             no figures (otherwise drawn by dempack_plot.py when matplotlib is present)\n"
      "  --stop-after-steps N   stop as if interrupted after N steps (checkpoint written; for testing resume)\n"
      "Writes DIR/summary.json, thermo.csv, particles_*.vtp + particles.pvd, checkpoint.bin and the analysis CSVs.\n"
      "Exit status: 0 done, 2 bad input (nothing run), 75 the folder is in use by another dempack pack,\n"
      "128 + N stopped by signal N (resume with --resume DIR).\n";
}

struct PackRequest {
  Scenario scenario;
  fs::path out_dir;
  bool resume = false;
  std::string checkpoint_scenario;      ///< --resume: the scenario text of the checkpoint read before the lock
  std::uint64_t stop_after_steps = 0;   ///< 0 = off
};

/// A resume goes on with its checkpoint's scenario. A scenario.toml changed since the run started
/// would then describe a run that was not made (a study judges finished runs by that file, and a
/// user rereads it): refused, naming the first line that differs. Where the folder is and how many
/// threads run it are not part of the comparison (a folder may be moved, --threads changed).
void refuse_edited_scenario(const fs::path& dir, const std::string& checkpoint_scenario) {
  const fs::path file = dir / "scenario.toml";
  if (!fs::exists(file)) return;
  const auto normal = [](Scenario s) {
    s.output.out_dir.clear();
    s.run.threads = 0;
    return s.to_toml();
  };
  std::string now;
  try {
    now = normal(Scenario::parse_toml_file(file, Scenario::paper()));
  } catch (const InputError& e) {
    throw InputError("--resume", dir.string(), "its scenario.toml cannot be read (" + std::string(e.what()) +
                                                   "); a resume goes on with the scenario of its checkpoint: restore "
                                                   "the file, or remove it");
  }
  const std::string was = normal(Scenario::parse_toml(checkpoint_scenario, "checkpoint", Scenario::paper()));
  if (now == was) return;
  std::istringstream a(now), b(was);
  std::string line_now, line_was;
  while (std::getline(a, line_now) && std::getline(b, line_was) && line_now == line_was) {
  }
  const auto setting = [](const std::string& line) {   // without its comment
    return std::string(detail::trim_blanks(std::string_view(line).substr(0, line.find('#'))));
  };
  throw InputError("--resume", dir.string(),
                   "its scenario.toml was changed after the run started (it has '" + setting(line_now) +
                       "' where the run has '" + setting(line_was) +
                       "'); a resume goes on with the scenario of its checkpoint. Restore the file, or run the changed "
                       "scenario afresh (dempack pack FILE --out DIR --force)");
}

/// Builds and validates the scenario from the flags. Nothing is written here.
PackRequest parse_request(const Args& a) {
  PackRequest req;
  if (a.has("--resume")) {
    for (const char* f : {"--preset", "--set", "--out", "--allow-large-dt", "--force"})
      if (a.has(f)) throw InputError(f, a.shown(f), "cannot be combined with --resume (the checkpoint holds the scenario)");
    if (!a.positional().empty()) throw InputError("argument", a.positional().front(), "cannot be combined with --resume");
    req.resume = true;
    req.out_dir = a.text("--resume", "");
    const Checkpoint c = read_checkpoint(req.out_dir / checkpoint_file);
    req.checkpoint_scenario = c.scenario;
    req.scenario = Scenario::parse_toml(c.scenario, (req.out_dir / checkpoint_file).string(), Scenario::paper());
    req.scenario.output.out_dir = req.out_dir.string();
  } else {
    if (a.positional().size() > 1) throw InputError("argument", a.positional()[1], "only one scenario file is accepted");
    const std::string preset = a.text("--preset", a.positional().empty() ? "default" : "paper");
    Scenario base;
    if (preset == "default") base = Scenario::reduced_default();
    else if (preset == "paper") base = Scenario::paper();
    else throw InputError("--preset", preset, "unknown preset; valid: default, paper");
    req.scenario = a.positional().empty() ? base : Scenario::parse_toml_file(a.positional().front(), base);
    for (const std::string& s : a.all("--set")) req.scenario.apply_override(s);
    // A flag and an override that choose the same thing: one of them would be silently dropped.
    for (const std::string& s : a.all("--set")) {
      const std::string key(Scenario::override_key(s));
      if (key == "output.out_dir" && a.has("--out"))
        throw InputError("--out", a.text("--out", ""), "and --set " + s + " both choose the folder; give one");
      if (key == "run.threads" && a.has("--threads"))
        throw InputError("--threads", a.text("--threads", ""), "and --set " + s + " both choose the threads; give one");
    }
    if (a.has("--out")) req.scenario.output.out_dir = a.folder("--out", "");
    if (a.has("--allow-large-dt")) req.scenario.run.allow_large_dt = true;
    req.out_dir = req.scenario.effective_out_dir();
  }
  if (a.has("--threads")) {
    const long t = a.integer("--threads", 0);
    require(t >= 1 && t <= 4096, "--threads", static_cast<double>(t), "must be in [1, 4096]");
    req.scenario.run.threads = static_cast<std::uint64_t>(t);
  }
  if (a.has("--stop-after-steps")) {
    const long n = a.integer("--stop-after-steps", 0);
    require(n >= 1, "--stop-after-steps", static_cast<double>(n), "must be >= 1");
    req.stop_after_steps = static_cast<std::uint64_t>(n);
  }
  req.scenario.validate();
  return req;
}

/// A run is finished when its summary names a stop rule other than an interruption (the study's
/// reading of a run folder; a damaged summary throws, naming the file).
bool finished_run(const fs::path& dir) { return study::read_run(dir).has_value(); }

/// Whether `name` is a file `dempack pack` writes (and may replace with --force).
bool written_by_pack(const std::string& name) {
  static const std::set<std::string> fixed = {"summary.json",  "scenario.toml", "thermo.csv", "particles.pvd",
                                              "checkpoint.bin", "structure.csv", "figures",    folder_lock_file};
  if (fixed.count(name)) return true;
  for (const char* table : analysis::table_files)
    if (name == table) return true;
  // A temporary of an atomic write (name.tmp, or name.PID.tmp where several processes may write
  // it: a study's scenario.toml) that a kill left behind.
  if (const std::string target = io::atomic_target_name(name); !target.empty()) return written_by_pack(target);
  return name.rfind("particles_", 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".vtp") == 0;
}

/// A folder that exists must be a folder, holding only dempack's own files (checked before the
/// lock file is made in it, and again by check_output_folder once the lock is held).
void refuse_foreign_folder(const PackRequest& req) {
  if (req.resume) return;
  const fs::path dir = req.out_dir;
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir)) throw InputError("output.out_dir", dir.string(), "exists and is not a folder");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!written_by_pack(name))
      throw InputError("output.out_dir", dir.string(), "holds '" + name + "', not written by dempack pack: choose another --out");
  }
}

/// A new run goes into a missing or empty folder. A folder with an earlier run (finished or not:
/// a long run is never lost to a typo) is reused only with --force, which replaces dempack's own
/// files and nothing else; a folder with other files is refused.
void check_output_folder(const PackRequest& req, bool force) {
  refuse_foreign_folder(req);
  if (req.resume || force || !fs::exists(req.out_dir)) return;
  const fs::path dir = req.out_dir;
  bool empty = true;   // but for the lock: it says nothing about a run
  for (const auto& e : fs::directory_iterator(dir)) empty = empty && e.path().filename() == folder_lock_file;
  if (empty) return;
  if (fs::exists(dir / checkpoint_file) && !finished_run(dir))
    throw InputError("output.out_dir", dir.string(),
                     "holds an unfinished run; continue it with --resume " + dir.string() + ", or pass --force to replace it");
  throw InputError("output.out_dir", dir.string(), "holds an earlier run; pass --force to replace it");
}

/// The run folder's lock (folder_lock.hpp), taken in a folder that exists and holds nothing
/// foreign. Another process holding it is refused (FolderInUse, exit folder_in_use_status); where
/// the file system gives no lock, a warning, and the run goes on without.
FolderLock lock_output_folder(const PackRequest& req) {
  FolderLock lock = FolderLock::try_take(req.out_dir);
  if (lock.held_elsewhere()) {
    const std::string pid = FolderLock::holder(req.out_dir);
    throw FolderInUse(req.resume ? "--resume" : "output.out_dir", req.out_dir.string(),
                      "is in use by another dempack process" + (pid.empty() ? std::string() : " (pid " + pid + ")") +
                          ", which holds its " + folder_lock_file + ": wait for it to end, or choose another folder");
  }
  if (!lock.taken())
    std::cerr << "dempack pack: warning: " << lock.unavailable()
              << "; running without the folder lock (a second process on this folder would not be refused)\n";
  return lock;
}

json::Value size_report_json(const SizeReport& s) {
  json::Value o{json::Object{}};
  o.set("count", s.count);
  o.set("min_radius", s.min_radius);
  o.set("max_radius", s.max_radius);
  o.set("mean_radius", s.mean_radius);
  o.set("std_radius", s.std_radius);
  o.set("d10", s.d10);
  o.set("d50", s.d50);
  o.set("d90", s.d90);
  o.set("solid_volume", s.solid_volume);
  return o;
}

json::Value time_step_json(const TimeStepReport& t) {
  json::Value o{json::Object{}};
  o.set("dt", t.dt);
  o.set("min_radius", t.min_radius);
  o.set("impact_speed", t.impact_speed);
  o.set("rayleigh_time", t.rayleigh_time);
  o.set("hertz_time", t.hertz_time);
  o.set("dt_over_rayleigh", t.rayleigh_fraction());
  o.set("dt_over_hertz", t.hertz_fraction());
  if (t.hooke) {
    o.set("hooke_time", t.hooke_time);
    o.set("dt_over_hooke", t.hooke_fraction());
  }
  return o;
}

/// Per-particle net contact force of the last step (N, gravity excluded; van der Waals across gaps
/// included) and number of touching particle contacts, in the simulation's array order, for the VTK files.
template <class Sim>
void contact_fields(const Sim& sim, std::vector<Vec3>& net, std::vector<std::int32_t>& z) {
  const std::size_t n = sim.particles().size();
  net.assign(n, Vec3::Zero());
  z.assign(n, 0);
  sim.for_each_contact([&](std::size_t i, long j, const PairForce& f) {
    net[i] += f.force;
    if (j >= 0) {
      net[static_cast<std::size_t>(j)] -= f.force;
      if (f.touching) {
        ++z[i];
        ++z[static_cast<std::size_t>(j)];
      }
    }
  });
}

/// structure.csv: the packing's structure and distance from equilibrium along the run.
constexpr const char* structure_header =
    "step,time_s,mean_speed_m_s,kinetic_energy_J,kinetic_energy_ratio,unbalanced_force_ratio,porosity,porosity_bulk,"
    "coordination_number,rdf_first_peak_r_over_d";

/// The header and the whole rows of a step-keyed CSV (thermo.csv, structure.csv), each with its
/// step. A row is whole when it ends in a newline and has the header's number of fields: one cut
/// short (a full disk, a kill in mid-write) is not.
struct StepRows {
  std::string header;
  std::vector<std::pair<std::uint64_t, std::string>> rows;
};

StepRows read_step_rows(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  StepRows out;
  std::ptrdiff_t fields = -1;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t eol = text.find('\n', at);
    if (eol == std::string::npos) break;   // no newline: cut short
    const std::string line = text.substr(at, eol - at);
    at = eol + 1;
    if (line.empty()) continue;
    const std::ptrdiff_t commas = std::count(line.begin(), line.end(), ',');
    if (fields < 0) {
      fields = commas;
      out.header = line;
      continue;
    }
    std::uint64_t step = 0;
    const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), step);
    if (commas == fields && ec == std::errc{} && *end == ',') out.rows.emplace_back(step, line);
  }
  return out;
}

/// Keeps the whole rows of a step-keyed CSV up to `step` (a resumed run writes the later ones
/// again). Rewritten atomically: a kill meanwhile leaves the file as it was, never empty.
/// A missing file (removed by hand, or by a `--force` killed while clearing the folder before it
/// removed the checkpoint, as older versions could be) starts again with its header, and a warning.
void truncate_rows(const fs::path& file, std::uint64_t step, const char* header) {
  if (!fs::exists(file)) {
    std::cerr << "dempack pack: warning: " << file.string() << " is missing; it is written again from step " << step
              << ", without the rows before it\n";
    io::write_file_atomically(file, std::string(header) + "\n", "run history");
    return;
  }
  const StepRows r = read_step_rows(file);
  std::string kept = r.header.empty() ? "" : r.header + "\n";
  for (const auto& [row_step, line] : r.rows)
    if (row_step <= step) kept += line + "\n";
  io::write_file_atomically(file, kept, "run history");
}

/// The step of the last whole row of a step-keyed CSV (UINT64_MAX if it has none).
std::uint64_t last_row_step(const fs::path& file) {
  const StepRows r = read_step_rows(file);
  return r.rows.empty() ? UINT64_MAX : r.rows.back().first;
}

/// Appends one row; a row that cannot be written (a full disk) stops the run with an error naming
/// the file rather than leaving a gap in its history. The last checkpoint stays as it was.
void append_row(const fs::path& file, const std::string& row) {
  std::ofstream out(file, std::ios::app);
  out << row << "\n";
  out.flush();
  if (!out) throw OutputError("cannot append a row to " + file.string());
}

template <class Model>
class PackRun {
 public:
  /// `checkpoint`: for a resume, the one read under the folder's lock (its state is read once).
  PackRun(const PackRequest& req, Insertion start, const TimeStepReport& ts, const SizeReport& sizes,
          std::optional<Checkpoint> checkpoint)
      : req_(req),
        checkpoint_(std::move(checkpoint)),
        s_(req.scenario),
        dir_(req.out_dir),
        ts_(ts),
        sizes_(sizes),
        box_height_(start.box.extent().z()),
        sim_({s_.material, s_.wall_material}, 1, std::move(start.particles), start.box, config(s_, sizes)),
        rule_{s_.run.stop_mean_speed, s_.stop_min_time(box_height_), s_.run.max_time, s_.run.stop_unbalanced_force,
              s_.run.stop_kinetic_energy_ratio, s_.run.stop_consecutive_checks},
        estimator_(rule_.mean_speed, rule_.min_time, rule_.max_time),
        pvd_(dir_ / "particles.pvd") {}

  int run() {
    fs::create_directories(dir_);
    if (req_.resume) resume();
    else start_fresh();
    const StopReason reason = settle();
    return finish(reason);
  }

 private:
  static SimulationConfig config(const Scenario& s, const SizeReport& sizes) {
    SimulationConfig c;
    c.dt = s.run.dt;
    c.gravity = s.run.gravity_vector();
    c.options = s.model.contact_options();
    c.skin = s.skin(sizes.min_radius);
    return c;
  }

  void start_fresh() {
    std::vector<fs::path> old;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      // Not the lock this process holds: a new file in its place would be a second, free lock.
      // Not scenario.toml, replaced atomically below: a second pack started on this folder (a
      // second study's) reads it before it finds the lock held, and must not find it gone. Nor a
      // temporary of it (scenario.toml.PID.tmp): that second study may be writing it right now,
      // and would fail to rename it.
      const bool scenario_file = name == "scenario.toml" || io::atomic_target_name(name) == "scenario.toml";
      if (written_by_pack(name) && name != folder_lock_file && !scenario_file) old.push_back(e.path());
    }
    // summary.json first: a kill while clearing must not leave a folder that reads as finished.
    // The checkpoint next: nor one that reads as resumable, with its history half removed.
    std::stable_partition(old.begin(), old.end(), [](const fs::path& f) { return f.filename() == checkpoint_file; });
    std::stable_partition(old.begin(), old.end(), [](const fs::path& f) { return f.filename() == "summary.json"; });
    for (const auto& f : old) fs::remove_all(f);
    io::write_file_atomically(dir_ / "scenario.toml", s_.to_toml(), "scenario");
    std::ofstream(dir_ / "thermo.csv") << thermo_header << "\n";
    if (s_.output.structure_every_steps) std::ofstream(dir_ / "structure.csv") << structure_header << "\n";
    progress(motion_stats(sim_.particles()));
    if (s_.output.structure_every_steps) structure_row(motion_stats(sim_.particles()));
    snapshot();
    write_checkpoint_now();
  }

  void resume() {
    Checkpoint c = std::move(checkpoint_.value());   // read under the lock, its model checked (run_pack)
    checkpoint_.reset();
    {
      std::istringstream is(std::move(c.payload));   // freed once the state is read
      sim_.read_state(is);
    }
    if (sim_.step_count() != c.step)
      throw CheckpointError("checkpoint header says step " + std::to_string(c.step) + ", its state step " +
                            std::to_string(sim_.step_count()) + ": damaged, refusing to resume");
    min_mean_speed_ = c.lowest_mean_speed;
    streak_ = c.equilibrium_streak;
    earlier_wall_seconds_ = c.wall_seconds;
    note_builds(std::move(c.builds));
    truncate_rows(dir_ / "thermo.csv", c.step, thermo_header);
    if (s_.output.structure_every_steps) truncate_rows(dir_ / "structure.csv", c.step, structure_header);
    pvd_ = PvdCollection::load(dir_ / "particles.pvd");
    pvd_.drop_after(sim_.time());
    std::cerr << "dempack pack: resumed " << dir_.string() << " at step " << c.step << " (t = " << sim_.time()
              << " s)\n";
  }

  /// The programs before this one (from the checkpoint), then this one unless it was the last.
  /// A resume by another build continues the run, as a user rebuilding mid-study expects, but says
  /// so: it is bitwise the uninterrupted run only if the two builds compute the same.
  void note_builds(std::vector<std::string> earlier) {
    builds_ = std::move(earlier);
    if (builds_.empty()) builds_.push_back(unknown_build);   // a checkpoint of format 1 or 2
    const std::string self = build_id();
    if (builds_.back() == self) return;
    std::cerr << "dempack pack: note: the checkpoint was written by build " << builds_.back() << "; this is build "
              << self << ": the resumed run is bitwise the uninterrupted one only if the two compute the same "
                 "(summary.json lists both under \"builds\")\n";
    builds_.push_back(self);
  }

  std::uint64_t next_multiple(std::uint64_t step, std::uint64_t every) const {
    return every == 0 ? UINT64_MAX : (step / every + 1) * every;
  }

  StopReason settle() {
    const auto& out = s_.output;
    const std::uint64_t max_steps = static_cast<std::uint64_t>(std::ceil(rule_.max_time / s_.run.dt));
    last_row_wall_ = last_checkpoint_wall_ = Clock::now();
    row_step_ = sim_.step_count();
    std::uint64_t steps_this_session = 0;
    if (req_.resume) {
      // A run killed after the checkpoint of the step where it stopped, before its final files:
      // it stops there again.
      const MotionStats m = motion_stats(sim_.particles());
      const std::uint64_t now = sim_.step_count();
      StopReason r = StopReason::none;
      // The count reached: the uninterrupted run stopped at this very check. Not measured again:
      // the contact forces after read_state differ from the step's by one step's change, which
      // could tip a ratio that held by a hair.
      if (rule_.tests_equilibrium() && streak_ >= rule_.consecutive) r = rule_.equilibrium_reason();
      if (r == StopReason::none && now > 0 && (now % stop_check_interval == 0 || now >= max_steps))
        r = rule_.check(sim_.time(), m.mean_speed);
      if (r != StopReason::none) {
        final_stats_ = m;
        return r;
      }
    }
    while (true) {
      const std::uint64_t now = sim_.step_count();
      if (now >= max_steps) {   // resumed from the final checkpoint of a finished run
        final_stats_ = motion_stats(sim_.particles());
        return StopReason::time_cap;
      }
      std::uint64_t next = std::min({next_multiple(now, stop_check_interval), next_multiple(now, out.progress_every_steps),
                                     next_multiple(now, out.snapshot_every_steps),
                                     next_multiple(now, out.checkpoint_every_steps), next_multiple(now, out.structure_every_steps),
                                     next_multiple(now, rule_.tests_equilibrium() ? s_.run.stop_check_every_steps : 0),
                                     max_steps});
      if (req_.stop_after_steps) next = std::min(next, sim_.step_count() - steps_this_session + req_.stop_after_steps);
      sim_.run(next - now);
      steps_this_session += next - now;
      const std::uint64_t step = sim_.step_count();
      const MotionStats m = motion_stats(sim_.particles());
      if (sim_.time() >= rule_.min_time) min_mean_speed_ = std::min(min_mean_speed_, m.mean_speed);
      const double seconds_since_row = std::chrono::duration<double>(Clock::now() - last_row_wall_).count();
      if (step % out.progress_every_steps == 0 || seconds_since_row >= out.progress_seconds) progress(m);
      if (out.snapshot_every_steps && step % out.snapshot_every_steps == 0) snapshot();
      if (out.structure_every_steps && step % out.structure_every_steps == 0) structure_row(m);
      // The equilibrium check counts before a checkpoint is written, so that the checkpoint of
      // this step carries the count that includes it.
      const StopReason equilibrium_stop =
          rule_.tests_equilibrium() && step % s_.run.stop_check_every_steps == 0
              ? rule_.check_equilibrium(sim_.time(), equilibrium(sim_, s_.run.gravity, m), streak_)
              : StopReason::none;
      StopReason stop = equilibrium_stop;
      if (stop == StopReason::none && (step % stop_check_interval == 0 || step >= max_steps)) {
        const StopReason r = rule_.check(sim_.time(), m.mean_speed);
        if (r != StopReason::none || step >= max_steps) stop = r == StopReason::none ? StopReason::time_cap : r;
      }
      // No checkpoint at the step where the run stops. finish() writes the final files from this
      // step's own contact forces; a run killed before they are all written resumes from the
      // checkpoint before and comes back here by the same steps. From a checkpoint of this step it
      // would have only the forces of an evaluation after read_state, which differ from the step's
      // by one step's change, and so would its analysis (the state and its checksum would not).
      const double seconds_since_ckpt = std::chrono::duration<double>(Clock::now() - last_checkpoint_wall_).count();
      if (stop == StopReason::none && ((out.checkpoint_every_steps && step % out.checkpoint_every_steps == 0) ||
                                       (out.checkpoint_seconds > 0 && seconds_since_ckpt >= out.checkpoint_seconds)))
        write_checkpoint_now();
      // The stop rule before the signal: an interruption at a step where the rule holds would
      // otherwise let the resumed run go past the step where an uninterrupted one stops.
      if (stop != StopReason::none) {
        final_stats_ = m;
        return stop;
      }
      if (g_signal != 0 || (req_.stop_after_steps && steps_this_session >= req_.stop_after_steps)) {
        final_stats_ = m;
        return StopReason::signal;
      }
    }
  }

  void progress(const MotionStats& m) {
    const auto wall_now = Clock::now();
    const double seconds = std::chrono::duration<double>(wall_now - last_row_wall_).count();
    const std::uint64_t step = sim_.step_count();
    ProgressRow r;
    r.step = step;
    r.time = sim_.time();
    r.mean_speed = m.mean_speed;
    r.max_speed = m.max_speed;
    r.kinetic_energy = m.kinetic_energy;
    const auto& tally = sim_.diagnostics().contacts;
    r.contacts = tally.pairs + tally.walls;
    r.max_overlap_ratio = tally.max_overlap_ratio;
    r.particle_steps_per_second =
        seconds > 0 ? static_cast<double>(step - row_step_) * static_cast<double>(sim_.particles().size()) / seconds : 0;
    r.sim_time_left = estimator_.sim_time_left(r.time, r.mean_speed);
    const double sim_rate = seconds > 0 ? static_cast<double>(step - row_step_) * s_.run.dt / seconds : 0;
    r.wall_seconds_left = sim_rate > 0 ? r.sim_time_left / sim_rate : std::nan("");
    std::cerr << progress_line(r) << "\n";
    append_row(dir_ / "thermo.csv", thermo_line(r));
    last_row_wall_ = wall_now;
    row_step_ = step;
  }

  /// A structure.csv row: the paper's porosity, coordination and RDF peak of the current state
  /// (the full analysis), with the equilibrium ratios of the stop rules.
  void structure_row(const MotionStats& m) {
    const auto packing = analysis::packing_from_simulation(sim_);
    const analysis::AnalysisResult a = analysis::analyze(packing, s_.analysis_options());
    const Equilibrium e = equilibrium(sim_, s_.run.gravity, m);
    const double d = a.mean_diameter;
    char line[512];
    std::snprintf(line, sizeof line, "%llu,%.9g,%.6e,%.6e,%.6e,%.6e,%.6f,%.6f,%.4f,%.4f",
                  static_cast<unsigned long long>(sim_.step_count()), sim_.time(), m.mean_speed, m.kinetic_energy,
                  e.kinetic_energy_ratio, e.unbalanced_force_ratio, a.porosity.bed.porosity, a.porosity.bulk.porosity,
                  a.coordination.pairs_only.all, analysis::peak_position(a.rdf, 0.5 * d, 1.5 * d) / d);
    append_row(dir_ / "structure.csv", line);
  }

  static std::string snapshot_name(std::uint64_t step) {
    char name[64];
    std::snprintf(name, sizeof name, "particles_%012llu.vtp", static_cast<unsigned long long>(step));
    return name;
  }

  /// Whether this step's snapshot is listed and on disk (written atomically: whole if there).
  bool has_snapshot_now() const {
    const std::string name = snapshot_name(sim_.step_count());
    for (const auto& e : pvd_.entries())
      if (e.file == name) return fs::exists(dir_ / name);
    return false;
  }

  void snapshot() {
    std::vector<Vec3> net;
    std::vector<std::int32_t> z;
    contact_fields(sim_, net, z);
    const std::string name = snapshot_name(sim_.step_count());
    write_vtp(dir_ / name, sim_.particles(), net, z);
    pvd_.add(sim_.time(), name);
  }

  void write_checkpoint_now() {
    Checkpoint c;
    c.model_name = Model::name();
    c.scenario = s_.to_toml();
    c.step = sim_.step_count();
    c.lowest_mean_speed = min_mean_speed_;
    c.equilibrium_streak = streak_;
    c.builds = builds_;
    c.wall_seconds = earlier_wall_seconds_ + std::chrono::duration<double>(Clock::now() - started_).count();
    std::ostringstream os;
    sim_.write_state(os);
    c.payload = std::move(os).str();   // moved, not copied: the state is most of the run's memory
    write_checkpoint(dir_ / checkpoint_file, c);
    last_checkpoint_wall_ = Clock::now();
  }

  int finish(StopReason reason) {
    const bool interrupted = reason == StopReason::signal;
    // The last row of a finished run; an interrupted one leaves it to the session that resumes. A
    // resumed run that stops at once (killed after a checkpoint at its stopping step) looks at the
    // file: no step of this session has written it.
    if (!interrupted && (row_step_ != sim_.step_count() || last_row_step(dir_ / "thermo.csv") != sim_.step_count()))
      progress(final_stats_);
    // An interrupted run's checkpoint is what it resumes from. A finished run's comes last, after
    // summary.json: until that is written a kill resumes from the checkpoint before the stop (see
    // settle()), so that every final file is made from the stopping step's own forces.
    if (interrupted) write_checkpoint_now();
    // A folder from a dempack that checkpointed its stopping step, killed after that checkpoint,
    // comes here at once on resume: it keeps the final snapshot and structure row its first pass
    // wrote (written again they would hold the forces of the evaluation after read_state).
    if (!interrupted && (s_.output.snapshot_every_steps == 0 || sim_.step_count() % s_.output.snapshot_every_steps != 0) &&
        !has_snapshot_now())
      snapshot();
    if (!interrupted && s_.output.structure_every_steps && sim_.step_count() % s_.output.structure_every_steps != 0 &&
        last_row_step(dir_ / "structure.csv") != sim_.step_count())
      structure_row(final_stats_);
    const double wall = std::chrono::duration<double>(Clock::now() - started_).count();

    json::Value summary{json::Object{}};
    summary.set("scenario", s_.name);
    summary.set("model", Model::name());
    summary.set("build", build_id());   // of this session's program; a resumed run may have had others:
    json::Array builds;                  // every program that ran it, oldest first
    for (const std::string& b : builds_) builds.push_back(b);
    summary.set("builds", std::move(builds));
    summary.set("normal_model", s_.model.normal);
    summary.set("cohesion", s_.model.cohesion);
    summary.set("particles", sim_.particles().size());
    summary.set("steps", sim_.step_count());
    summary.set("simulated_time", sim_.time());
    summary.set("wall_seconds_this_session", wall);
    summary.set("wall_seconds", earlier_wall_seconds_ + wall);
    summary.set("stop_reason", to_string(reason));
    summary.set("stop_rule", json::Object{{"mean_speed_threshold", rule_.mean_speed},
                                          {"min_time", rule_.min_time},
                                          {"max_time", rule_.max_time},
                                          {"unbalanced_force_threshold", rule_.unbalanced_force},
                                          {"kinetic_energy_ratio_threshold", rule_.kinetic_energy_ratio},
                                          {"equilibrium_check_every_steps", s_.run.stop_check_every_steps},
                                          {"equilibrium_consecutive_checks", s_.run.stop_consecutive_checks}});
    const Equilibrium eq = equilibrium(sim_, s_.run.gravity, final_stats_);
    summary.set("final_equilibrium", json::Object{{"unbalanced_force_ratio", eq.unbalanced_force_ratio},
                                                  {"kinetic_energy_ratio", eq.kinetic_energy_ratio}});
    summary.set("final_mean_speed", final_stats_.mean_speed);
    summary.set("final_max_speed", final_stats_.max_speed);
    summary.set("final_kinetic_energy", final_stats_.kinetic_energy);
    summary.set("lowest_mean_speed_after_min_time", min_mean_speed_);
    summary.set("neighbor_rebuilds", sim_.diagnostics().neighbor_rebuilds);
    summary.set("box", json::Object{{"lo", json::Array{sim_.box().lo.x(), sim_.box().lo.y(), sim_.box().lo.z()}},
                                    {"hi", json::Array{sim_.box().hi.x(), sim_.box().hi.y(), sim_.box().hi.z()}}});
    summary.set("initial_porosity", s_.box.initial_porosity);
    summary.set("size_distribution", size_report_json(sizes_));
    summary.set("time_step", time_step_json(ts_));
    char checksum[32];
    std::snprintf(checksum, sizeof checksum, "%016llx", static_cast<unsigned long long>(sim_.state_checksum()));
    summary.set("state_checksum", std::string(checksum));
    if (!interrupted) summary.set("analysis", analysis::analyze_and_write(analysis::packing_from_simulation(sim_),
                                                                           s_.analysis_options(), dir_));
    // Fault injection for the tests: the kill that this window (every final file written but this
    // one, which marks the run finished) must survive.
    if (!interrupted && std::getenv("DEMPACK_TEST_KILL_BEFORE_SUMMARY") != nullptr) std::raise(SIGKILL);
    // Atomically: a study reads this file to tell a finished run, possibly while it is written.
    io::write_file_atomically(dir_ / "summary.json", summary.dump() + "\n", "summary");
    // The final state, for the record (a finished run is not resumed).
    if (!interrupted) write_checkpoint_now();

    if (interrupted) {
      std::cerr << "dempack pack: interrupted at step " << sim_.step_count() << "; checkpoint written. Continue with: "
                << "dempack pack --resume " << dir_.string() << "\n";
      return g_signal != 0 ? 128 + static_cast<int>(g_signal) : 0;
    }
    std::cerr << "dempack pack: stopped by " << to_string(reason) << " at t = " << sim_.time() << " s (step "
              << sim_.step_count() << "), mean speed " << final_stats_.mean_speed << " m/s; results in "
              << dir_.string() << "/\n";
    std::cout << (dir_ / "summary.json").string() << "\n";
    return 0;
  }

  const PackRequest& req_;
  std::optional<Checkpoint> checkpoint_;
  const Scenario& s_;
  fs::path dir_;
  TimeStepReport ts_;
  SizeReport sizes_;
  double box_height_;
  Simulation<Model> sim_;
  StopRule rule_;
  TimeLeftEstimator estimator_;
  PvdCollection pvd_;
  Clock::time_point started_ = Clock::now();
  Clock::time_point last_row_wall_, last_checkpoint_wall_;
  std::uint64_t row_step_ = 0;
  double min_mean_speed_ = INFINITY;
  std::uint64_t streak_ = 0;            ///< consecutive equilibrium checks passed
  double earlier_wall_seconds_ = 0;   ///< wall time of the sessions before a resume
  std::vector<std::string> builds_{build_id()};   ///< the programs that ran this run (Checkpoint::builds)
  MotionStats final_stats_;
};

void report_start(const Scenario& s, const Insertion& start, const TimeStepReport& ts, const SizeReport& sizes) {
  std::fprintf(stderr,
               "dempack pack: scenario '%s': %zu particles (%s, radius %.4g..%.4g m, mean %.4g m), box %.4g x %.4g x "
               "%.4g m, porosity %.4f, model %s + %s\n",
               s.name.c_str(), start.particles.size(), std::string(to_string(s.particles.distribution)).c_str(), sizes.min_radius,
               sizes.max_radius, sizes.mean_radius, start.box.extent().x(), start.box.extent().y(),
               start.box.extent().z(), start.porosity, s.model.normal.c_str(), s.model.cohesion.c_str());
  std::fprintf(stderr,
               "dempack pack: dt = %.3g s = %.3f of the Rayleigh time (%.3g s) and %.4f of the Hertz collision time "
               "(%.3g s at the largest impact speed %.3g m/s)\n",
               ts.dt, ts.rayleigh_fraction(), ts.rayleigh_time, ts.hertz_fraction(), ts.hertz_time, ts.impact_speed);
  if (ts.hooke)
    std::fprintf(stderr, "dempack pack: Hooke: %.1f steps per collision (t_c = %.3g s, at least %.0f needed)\n",
                 ts.hooke_time / ts.dt, ts.hooke_time, min_steps_per_hooke_collision);
}

}  // namespace

int run_pack(const std::vector<std::string>& argv) {
  const Args a(argv, {"--preset", "--set", "--out", "--resume", "--threads", "--stop-after-steps"},
               {"--print-config", "--allow-large-dt", "--force", "--no-plots", "--help"});
  if (a.has("--help")) {
    pack_help();
    return 0;
  }
  PackRequest req;
  try {
    req = parse_request(a);
  } catch (const CheckpointError& e) {
    throw InputError("--resume", a.text("--resume", ""), e.what());
  }
  if (a.has("--print-config")) {
    std::cout << req.scenario.to_toml();
    return 0;
  }
  const Scenario& s = req.scenario;
  const AnyModel model = select_model(s.model.normal, s.model.cohesion, "model.normal", "model.cohesion");
  // Everything that can be refused is refused here, before the first step or the first file.
  Insertion start = initial_state(s);
  const TimeStepReport ts = time_step_report(s, start);
  check_time_step(ts, s.run.allow_large_dt);
  const SizeReport sizes = size_report(start.particles.radius, s.particles.weighting);
  // One process per folder: the lock comes before the folder is judged, so that a run going on
  // there is reported as such (not as an unfinished run to resume), and no other process can start
  // a run there between the judgement and the first write.
  refuse_foreign_folder(req);
  make_output_folder(req.out_dir, "output.out_dir");
  const FolderLock lock = lock_output_folder(req);
  check_output_folder(req, a.has("--force"));
  if (req.resume && finished_run(req.out_dir)) {
    std::cerr << "dempack pack: the run in " << req.out_dir.string() << " has finished; nothing to resume\n";
    std::cout << (req.out_dir / "summary.json").string() << "\n";
    return 0;
  }
  // Read once, under the lock: the scenario was taken from a read before it, which another process
  // could have replaced since (a run it made in the folder meanwhile).
  std::optional<Checkpoint> checkpoint;
  if (req.resume) {
    try {
      checkpoint = read_checkpoint(req.out_dir / checkpoint_file);
      const Checkpoint& c = *checkpoint;
      if (c.scenario != req.checkpoint_scenario)
        throw CheckpointError("checkpoint.bin changed while this resume started (another process wrote it): "
                              "start the resume again");
      refuse_edited_scenario(req.out_dir, c.scenario);
      std::visit([&](auto tag) {
        using M = typename decltype(tag)::type;
        if (c.model_name != M::name())
          throw CheckpointError("checkpoint was written by contact model '" + c.model_name + "' but its scenario gives '" +
                                M::name() + "': refusing to resume");
      }, model);
    } catch (const CheckpointError& e) {
      throw InputError("--resume", req.out_dir.string(), e.what());
    }
  }
#ifdef _OPENMP
  if (s.run.threads > 0) omp_set_num_threads(static_cast<int>(s.run.threads));
#endif
  report_start(s, start, ts, sizes);
  on_stop_signals(on_signal);
  const int status = std::visit(
      [&](auto tag) {
        using M = typename decltype(tag)::type;
        PackRun<M> run(req, std::move(start), ts, sizes, std::move(checkpoint));
        return run.run();
      },
      model);
  if (status == 0 && !a.has("--no-plots") && finished_run(req.out_dir)) make_figures("run", req.out_dir);
  return status;
}

}  // namespace dempack::cli
