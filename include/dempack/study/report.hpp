#pragma once
// The report of a study: what every finished run left in its folder (summary.json, rdf.csv, the
// force distributions), gathered per grid cell into means with 95% confidence intervals over the
// replicates, beside the paper's values, as CSV files (read by scripts/dempack_plot.py) and
// Markdown tables in the paper's layout.
//
//   study_info.csv    key,value: name, replicates, physics_note, confidence, runs, finished
//   axes.csv          axis,position,label,numeric_value,paper_label
//   definitions.csv   quantity,definition
//   results.csv       one row per run: its axis labels, replicate, seed, stop, every quantity
//   cells.csv         one row per grid cell and quantity: replicates, mean, CI, paper, difference
//   curves_rdf.csv    <axes>,replicate,r_over_d,g
//   curves_force.csv  <axes>,replicate,kind,f_lo_N,f_hi_N,f_mid_over_mean,count,probability_density_per_N
//   tables.md         Tables 2-7 in the paper's layout (studies with the paper's four axes), or one
//                     table per quantity; table_<N>[_<condition>].csv the same in CSV
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <dempack/analysis/analysis_version.hpp>
#include <dempack/core/text.hpp>
#include <dempack/io/json.hpp>
#include <dempack/io/study.hpp>
#include <dempack/study/paper_tables.hpp>
#include <dempack/study/statistics.hpp>

namespace dempack::study {

namespace fs = std::filesystem;

/// A reported quantity: its column name, where summary.json holds it, and what it means.
struct Quantity {
  std::string_view name;
  std::vector<std::string_view> path;   ///< below "analysis"
  std::string_view definition;
};

inline const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> q = {
      {"porosity", {"paper_comparable", "porosity"},
       "bed porosity 1 - V_solid / (A h_bed), h_bed where the smoothed solid fraction falls to half its bulk value "
       "(the paper's Tables 2-5)"},
      {"coordination_number", {"paper_comparable", "coordination_number"},
       "mean number of particle-particle contacts per particle, all particles, contact when the centre distance is "
       "below f (r_i + r_j), f the contact factor (the paper's 1.01; the report says which f its runs used) (the paper's Tables 2-5)"},
      {"mean_net_force_N", {"paper_comparable", "mean_net_force_per_particle_N"},
       "mean over particles of |sum of the contact forces on the particle| (gravity excluded), N (the paper's "
       "Tables 6-7)"},
      {"mean_contact_force_N", {"paper_comparable", "mean_contact_force_N"},
       "mean |F| over particle-particle contacts, N"},
      {"porosity_bulk", {"porosity", "bulk", "porosity"},
       "porosity of a box kept two mean diameters from walls, floor and surface where the bed is deep enough; "
       "in a thinner bed the floor and surface margins are shrunk to a quarter of the bed height (a box then holds "
       "the ordered floor layer; summary.json gives the margins used: porosity.bulk.margin_m)"},
      {"porosity_top", {"porosity", "top", "porosity"}, "1 - V_solid / (A h_top), h_top the highest sphere top"},
      {"coordination_with_walls", {"coordination", "mean_with_walls"},
       "mean contacts per particle counting wall contacts (centre-wall distance below f r_i, f the contact factor)"},
      {"coordination_without_rattlers", {"coordination", "mean_without_rattlers"},
       "mean particle-particle contacts over the particles that are not rattlers (a rattler has fewer than two); "
       "their contacts with rattlers still count"},
      {"rdf_first_peak_r_over_d", {"rdf", "first_peak_r_over_d"},
       "position of the RDF's first peak, mean diameters: the centre of the bin of largest g; bins [k w, (k+1) w), "
       "w = 0.02 d by default (analysis.rdf_bin_diameters), so a monosized bed's contacts (at d less overlaps of 1e-4 d) fall in [0.98, 1.00) d and read 0.99"},
  };
  return q;
}

struct ForceBin {
  std::string kind;   ///< pair | wall | net
  double f_lo = NAN, f_hi = NAN, f_mid_over_mean = NAN, count = NAN, density = NAN;
};

/// What a finished run left in its folder.
struct RunRecord {
  std::string stop_reason;
  std::string state_checksum;
  double particles = NAN, steps = NAN, simulated_time = NAN, wall_seconds = NAN, final_mean_speed = NAN;
  int analysis_version = 1;                          ///< analysis::analysis_version of the run's analysis
  double contact_factor = NAN;                       ///< the coordination criterion's f (analysis.contact_factor)
  std::vector<double> values;                        ///< parallel to quantities()
  std::vector<std::pair<double, double>> rdf;        ///< r / d, g
  std::vector<ForceBin> forces;
};

namespace detail {

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A CSV file as its header and rows of cells (the plain CSV dempack writes: no quoting).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t column(std::string_view name, const fs::path& file) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw std::runtime_error(file.string() + " has no column " + std::string(name));
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= line.size(); ++k)
    if (k == line.size() || line[k] == ',') cells.push_back(line.substr(start, k - start)), start = k + 1;
  return cells;
}

inline Csv read_csv(const fs::path& p) {
  std::istringstream in(read_file(p));
  Csv c;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (c.header.empty()) c.header = split_csv_line(line);
    else c.rows.push_back(split_csv_line(line));
  }
  return c;
}

inline double cell_number(const std::string& s) {
  if (s.empty() || s == "nan") return NAN;
  return std::strtod(s.c_str(), nullptr);
}

/// Shortest text that reads back exactly ("" for NaN: an empty CSV cell).
inline std::string num(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  for (int digits = 6; digits < 17; ++digits) {
    char shorter[40];
    std::snprintf(shorter, sizeof shorter, "%.*g", digits, v);
    if (std::strtod(shorter, nullptr) == v) return shorter;
  }
  return buf;
}

/// A number for a Markdown table, to `digits` significant digits, trailing zeros kept: the paper
/// prints 4.00 and 1.00E-06, and "4" would read as a value known to one digit.
inline std::string short_num(double v, int digits = 3) {
  if (std::isnan(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%#.*g", digits, v);
  std::string s = buf;
  if (!s.empty() && s.back() == '.') s.pop_back();   // "%#g" of 240 to 3 digits is "240."
  return s;
}

inline void read_curves(const fs::path& dir, RunRecord& r) {
  if (fs::exists(dir / "rdf.csv")) {
    const Csv c = read_csv(dir / "rdf.csv");
    const std::size_t x = c.column("r_over_d", dir / "rdf.csv"), g = c.column("g", dir / "rdf.csv");
    for (const auto& row : c.rows) r.rdf.emplace_back(cell_number(row.at(x)), cell_number(row.at(g)));
  }
  for (const auto& [kind, file] : {std::pair{"pair", "force_distribution_pair.csv"}, {"wall", "force_distribution_wall.csv"},
                                   {"net", "net_force_distribution.csv"}}) {
    const fs::path p = dir / file;
    if (!fs::exists(p)) continue;
    const Csv c = read_csv(p);
    const std::size_t lo = c.column("f_lo_N", p), hi = c.column("f_hi_N", p), mid = c.column("f_mid_over_mean", p),
                      n = c.column("count", p), d = c.column("probability_density_per_N", p);
    for (const auto& row : c.rows)
      r.forces.push_back({kind, cell_number(row.at(lo)), cell_number(row.at(hi)), cell_number(row.at(mid)),
                          cell_number(row.at(n)), cell_number(row.at(d))});
  }
}

}  // namespace detail

/// The record of the run in `dir`, or nothing when it has not finished (no summary.json, or one
/// written when the run was interrupted). A damaged summary throws, naming the file.
inline std::optional<RunRecord> read_run(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  if (!fs::exists(file)) return std::nullopt;
  json::Value s;
  try {
    s = json::parse(detail::read_file(file));
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  const json::Value* stop = s.find("stop_reason");
  if (!stop || !stop->is_string() || stop->string() == "signal") return std::nullopt;
  const json::Value* analysis = s.find("analysis");
  if (!analysis) throw std::runtime_error(file.string() + ": a finished run without \"analysis\"");
  RunRecord r;
  r.stop_reason = stop->string();
  const auto number = [&](std::string_view key) {
    const json::Value* v = s.find(key);
    return v && v->is_number() ? v->number() : NAN;
  };
  r.particles = number("particles");
  r.steps = number("steps");
  r.simulated_time = number("simulated_time");
  r.wall_seconds = number("wall_seconds");
  r.final_mean_speed = number("final_mean_speed");
  if (const json::Value* c = s.find("state_checksum"); c && c->is_string()) r.state_checksum = c->string();
  if (const json::Value* v = analysis->find("version"); v && v->is_number())
    r.analysis_version = static_cast<int>(v->number());
  if (const json::Value* v = analysis->find_path({"options", "contact_factor"}); v && v->is_number())
    r.contact_factor = v->number();
  for (const Quantity& q : quantities()) {
    const json::Value* v = analysis->find_path(q.path);
    r.values.push_back(v && v->is_number() ? v->number() : NAN);
  }
  detail::read_curves(dir, r);
  return r;
}

/// A grid cell: one point of the grid, all its replicates.
struct Cell {
  std::vector<std::size_t> value;                ///< per axis
  std::vector<const RunRecord*> replicates;      ///< the finished ones
  std::vector<Estimate> estimate;                ///< parallel to quantities()
  std::vector<double> paper;                     ///< parallel to quantities(); NaN: none
  std::vector<std::size_t> left_out;             ///< parallel to quantities(): values of an older meaning
};

/// The paper's four axes, when the study has them all (the paper's tables and figures need them).
struct PaperAxes {
  const StudyAxis* radius = nullptr;
  const StudyAxis* distribution = nullptr;
  const StudyAxis* model = nullptr;
  const StudyAxis* cohesion = nullptr;
  std::size_t ir = 0, id = 0, im = 0, ic = 0;   ///< their positions

  explicit PaperAxes(const Study& s) {
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      const std::string& n = s.axes[a].name;
      if (n == "radius") radius = &s.axes[a], ir = a;
      if (n == "distribution") distribution = &s.axes[a], id = a;
      if (n == "model") model = &s.axes[a], im = a;
      if (n == "cohesion") cohesion = &s.axes[a], ic = a;
    }
  }
  bool complete() const { return radius && distribution && model && cohesion; }
};

/// The paper's value of quantity `q` at a grid point, NaN when the paper has none.
inline double paper_value_of(const Study& s, const PaperAxes& pa, const std::vector<std::size_t>& value,
                             std::string_view q) {
  if (!pa.complete()) return NAN;
  // Tables 6-7 are compared under two readings (paper_table_specs): the per-particle resultant
  // and the per-contact force.
  const bool table_6_7 = q == "mean_net_force_N" || q == "mean_contact_force_N";
  std::string_view paper_q = table_6_7 ? "mean_net_contact_force_N" : q;
  const auto label = [&](std::size_t axis) -> const std::string& { return s.axes[axis].values[value[axis]].paper; };
  return paper_value(label(pa.im), label(pa.ic), label(pa.ir), label(pa.id), paper_q).value;
}

/// Whether record r of run `run` holds quantity q in another meaning than this analysis gives it:
/// before analysis version 2 a particle's net force left out van der Waals across gaps, so
/// mean_net_force_N differs where vdW acts (elsewhere the two versions agree).
inline bool older_meaning(const StudyRun& run, const RunRecord& r, std::size_t q) {
  return r.analysis_version < 2 && quantities()[q].name == "mean_net_force_N" &&
         run.scenario.model.cohesion.find("vdw") != std::string::npos;
}

/// Groups the records (parallel to `runs`; nullopt = not finished) into cells, in grid order. A
/// value of an older meaning (older_meaning) is left out of its cell's estimate.
inline std::vector<Cell> make_cells(const Study& s, const std::vector<StudyRun>& runs,
                                    const std::vector<std::optional<RunRecord>>& records) {
  std::vector<Cell> cells;
  std::vector<std::vector<const StudyRun*>> cell_runs;   // parallel to each cell's replicates
  const PaperAxes pa(s);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (cells.empty() || cells.back().value != runs[k].value) {
      cells.push_back({runs[k].value, {}, {}, {}, {}});
      cell_runs.emplace_back();
    }
    if (records[k]) {
      cells.back().replicates.push_back(&*records[k]);
      cell_runs.back().push_back(&runs[k]);
    }
  }
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (std::size_t q = 0; q < quantities().size(); ++q) {
      std::vector<double> v;
      std::size_t left_out = 0;
      for (std::size_t m = 0; m < cells[c].replicates.size(); ++m) {
        if (older_meaning(*cell_runs[c][m], *cells[c].replicates[m], q)) ++left_out;
        else v.push_back(cells[c].replicates[m]->values[q]);
      }
      cells[c].estimate.push_back(estimate(v));
      cells[c].left_out.push_back(left_out);
      cells[c].paper.push_back(paper_value_of(s, pa, cells[c].value, quantities()[q].name));
    }
  return cells;
}

namespace detail {

class CsvOut {
 public:
  CsvOut(const fs::path& p, const std::string& header) : os_(p) {
    if (!os_) throw std::runtime_error("cannot write " + p.string());
    os_ << header << "\n";
  }
  /// A cell with a comma or a quote is quoted (RFC 4180), as Python's csv module reads it.
  void row(const std::vector<std::string>& cells) {
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (k) os_ << ",";
      if (cells[k].find_first_of(",\"\n") == std::string::npos) {
        os_ << cells[k];
        continue;
      }
      os_ << '"';
      for (char c : cells[k]) os_ << (c == '"' ? "\"\"" : std::string(1, c));
      os_ << '"';
    }
    os_ << "\n";
  }
 private:
  std::ofstream os_;
};

inline std::string axis_header(const Study& s) {
  std::string h;
  for (const auto& a : s.axes) h.append(h.empty() ? "" : ",").append(a.name);
  return h;
}

inline std::vector<std::string> axis_labels(const Study& s, const std::vector<std::size_t>& value) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a < s.axes.size(); ++a) out.push_back(s.axes[a].values[value[a]].label);
  return out;
}

/// (mean - paper) / CI half-width: how many CI half-widths dempack is from the paper (negative:
/// dempack lower). NaN where there is no interval (K = 1, or the replicates tied).
inline double diff_over_ci(const Estimate& e, double paper) {
  return e.half_width > 0 ? (e.mean - paper) / e.half_width : NAN;
}

inline void write_info(const Study& s, std::size_t runs, std::size_t finished, const fs::path& dir) {
  CsvOut f(dir / "study_info.csv", "key,value");
  f.row({"name", s.name});
  f.row({"replicates", std::to_string(s.replicates)});
  f.row({"physics_note", s.physics_note});
  f.row({"confidence", "95% CI, Student t over replicates"});
  f.row({"runs", std::to_string(runs)});
  f.row({"finished", std::to_string(finished)});
}

/// The contact factor f of the coordination criteria in the finished runs, in words: a study may
/// set analysis.contact_factor, so the definitions say which f the numbers used.
inline std::string contact_factor_used(const std::vector<std::optional<RunRecord>>& records) {
  std::vector<double> f;
  for (const auto& r : records)
    if (r && std::isfinite(r->contact_factor)) f.push_back(r->contact_factor);
  std::sort(f.begin(), f.end());
  f.erase(std::unique(f.begin(), f.end()), f.end());
  if (f.empty()) return "no finished run records it (the default is 1.01)";
  if (f.size() == 1) return num(f[0]) + " in every finished run that records it";
  std::string list;
  for (double v : f) list += (list.empty() ? "" : ", ") + num(v);
  return "not the same in every run (" + list + "): results.csv gives each run's";
}

inline void write_axes(const Study& s, const std::vector<std::optional<RunRecord>>& records, const fs::path& dir) {
  CsvOut f(dir / "axes.csv", "axis,position,label,numeric_value,paper_label");
  for (const auto& a : s.axes)
    for (std::size_t k = 0; k < a.values.size(); ++k)
      f.row({a.name, std::to_string(k), a.values[k].label, num(a.values[k].numeric), a.values[k].paper});
  CsvOut d(dir / "definitions.csv", "quantity,definition");
  for (const Quantity& q : quantities()) d.row({std::string(q.name), std::string(q.definition)});
  d.row({"contact_factor", "f of the coordination criteria (analysis.contact_factor): " + contact_factor_used(records)});
}

inline void write_results(const Study& s, const std::vector<StudyRun>& runs,
                          const std::vector<std::optional<RunRecord>>& records, const fs::path& dir) {
  std::string h = "folder," + axis_header(s) + ",replicate,seed,status,stop_reason,particles,steps,simulated_time_s,"
                  "wall_seconds,final_mean_speed_m_s,state_checksum";
  for (const Quantity& q : quantities()) h.append(",").append(q.name);
  h.append(",analysis_version");   // which runs an older analysis leaves out of a quantity
  h.append(",contact_factor");
  CsvOut f(dir / "results.csv", h);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::vector<std::string> row = {runs[k].folder};
    for (auto& l : axis_labels(s, runs[k].value)) row.push_back(l);
    row.push_back(std::to_string(runs[k].replicate));
    row.push_back(std::to_string(runs[k].scenario.particles.seed));
    const auto& r = records[k];
    row.push_back(r ? "finished" : "missing");
    row.push_back(r ? r->stop_reason : "");
    for (double v : {r ? r->particles : NAN, r ? r->steps : NAN, r ? r->simulated_time : NAN, r ? r->wall_seconds : NAN,
                     r ? r->final_mean_speed : NAN})
      row.push_back(num(v));
    row.push_back(r ? r->state_checksum : "");
    for (std::size_t q = 0; q < quantities().size(); ++q) row.push_back(r ? num(r->values[q]) : "");
    row.push_back(r ? std::to_string(r->analysis_version) : "");
    row.push_back(r ? num(r->contact_factor) : "");
    f.row(row);
  }
}

inline void write_cells(const Study& s, const std::vector<Cell>& cells, const fs::path& dir) {
  CsvOut f(dir / "cells.csv",
           axis_header(s) + ",quantity,replicates,mean,ci95_half,ci95_low,ci95_high,paper,diff_over_ci");
  for (const Cell& c : cells) {
    if (c.replicates.empty()) continue;
    for (std::size_t q = 0; q < quantities().size(); ++q) {
      const Estimate& e = c.estimate[q];
      std::vector<std::string> row = axis_labels(s, c.value);
      row.insert(row.end(), {std::string(quantities()[q].name), std::to_string(e.count), num(e.mean),
                             num(e.half_width), num(e.low()), num(e.high()), num(c.paper[q]),
                             num(diff_over_ci(e, c.paper[q]))});
      f.row(row);
    }
  }
}

inline void write_curves(const Study& s, const std::vector<StudyRun>& runs,
                         const std::vector<std::optional<RunRecord>>& records, const fs::path& dir) {
  CsvOut rdf(dir / "curves_rdf.csv", axis_header(s) + ",replicate,r_over_d,g");
  CsvOut force(dir / "curves_force.csv", axis_header(s) +
                                             ",replicate,kind,f_lo_N,f_hi_N,f_mid_over_mean,count,probability_density_per_N");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!records[k]) continue;
    std::vector<std::string> labels = axis_labels(s, runs[k].value);
    labels.push_back(std::to_string(runs[k].replicate));
    for (const auto& [x, g] : records[k]->rdf) {
      auto row = labels;
      row.insert(row.end(), {num(x), num(g)});
      rdf.row(row);
    }
    for (const ForceBin& b : records[k]->forces) {
      auto row = labels;
      row.insert(row.end(), {b.kind, num(b.f_lo), num(b.f_hi), num(b.f_mid_over_mean), num(b.count), num(b.density)});
      force.row(row);
    }
  }
}

/// A difference in CI half-widths: two significant digits, and whole numbers from 10 up (a
/// difference of 240 half-widths reads "-240", not "-2.4e+02").
inline std::string ci_units(double d) {
  if (!(std::fabs(d) >= 10)) return short_num(d, 2);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", d);
  return buf;
}

/// A Markdown cell: dempack's value with its CI, the paper's, and their difference in CIs; a cell
/// with fewer than `replicates` values says how many it has (its t factor is larger).
/// `empty`: what a cell without a value says (no run finished, none defined, none measured).
inline std::string md_cell(const Estimate& e, double paper, int digits, std::size_t replicates,
                           std::string_view empty = "no finished run") {
  std::string s = e.count == 0 ? std::string(empty) : short_num(e.mean, digits);
  if (!std::isnan(e.half_width)) s += " ± " + short_num(e.half_width, 2);
  if (e.count > 0 && e.count < replicates)
    s += " (n = " + std::to_string(e.count) + "/" + std::to_string(replicates) + ")";
  if (e.tied()) s += " (" + std::to_string(e.count) + " seeds tied: no CI)";
  if (!std::isnan(paper)) {
    s += " (paper " + short_num(paper, digits);
    if (const double d = diff_over_ci(e, paper); !std::isnan(d)) s += "; " + ci_units(d) + " CI";
    s += ")";
  }
  return s;
}

inline std::size_t quantity_index(std::string_view name) {
  for (std::size_t q = 0; q < quantities().size(); ++q)
    if (quantities()[q].name == name) return q;
  throw std::logic_error("no quantity " + std::string(name));
}

/// The cell with exactly these axis values, or nullptr.
inline const Cell* find_cell(const std::vector<Cell>& cells, const std::vector<std::size_t>& value) {
  for (const Cell& c : cells)
    if (c.value == value) return &c;
  return nullptr;
}

/// One paper table: rows radius, column groups (quantity, condition) x distribution.
struct TableSpec {
  int number;
  std::string model;                                     ///< model label
  std::vector<std::pair<std::string, std::string>> groups;  ///< (quantity, cohesion label)
  std::string title, tag;
  std::string reading;   ///< "" or a second reading of the same paper table ("per_contact")
};

inline std::vector<TableSpec> paper_table_specs(const PaperAxes& pa) {
  std::vector<TableSpec> specs;
  const auto with = [](const std::string& c) {
    return c == "cohesion" ? std::string(" with cohesion") : " (cohesion: " + c + ")";
  };
  const auto labels_with_paper = [&](std::string_view paper) {
    std::vector<std::string> out;
    for (const auto& v : pa.cohesion->values)
      if (v.paper == paper) out.push_back(v.label);
    return out;
  };
  const std::vector<std::string> cohesive = labels_with_paper("cohesion"), none = labels_with_paper("none");
  for (const auto& m : pa.model->values) {
    const bool hertz = m.paper == "hertz", hooke = m.paper == "hooke";
    if (!hertz && !hooke) continue;
    const std::string model_name = hertz ? "the modified Gran-Hertz-History model" : "Gran-Hooke-History model";
    for (const auto& c : cohesive)
      specs.push_back({hertz ? 2 : 3, m.label, {{"porosity", c}, {"coordination_number", c}},
                       "Porosity and coordination number for " + model_name + with(c), c, ""});
    for (const auto& c : none)
      specs.push_back({hertz ? 4 : 5, m.label, {{"porosity", c}, {"coordination_number", c}},
                       "Porosity and coordination number for " + model_name + " without cohesion", c, ""});
    // Two readings of "magnitude of mean net contact force" (analysis/forces.hpp): the words say the
    // per-particle resultant, which in a settled bed balances the weight (about m g); the printed
    // values (1.4 to 4.4 m g of the paper's iron spheres) have the size of a contact's force.
    for (const auto& c : cohesive)
      for (const auto& n : none) {
        // One file per (cohesive, non-cohesive) pair of conditions: named by both when there are several.
        const std::string tag = none.size() > 1 ? c + "_" + n : c;
        // The table holds both conditions, as the paper's: its title names them only where the study
        // has several of either kind.
        const std::string which = cohesive.size() > 1 || none.size() > 1 ? " (" + c + " and " + n + ")" : "";
        specs.push_back({hertz ? 6 : 7, m.label, {{"mean_net_force_N", c}, {"mean_net_force_N", n}},
                         "Magnitude of mean net contact force (N) for " + model_name + which, tag, ""});
        specs.push_back({hertz ? 6 : 7, m.label, {{"mean_contact_force_N", c}, {"mean_contact_force_N", n}},
                         "The same table read as the mean force per contact (N), " + model_name + which, tag,
                         "per_contact"});
      }
  }
  // In the paper's order, 2 to 7 (each model's tables were gathered together above).
  std::stable_sort(specs.begin(), specs.end(),
                   [](const TableSpec& a, const TableSpec& b) { return a.number < b.number; });
  return specs;
}

/// A study with more axes than the paper's four shows, in these tables, the first value of each
/// other axis (cells.csv has them all).
inline void write_paper_tables(const Study& s, const PaperAxes& pa, const std::vector<Cell>& cells,
                               std::ostream& md, const fs::path& dir) {
  const std::size_t nd = pa.distribution->values.size();
  const std::vector<std::size_t> base(s.axes.size(), 0);
  for (const TableSpec& t : paper_table_specs(pa)) {
    // The cells of each row (radius), group and distribution; rows and tables without any run
    // are left out.
    const auto point = [&](std::size_t r, std::size_t d, const std::string& condition) {
      std::vector<std::size_t> v = base;
      v[pa.ir] = r;
      v[pa.id] = d;
      v[pa.im] = static_cast<std::size_t>(pa.model->find(t.model) - pa.model->values.data());
      v[pa.ic] = static_cast<std::size_t>(pa.cohesion->find(condition) - pa.cohesion->values.data());
      return v;
    };
    std::vector<std::vector<const Cell*>> rows(pa.radius->values.size());
    bool any = false;
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (const auto& group : t.groups)
        for (std::size_t d = 0; d < nd; ++d) {
          const Cell* c = find_cell(cells, point(r, d, group.second));
          if (c && c->replicates.empty()) c = nullptr;
          rows[r].push_back(c);
          any = any || c;
        }
    if (!any) continue;
    const bool two_conditions = t.groups[0].second != t.groups[1].second;
    // Two model values read as one paper model (two Hertz variants) each get their Table 2: named
    // by the model too, or the second would overwrite the first.
    const std::string paper_model = pa.model->find(t.model)->paper;
    const auto sharing = std::count_if(pa.model->values.begin(), pa.model->values.end(),
                                       [&](const auto& v) { return v.paper == paper_model; });
    const std::string csv_name = "table_" + std::to_string(t.number) + (sharing > 1 ? "_" + t.model : "") +
                                 (t.tag == "cohesion" || t.tag == "none" ? "" : "_" + t.tag) +
                                 (t.reading.empty() ? "" : "_" + t.reading) + ".csv";
    md << "\n### Table " << t.number << ": " << t.title << "\n\n";
    if (t.groups[0].first == "porosity")
      md << "Porosity: " << quantities()[0].definition << ". Coordination number: " << quantities()[1].definition;
    else if (t.reading.empty())
      md << "Net force: " << quantities()[quantity_index(t.groups[0].first)].definition
         << ". In a settled bed this resultant balances the particle's weight, so it is about m g (1.36e-7 N for the "
            "paper's 75 um iron sphere) whatever the packing; the paper's values in Tables 6-7 are 1.4 to 4.4 m g of "
            "its spheres (one probable misprint apart), the size of a contact's force, which the next table compares"
         << (t.number == 6 ? ". The paper's 2.20e-6 N (75 um, Gaussian, cohesion) is ten times its neighbours "
                             "(2.25e-7 without cohesion, 2.23e-7 in Table 7): probably a misprint of 2.20e-7, shown "
                             "as printed"
                           : "");
    else
      md << "Force per contact: " << quantities()[quantity_index(t.groups[0].first)].definition
         << "; the paper's Table " << t.number << " values beside it";
    md << ". Other definitions: cells.csv and definitions.csv. CSV: " << csv_name << ".\n\n";
    std::string csv_header = "radius";
    md << "| Radius (" << (pa.radius->unit.empty() ? "label" : pa.radius->unit) << ") |";
    for (const auto& [q, cond] : t.groups)
      for (const auto& d : pa.distribution->values) {
        md << " " << q << (two_conditions ? ", " + cond : "") << ", " << d.label << " |";
        const std::string col = q + "_" + cond + "_" + d.label;
        csv_header += "," + col + "," + col + "_ci95_half," + col + "_paper," + col + "_diff_over_ci," + col + "_n";
      }
    md << "\n|---|\n";   // fix_separators gives it one cell per column
    CsvOut csv(dir / csv_name, csv_header);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      bool row_has_run = false;
      for (const Cell* c : rows[r]) row_has_run = row_has_run || c;
      if (!row_has_run) continue;
      std::vector<std::string> csv_row = {pa.radius->values[r].label};
      std::string line = "| ";
      line.append(pa.radius->values[r].label).append(" |");
      std::size_t k = 0;
      for (const auto& group : t.groups) {
        const std::size_t qi = quantity_index(group.first);
        for (std::size_t d = 0; d < nd; ++d, ++k) {
          const Cell* c = rows[r][k];
          const Estimate e = c ? c->estimate[qi] : Estimate{};
          const double paper = paper_value_of(s, pa, point(r, d, group.second), group.first);
          // Why a cell is empty: the study does not run that grid point (a skip, such as full JKR's
          // Hooke cells), its runs measured no value, or none has finished yet.
          const std::string_view empty = s.skipped(point(r, d, group.second)) ? "not run (not in this study's grid)"
                                         : c && c->left_out[qi] > 0 ? "left out (older analysis)"
                                         : c                        ? "n/a (not measured in its runs)"
                                                                    : "no finished run";
          line.append(" ").append(md_cell(e, paper, 3, s.replicates, empty)).append(" |");
          csv_row.insert(csv_row.end(), {num(e.mean), num(e.half_width), num(paper), num(diff_over_ci(e, paper)),
                                         std::to_string(e.count)});
        }
      }
      md << line << "\n";
      csv.row(csv_row);
    }
  }
}

inline void write_generic_tables(const Study& s, const std::vector<Cell>& cells, std::ostream& md) {
  for (std::size_t q = 0; q < quantities().size(); ++q) {
    md << "\n### " << quantities()[q].name << "\n\n" << quantities()[q].definition << ".\n\n|";
    for (const auto& a : s.axes) md << " " << a.name << " |";
    md << " value |\n|";
    for (std::size_t a = 0; a <= s.axes.size(); ++a) md << "---|";
    md << "\n";
    for (const Cell& c : cells) {
      md << "|";
      for (auto& l : axis_labels(s, c.value)) md << " " << l << " |";
      md << " " << md_cell(c.estimate[q], c.paper[q], 4, s.replicates) << " |\n";
    }
  }
}

/// Gives each table's separator row ("|---|" placeholder) one cell per header column.
inline std::string fix_separators(const std::string& text) {
  std::istringstream in(text);
  std::string line, out, previous;
  while (std::getline(in, line)) {
    if (line.rfind("|---|", 0) == 0 && previous.rfind("|", 0) == 0) {
      std::size_t columns = 0;
      for (char ch : previous) columns += ch == '|';
      line = "|";
      for (std::size_t k = 1; k < columns; ++k) line += "---|";
    }
    out += line + "\n";
    previous = line;
  }
  return out;
}

/// A warning naming the finished runs analysed by an older dempack ("" if none): their quantities
/// may mean something else (version 1: net forces without cohesion across gaps, which only van der
/// Waals cells feel), and says how many of them lose a value in the tables for it.
inline std::string older_analyses(const std::vector<StudyRun>& runs,
                                  const std::vector<std::optional<RunRecord>>& records) {
  std::vector<std::string> names;
  std::size_t left_out = 0;   // runs with a value make_cells leaves out (older_meaning)
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!records[k] || records[k]->analysis_version == analysis::analysis_version) continue;
    names.push_back(runs[k].folder);
    bool any = false;
    for (std::size_t q = 0; q < quantities().size(); ++q) any = any || older_meaning(runs[k], *records[k], q);
    if (any) ++left_out;
  }
  if (names.empty()) return "";
  std::string w = std::to_string(names.size()) +
                  " finished run(s) were analysed by an older dempack (analysis version other than " +
                  std::to_string(analysis::analysis_version) +
                  ", or none: runs analysed before 2026-12-18 do not record it): " + join_first(names, ", ", 5) +
                  ". Runs analysed before commit 021c2f2 (2026-12-16) left cohesion across gaps out of a particle's "
                  "net force, so their mean_net_force_N differs in van der Waals cells, and only there. ";
  if (left_out == 0) return w + "None of these is in such a cell: every value of theirs is in the tables";
  return w + std::to_string(left_out) + " of them " + (left_out == 1 ? "is" : "are") +
         ": the tables leave that value of theirs out (rerun them, removing their folders, to have it)";
}

/// How the finished runs stopped, for tables.md ("" if none finished): the count per stop reason
/// (the summary's stop_reason, in order of first appearance), and the runs that went to the time
/// cap by name, since the settled-bed rule was not met in them.
inline std::string stop_reasons(const std::vector<StudyRun>& runs,
                                const std::vector<std::optional<RunRecord>>& records) {
  std::vector<std::pair<std::string, std::size_t>> counts;
  std::vector<std::string> capped;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!records[k]) continue;
    const std::string reason = records[k]->stop_reason.empty() ? "unknown" : records[k]->stop_reason;
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == reason; });
    if (it == counts.end()) counts.emplace_back(reason, 1);
    else ++it->second;
    if (reason == "time_cap") capped.push_back(runs[k].folder);
  }
  if (counts.empty()) return "";
  std::vector<std::string> parts;
  for (const auto& [reason, n] : counts) parts.push_back(reason + ": " + std::to_string(n));
  std::string text = "How the runs stopped (summary.json's stop_reason): " + join_first(parts, ", ", parts.size()) + ".";
  if (!capped.empty())
    text += " At the time cap, the settled-bed rule not met: " + join_first(capped, ", ", 5) +
            " (the packing at the cap is what docs/STOPPING.md validates the rule against).";
  return text;
}

}  // namespace detail

/// Writes every report file of the study into `dir`. `runs` are all the study's runs, `records`
/// what was found for each (nullopt: not finished or not run here). Returns the warning that
/// tables.md shows about records of an older analysis ("" if none), for the caller to print.
inline std::string write_report(const Study& s, const std::vector<StudyRun>& runs,
                         const std::vector<std::optional<RunRecord>>& records, const fs::path& dir) {
  fs::create_directories(dir);
  // Tables of an earlier report whose cells are all gone would otherwise stay, stale.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("table_", 0) == 0 && e.path().extension() == ".csv") fs::remove(e.path());
  }
  std::size_t finished = 0;
  for (const auto& r : records) finished += r.has_value();
  const std::vector<Cell> cells = make_cells(s, runs, records);
  detail::write_info(s, runs.size(), finished, dir);
  detail::write_axes(s, records, dir);
  detail::write_results(s, runs, records, dir);
  detail::write_cells(s, cells, dir);
  detail::write_curves(s, runs, records, dir);

  std::ostringstream md;
  md << "# Study '" << s.name << "'\n\n";
  if (!s.physics_note.empty()) md << "**" << s.physics_note << ".**\n\n";
  md << finished << " of " << runs.size() << " runs finished; K = " << s.replicates
     << " replicate(s) per cell; values are means" << (s.replicates > 1 ? " ± the 95% CI half-width (Student t over replicates)" : "")
     << "; \"paper\" is Tayeb et al. 2015 as printed"
     << (s.replicates > 1 ? ", and the difference is (dempack - paper) / CI half-width (negative: dempack lower). "
                            "The paper's value is one run, which carries a run's own seed-to-seed noise: against it, a "
                            "difference up to sqrt(n + 1) half-widths (t s sqrt(1 + 1/n), n the cell's replicates; 2 at "
                            "n = 3, 1.7 at n = 2) is within that noise. A cell whose seeds agree exactly (\"seeds "
                            "tied\", as a coordination number of 2/N steps can) has no CI: equal draws of a noisy "
                            "quantity do not measure its spread"
                          : "")
     << ".\n";
  md << "\nContact factor f of the coordination numbers: " << detail::contact_factor_used(records) << ".\n";
  const std::string older = detail::older_analyses(runs, records);
  if (!older.empty()) md << "\n**" << older << "**\n";
  if (const std::string stops = detail::stop_reasons(runs, records); !stops.empty()) md << "\n" << stops << "\n";
  const PaperAxes pa(s);
  if (pa.complete()) detail::write_paper_tables(s, pa, cells, md, dir);
  else detail::write_generic_tables(s, cells, md);
  std::ofstream(dir / "tables.md") << detail::fix_separators(md.str());
  return older;
}

}  // namespace dempack::study
