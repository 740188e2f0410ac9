// dempack bench: times N steps of the real solver (Simulation<Model>, the same code `dempack pack`
// runs) on the paper's bed, and prints one JSON object: particle-steps per second, contacts,
// neighbour rebuilds, seconds per phase and a checksum of the final state (so that two runs, say
// with 1 and 2 threads, can be compared bit for bit).
//
//   dempack bench [--state dense|dilute|FILE] [--box xlo xhi ylo yhi zlo zhi] [--model NORMAL]
//                 [--cohesion COHESION] [--threads N] [--steps N] [--dt S] [--skin M]
// (NORMAL and COHESION: the names of the model table, contact/models.hpp)
//   dempack bench --make-dense-bed FILE [--seed N]
//   dempack bench ... [--velocities FILE] [--set material.KEY=V | model.KEY=V]... [--dump FILE [--dump-every N]]
//   dempack bench --write-start FILE [--set section.key=V]...
// The last forms exist for cross-validation against LIGGGHTS (bench/scripts/compare_liggghts.sh):
// the same initial state (positions, radii, velocities, spins) in both codes, the full state
// written as a LIGGGHTS `dump custom` so that one reader compares both.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include <sys/resource.h>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include <dempack/analysis/pair_search.hpp>
#include <dempack/contact/dispatch.hpp>
#include <dempack/io/json.hpp>
#include <dempack/io/scenario.hpp>
#include <dempack/solver/simulation.hpp>
#include <dempack/version.hpp>

#include "bench_beds.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace dempack::cli {

namespace {

void bench_help() {
  std::cout << "usage: dempack bench [flags]        times the solver; prints one JSON object\n"
               "  --state dense|dilute|FILE   the bed (default dense: data/dense_bed_4500.txt, the paper's\n"
               "                              4500 x 75 um settled under Hertz; with another --model NAME\n"
               "                              the same case settled under that law,\n"
               "                              data/dense_bed_4500_NAME.txt (there: hooke);\n"
               "                              dilute: its contact-free start at\n"
               "                              porosity 0.75; FILE: one sphere per line, `x y z r` or\n"
               "                              `id x y z r` in m, '#' comments). Every sphere starts at rest\n"
               "                              with empty contact history.\n"
               "  --box XLO XHI YLO YHI ZLO ZHI   the walls for a FILE (else its `# box ...` line)\n"
               "  --tile NX NY                the bed repeated NX x NY times side by side in x and y, the\n"
               "                              walls between copies removed: the dense bed at 45,000\n"
               "                              (--tile 2 5) or 450,000 spheres (--tile 10 10), same depth\n"
               "                              and contacts per sphere (the JSON adds peak_rss_bytes)\n"
               "  --model NAME                normal law (default hertz): " << join_names(normal_model_names, "|") << ";\n"
               "                              tangential history and CDT rolling\n"
               "  --cohesion NAME             cohesion law (default none): " << join_names(cohesion_names, "|") << "\n"
               "  --threads N                 OpenMP threads (default: OMP_NUM_THREADS or all cores)\n"
               "  --balance-every N           move the threads' blocks of particles towards equal work time\n"
               "                              every N steps (default 256; 0 = equal blocks); the JSON's\n"
               "                              thread_blocks gives the particles per thread at the end\n"
               "  --steps N                   steps to time (default 20000)\n"
               "  --dt S                      time step, s (default 1e-8; refused above 0.3 Rayleigh times\n"
               "                              of the smallest sphere, as by pack, unless --allow-large-dt)\n"
               "  --allow-large-dt            accept a --dt above the stable limit, on purpose\n"
               "  --skin M                    Verlet skin, m (default 0: automatic, 0.2 x smallest radius)\n"
               "  --seed N                    seed of the dilute placement (default 1)\n"
               "  --make-dense-bed FILE       settle the dilute paper case (softened stiffness, larger dt,\n"
               "                              then stiffened to Table 1 iron) and write it to FILE;\n"
               "                              under the --model law (default hertz; no cohesion)\n"
               "  --velocities FILE           initial velocities and spins of a FILE bed: `id vx vy vz wx wy wz`\n"
               "                              per line (m/s, rad/s; ids as in the bed; '#' comments); spheres\n"
               "                              not listed start at rest\n"
               "  --set material.KEY=V        change the Table 1 material (keys of `dempack pack`'s [material]),\n"
               "  --set model.KEY=V           or a contact option (limit_force, tangential_damping,\n"
               "                              keep_history_until_rebuild, sjkr2_area, vdw_cutoff_factor);\n"
               "                              repeatable. The law itself is --model / --cohesion.\n"
               "  --dump FILE                 write the final state as a LIGGGHTS `dump custom` (id x y z vx vy\n"
               "                              vz fx fy fz omegax omegay omegaz radius mass, %.17g, by id; fx\n"
               "                              includes gravity, as LIGGGHTS' does)\n"
               "  --dump-every N              also every N steps from step 0; a `*` in FILE becomes the step\n"
               "                              (dump writing is not timed)\n"
               "  --write-start FILE          write the initial state of `dempack pack`'s default scenario\n"
               "                              (with the --set overrides, e.g. particles.seed) as a bed and exit\n";
}

std::string hex(std::uint64_t v) {
  char buffer[19];
  std::snprintf(buffer, sizeof buffer, "0x%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

/// The process's peak resident memory, bytes (Linux reports ru_maxrss in KiB).
long long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<long long>(u.ru_maxrss) * 1024;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "unknown";
}

/// Where and how often the state is dumped (empty pattern: never).
struct DumpSpec {
  std::string pattern;
  long every = 0;   ///< 0: the final state only
};

/// Writes the state as one LIGGGHTS `dump custom` snapshot, particles by increasing id, every value
/// with 17 significant digits so that it reads back exactly.
template <class Sim>
void write_dump(const std::string& pattern, const Sim& sim) {
  std::string file = pattern;
  if (const auto star = file.find('*'); star != std::string::npos)
    file.replace(star, 1, std::to_string(sim.step_count()));
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw InputError("--dump", file, "cannot be written");
  const auto& p = sim.particles();
  const Box& b = sim.box();
  std::vector<std::size_t> by_id(p.size());
  for (std::size_t q = 0; q < p.size(); ++q) by_id[q] = q;
  std::sort(by_id.begin(), by_id.end(), [&](std::size_t a, std::size_t c) { return p.id[a] < p.id[c]; });
  std::fprintf(f, "ITEM: TIMESTEP\n%llu\nITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS ff ff ff\n",
               static_cast<unsigned long long>(sim.step_count()), p.size());
  for (int a = 0; a < 3; ++a) std::fprintf(f, "%.17g %.17g\n", b.lo[a], b.hi[a]);
  std::fprintf(f, "ITEM: ATOMS id x y z vx vy vz fx fy fz omegax omegay omegaz radius mass\n");
  for (std::size_t q : by_id) {
    const Vec3 &x = p.position[q], &v = p.velocity[q], &F = p.force[q], &w = p.omega[q];
    std::fprintf(f, "%u %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p.id[q],
                 x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), F.x(), F.y(), F.z(), w.x(), w.y(), w.z(), p.radius[q],
                 p.mass[q]);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("--dump: writing " + file + " failed");
}

template <class Model>
json::Value time_solver(bench::Bed&& bed, const Material& m, const SimulationConfig& config, long steps,
                        const DumpSpec& dump = {}) {
  // The bed moves into the solver: the process then holds one copy of the particles, so that
  // peak_rss_bytes measures the solver, not the bed file.
  Simulation<Model> sim({m}, 0, std::move(bed.particles), bed.box, config);
  sim.reset_timings();
  double seconds = 0;
  // In chunks between dumps: Simulation::run(a) then run(b) is bitwise run(a + b).
  const long chunk = dump.every > 0 ? dump.every : steps;
  if (dump.every > 0) write_dump(dump.pattern, sim);
  for (long done = 0; done < steps;) {
    const long n = std::min(chunk, steps - done);
    const auto start = std::chrono::steady_clock::now();
    sim.run(static_cast<std::uint64_t>(n));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    done += n;
    if (dump.every > 0 || (!dump.pattern.empty() && done == steps)) write_dump(dump.pattern, sim);
  }
  const auto& d = sim.diagnostics();
  const double n = static_cast<double>(sim.particles().size());
  json::Value out{json::Object{}};
  out.set("particle_steps_per_second", n * static_cast<double>(steps) / seconds);
  out.set("seconds", seconds);
  out.set("contact_model", Model::name());
  out.set("build", build_id());
  out.set("particles", sim.particles().size());
  out.set("steps", steps);
  out.set("dt", config.dt);
  out.set("skin", sim.config().skin);
  json::Value contacts{json::Object{}};
  contacts.set("pairs", d.contacts.pairs);
  contacts.set("walls", d.contacts.walls);
  contacts.set("pairs_per_particle", static_cast<double>(d.contacts.pairs) / n);
  out.set("contacts", std::move(contacts));
  out.set("max_overlap_ratio", d.contacts.max_overlap_ratio);
  out.set("listed_pairs", d.listed_pairs);
  out.set("listed_pairs_per_particle", static_cast<double>(d.listed_pairs) / n);
  out.set("neighbor_rebuilds", d.neighbor_rebuilds);
  json::Value phases{json::Object{}};
  phases.set("neighbor", d.timings.neighbor_seconds);
  phases.set("pairs", d.timings.pair_seconds);
  phases.set("walls", d.timings.wall_seconds);
  phases.set("integration", d.timings.integration_seconds);
  out.set("phase_seconds", std::move(phases));
  out.set("mean_speed", bench::mean_speed(sim.particles()));
  out.set("state_checksum", hex(sim.state_checksum()));
  // Particles per thread at the end: unequal where the balancing found unequal cores.
  json::Array blocks;
  const auto& bounds = sim.thread_blocks();
  for (std::size_t t = 0; t + 1 < bounds.size(); ++t) blocks.emplace_back(bounds[t + 1] - bounds[t]);
  out.set("thread_blocks", std::move(blocks));
  return out;
}

/// Refuses a bed that no timed run should start from: a sphere wider than the box, or a sphere
/// overlapping another sphere or a wall by more than 5% of the smaller radius (a settled bed's
/// overlaps are about 1e-4 of it; one of 5% holds an elastic energy that throws the bed apart in
/// the first steps).
void check_bed(const bench::Bed& bed, const std::string& state) {
  const ParticleSystem& p = bed.particles;
  const double narrowest = bed.box.extent().minCoeff();
  double r_max = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    if (2 * p.radius[q] > narrowest)
      throw InputError("--state", state,
                       "sphere id " + std::to_string(p.id[q]) + " (R = " + format_value(p.radius[q]) +
                           " m) is wider than the box's narrowest extent, " + format_value(narrowest) + " m");
    r_max = std::max(r_max, p.radius[q]);
    for (int w = 0; w < Box::wall_count; ++w) {
      const double into = (p.radius[q] - bed.box.wall_distance(w, p.position[q])) / p.radius[q];
      if (into > 0.05)
        throw InputError("--state", state,
                         "sphere id " + std::to_string(p.id[q]) + " overlaps the " + (w & 1 ? "upper " : "lower ") +
                             "xyz"[w >> 1] + " wall by " + format_value(into) +
                             " of its radius (more than 0.05): not a bed to start from");
    }
  }
  double worst = 0;
  std::size_t wi = 0, wj = 0;
  analysis::for_each_pair_within(p.position, 2 * r_max, [&](std::size_t i, std::size_t j, double r) {
    const double ratio = (p.radius[i] + p.radius[j] - r) / std::min(p.radius[i], p.radius[j]);
    if (ratio > worst) worst = ratio, wi = i, wj = j;
  });
  if (worst > 0.05)
    throw InputError("--state", state,
                     "spheres id " + std::to_string(p.id[wi]) + " and " + std::to_string(p.id[wj]) + " overlap by " +
                         format_value(worst) + " of the smaller radius (more than 0.05): not a bed to start from");
}

}  // namespace

int run_bench(const std::vector<std::string>& argv) {
  const Args a(argv, {"--state", "--model", "--cohesion", "--threads", "--steps", "--dt", "--skin", "--seed",
                      "--make-dense-bed", "--velocities", "--set", "--dump", "--dump-every", "--write-start",
                      "--balance-every"},
               {"--help", "--allow-large-dt"}, {{"--box", 6}, {"--tile", 2}});
  if (a.has("--help")) {
    bench_help();
    return 0;
  }
  if (!a.positional().empty()) throw InputError("argument", a.positional().front(), "unexpected positional argument");
  const long seed = a.integer("--seed", 1);
  if (seed < 0) throw InputError("--seed", a.text("--seed", ""), "must be >= 0");
  const long threads = a.integer("--threads", 0);
  if (threads < 0 || threads > 1024)
    throw InputError("--threads", a.text("--threads", ""), "must be in [0, 1024] (0 = OpenMP's default)");
#if defined(_OPENMP)
  if (threads > 0) omp_set_num_threads(static_cast<int>(threads));
  const int threads_used = omp_get_max_threads();
#else
  const int threads_used = 1;
#endif

  // --set: onto `dempack pack`'s default scenario, whose material is Table 1 iron (the bench's).
  Scenario scenario = Scenario::reduced_default();
  bool model_options_set = false;
  for (const std::string& assignment : a.all("--set")) {
    const bool material = assignment.rfind("material.", 0) == 0;
    const bool option = assignment.rfind("model.", 0) == 0 && assignment.rfind("model.normal", 0) != 0 &&
                        assignment.rfind("model.cohesion", 0) != 0;
    if (!a.has("--write-start") && !material && !option)
      throw InputError("--set", assignment, "a timed run takes material.* and model.* options only (the law: --model, --cohesion)");
    scenario.apply_override(assignment);
    model_options_set = model_options_set || option;
  }

  if (a.has("--write-start")) {
    const std::string file = a.text("--write-start", "");
    if (file.empty()) throw InputError("--write-start", file, "needs a file name");
    for (const char* f : {"--state", "--model", "--cohesion", "--threads", "--steps", "--dt", "--skin", "--box",
                          "--seed", "--velocities", "--dump", "--dump-every", "--tile", "--balance-every",
                          "--allow-large-dt", "--make-dense-bed"})
      if (a.has(f)) throw InputError(f, a.shown(f), "not used with --write-start (use --set particles.seed=N)");
    require_writable_file("--write-start", file);
    scenario.validate();
    const Insertion start = initial_state(scenario);
    bench::write_bed(file, bench::Bed{start.particles, start.box},
                     "initial state of `dempack pack`'s default scenario (" + std::to_string(start.particles.size()) +
                         " spheres, seed " + std::to_string(scenario.particles.seed) + ", porosity " +
                         std::to_string(start.porosity) + "), by `dempack bench --write-start`, dempack " +
                         std::string(version_string),
                     "--write-start");
    json::Value out{json::Object{}};
    out.set("start", file);
    out.set("particles", start.particles.size());
    out.set("seed", scenario.particles.seed);
    out.set("porosity", start.porosity);
    out.write(std::cout);
    std::cout << "\n";
    return 0;
  }

  if (a.has("--make-dense-bed")) {
    const std::string file = a.text("--make-dense-bed", "");
    if (file.empty()) throw InputError("--make-dense-bed", file, "needs a file name");
    for (const char* f : {"--state", "--cohesion", "--steps", "--dt", "--skin", "--box", "--velocities", "--set",
                          "--dump", "--dump-every", "--tile", "--balance-every", "--allow-large-dt"})
      if (a.has(f)) throw InputError(f, a.shown(f), "not used with --make-dense-bed");
    require_writable_file("--make-dense-bed", file);
    const std::string law = a.text("--model", "hertz");
    // The bed settles under the normal law alone (the table's row `law`, "none").
    const AnyModel settling = select_model(law, "none", "--model", "--cohesion");
    const auto start = std::chrono::steady_clock::now();
    const bench::Bed bed = std::visit(
        [&](auto tag) {
          return bench::make_dense_bed<typename decltype(tag)::type>(static_cast<std::uint64_t>(seed), std::cerr);
        },
        settling);
    bench::write_bed(file, bed,
                     "dense bed: the paper's case (4500 x 75 um Table 1 iron, 6 x 6 mm box) settled under " + law +
                         " by `dempack bench --make-dense-bed FILE --model " + law + "` (seed " + std::to_string(seed) +
                         ", dempack " + std::string(version_string) + ")",
                     "--make-dense-bed");
    json::Value out{json::Object{}};
    out.set("dense_bed", file);
    out.set("model", law);
    out.set("particles", bed.particles.size());
    out.set("seed", seed);
    out.set("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    out.write(std::cout);
    std::cout << "\n";
    return 0;
  }

  const std::string state = a.text("--state", "dense");
  const std::string model = a.text("--model", "hertz");
  const std::string cohesion = a.text("--cohesion", "none");
  const long steps = a.integer("--steps", 20000);
  if (steps <= 0) throw InputError("--steps", a.text("--steps", ""), "must be > 0");
  SimulationConfig config;
  config.dt = a.number("--dt", 1e-8);
  if (!(config.dt > 0)) throw InputError("--dt", a.text("--dt", ""), "must be > 0");
  if (model_options_set) config.options = scenario.model.contact_options();
  config.skin = a.number("--skin", 0.0);
  if (config.skin < 0) throw InputError("--skin", a.text("--skin", ""), "must be >= 0 (0 = automatic)");
  const long balance = a.integer("--balance-every", static_cast<long>(config.balance_every_steps));
  if (balance < 0) throw InputError("--balance-every", a.text("--balance-every", ""), "must be >= 0 (0 = equal blocks)");
  config.balance_every_steps = static_cast<std::uint64_t>(balance);
  std::optional<Box> box;
  if (a.has("--box")) {
    const auto v = a.numbers("--box", 6);
    box = Box{Vec3(v[0], v[2], v[4]), Vec3(v[1], v[3], v[5])};
    for (int ax = 0; ax < 3; ++ax)
      require(box->hi[ax] > box->lo[ax], "--box", box->hi[ax] - box->lo[ax],
              std::string("the ") + "xyz"[ax] + " extent (hi - lo) must be > 0");
    if (state == "dense" || state == "dilute") throw InputError("--box", a.shown("--box"), "only used with --state FILE");
  }
  const AnyModel chosen = select_model(model, cohesion, "--model", "--cohesion");
  if (model_options_set) {
    // The --set model.* options checked as pack checks them, under the keys the user typed.
    Scenario laws = scenario;
    laws.model.normal = model;
    laws.model.cohesion = cohesion;
    laws.validate();
  }

  const Material iron = scenario.material;   // Table 1 iron unless --set material.* changed it
  iron.validate("--set material");
  DumpSpec dump;
  dump.pattern = a.text("--dump", "");
  dump.every = a.integer("--dump-every", 0);
  if (a.has("--dump") && dump.pattern.empty()) throw InputError("--dump", "", "needs a file name");
  if (dump.every < 0) throw InputError("--dump-every", a.text("--dump-every", ""), "must be >= 0");
  if (dump.every > 0 && dump.pattern.find('*') == std::string::npos)
    throw InputError("--dump", dump.pattern, "needs a `*` (the step) with --dump-every");
  if (a.has("--dump-every") && dump.pattern.empty()) throw InputError("--dump-every", a.text("--dump-every", ""), "needs --dump");
  if (!dump.pattern.empty()) require_writable_file("--dump", dump.pattern);
  if (a.has("--seed") && state != "dilute")
    throw InputError("--seed", a.text("--seed", ""), "only used with --state dilute and --make-dense-bed (a bed file is its own state)");
  if (a.has("--velocities") && (state == "dense" || state == "dilute"))
    throw InputError("--velocities", a.text("--velocities", ""), "only used with --state FILE");
  bench::Bed bed;
  std::string state_file;
  if (state == "dilute") {
    bed = bench::dilute_bed(iron, static_cast<std::uint64_t>(seed));
  } else if (state == "dense") {
    // The bed settled under the chosen normal law (see bench_beds.hpp).
    const std::string name = bench::dense_bed_name(model);
    const auto found = bench::find_dense_bed(name);
    if (!found)
      throw InputError("--state", "dense",
                       "data/" + name + " not found (set DEMPACK_DATA_DIR, or make it with `dempack bench "
                       "--make-dense-bed FILE --model " + model + "` and pass --state FILE)");
    state_file = found->string();
    bed = bench::read_bed(*found, iron);
  } else {
    state_file = state;
    bed = bench::read_bed(state, iron, box);
    if (a.has("--velocities")) bench::read_velocities(a.text("--velocities", ""), bed);
  }
  int tile_x = 1, tile_y = 1;
  if (a.has("--tile")) {
    const auto t = a.numbers("--tile", 2);
    for (int k = 0; k < 2; ++k)
      if (!(t[k] >= 1 && t[k] <= 1000 && t[k] == std::floor(t[k])))
        throw InputError(k == 0 ? "--tile NX" : "--tile NY", format_value(t[k]), "must be a whole number in [1, 1000]");
    tile_x = static_cast<int>(t[0]);
    tile_y = static_cast<int>(t[1]);
    bed = bench::tiled(bed, tile_x, tile_y, iron);
  }

  check_bed(bed, state);
  {
    // The stability check of `dempack pack`, for the bed's smallest sphere and the material as set.
    double r_min = std::numeric_limits<double>::infinity();
    for (double r : bed.particles.radius) r_min = std::min(r_min, r);
    try {
      check_time_step(time_step_report(config.dt, r_min, iron, bed.box.extent().z(), 9.81, normal_model_kind(model)),
                      a.has("--allow-large-dt"));
    } catch (const InputError& e) {
      throw InputError("--dt", a.text("--dt", format_value(config.dt)), e.why());
    }
  }
  const std::size_t particles = bed.particles.size();
  json::Value out = std::visit(
      [&](auto tag) {
        using M = typename decltype(tag)::type;
        return time_solver<M>(std::move(bed), iron, config, steps, dump);
      },
      chosen);
  out.set("state", state);
  if (!state_file.empty()) out.set("state_file", state_file);
  if (a.has("--tile")) out.set("tile", json::Array{json::Value(tile_x), json::Value(tile_y)});
  // The whole process (program, bed file, solver): compare two sizes for the cost per particle.
  const long long rss = peak_rss_bytes();
  out.set("peak_rss_bytes", rss);
  out.set("peak_rss_bytes_per_particle", static_cast<double>(rss) / static_cast<double>(particles));
  out.set("model", model);
  out.set("cohesion", cohesion);
  out.set("threads", threads_used);
  out.set("cpu", cpu_model());
  out.set("batched_loops", std::string(batched_loops_isa()));   // which instance ran the contacts
  out.set("dempack_version", std::string(version_string));
  out.write(std::cout);
  std::cout << "\n";
  return 0;
}

}  // namespace dempack::cli
