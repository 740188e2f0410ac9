// dempack analyze: porosity, coordination number, RDF and force distributions of a packing read
// from a text file or a LIGGGHTS dump (io/packing_reader.hpp). Writes the same outputs as a packing
// run (summary.json with the "analysis" object, plus the CSV tables) into --out, prints a short
// summary on stderr and the path of summary.json on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <dempack/analysis/report.hpp>
#include <dempack/io/json.hpp>
#include <dempack/io/packing_reader.hpp>
#include <dempack/version.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "figures.hpp"

namespace dempack::cli {

namespace {

void analyze_help() {
  std::cout << "usage: dempack analyze FILE [flags]\n"
               "FILE: text (x y z r | id x y z r [fx fy fz] per line, '#' comments, a line\n"
               "      'box xlo xhi ylo yhi zlo zhi') or a LIGGGHTS 'dump custom' file (id x y z radius\n"
               "      [fx fy fz] [mass]; the last snapshot is read). Lengths in m, forces in N.\n"
               "  --box XLO XHI YLO YHI ZLO ZHI   the container walls (overrides the file's box)\n"
               "  --out DIR                    output folder (default analysis/<file stem>)\n"
               "  --contact-factor F           contact when distance < F (r_i + r_j), F in [1, 2] (default 1.01)\n"
               "  --margin D                   bulk-porosity margin, mean diameters (default 2)\n"
               "  --rdf-max D --rdf-bin D      g(r) range and bin, mean diameters (default 5, 0.02)\n"
               "  --profile-bin D              phi(z) bin, mean diameters (default 0.05)\n"
               "  --surface-window D           phi(z) window that defines h_bed, diameters (default 1)\n"
               "  --force-bins N               bins of the force histograms (default 50)\n"
               "  --gravity GX GY GZ           subtract m g from the file's forces (LIGGGHTS dumps\n"
               "                               include gravity in fx fy fz), m/s^2\n"
               "  --density RHO                particle density for m when the file has no mass, kg/m^3\n"
               "  --no-particles               do not write particles.csv\n"
               "  --no-plots                   no figures (otherwise drawn by dempack_plot.py when matplotlib is present)\n";
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

void print_summary(std::ostream& os, const io::PackingSource& src, const analysis::AnalysisResult& a) {
  const auto& c = a.coordination;
  const auto& p = a.porosity;
  const double d = a.mean_diameter;
  os << "dempack analyze: " << a.particles << " spheres (" << src.format << "), mean diameter " << sci(d)
     << " m, box from " << src.box_source << "\n";
  os << "  coordination (f = " << c.contact_factor << "): " << fixed(c.pairs_only.all, 3) << " particle contacts, "
     << fixed(c.with_walls.all, 3) << " with walls; without rattlers " << fixed(c.pairs_only.without_rattlers, 3)
     << " (" << c.pairs_only.rattlers << " rattlers)\n";
  os << "  porosity: bed " << fixed(p.bed.porosity, 4) << " (h_bed = " << fixed(p.bed.height / d, 2)
     << " d), top " << fixed(p.bed.top_porosity, 4) << ", bulk " << fixed(p.bulk.porosity, 4);
  if (p.bulk.shrunk) {
    // The floor margin shrinks for a thin bed, the side margins for a narrow box (porosity.hpp).
    const bool thin = p.bulk.margin_floor < p.bulk.margin_requested;
    const bool narrow = std::min(p.bulk.margin_side_x, p.bulk.margin_side_y) < p.bulk.margin_requested;
    os << " (margin shrunk: " << (thin && narrow ? "bed thinner and box narrower" : thin ? "bed thinner" : "box narrower")
       << " than "
       << fixed(4 * a.options.margin_diameters, 1) << " d)";
  }
  os << "\n";
  os << "  rdf: first peak at r/d = " << fixed(analysis::peak_position(a.rdf, 0.5 * d, 1.5 * d) / d, 3);
  if (a.rdf_centres.size() > 0)
    os << " (" << fixed(analysis::peak_position(a.rdf_centres, 0.5 * d, 1.5 * d) / d, 3)
       << " over the region the centres reach)";
  os << "\n";
  if (a.forces.has_contacts)
    os << "  forces: mean |F_n| " << sci(analysis::stats_of(a.forces.pair.normal).mean) << " N over "
       << a.forces.pair.normal.size() << " particle contacts, " << sci(analysis::stats_of(a.forces.wall.normal).mean)
       << " N over " << a.forces.wall.normal.size() << " wall contacts\n";
  if (a.forces.has_net) os << "  mean |net contact force| per particle " << sci(analysis::stats_of(a.forces.net).mean) << " N\n";
  if (src.box_source == "file" && src.format == "liggghts-dump")
    os << "  note: the box is the dump's domain; pass --box if the walls are elsewhere\n";
}

}  // namespace

int run_analyze(const std::vector<std::string>& argv) {
  const Args a(argv,
               {"--out", "--contact-factor", "--margin", "--rdf-max", "--rdf-bin", "--profile-bin", "--surface-window",
                "--force-bins", "--density"},
               {"--no-particles", "--no-plots", "--help"}, {{"--box", 6}, {"--gravity", 3}});
  if (a.has("--help")) {
    analyze_help();
    return 0;
  }
  if (a.positional().empty()) throw InputError("FILE", "(missing)", "give the packing file to analyse");
  if (a.positional().size() > 1) throw InputError("argument", a.positional()[1], "unexpected second file");
  const std::filesystem::path file = a.positional().front();

  analysis::AnalysisOptions o;
  o.contact_factor = a.number("--contact-factor", o.contact_factor);
  o.margin_diameters = a.number("--margin", o.margin_diameters);
  o.rdf_max_diameters = a.number("--rdf-max", o.rdf_max_diameters);
  o.rdf_bin_diameters = a.number("--rdf-bin", o.rdf_bin_diameters);
  o.profile_bin_diameters = a.number("--profile-bin", o.profile_bin_diameters);
  o.surface_window_diameters = a.number("--surface-window", o.surface_window_diameters);
  const long bins = a.integer("--force-bins", static_cast<long>(o.force_bins));
  o.write_particles = !a.has("--no-particles");
  // Checks name the flag the user typed, before the file is read.
  require(bins >= 1 && bins <= 1000000, "--force-bins", static_cast<double>(bins), "must be in [1, 1e6]");
  o.force_bins = static_cast<std::size_t>(bins);
  analysis::AnalysisOptionNames flags;
  flags.contact_factor = "--contact-factor";
  flags.margin_diameters = "--margin";
  flags.rdf_max_diameters = "--rdf-max";
  flags.rdf_bin_diameters = "--rdf-bin";
  flags.profile_bin_diameters = "--profile-bin";
  flags.surface_window_diameters = "--surface-window";
  flags.force_bins = "--force-bins";
  o.validate(flags);

  io::PackingReadOptions ro;
  if (const auto b = a.numbers("--box", 6); !b.empty()) {
    Box box;
    box.lo = Vec3(b[0], b[2], b[4]);
    box.hi = Vec3(b[1], b[3], b[5]);
    for (int ax = 0; ax < 3; ++ax)
      require(box.hi[ax] > box.lo[ax], "--box", box.hi[ax] - box.lo[ax],
              std::string("the ") + "xyz"[ax] + " extent (hi - lo) must be > 0");
    ro.box = box;
  }
  if (const auto g = a.numbers("--gravity", 3); !g.empty()) ro.subtract_gravity = Vec3(g[0], g[1], g[2]);
  if (a.has("--density")) {
    ro.density = a.number("--density", 0.0);
    require(*ro.density > 0, "--density", *ro.density, "must be > 0");
    if (!ro.subtract_gravity)
      throw InputError("--density", a.text("--density", ""), "only used with --gravity (for m g, where the file has no mass)");
  }
  const std::filesystem::path out_dir =
      a.has("--out") ? std::filesystem::path(a.folder("--out", "")) : std::filesystem::path("analysis") / file.stem();

  // A `dempack pack` run folder holds its own analysis: writing another over it would make the
  // run's summary.json that of this file (and the run read as unfinished).
  for (const char* own : {"scenario.toml", "checkpoint.bin"})
    if (std::filesystem::exists(out_dir / own))
      throw InputError("--out", out_dir.string(),
                       std::string("holds a dempack pack run (its ") + own + "): choose another --out");
  const io::PackingSource src = [&] {
    try {
      return io::read_packing_file(file, ro);
    } catch (const InputError& e) {
      if (e.field() == "density") throw InputError("--density", e.value(), e.why());   // the flag that gives it
      throw;
    }
  }();
  if (ro.subtract_gravity && src.force_source.empty())
    std::cerr << "dempack analyze: warning: " << file.string()
              << " holds no forces: --gravity changes nothing (the net contact force is not reported)\n";
  if (src.format == "liggghts-dump" && !src.force_source.empty() && !ro.subtract_gravity)
    std::cerr << "dempack analyze: warning: the dump's fx fy fz include gravity (and every fix); the net contact "
                 "force of a settled bed is then about 0. Pass --gravity 0 0 -9.81 (with --density or a mass "
                 "column) to subtract m g.\n";
  const analysis::AnalysisResult result = analysis::analyze(src.packing, o);
  make_output_folder(out_dir, "--out");
  const std::vector<std::string> files = analysis::write_tables(result, src.packing, out_dir);

  json::Value input = json::Object{{"file", file.string()},
                                   {"format", src.format},
                                   {"particles", src.packing.size()},
                                   {"box_source", src.box_source},
                                   {"force_source", src.force_source.empty() ? json::Value() : json::Value(src.force_source)}};
  if (src.timestep) input.set("timestep", *src.timestep);
  if (src.format == "liggghts-dump") input.set("snapshots", src.snapshots);
  json::Value summary = json::Object{{"command", "analyze"}, {"dempack_version", version_string}};
  summary.set("input", std::move(input));
  summary.set("analysis", analysis::to_json(result, src.packing, files));
  const std::filesystem::path summary_path = out_dir / "summary.json";
  {
    std::ofstream os(summary_path);
    if (!os) throw InputError("--out", out_dir.string(), "summary.json cannot be written there");
    summary.write(os);
    os << "\n";
  }
  print_summary(std::cerr, src, result);
  if (a.has("--no-plots") || !make_figures("run", out_dir)) warn_if_figures_older("run", out_dir);
  std::cout << summary_path.string() << "\n";
  return 0;
}

}  // namespace dempack::cli
