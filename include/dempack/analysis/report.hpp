#pragma once
// The whole analysis of a packing and its outputs: CSV tables in a folder plus one JSON object
// ("analysis") that `dempack pack` and `dempack analyze` put into summary.json.
//
// Files written (lengths in m, forces in N; d = the mean diameter):
//   coordination_distribution.csv  Z, particles and fraction with Z pair contacts / with walls
//   solid_fraction_profile.csv     z bins: phi (exact slab) and phi_smoothed (one-d window)
//   rdf.csv                        r bins: r / d, g (exact shell-box correction), g_ideal, pairs,
//                                  g_centres (the same estimator over the region centres reach)
//   particles.csv                  per particle: id, x, y, z, r, Z pairs, Z walls, |net force|
//   force_distribution_pair.csv    histogram of |F_n| over particle-particle contacts  } only when the
//   force_distribution_wall.csv    histogram of |F_n| over particle-wall contacts      } packing has
//   force_distribution_pair_signed.csv, force_distribution_wall_signed.csv             } forces
//                                  the same of the signed F_n (< 0: tensile)           }
//   net_force_distribution.csv     histogram of |net contact force| per particle       }
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <dempack/analysis/analysis_version.hpp>
#include <dempack/analysis/coordination.hpp>
#include <dempack/analysis/forces.hpp>
#include <dempack/analysis/options.hpp>
#include <dempack/analysis/packing.hpp>
#include <dempack/analysis/porosity.hpp>
#include <dempack/analysis/rdf.hpp>
#include <dempack/core/error.hpp>
#include <dempack/core/json.hpp>
#include <dempack/io/atomic_file.hpp>

namespace dempack::analysis {

struct AnalysisResult {
  AnalysisOptions options;
  std::size_t particles = 0;
  double mean_diameter = 0, min_diameter = 0, max_diameter = 0;   ///< m
  Coordination coordination;
  Porosity porosity;
  RadialDistribution rdf;
  RadialDistribution rdf_centres;   ///< over centre_region(rdf.domain, its inset); empty where the bed is too thin for one
  ForceStatistics forces;
};

/// Runs every analysis. Throws InputError for an invalid packing or options.
inline AnalysisResult analyze(const Packing& p, const AnalysisOptions& o) {
  o.validate();
  p.validate();
  AnalysisResult a;
  a.options = o;
  a.particles = p.size();
  a.mean_diameter = p.mean_diameter();
  a.min_diameter = 2.0 * *std::min_element(p.radius.begin(), p.radius.end());
  a.max_diameter = 2.0 * p.max_radius();
  const double d = a.mean_diameter;
  require(p.box.extent().z() / (d * o.profile_bin_diameters) <= 1e7, "analysis.profile_bin_diameters",
          o.profile_bin_diameters, "more than 1e7 profile bins over the box height");
  a.coordination = coordination(p, o.contact_factor);
  a.porosity = porosity(p, o.margin_diameters * d, o.profile_bin_diameters * d, o.surface_window_diameters * d);
  Box domain = p.box;
  domain.hi.z() = std::max(a.porosity.bed.surface_z, p.box.lo.z() + o.profile_bin_diameters * d);
  a.rdf = radial_distribution(p, domain, o.rdf_max_diameters * d, o.rdf_bin_diameters * d);
  if (const Box reach = centre_region(domain, centre_region_inset(0.5 * a.min_diameter));
      (reach.extent().array() > 0).all())
    a.rdf_centres = radial_distribution(p, reach, o.rdf_max_diameters * d, o.rdf_bin_diameters * d);
  a.forces = force_statistics(p);
  return a;
}

namespace detail {

inline json::Value vec_json(const Vec3& v) { return json::Array{v.x(), v.y(), v.z()}; }
inline json::Value box_json(const Box& b) { return json::Object{{"lo", vec_json(b.lo)}, {"hi", vec_json(b.hi)}}; }

inline std::string csv_number(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

/// A table built in memory and written whole by write(), or not at all: a full disk throws, naming
/// the file, rather than leaving a table cut short that a study would read as whole.
class CsvFile {
 public:
  CsvFile(std::filesystem::path path, const std::string& header) : path_(std::move(path)), text_(header + '\n') {}
  template <class... T>
  void row(const T&... values) {
    bool first = true;
    ((text_.append(first ? "" : ",").append(cell(values)), first = false), ...);
    text_ += '\n';
  }
  void write() const { io::write_file_atomically(path_, text_, "analysis table"); }

 private:
  template <class T>
  static std::string cell(T v) {
    if constexpr (std::is_floating_point_v<T>) return csv_number(v);
    else return std::to_string(v);
  }
  std::filesystem::path path_;
  std::string text_;
};

inline json::Value contact_stats_json(const ContactForceSamples& s) {
  const SampleStats normal = stats_of(s.normal), magnitude = stats_of(s.magnitude);
  const SampleStats signed_normal = stats_of(s.signed_normal);   // its max too; the min needs a pass of its own
  const double least = s.signed_normal.empty() ? std::numeric_limits<double>::quiet_NaN()
                                               : *std::min_element(s.signed_normal.begin(), s.signed_normal.end());
  return json::Object{{"contacts", normal.count},
                      {"tensile", s.tensile},
                      {"mean_normal_force_N", normal.mean},
                      {"max_normal_force_N", normal.max},
                      {"mean_force_magnitude_N", magnitude.mean},
                      // Signed (< 0: tensile): the mean is the load the contacts carry on balance.
                      {"mean_signed_normal_force_N", signed_normal.mean},
                      {"min_signed_normal_force_N", least},
                      {"max_signed_normal_force_N", signed_normal.max}};
}

inline void write_histogram(const std::filesystem::path& path, const std::vector<double>& samples, std::size_t bins) {
  const Histogram h = histogram(samples, bins);
  const double mean = stats_of(samples).mean;
  CsvFile f(path, "f_lo_N,f_hi_N,f_mid_over_mean,count,probability_density_per_N");
  for (std::size_t k = 0; k < h.counts.size(); ++k) {
    f.row(h.lo(k), h.hi(k), 0.5 * (h.lo(k) + h.hi(k)) / mean, h.counts[k], h.density(k));
  }
  f.write();
}

/// Signed samples have no positive mean to scale by: the columns are the bin's edges and density.
inline void write_signed_histogram(const std::filesystem::path& path, const std::vector<double>& samples,
                                   std::size_t bins) {
  const Histogram h = signed_histogram(samples, bins);
  CsvFile f(path, "f_lo_N,f_hi_N,count,probability_density_per_N");
  for (std::size_t k = 0; k < h.counts.size(); ++k) {
    f.row(h.lo(k), h.hi(k), h.counts[k], h.density(k));
  }
  f.write();
}

}  // namespace detail

/// The "analysis" object of summary.json. `files` lists the tables written (relative names).
inline json::Value to_json(const AnalysisResult& a, const Packing& p, const std::vector<std::string>& files) {
  using json::Object;
  using json::Value;
  const AnalysisOptions& o = a.options;
  const double d = a.mean_diameter;
  Value out = Object{};
  out.set("version", analysis_version);
  out.set("particles", a.particles);
  out.set("box", detail::box_json(p.box));
  out.set("diameter", Object{{"mean_m", d}, {"min_m", a.min_diameter}, {"max_m", a.max_diameter}});
  out.set("solid_volume_m3", a.porosity.solid_volume);
  out.set("options", Object{{"contact_factor", o.contact_factor},
                            {"margin_diameters", o.margin_diameters},
                            {"rdf_max_diameters", o.rdf_max_diameters},
                            {"rdf_bin_diameters", o.rdf_bin_diameters},
                            {"profile_bin_diameters", o.profile_bin_diameters},
                            {"surface_window_diameters", o.surface_window_diameters},
                            {"force_bins", o.force_bins}});

  const Coordination& c = a.coordination;
  out.set("coordination",
          Object{{"contact_factor", c.contact_factor},
                 {"criterion", "pair: distance < f (r_i + r_j); wall: centre-wall distance < f r_i"},
                 {"pair_contacts", c.pair_contact_count},
                 {"wall_contacts", c.wall_contact_count},
                 {"mean", c.pairs_only.all},
                 {"mean_without_rattlers", c.pairs_only.without_rattlers},
                 {"rattlers", c.pairs_only.rattlers},
                 {"mean_with_walls", c.with_walls.all},
                 {"mean_with_walls_without_rattlers", c.with_walls.without_rattlers},
                 {"rattlers_with_walls", c.with_walls.rattlers},
                 {"max", c.with_walls.distribution.size() - 1},   // with walls, as written since the first format
                 {"max_with_walls", c.with_walls.distribution.size() - 1},
                 {"max_pairs", c.pairs_only.distribution.size() - 1},   // the largest of what "mean" averages
                 {"distribution_csv", "coordination_distribution.csv"}});

  const Porosity& por = a.porosity;
  const BulkPorosity& b = por.bulk;
  const double smallest_margin =
      std::min({b.margin_side_x, b.margin_side_y, b.margin_floor, b.margin_surface});
  out.set("porosity",
          Object{{"bed", Object{{"porosity", por.bed.porosity},
                                {"h_bed_m", por.bed.height},
                                {"h_bed_diameters", por.bed.height / d},
                                {"surface_z_m", por.bed.surface_z},
                                {"definition", "1 - V_solid / (A h_bed); h_bed: where phi(z) averaged over "
                                               "a window of surface_window_diameters falls to half the bulk "
                                               "solid fraction"}}},
                 {"top", Object{{"porosity", por.bed.top_porosity},
                                {"h_top_m", por.bed.top_height},
                                {"surface_z_m", por.bed.top_z},
                                {"definition", "1 - V_solid / (A h_top); h_top: highest sphere top"}}},
                 {"bulk", Object{{"porosity", b.porosity},
                                 {"solid_fraction", b.solid_fraction},
                                 {"region", detail::box_json(b.region)},
                                 {"margin_requested_m", b.margin_requested},
                                 {"margin_m", Object{{"side_x", b.margin_side_x},
                                                     {"side_y", b.margin_side_y},
                                                     {"floor", b.margin_floor},
                                                     {"surface", b.margin_surface}}},
                                 {"smallest_margin_diameters", smallest_margin / d},
                                 {"shrunk", b.shrunk},
                                 {"solid_volume_m3", b.solid_volume}}},
                 {"paper_tables_match", "bed"},
                 {"profile_csv", "solid_fraction_profile.csv"},
                 {"profile_bin_m", por.profile.bin_width},
                 {"smoothing_window_m", por.profile.window}});

  const RadialDistribution& r = a.rdf;
  Value rdf = Object{{"csv", "rdf.csv"},
                     {"r_max_m", static_cast<double>(r.size()) * r.bin_width},
                     {"bin_m", r.bin_width},
                     {"normalisation", "exact shell-box volume correction, every particle a reference"},
                     {"domain", detail::box_json(r.domain)},
                     {"particles", r.particles},
                     {"number_density_per_m3", r.number_density},
                     {"first_peak_r_over_d", peak_position(r, 0.5 * d, 1.5 * d) / d}};
  if (const RadialDistribution& c = a.rdf_centres; c.size() > 0)
    rdf.set("centres", Object{{"csv_column", "g_centres"},
                              {"normalisation", "the same, over the region the centres reach: the smallest "
                                                "radius less 1% in from the side walls and floor and below the bed "
                                                "surface (rdf.hpp)"},
                              {"domain", detail::box_json(c.domain)},
                              {"particles", c.particles},
                              {"number_density_per_m3", c.number_density},
                              {"first_peak_r_over_d", peak_position(c, 0.5 * d, 1.5 * d) / d}});
  out.set("rdf", std::move(rdf));

  const ForceStatistics& f = a.forces;
  Value forces = Object{{"contact_records", f.has_contacts}, {"net_forces", f.has_net}};
  if (f.has_contacts) {
    forces.set("pair", detail::contact_stats_json(f.pair));
    forces.set("wall", detail::contact_stats_json(f.wall));
    forces.set("mean_sum_of_contact_force_magnitudes_per_particle_N", stats_of(f.sum_of_magnitudes).mean);
  }
  if (f.has_net) {
    const SampleStats net = stats_of(f.net);
    forces.set("net_per_particle", Object{{"mean_N", net.mean}, {"max_N", net.max}});
  }
  out.set("forces", forces);

  Value paper = Object{{"porosity", por.bed.porosity},
                       {"porosity_definition", "bed (1 - V_solid / (A h_bed))"},
                       {"coordination_number", c.pairs_only.all},
                       {"coordination_definition", "mean particle-particle contacts over all particles"}};
  if (f.has_contacts) paper.set("mean_contact_force_N", stats_of(f.pair.magnitude).mean);
  if (f.has_net) paper.set("mean_net_force_per_particle_N", stats_of(f.net).mean);
  out.set("paper_comparable", paper);

  json::Array names;
  for (const auto& s : files) names.emplace_back(s);
  out.set("files", names);
  return out;
}

/// Every table write_tables() may write (which it writes depends on the packing and the options),
/// for a program that must tell its own files in a folder from a user's.
inline constexpr const char* table_files[] = {
    "coordination_distribution.csv",      "solid_fraction_profile.csv",         "rdf.csv",
    "particles.csv",                      "force_distribution_pair.csv",        "force_distribution_wall.csv",
    "force_distribution_pair_signed.csv", "force_distribution_wall_signed.csv", "net_force_distribution.csv"};

/// Writes the CSV tables into `dir` (created if needed); returns their names.
inline std::vector<std::string> write_tables(const AnalysisResult& a, const Packing& p,
                                             const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error("output directory " + dir.string() + " cannot be created: " + ec.message());
  const double d = a.mean_diameter;
  std::vector<std::string> files;
  const auto open = [&](const std::string& name, const std::string& header) {
    files.push_back(name);
    return detail::CsvFile(dir / name, header);
  };
  {
    const Coordination& c = a.coordination;
    auto f = open("coordination_distribution.csv",
                  "Z,particles_pairs_only,fraction_pairs_only,particles_with_walls,fraction_with_walls");
    const std::size_t n = std::max(c.pairs_only.distribution.size(), c.with_walls.distribution.size());
    const auto at = [](const std::vector<std::size_t>& v, std::size_t k) { return k < v.size() ? v[k] : 0; };
    const auto total = static_cast<double>(a.particles);
    for (std::size_t z = 0; z < n; ++z) {
      const std::size_t np = at(c.pairs_only.distribution, z), nw = at(c.with_walls.distribution, z);
      f.row(z, np, static_cast<double>(np) / total, nw, static_cast<double>(nw) / total);
    }
    f.write();
  }
  {
    const SolidFractionProfile& s = a.porosity.profile;
    auto f = open("solid_fraction_profile.csv", "z_lo_m,z_hi_m,z_mid_m,z_mid_over_d,phi,phi_smoothed");
    for (std::size_t k = 0; k < s.size(); ++k)
      f.row(s.bin_lo(k), s.bin_hi(k), s.bin_mid(k), (s.bin_mid(k) - s.z_floor) / d, s.phi[k], s.phi_smoothed[k]);
    f.write();
  }
  {
    const RadialDistribution& r = a.rdf;
    const RadialDistribution& c = a.rdf_centres;   // the same bins, or none
    auto f = open("rdf.csv", "r_lo_m,r_hi_m,r_mid_m,r_over_d,g,g_ideal,pairs,g_centres");
    for (std::size_t k = 0; k < r.size(); ++k)
      f.row(r.r_lo(k), r.r_hi(k), r.r_mid(k), r.r_mid(k) / d, r.g[k], r.g_ideal[k], r.pairs[k],
            k < c.size() ? c.g[k] : std::numeric_limits<double>::quiet_NaN());
    f.write();
  }
  if (a.options.write_particles) {
    auto f = open("particles.csv", "id,x_m,y_m,z_m,radius_m,z_pairs,z_walls,net_contact_force_N");
    const bool net = a.forces.has_net;
    for (std::size_t k = 0; k < p.size(); ++k)
      f.row(p.id[k], p.position[k].x(), p.position[k].y(), p.position[k].z(), p.radius[k],
            a.coordination.pair_contacts[k], a.coordination.wall_contacts[k],
            net ? a.forces.net[k] : std::numeric_limits<double>::quiet_NaN());
    f.write();
  }
  const std::size_t bins = a.options.force_bins;
  if (a.forces.has_contacts) {
    files.push_back("force_distribution_pair.csv");
    detail::write_histogram(dir / files.back(), a.forces.pair.normal, bins);
    files.push_back("force_distribution_wall.csv");
    detail::write_histogram(dir / files.back(), a.forces.wall.normal, bins);
    files.push_back("force_distribution_pair_signed.csv");
    detail::write_signed_histogram(dir / files.back(), a.forces.pair.signed_normal, bins);
    files.push_back("force_distribution_wall_signed.csv");
    detail::write_signed_histogram(dir / files.back(), a.forces.wall.signed_normal, bins);
  }
  if (a.forces.has_net) {
    files.push_back("net_force_distribution.csv");
    detail::write_histogram(dir / files.back(), a.forces.net, bins);
  }
  return files;
}

/// Analyses `p`, writes the tables into `out_dir` and returns the "analysis" JSON object.
inline json::Value analyze_and_write(const Packing& p, const AnalysisOptions& o, const std::filesystem::path& out_dir) {
  const AnalysisResult a = analyze(p, o);
  const std::vector<std::string> files = write_tables(a, p, out_dir);
  return to_json(a, p, files);
}

}  // namespace dempack::analysis
