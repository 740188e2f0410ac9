#pragma once
// Reads a packing made by any code, as analysis::Packing.
//
// Text files, one sphere per line, whitespace (or comma) separated, SI units:
//     x y z r              id x y z r
//     x y z r fx fy fz     id x y z r fx fy fz      (fx fy fz: net contact force on it, N)
// The first data line fixes the layout. '#' starts a comment. The box (the container walls) is
// given by a line `box xlo xhi ylo yhi zlo zhi`, which may also be written as a comment
// `# box xlo xhi ylo yhi zlo zhi` so that other tools skip it, or by PackingReadOptions::box
// (which wins over the file).
//
// LIGGGHTS / LAMMPS `dump custom` files (recognised by a first line "ITEM: ..."): the ATOMS
// header names the columns; needed are id, x y z (or xu yu zu, or scaled xs ys zs) and radius
// (or diameter). With fx fy fz they are read as the per-particle force. In LIGGGHTS that force
// includes gravity (and every other fix), so PackingReadOptions::subtract_gravity removes m g
// (mass from a `mass` column, else from PackingReadOptions::density). The box is the dump's BOX
// BOUNDS unless PackingReadOptions::box is given: a LIGGGHTS domain is often larger than the wall
// planes, so pass the walls when they differ. A file with several snapshots gives the last one.
//
// Malformed input throws InputError naming the file and line: a short line, a token that is not
// a number, a radius that is not > 0, a centre outside the box, an unknown column layout, a
// duplicate id, a missing box.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <istream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/core/packing.hpp>
#include <dempack/core/vec3.hpp>
#include <dempack/walls/box.hpp>
#include <dempack/io/input_file.hpp>

namespace dempack::io {

struct PackingReadOptions {
  std::optional<Box> box;                  ///< the walls; overrides the file's box
  std::optional<Vec3> subtract_gravity;    ///< g (m/s^2): net contact force = file force - m g
  std::optional<double> density;           ///< kg/m^3, for m when the file has no mass column
};

struct PackingSource {
  analysis::Packing packing;
  std::string format;                  ///< "text" or "liggghts-dump"
  std::string box_source;              ///< "option", "file"
  std::optional<long long> timestep;   ///< dump: timestep of the snapshot read
  std::size_t snapshots = 0;           ///< dump: snapshots in the file (the last one is read)
  std::string force_source;            ///< where net contact forces came from ("" when none)
};

namespace detail {

inline std::vector<std::string> split_tokens(const std::string& line, bool commas) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    const bool sep = std::isspace(static_cast<unsigned char>(ch)) || (commas && ch == ',');
    if (sep) {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur.push_back(ch);
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

class LineReader {
 public:
  LineReader(std::istream& is, std::string name) : name_(std::move(name)) {
    std::string line;
    while (std::getline(is, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(std::move(line));
    }
  }
  std::size_t size() const noexcept { return lines_.size(); }
  const std::string& line(std::size_t k) const { return lines_[k]; }
  /// "FILE line N" (1-based), the field of every error about line k.
  std::string where(std::size_t k) const { return name_ + " line " + std::to_string(k + 1); }
  const std::string& name() const noexcept { return name_; }

  double number(std::size_t k, const std::string& token, const std::string& what) const {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError(where(k) + " " + what, token, "not a finite number");
    return v;
  }
  std::uint32_t id(std::size_t k, const std::string& token) const {
    char* end = nullptr;
    const long long v = std::strtoll(token.c_str(), &end, 10);
    if (token.empty() || *end != '\0' || v < 0 || v > 0xffffffffLL)
      throw InputError(where(k) + " id", token, "not an integer id in [0, 2^32)");
    return static_cast<std::uint32_t>(v);
  }

 private:
  std::string name_;
  std::vector<std::string> lines_;
};

/// What is read per sphere before the box is known, with its line for later errors.
struct RawSphere {
  std::optional<std::uint32_t> id;
  Vec3 x = Vec3::Zero();
  double r = 0;
  std::optional<Vec3> force;
  std::optional<double> mass;
  std::size_t line = 0;
};

inline Box box_from(const LineReader& in, std::size_t k, const std::vector<std::string>& t, std::size_t first) {
  if (t.size() != first + 6)
    throw InputError(in.where(k) + " box", in.line(k), "a box line needs 6 numbers: xlo xhi ylo yhi zlo zhi");
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = in.number(k, t[first + 2 * a], "box");
    b.hi[a] = in.number(k, t[first + 2 * a + 1], "box");
    if (!(b.hi[a] > b.lo[a]))
      throw InputError(in.where(k) + " box", in.line(k), std::string("box ") + "xyz"[a] + " extent must be > 0");
  }
  return b;
}

inline bool is_box_keyword(const std::vector<std::string>& t, std::size_t at) {
  if (t.size() <= at) return false;
  std::string w = t[at];
  if (!w.empty() && w.back() == ':') w.pop_back();
  std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return w == "box";
}

/// Validates the spheres against the box (naming lines) and builds the Packing.
inline analysis::Packing assemble(const LineReader& in, const std::vector<RawSphere>& raw, const Box& box,
                                  const PackingReadOptions& o, std::string& force_source) {
  if (raw.empty()) throw InputError(in.name(), "(no spheres)", "the file holds no sphere");
  analysis::Packing p;
  p.box = box;
  std::map<std::uint32_t, std::size_t> seen;
  const bool forces = raw.front().force.has_value();
  if (forces) p.net_contact_force.emplace();
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const RawSphere& s = raw[k];
    for (int a = 0; a < 3; ++a)
      if (s.x[a] < box.lo[a] || s.x[a] > box.hi[a])
        throw InputError(in.where(s.line) + " " + "xyz"[a], format_value(s.x[a]),
                         "centre outside the box [" + format_value(box.lo[a]) + ", " + format_value(box.hi[a]) + "]");
    const std::uint32_t id = s.id ? *s.id : static_cast<std::uint32_t>(k);
    if (const auto it = seen.find(id); it != seen.end())
      throw InputError(in.where(s.line) + " id", std::to_string(id),
                       "duplicate id (also on line " + std::to_string(it->second + 1) + ")");
    seen.emplace(id, s.line);
    p.add(s.x, s.r, id);
    if (forces) {
      Vec3 f = *s.force;
      if (o.subtract_gravity) {
        const double m = s.mass ? *s.mass : *o.density * (4.0 / 3.0) * pi * s.r * s.r * s.r;
        f -= m * *o.subtract_gravity;
      }
      p.net_contact_force->push_back(f);
    }
  }
  if (forces) force_source += o.subtract_gravity ? " minus m g" : "";
  return p;
}

/// Refuses a second box line (the last would silently win), naming both lines.
inline void refuse_second_box(const LineReader& in, std::size_t k, std::optional<std::size_t>& box_line) {
  if (box_line)
    throw InputError(in.where(k), in.line(k), "a second box line (the first is " + in.where(*box_line) + "): give one");
  box_line = k;
}

inline PackingSource read_text(const LineReader& in, const PackingReadOptions& o) {
  PackingSource out;
  out.format = "text";
  std::optional<Box> file_box;
  std::optional<std::size_t> box_line;   // the line that gave file_box
  std::size_t columns = 0;
  std::vector<RawSphere> raw;
  for (std::size_t k = 0; k < in.size(); ++k) {
    std::string text = in.line(k);
    const auto hash = text.find('#');
    if (hash != std::string::npos) {
      // A comment is free text unless it is exactly "box" and six numbers.
      const auto comment = split_tokens(text.substr(hash + 1), true);
      const auto numeric = [](const std::string& w) {
        char* end = nullptr;
        std::strtod(w.c_str(), &end);
        return !w.empty() && *end == '\0';
      };
      if (is_box_keyword(comment, 0) && comment.size() == 7 && std::all_of(comment.begin() + 1, comment.end(), numeric)) {
        refuse_second_box(in, k, box_line);
        file_box = box_from(in, k, comment, 1);
      }
      text.resize(hash);
    }
    const auto t = split_tokens(text, true);
    if (t.empty()) continue;
    if (is_box_keyword(t, 0)) {
      refuse_second_box(in, k, box_line);
      file_box = box_from(in, k, t, 1);
      continue;
    }
    if (columns == 0) {
      if (t.size() != 4 && t.size() != 5 && t.size() != 7 && t.size() != 8)
        throw InputError(in.where(k), std::to_string(t.size()) + " columns",
                         "unknown column layout; expected x y z r, id x y z r, or either followed by fx fy fz");
      columns = t.size();
    }
    if (t.size() != columns)
      throw InputError(in.where(k), std::to_string(t.size()) + " columns",
                       std::string(t.size() < columns ? "short line" : "long line") + ": expected " +
                           std::to_string(columns) + " columns like the first data line");
    RawSphere s;
    s.line = k;
    const bool has_id = columns == 5 || columns == 8;
    const std::size_t c0 = has_id ? 1 : 0;
    if (has_id) s.id = in.id(k, t[0]);
    for (int a = 0; a < 3; ++a) s.x[a] = in.number(k, t[c0 + static_cast<std::size_t>(a)], std::string(1, "xyz"[a]));
    s.r = in.number(k, t[c0 + 3], "radius");
    if (!(s.r > 0)) throw InputError(in.where(k) + " radius", t[c0 + 3], "must be > 0");
    if (columns >= 7) {
      Vec3 f;
      for (int a = 0; a < 3; ++a) f[a] = in.number(k, t[c0 + 4 + static_cast<std::size_t>(a)], "force");
      s.force = f;
    }
    raw.push_back(s);
  }
  if (o.box) {
    out.box_source = "option";
  } else if (file_box) {
    out.box_source = "file";
  } else {
    throw InputError(in.name(), "(no box)", "no box: give one with --box or a line 'box xlo xhi ylo yhi zlo zhi'");
  }
  if (columns >= 7) out.force_source = "file columns fx fy fz";
  if (columns >= 7 && o.subtract_gravity && !o.density)
    throw InputError("density", "(missing)", "subtracting gravity from the file's forces needs the particle density");
  out.packing = assemble(in, raw, o.box ? *o.box : *file_box, o, out.force_source);
  return out;
}

inline PackingSource read_dump(const LineReader& in, const PackingReadOptions& o) {
  PackingSource out;
  out.format = "liggghts-dump";
  std::optional<Box> box;
  std::vector<RawSphere> raw;
  std::optional<std::size_t> atoms;
  bool has_forces = false, has_mass = false;
  std::size_t k = 0;
  const auto next_line = [&](const std::string& what) -> const std::string& {
    if (k + 1 >= in.size()) throw InputError(in.where(k), "(end of file)", "the file ends where " + what + " should be");
    return in.line(++k);
  };
  for (; k < in.size(); ++k) {
    const auto t = split_tokens(in.line(k), false);
    if (t.empty()) continue;
    if (t[0] != "ITEM:") throw InputError(in.where(k), in.line(k), "expected an 'ITEM:' line of a dump file");
    const std::string item = t.size() > 1 ? t[1] : "";
    if (item == "TIMESTEP") {
      const auto v = split_tokens(next_line("the timestep"), false);
      out.timestep = v.empty() ? 0LL : static_cast<long long>(in.number(k, v[0], "timestep"));
      ++out.snapshots;
      raw.clear();
    } else if (item == "NUMBER" && t.size() >= 4 && t[2] == "OF" && t[3] == "ATOMS") {
      const auto v = split_tokens(next_line("the number of atoms"), false);
      const double n = v.size() == 1 ? in.number(k, v[0], "number of atoms") : -1;
      if (!(n >= 0) || n != std::floor(n)) throw InputError(in.where(k), in.line(k), "not a number of atoms");
      // One line per atom: a count the rest of the file cannot hold is refused before it is used.
      if (n > static_cast<double>(in.size() - k - 1))
        throw InputError(in.where(k), v[0],
                         "more atoms than the file has lines left (" + std::to_string(in.size() - k - 1) + ")");
      atoms = static_cast<std::size_t>(n);
    } else if (item == "BOX" && t.size() >= 3 && t[2] == "BOUNDS") {
      if (t.size() > 3 && (t[3] == "xy" || t.size() > 6))
        throw InputError(in.where(k), in.line(k), "triclinic boxes are not supported");
      Box b;
      for (int a = 0; a < 3; ++a) {
        const auto v = split_tokens(next_line("the box bounds"), false);
        if (v.size() != 2) throw InputError(in.where(k), in.line(k), "a box bounds line needs 2 numbers: lo hi");
        b.lo[a] = in.number(k, v[0], "box");
        b.hi[a] = in.number(k, v[1], "box");
        if (!(b.hi[a] > b.lo[a])) throw InputError(in.where(k), in.line(k), "box extent must be > 0");
      }
      box = b;
    } else if (item == "ATOMS") {
      if (!atoms) throw InputError(in.where(k), in.line(k), "ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      if (!box && !o.box) throw InputError(in.where(k), in.line(k), "ITEM: ATOMS before ITEM: BOX BOUNDS");
      std::map<std::string, std::size_t> col;
      for (std::size_t c = 2; c < t.size(); ++c)
        if (!col.emplace(t[c], c - 2).second)
          throw InputError(in.where(k), t[c], "names a column twice: which one holds the values is not known");
      const auto find = [&](std::initializer_list<const char*> names) -> std::optional<std::size_t> {
        for (const char* n : names)
          if (const auto it = col.find(n); it != col.end()) return it->second;
        return std::nullopt;
      };
      const auto id_col = find({"id"});
      std::optional<std::size_t> pos[3] = {find({"x", "xu"}), find({"y", "yu"}), find({"z", "zu"})};
      const std::optional<std::size_t> scaled[3] = {find({"xs", "xsu"}), find({"ys", "ysu"}), find({"zs", "zsu"})};
      const auto r_col = find({"radius"});
      const auto d_col = find({"diameter"});
      const std::optional<std::size_t> f_col[3] = {find({"fx"}), find({"fy"}), find({"fz"})};
      const auto m_col = find({"mass"});
      for (int a = 0; a < 3; ++a)
        if (!pos[a] && !scaled[a])
          throw InputError(in.where(k), in.line(k), std::string("unknown column layout: no ") + "xyz"[a] + " column");
      if (!id_col) throw InputError(in.where(k), in.line(k), "unknown column layout: no id column");
      if (!r_col && !d_col) throw InputError(in.where(k), in.line(k), "unknown column layout: no radius column");
      has_forces = f_col[0] && f_col[1] && f_col[2];
      has_mass = m_col.has_value();
      const Box frame_box = box ? *box : *o.box;
      const std::size_t width = t.size() - 2;
      raw.clear();
      for (std::size_t n = 0; n < *atoms; ++n) {
        const auto v = split_tokens(next_line("atom " + std::to_string(n + 1) + " of " + std::to_string(*atoms)), false);
        if (!v.empty() && v[0] == "ITEM:")
          throw InputError(in.where(k), in.line(k),
                           "the ATOMS section ends after " + std::to_string(n) + " of the " + std::to_string(*atoms) +
                               " atoms that ITEM: NUMBER OF ATOMS declares");
        if (v.size() < width)
          throw InputError(in.where(k), std::to_string(v.size()) + " columns",
                           "short line: the ATOMS header names " + std::to_string(width) + " columns");
        if (v.size() > width)
          throw InputError(in.where(k), std::to_string(v.size()) + " columns",
                           "long line: the ATOMS header names " + std::to_string(width) + " columns");
        RawSphere s;
        s.line = k;
        s.id = in.id(k, v[*id_col]);
        for (int a = 0; a < 3; ++a) {
          if (pos[a]) {
            s.x[a] = in.number(k, v[*pos[a]], std::string(1, "xyz"[a]));
          } else {
            const double f = in.number(k, v[*scaled[a]], std::string(1, "xyz"[a]) + "s");
            s.x[a] = frame_box.lo[a] + f * (frame_box.hi[a] - frame_box.lo[a]);
          }
        }
        s.r = r_col ? in.number(k, v[*r_col], "radius") : 0.5 * in.number(k, v[*d_col], "diameter");
        if (!(s.r > 0)) throw InputError(in.where(k) + " radius", format_value(s.r), "must be > 0");
        if (has_forces) {
          Vec3 f;
          for (int a = 0; a < 3; ++a) f[a] = in.number(k, v[*f_col[a]], std::string("f") + "xyz"[a]);
          s.force = f;
        }
        if (has_mass) {
          s.mass = in.number(k, v[*m_col], "mass");
          if (!(*s.mass > 0)) throw InputError(in.where(k) + " mass", v[*m_col], "must be > 0");
        }
        raw.push_back(s);
      }
    } else {
      // Other items (user-defined) are skipped up to the next ITEM line.
      while (k + 1 < in.size() && in.line(k + 1).rfind("ITEM:", 0) != 0) ++k;
    }
  }
  if (raw.empty()) throw InputError(in.name(), "(no atoms)", "the dump holds no ITEM: ATOMS section with atoms");
  out.box_source = o.box ? "option" : "file";
  if (has_forces) out.force_source = "dump columns fx fy fz (LIGGGHTS: includes gravity and all fixes)";
  if (has_forces && o.subtract_gravity && !has_mass && !o.density)
    throw InputError("density", "(missing)", "subtracting gravity needs a mass column or the particle density");
  out.packing = assemble(in, raw, o.box ? *o.box : *box, o, out.force_source);
  return out;
}

}  // namespace detail

/// Reads a packing from `is`; `name` (the file name) goes into every error message.
inline PackingSource read_packing(std::istream& is, const std::string& name, const PackingReadOptions& o = {}) {
  if (o.box) o.box->validate();
  if (o.density) require(*o.density > 0 && std::isfinite(*o.density), "density", *o.density, "must be > 0");
  const detail::LineReader in(is, name);
  for (std::size_t k = 0; k < in.size(); ++k) {
    const auto t = detail::split_tokens(in.line(k), false);
    if (t.empty()) continue;
    return t[0] == "ITEM:" ? detail::read_dump(in, o) : detail::read_text(in, o);
  }
  throw InputError(name, "(empty)", "the file holds no sphere");
}

inline PackingSource read_packing_file(const std::filesystem::path& path, const PackingReadOptions& o = {}) {
  std::ifstream is = open_input_file("file", path, "packing file");
  return read_packing(is, path.string(), o);
}

}  // namespace dempack::io
