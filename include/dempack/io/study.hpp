#pragma once
// A study: a grid of packing scenarios (the paper's is 5 radii x 3 size distributions x 2 normal
// models x cohesion on/off), each run as an ordinary `dempack pack` scenario, with K replicates
// that differ only in their seed.
//
// The TOML form:
//
//   name = "paper"                  # study name: folder runs/study-<name>, report titles
//   base = "paper"                  # a preset (default | paper) or a scenario file (relative to
//                                   # the study file)
//   set = ["run.max_time=0.2"]      # --set overrides of the base, applied before the axes
//   replicates = 1                  # K seeds per grid point: particles.seed, seed + 1, ...
//   physics_note = ""               # non-empty: shown in every table and figure (--quick sets it)
//
//   [[axis]]                        # an axis over one scenario key ...
//   name = "radius"
//   key = "particles.mean_radius"
//   values = [75e-6, 85e-6]
//   labels = ["75", "85"]           # optional; default: the values as text
//   numeric = [75, 85]              # optional: where a figure plots each value; default: the value
//   unit = "um"                     # optional: unit of `numeric`
//   paper = ["75", "85"]            # optional: the label the paper's tables use; default: the label
//
//   [[axis]]                        # ... or an axis of named conditions, each setting several keys
//   name = "cohesion"
//   [[axis.condition]]
//   label = "cohesion"
//   set = ["model.cohesion=sjkr+vdw"]
//   when = { "model=hooke" = ["model.cohesion=sjkr"] }   # applied after `set` when another axis
//   paper = "cohesion"                                   # (here "model") has that label
//
// At a grid point each scenario key is set by one axis at most: a condition's `when` may refine
// its own `set`, not another axis's (that run's label would name a value it did not run); an
// axis value's list may not name a key twice. The study's `set` comes first and applies in order,
// so the axes, and a later entry of its own, may replace what it sets.
//
// The grid is the product of the axes in order (the first outermost), each point with
// replicates 1..K innermost; that order numbers the runs, for --shard and for the report.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include <dempack/core/error.hpp>
#include <dempack/io/scenario.hpp>
#include <dempack/io/input_file.hpp>

namespace dempack {

/// One value of a study axis.
struct StudyValue {
  std::string label;                 ///< [A-Za-z0-9._-]: folder names, table rows, --only
  std::vector<std::string> set;      ///< overrides "section.key=value"
  /// Overrides applied after every axis's `set`, when the axis named before '=' has the label
  /// after it ("model=hooke").
  std::vector<std::pair<std::string, std::vector<std::string>>> when;
  /// Grid points not run: those where the axis named before '=' has the label after it
  /// ("model=hooke": full JKR has no Hooke form). Their cells stay empty in the reports.
  std::vector<std::string> skip;
  double numeric = NAN;              ///< position on a figure's axis; NaN: categorical
  std::string paper;                 ///< the paper tables' label for it; "" = none
};

struct StudyAxis {
  std::string name;                  ///< [A-Za-z0-9_-]; a column of every report
  std::string key;                   ///< the scenario key of a key axis; "" for named conditions
  std::string unit;                  ///< unit of `numeric`
  std::vector<StudyValue> values;

  const StudyValue* find(std::string_view label) const {
    for (const auto& v : values)
      if (v.label == label) return &v;
    return nullptr;
  }
};

/// One scenario of the study: a grid point and a replicate.
struct StudyRun {
  std::size_t index = 0;             ///< position in the grid order
  std::vector<std::size_t> value;    ///< per axis: the index of its value
  std::uint64_t replicate = 1;       ///< 1..K
  std::string folder;                ///< folder name under <study>/scenarios/, also the scenario name
  Scenario scenario;
};

struct Study {
  std::string name = "paper";
  std::string base = "paper";
  std::vector<std::string> set;
  std::uint64_t replicates = 1;
  std::string physics_note;
  std::vector<StudyAxis> axes;

  /// The paper's grid: 5 radii x 3 distributions x 2 models x 2 cohesion conditions, on the paper
  /// scenario. The cohesive condition is the paper's Eq. 7-10 as LIGGGHTS takes them: Hertz with
  /// sJKR + vdW, Hooke with sJKR (a `--set model.normal=hooke` alone would keep sjkr+vdw).
  static Study paper_grid();

  /// Parses a study file's text. Relative `base` paths are taken against `dir`, and made absolute.
  /// Unknown keys, a wrong type or malformed TOML throw InputError naming the key. Call validate()
  /// afterwards.
  static Study parse_toml(std::string_view text, std::string_view source, const std::filesystem::path& dir);
  static Study parse_toml_file(const std::filesystem::path& path);
  /// The effective study in the same form; parse_toml of it gives back the same study.
  std::string to_toml() const;

  /// --quick: the whole grid at a fraction of the cost, and labelled so everywhere: 200 particles
  /// in a box scaled to keep the bed depth and initial porosity, Young's modulus / 400 (walls too),
  /// dt = 2e-7 s, cap 0.05 s, no intermediate snapshots.
  void make_quick();
  /// --reduced: the paper's physics on the default scenario's smaller box: 1000 particles at the
  /// paper's depth and initial porosity, stopped when settled by the default scenario's rule
  /// (docs/STOPPING.md) or at the paper's 0.2 s.
  void make_reduced();

  /// `base` names a scenario file, not a preset (default | paper).
  bool base_is_file() const { return base != "paper" && base != "default"; }
  /// The base scenario with the study's overrides (no axis applied).
  Scenario base_scenario() const;
  /// Every run of the grid in order, each scenario built and validated (InputError naming the
  /// run's folder and the field). Also checks the axes: names, labels, `when` references.
  std::vector<StudyRun> runs() const;
  /// The folder name of a grid point and replicate.
  std::string folder_name(const std::vector<std::size_t>& value, std::uint64_t replicate) const;
  /// "axis=label" of the first axis value at grid point `value` (per axis, the index of its value)
  /// whose `set`, or a `when` that applies there, overrides scenario key `key` ("section.name"); ""
  /// if none does. The axes are applied after the study's own overrides, so an override of such a
  /// key on the whole study would be undone at that point.
  std::string axis_setting(std::string_view key, const std::vector<std::size_t>& value) const;

  /// The readings of Table 1's cohesion numbers that the embedded grid's cohesion axis can hold:
  /// "liggghts" (the default: the paper's Eq. 7-10 as LIGGGHTS takes them, Hertz sJKR + vdW,
  /// Hooke sJKR), "surface-energy" (0.28 J/m^2 as the surface energy it is: Hertz + full JKR;
  /// full JKR has no Hooke form, so the Hooke cells of that reading are not run), or "both".
  /// Replaces the axis's cohesive condition(s); the no-cohesion condition stays. The study's name
  /// gains the reading (its folder differs from the default study's).
  void set_cohesion_reading(std::string_view reading);

  /// Whether a grid point is excluded by a `skip` of one of its values (it has no runs).
  bool skipped(const std::vector<std::size_t>& value) const;

 private:
  void validate_axes() const;
  /// Refuses a grid point where two axes set one key (the one applied later would win silently).
  void refuse_double_writes(const std::vector<std::size_t>& value) const;
  /// Whether a `when` condition "axis=label" holds at grid point `value`.
  bool when_holds(std::string_view condition, const std::vector<std::size_t>& value) const;
};

namespace detail {

inline bool study_name_ok(std::string_view s, bool allow_dot) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
          (allow_dot && c == '.')))
      return false;
  return true;
}

/// A number's shortest exact text, as a scenario override reads it.
inline std::string study_number_text(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// A scalar TOML node as the text of an override value.
inline std::string study_scalar_text(const toml::node& n, const std::string& field) {
  if (n.is_string()) return *n.value<std::string>();
  if (n.is_integer()) return std::to_string(*n.value_exact<std::int64_t>());
  if (n.is_floating_point()) return study_number_text(*n.value_exact<double>());
  if (n.is_boolean()) return *n.value<bool>() ? "true" : "false";
  throw InputError(field, toml_node_text(n), "must be a number, a string or true/false (" + toml_where(n) + ")");
}

inline const toml::array& study_array(const toml::node& n, const std::string& field) {
  if (!n.is_array()) throw InputError(field, toml_node_text(n), "must be an array (" + toml_where(n) + ")");
  return *n.as_array();
}

inline std::vector<std::string> study_strings(const toml::node& n, const std::string& field) {
  std::vector<std::string> out;
  for (const auto& e : study_array(n, field)) {
    if (!e.is_string()) throw InputError(field, toml_node_text(e), "must be an array of strings (" + toml_where(e) + ")");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

inline std::string study_string(const toml::node& n, const std::string& field) {
  if (!n.is_string()) throw InputError(field, toml_node_text(n), "must be a string (" + toml_where(n) + ")");
  return *n.value<std::string>();
}

inline double study_number(const toml::node& n, const std::string& field) {
  if (n.is_floating_point()) return *n.value_exact<double>();
  if (n.is_integer()) return static_cast<double>(*n.value_exact<std::int64_t>());
  throw InputError(field, toml_node_text(n), "must be a number (" + toml_where(n) + ")");
}

/// Rejects keys of `t` outside `valid`, naming the first.
inline void study_known_keys(const toml::table& t, const std::string& where, std::initializer_list<std::string_view> valid) {
  for (const auto& [k, node] : t) {
    bool ok = false;
    for (auto v : valid) ok = ok || v == k.str();
    if (!ok) {
      std::string list;
      for (auto v : valid) list.append(list.empty() ? "" : ", ").append(v);
      throw InputError(where + std::string(k.str()), toml_node_text(node),
                       "unknown key (" + toml_where(node) + "); valid: " + list);
    }
  }
}

inline std::string toml_string_array(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s.append(k ? ", " : "").append(toml_string(v[k]));
  return s + "]";
}

/// An override value printed as TOML: a number when it reads back as one, else a string.
inline std::string toml_override_value(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0' && std::isfinite(v) && text.find_first_not_of("0123456789+-.eE") == std::string::npos)
    return text.find_first_of(".eE") == std::string::npos ? text : toml_double(v);
  if (text == "true" || text == "false") return text;
  return toml_string(text);
}

inline StudyAxis parse_key_axis(const toml::table& t, const std::string& where, StudyAxis axis) {
  const toml::node* values = t.get("values");
  if (!values) throw InputError(where + "values", "(missing)", "a key axis needs values");
  std::vector<std::string> texts;
  for (const auto& e : study_array(*values, where + "values")) texts.push_back(study_scalar_text(e, where + "values"));
  const auto parallel = [&](const char* key) -> const toml::array* {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    const toml::array& a = study_array(*n, where + key);
    if (a.size() != texts.size())
      throw InputError(where + key, std::to_string(a.size()) + " entries",
                       "must have one entry per value (" + std::to_string(texts.size()) + ")");
    return &a;
  };
  const toml::array* labels = parallel("labels");
  const toml::array* numeric = parallel("numeric");
  const toml::array* paper = parallel("paper");
  for (std::size_t k = 0; k < texts.size(); ++k) {
    StudyValue v;
    v.label = labels ? study_string(*labels->get(k), where + "labels") : texts[k];
    v.set = {axis.key + "=" + texts[k]};
    if (numeric) v.numeric = study_number(*numeric->get(k), where + "numeric");
    else if (const auto& n = *values->as_array()->get(k); n.is_number()) v.numeric = study_number(n, where + "values");
    v.paper = paper ? study_string(*paper->get(k), where + "paper") : v.label;
    axis.values.push_back(std::move(v));
  }
  return axis;
}

inline StudyValue parse_condition(const toml::node& n, const std::string& where) {
  if (!n.is_table()) throw InputError(where, toml_node_text(n), "must be a table ([[axis.condition]])");
  const toml::table& t = *n.as_table();
  study_known_keys(t, where, {"label", "set", "when", "skip", "numeric", "paper"});
  StudyValue v;
  const toml::node* label = t.get("label");
  if (!label) throw InputError(where + "label", "(missing)", "every condition needs a label");
  v.label = study_string(*label, where + "label");
  if (const toml::node* s = t.get("set")) v.set = study_strings(*s, where + "set");
  if (const toml::node* w = t.get("when")) {
    if (!w->is_table()) throw InputError(where + "when", toml_node_text(*w), "must be a table {\"axis=label\" = [...]}");
    for (const auto& [k, list] : *w->as_table())
      v.when.emplace_back(std::string(k.str()), study_strings(list, where + "when." + std::string(k.str())));
  }
  if (const toml::node* k = t.get("skip")) v.skip = study_strings(*k, where + "skip");
  if (const toml::node* x = t.get("numeric")) v.numeric = study_number(*x, where + "numeric");
  v.paper = t.get("paper") ? study_string(*t.get("paper"), where + "paper") : v.label;
  return v;
}

inline StudyAxis parse_axis(const toml::node& n, std::size_t k) {
  const std::string where = "axis[" + std::to_string(k + 1) + "].";
  if (!n.is_table()) throw InputError("axis", toml_node_text(n), "must be an array of tables ([[axis]])");
  const toml::table& t = *n.as_table();
  study_known_keys(t, where, {"name", "key", "values", "labels", "numeric", "unit", "paper", "condition"});
  StudyAxis axis;
  const toml::node* name = t.get("name");
  if (!name) throw InputError(where + "name", "(missing)", "every axis needs a name");
  axis.name = study_string(*name, where + "name");
  if (const toml::node* u = t.get("unit")) axis.unit = study_string(*u, where + "unit");
  const toml::node* key = t.get("key");
  const toml::node* cond = t.get("condition");
  if ((key != nullptr) == (cond != nullptr))
    throw InputError(where + "key", key ? study_string(*key, where + "key") : "(missing)",
                     key ? "an axis has either a key with values or [[axis.condition]] tables, not both"
                         : "an axis needs a key with values, or [[axis.condition]] tables");
  if (key) {
    axis.key = std::string(Scenario::override_key(study_string(*key, where + "key")));
    return parse_key_axis(t, where, std::move(axis));
  }
  for (const char* k2 : {"values", "labels", "numeric", "paper"})
    if (t.get(k2)) throw InputError(where + k2, toml_node_text(*t.get(k2)), "only a key axis has this (conditions have their own)");
  std::size_t c = 0;
  for (const auto& e : study_array(*cond, where + "condition"))
    axis.values.push_back(parse_condition(e, where + "condition[" + std::to_string(++c) + "]."));
  return axis;
}

}  // namespace detail

namespace detail {
/// The cohesive condition "as LIGGGHTS takes it": Hertz sJKR (k = 0.28 J/m^3) + vdW, Hooke sJKR.
inline StudyValue liggghts_reading() {
  return {"cohesion", {"model.cohesion=sjkr+vdw"}, {{"model=hooke", {"model.cohesion=sjkr"}}}, {}, NAN, "cohesion"};
}
/// The cohesive condition "surface-energy reading": Hertz + full JKR with gamma = 0.28 J/m^2.
inline StudyValue surface_energy_reading() {
  return {"jkr", {"model.cohesion=jkr", "material.surface_energy=0.28"}, {}, {"model=hooke"}, NAN, "cohesion"};
}
}  // namespace detail

inline void Study::set_cohesion_reading(std::string_view reading) {
  StudyAxis* axis = nullptr;
  for (auto& a : axes) axis = a.name == "cohesion" && a.key.empty() ? &a : axis;
  if (!axis) throw InputError("--reading", std::string(reading), "the study has no cohesion axis of named conditions");
  std::vector<StudyValue> cohesive;
  if (reading == "liggghts" || reading == "both") cohesive.push_back(detail::liggghts_reading());
  if (reading == "surface-energy" || reading == "both") cohesive.push_back(detail::surface_energy_reading());
  if (cohesive.empty())
    throw InputError("--reading", std::string(reading), "must be liggghts, surface-energy or both");
  std::vector<StudyValue> kept;
  for (auto& v : axis->values)
    if (v.paper != "cohesion") kept.push_back(v);
  cohesive.insert(cohesive.end(), kept.begin(), kept.end());
  axis->values = std::move(cohesive);
  if (reading != "liggghts") name += reading == "both" ? "-both-readings" : "-surface-energy";
}

inline Study Study::paper_grid() {
  Study s;
  s.name = "paper";
  s.base = "paper";
  StudyAxis radius{"radius", "particles.mean_radius", "um", {}};
  for (int r : {75, 85, 100, 110, 120}) {
    const std::string label = std::to_string(r);
    radius.values.push_back({label, {"particles.mean_radius=" + label + "e-6"}, {}, {}, double(r), label});
  }
  StudyAxis distribution{"distribution", "particles.distribution", "", {}};
  for (const char* d : {"monosized", "uniform", "gaussian"})
    distribution.values.push_back({d, {std::string("particles.distribution=") + d}, {}, {}, NAN, d});
  StudyAxis model{"model", "model.normal", "", {}};
  for (const char* m : {"hertz", "hooke"}) model.values.push_back({m, {std::string("model.normal=") + m}, {}, {}, NAN, m});
  StudyAxis cohesion{"cohesion", "", "", {}};
  cohesion.values.push_back(detail::liggghts_reading());
  cohesion.values.push_back({"none", {"model.cohesion=none"}, {}, {}, NAN, "none"});
  s.axes = {radius, distribution, model, cohesion};
  return s;
}

namespace detail {

/// Refuses a list of overrides that sets one key twice (the later would silently win).
inline void refuse_repeated_keys(const std::vector<std::string>& overrides, const std::string& where) {
  std::map<std::string_view, std::size_t> first;
  for (std::size_t k = 0; k < overrides.size(); ++k)
    if (const auto [it, fresh] = first.emplace(Scenario::override_key(overrides[k]), k); !fresh)
      throw InputError(where, overrides[k],
                       "sets " + std::string(it->first) + " a second time (entry " + std::to_string(it->second + 1) +
                           " is " + overrides[it->second] + "): give each key once");
}

}  // namespace detail

inline Study Study::parse_toml(std::string_view text, std::string_view source, const std::filesystem::path& dir) {
  const toml::table table = detail::parse_toml_table(text, source);
  detail::study_known_keys(table, "", {"name", "base", "set", "replicates", "physics_note", "axis"});
  Study s;
  s.axes.clear();
  if (const toml::node* n = table.get("name")) s.name = detail::study_string(*n, "name");
  if (const toml::node* n = table.get("base")) {
    s.base = detail::study_string(*n, "base");
    // Made absolute: the study folder's study.toml (to_toml) is read again from other folders
    // (--merge of shards, a rerun from another working directory) and must name the same file.
    if (s.base_is_file() && std::filesystem::path(s.base).is_relative())
      s.base = std::filesystem::absolute(dir / s.base).lexically_normal().string();
  }
  // The study's own `set` may name a key again: its overrides apply in order, and --quick,
  // --reduced, --set and --allow-large-dt append theirs to it (the study.toml a study writes holds
  // them all). An axis value's lists have no such order of authority: a repeat there is refused.
  if (const toml::node* n = table.get("set")) s.set = detail::study_strings(*n, "set");
  if (const toml::node* n = table.get("replicates")) {
    if (!n->is_integer() || *n->value_exact<std::int64_t>() < 1)
      throw InputError("replicates", detail::toml_node_text(*n), "must be an integer >= 1");
    s.replicates = static_cast<std::uint64_t>(*n->value_exact<std::int64_t>());
  }
  if (const toml::node* n = table.get("physics_note")) s.physics_note = detail::study_string(*n, "physics_note");
  const toml::node* axes = table.get("axis");
  if (!axes) throw InputError("axis", "(missing)", "a study needs at least one [[axis]]");
  std::size_t k = 0;
  for (const auto& a : detail::study_array(*axes, "axis")) s.axes.push_back(detail::parse_axis(a, k++));
  return s;
}

inline Study Study::parse_toml_file(const std::filesystem::path& path) {
  std::ifstream in = io::open_input_file("study", path, "study file", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_toml(text.str(), path.string(), path.parent_path());
}

inline std::string Study::to_toml() const {
  using detail::toml_string;
  std::ostringstream os;
  os << "# dempack study: a grid of packing scenarios (dempack study --help)\n";
  os << "name = " << toml_string(name) << "\n";
  os << "base = " << toml_string(base) << "\n";
  os << "set = " << detail::toml_string_array(set) << "\n";
  os << "replicates = " << replicates << "\n";
  os << "physics_note = " << toml_string(physics_note) << "\n";
  for (const auto& a : axes) {
    os << "\n[[axis]]\nname = " << toml_string(a.name) << "\n";
    if (!a.unit.empty()) os << "unit = " << toml_string(a.unit) << "\n";
    if (!a.key.empty()) {
      std::vector<std::string> labels, paper, values;
      std::string numeric;
      bool has_numeric = false;
      for (const auto& v : a.values) {
        labels.push_back(v.label);
        paper.push_back(v.paper);
        values.push_back(detail::toml_override_value(v.set.front().substr(a.key.size() + 1)));
        has_numeric = has_numeric || !std::isnan(v.numeric);
        numeric.append(numeric.empty() ? "" : ", ").append(std::isnan(v.numeric) ? "nan" : detail::toml_double(v.numeric));
      }
      os << "key = " << toml_string(a.key) << "\n";
      os << "values = [";
      for (std::size_t k = 0; k < values.size(); ++k) os << (k ? ", " : "") << values[k];
      os << "]\nlabels = " << detail::toml_string_array(labels) << "\n";
      if (has_numeric) os << "numeric = [" << numeric << "]\n";
      os << "paper = " << detail::toml_string_array(paper) << "\n";
      continue;
    }
    for (const auto& v : a.values) {
      os << "[[axis.condition]]\nlabel = " << toml_string(v.label) << "\nset = " << detail::toml_string_array(v.set) << "\n";
      if (!v.when.empty()) {
        os << "when = {";
        for (std::size_t k = 0; k < v.when.size(); ++k)
          os << (k ? ", " : " ") << toml_string(v.when[k].first) << " = " << detail::toml_string_array(v.when[k].second);
        os << " }\n";
      }
      if (!v.skip.empty()) os << "skip = " << detail::toml_string_array(v.skip) << "\n";
      if (!std::isnan(v.numeric)) os << "numeric = " << detail::toml_double(v.numeric) << "\n";
      os << "paper = " << toml_string(v.paper) << "\n";
    }
  }
  return os.str();
}

inline Scenario Study::base_scenario() const {
  Scenario s;
  if (base == "paper") s = Scenario::paper();
  else if (base == "default") s = Scenario::reduced_default();
  else s = Scenario::parse_toml_file(base, Scenario::paper());
  for (const auto& o : set) {
    try {
      s.apply_override(o);
    } catch (const InputError& e) {
      // Named by the study's list, not by the command line's flag (whose entries the command
      // checks as it reads them).
      if (e.field() == "--set") throw InputError("set", o, e.why());
      throw e.within("set: ");
    }
  }
  return s;
}

namespace detail {

/// Overrides that shrink a scenario to `count` particles at the same bed depth and initial
/// porosity: the box side scales with sqrt(count / base count).
inline std::vector<std::string> study_shrink(const Scenario& base, std::uint64_t count) {
  const double scale = std::sqrt(static_cast<double>(count) / static_cast<double>(base.particles.count));
  return {"particles.count=" + std::to_string(count), "box.x=" + study_number_text(base.box.x * scale),
          "box.y=" + study_number_text(base.box.y * scale)};
}

}  // namespace detail

inline void Study::make_quick() {
  const Scenario b = base_scenario();
  for (auto& o : detail::study_shrink(b, 200)) set.push_back(o);
  set.push_back("material.young_modulus=" + detail::study_number_text(b.material.young_modulus / 400));
  set.push_back("wall_material.young_modulus=" + detail::study_number_text(b.wall_material.young_modulus / 400));
  set.push_back("run.dt=2e-07");
  set.push_back("run.max_time=0.05");
  set.push_back("output.snapshot_every_steps=0");
  name += "-quick";
  physics_note = "not the paper's physics: 200 particles, Young's modulus / 400, dt 2e-7 s, cap 0.05 s";
}

inline void Study::make_reduced() {
  const Scenario b = base_scenario();
  for (auto& o : detail::study_shrink(b, 1000)) set.push_back(o);
  // The settled-bed rule of the default scenario (docs/STOPPING.md), the paper's cap.
  Scenario r = b;
  Scenario::apply_settled_rule(r);
  const auto& run = r.run;
  set.insert(set.end(), {"run.stop_kinetic_energy_ratio=" + detail::study_number_text(run.stop_kinetic_energy_ratio),
                         "run.stop_unbalanced_force=" + detail::study_number_text(run.stop_unbalanced_force),
                         "run.stop_check_every_steps=" + std::to_string(run.stop_check_every_steps),
                         "run.stop_consecutive_checks=" + std::to_string(run.stop_consecutive_checks),
                         "run.max_time=" + detail::study_number_text(run.max_time)});
  name += "-reduced";
}

inline std::string Study::folder_name(const std::vector<std::size_t>& value, std::uint64_t replicate) const {
  std::string f;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string& label = axes[a].values[value[a]].label;
    f.append(f.empty() ? "" : "_");
    // A label that starts with a digit says which axis it is ("radius75", not "75").
    if (!label.empty() && label.front() >= '0' && label.front() <= '9') f.append(axes[a].name);
    f.append(label);
  }
  return f + "_rep" + std::to_string(replicate);
}

namespace detail {

/// Why a study cannot take an override of `key`, or "" when it can: each run's name and folder
/// are the study's, and its thread count is the study's --threads (results do not depend on it).
inline std::string study_owned_key(std::string_view key) {
  if (key == "name" || key == "output.out_dir") return "is set by the study for each run (its folder under DIR/scenarios/)";
  if (key == "run.threads") return "is set by the study for each run (its --threads; results do not depend on it)";
  return "";
}

}  // namespace detail

inline void Study::refuse_double_writes(const std::vector<std::size_t>& value) const {
  // Per key, the axis value that sets it at this point (its `set`, or a `when` of it that holds
  // there: a value's `when` refines its own `set`).
  std::map<std::string_view, std::size_t> writer;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const StudyValue& v = axes[a].values[value[a]];
    std::set<std::string_view> keys;
    for (const std::string& o : v.set) keys.insert(Scenario::override_key(o));
    for (const auto& [cond, overrides] : v.when)
      if (when_holds(cond, value))
        for (const std::string& o : overrides) keys.insert(Scenario::override_key(o));
    for (const std::string_view key : keys)
      if (const auto [it, fresh] = writer.emplace(key, a); !fresh) {
        const auto named = [&](std::size_t b) { return axes[b].name + "=" + axes[b].values[value[b]].label; };
        throw InputError("axis " + axes[a].name, axes[a].values[value[a]].label,
                         "sets " + std::string(key) + ", which " + named(it->second) + " sets too, in run " +
                             folder_name(value, 1) + ": one of them would be silently undone; set each key in one axis");
      }
  }
}

inline void Study::validate_axes() const {
  if (!detail::study_name_ok(name, true)) throw InputError("name", name, "must be non-empty and use only A-Z a-z 0-9 . _ -");
  if (replicates < 1 || replicates > 1000) throw InputError("replicates", std::to_string(replicates), "must be in [1, 1000]");
  if (axes.empty()) throw InputError("axis", "(none)", "a study needs at least one axis");
  static const std::set<std::string> reserved = {"folder", "replicate", "seed", "quantity", "status", "kind"};
  std::set<std::string> names;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const StudyAxis& ax = axes[a];
    const std::string where = "axis[" + std::to_string(a + 1) + "]";
    if (!detail::study_name_ok(ax.name, false)) throw InputError(where + ".name", ax.name, "must use only A-Z a-z 0-9 _ -");
    if (reserved.count(ax.name)) throw InputError(where + ".name", ax.name, "is a reserved report column name");
    if (!names.insert(ax.name).second) throw InputError(where + ".name", ax.name, "names two axes");
    if (ax.values.empty()) throw InputError(where + ".values", "(none)", "an axis needs at least one value");
    std::set<std::string> labels;
    for (const auto& v : ax.values) {
      if (!detail::study_name_ok(v.label, true)) throw InputError(where + ".label", v.label, "must use only A-Z a-z 0-9 . _ -");
      if (!labels.insert(v.label).second) throw InputError(where + ".label", v.label, "names two values of the axis");
    }
  }
  const auto check_reference = [&](const std::string& cond, const std::string& where) {
    const auto eq = cond.find('=');
    if (eq == std::string::npos) throw InputError(where, cond, "must be \"axis=label\"");
    const StudyAxis* other = nullptr;
    for (const auto& o : axes) other = o.name == cond.substr(0, eq) ? &o : other;
    if (!other) throw InputError(where, cond, "names no axis of the study");
    if (!other->find(cond.substr(eq + 1))) throw InputError(where, cond, "names no value of axis " + other->name);
  };
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (const auto& v : axes[a].values) {
      const std::string where = "axis[" + std::to_string(a + 1) + "].condition " + v.label;
      for (const auto& [cond, overrides] : v.when) check_reference(cond, where + ".when");
      for (const auto& cond : v.skip) check_reference(cond, where + ".skip");
    }
  // Overrides the study would silently undo, and seeds that the replicates would repeat.
  const auto check_overrides = [&](const std::vector<std::string>& overrides, const std::string& where) {
    for (const std::string& o : overrides) {
      const std::string_view key = Scenario::override_key(o);
      if (const std::string why = detail::study_owned_key(key); !why.empty()) throw InputError(where, o, why);
      if (key == "particles.seed" && replicates > 1)
        throw InputError(where, o,
                         "the replicates set particles.seed themselves (seed, seed + 1, ...): seeds set here as well "
                         "would repeat runs; set the first seed in `set`, or use replicates = 1");
    }
  };
  for (const std::string& o : set)
    if (const std::string why = detail::study_owned_key(Scenario::override_key(o)); !why.empty())
      throw InputError("set", o, why);
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (const auto& v : axes[a].values) {
      const std::string where = "axis[" + std::to_string(a + 1) + "]" +
                                (axes[a].key.empty() ? ".condition " + v.label + ".set" : ".key " + axes[a].key);
      check_overrides(v.set, where);
      detail::refuse_repeated_keys(v.set, where);
      for (const auto& [cond, overrides] : v.when) {
        check_overrides(overrides, where);
        detail::refuse_repeated_keys(overrides, where + ".when." + cond);
      }
    }
}

inline bool Study::when_holds(std::string_view condition, const std::vector<std::size_t>& value) const {
  const auto eq = condition.find('=');
  for (std::size_t b = 0; b < axes.size(); ++b)
    if (axes[b].name == condition.substr(0, eq)) return axes[b].values[value[b]].label == condition.substr(eq + 1);
  return false;
}

inline std::string Study::axis_setting(std::string_view key, const std::vector<std::size_t>& value) const {
  const auto writes = [&](const std::vector<std::string>& overrides) {
    for (const std::string& o : overrides)
      if (Scenario::override_key(o) == key) return true;
    return false;
  };
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const StudyValue& v = axes[a].values[value[a]];
    bool any = writes(v.set);
    for (const auto& [cond, overrides] : v.when) any = any || (when_holds(cond, value) && writes(overrides));
    if (any) return axes[a].name + "=" + v.label;
  }
  return "";
}

inline bool Study::skipped(const std::vector<std::size_t>& value) const {
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (const auto& cond : axes[a].values[value[a]].skip) {
      const auto eq = cond.find('=');
      for (std::size_t b = 0; b < axes.size(); ++b)
        if (axes[b].name == cond.substr(0, eq) && axes[b].values[value[b]].label == cond.substr(eq + 1)) return true;
    }
  return false;
}

inline std::vector<StudyRun> Study::runs() const {
  validate_axes();
  const Scenario base_s = base_scenario();
  std::vector<StudyRun> out;
  std::vector<std::size_t> idx(axes.size(), 0);
  while (true) {
    for (std::uint64_t rep = 1; rep <= (skipped(idx) ? 0 : replicates); ++rep) {
      StudyRun r;
      r.index = out.size();
      r.value = idx;
      r.replicate = rep;
      r.folder = folder_name(idx, rep);
      r.scenario = base_s;
      if (rep == 1) refuse_double_writes(idx);
      try {
        for (std::size_t a = 0; a < axes.size(); ++a)
          for (const auto& o : axes[a].values[idx[a]].set) r.scenario.apply_override(o);
        for (std::size_t a = 0; a < axes.size(); ++a)
          for (const auto& [cond, overrides] : axes[a].values[idx[a]].when)
            if (when_holds(cond, idx))
              for (const auto& o : overrides) r.scenario.apply_override(o);
        r.scenario.particles.seed += rep - 1;
        r.scenario.name = r.folder;
        r.scenario.output.out_dir.clear();
        r.scenario.validate();
      } catch (const InputError& e) {
        throw e.within("scenario " + r.folder + ": ");
      }
      out.push_back(std::move(r));
    }
    std::size_t a = axes.size();
    while (a > 0 && ++idx[a - 1] == axes[a - 1].values.size()) idx[--a] = 0;
    if (a == 0) break;
  }
  // Labels may hold '_', the folder names' separator: two grid points could share one folder.
  std::map<std::string_view, std::size_t> seen;
  for (const StudyRun& r : out)
    if (const auto [it, fresh] = seen.emplace(r.folder, r.index); !fresh)
      throw InputError("axis labels", r.folder,
                       "two runs of the grid would share this folder (runs " + std::to_string(it->second + 1) +
                           " and " + std::to_string(r.index + 1) + "); rename a label so that the names differ");
  return out;
}

}  // namespace dempack
