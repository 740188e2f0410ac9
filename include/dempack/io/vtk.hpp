#pragma once
// ParaView output: one VTK XML PolyData file (.vtp) per snapshot, and a .pvd collection that lists
// the snapshots with their times (ParaView opens the .pvd as a time series).
//
// A .vtp holds the particle centres as points (each also a vertex cell, so that ParaView draws
// them without a filter) and the point arrays
//   id (UInt32), radius (m), velocity (m/s), angular_velocity (rad/s), net_contact_force (N),
//   coordination_number (Int32),
// in the particle system's array order (the `id` array names the particle). Floating-point
// arrays are Float64, so that values read back are the values written. Data are base64 "binary"
// by default (about 2.3 times smaller than ASCII), or ASCII with 17 significant digits.
//
// Every file is written to "<file>.tmp" and renamed, so a reader (or a run killed mid-write)
// never sees a half-written file; the .pvd is rewritten that way after each snapshot.
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/core/vec3.hpp>
#include <dempack/io/atomic_file.hpp>

namespace dempack {

/// A file that could not be written (disk full, no permission, missing folder).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class VtkEncoding { base64, ascii };

namespace detail {

/// Writes `content` to `path` atomically (io::write_file_atomically: flushed to disk, renamed, the
/// folder flushed), an OutputError on failure.
inline void vtk_write_atomically(const std::filesystem::path& path, std::string_view content) {
  try {
    io::write_file_atomically(path, content, "VTK file");
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
}

inline void vtk_base64(std::string& out, const unsigned char* data, std::size_t n) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::size_t k = 0;
  for (; k + 3 <= n; k += 3) {
    const std::uint32_t v = (std::uint32_t{data[k]} << 16) | (std::uint32_t{data[k + 1]} << 8) | data[k + 2];
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (n - k == 1) {
    const std::uint32_t v = std::uint32_t{data[k]} << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (n - k == 2) {
    const std::uint32_t v = (std::uint32_t{data[k]} << 16) | (std::uint32_t{data[k + 1]} << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
}

inline void vtk_ascii(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g ", v);
  out += buf;
}
inline void vtk_ascii(std::string& out, std::int64_t v) { out.append(std::to_string(v)).append(" "); }

/// One DataArray element. `values` are in memory (host) byte order, which byte_order declares.
/// Binary data: a UInt64 byte count, then the bytes, base64-encoded as one stream.
template <class T>
void vtk_data_array(std::string& out, std::string_view vtk_type, std::string_view name, int components,
                    const std::vector<T>& values, VtkEncoding enc) {
  out.append("        <DataArray type=\"").append(vtk_type).append("\" Name=\"").append(name).append("\"");
  if (components > 1) out.append(" NumberOfComponents=\"").append(std::to_string(components)).append("\"");
  out.append(enc == VtkEncoding::ascii ? " format=\"ascii\">\n" : " format=\"binary\">\n");
  if (enc == VtkEncoding::ascii) {
    out.append("          ");
    for (std::size_t k = 0; k < values.size(); ++k) {
      if constexpr (std::is_floating_point_v<T>) vtk_ascii(out, static_cast<double>(values[k]));
      else vtk_ascii(out, static_cast<std::int64_t>(values[k]));
      if ((k + 1) % 12 == 0 && k + 1 < values.size()) out.append("\n          ");
    }
  } else {
    const std::uint64_t bytes = values.size() * sizeof(T);
    std::vector<unsigned char> buf(sizeof bytes + bytes);
    std::memcpy(buf.data(), &bytes, sizeof bytes);
    if (bytes > 0) std::memcpy(buf.data() + sizeof bytes, values.data(), bytes);
    out.append("          ");
    vtk_base64(out, buf.data(), buf.size());
  }
  out.append("\n        </DataArray>\n");
}

inline std::vector<double> vtk_flatten(std::span<const Vec3> v) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const Vec3& x : v) {
    flat.push_back(x.x());
    flat.push_back(x.y());
    flat.push_back(x.z());
  }
  return flat;
}

inline std::string vtk_escape(std::string_view s) {
  std::string r;
  for (char c : s) {
    if (c == '&') r += "&amp;";
    else if (c == '"') r += "&quot;";
    else if (c == '<') r += "&lt;";
    else if (c == '>') r += "&gt;";
    else r += c;
  }
  return r;
}

}  // namespace detail

/// The text of a .vtp file for `p`; net_contact_force (N) and coordination_number are per particle,
/// in the same (array) order as `p`. Throws InputError when their lengths differ from p.size().
inline std::string vtp_text(const ParticleSystem& p, std::span<const Vec3> net_contact_force,
                            std::span<const std::int32_t> coordination_number, VtkEncoding enc = VtkEncoding::base64) {
  const std::size_t n = p.size();
  require(net_contact_force.size() == n, "net_contact_force size", static_cast<double>(net_contact_force.size()),
          "must equal the particle count " + std::to_string(n));
  require(coordination_number.size() == n, "coordination_number size",
          static_cast<double>(coordination_number.size()), "must equal the particle count " + std::to_string(n));
  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  std::string out;
  out.reserve(64 * n + 1024);
  out.append("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"")
      .append(order)
      .append("\" header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\"")
      .append(std::to_string(n))
      .append("\" NumberOfVerts=\"")
      .append(std::to_string(n))
      .append("\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n");
  out.append("      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
  detail::vtk_data_array(out, "UInt32", "id", 1, p.id, enc);
  detail::vtk_data_array(out, "Float64", "radius", 1, p.radius, enc);
  detail::vtk_data_array(out, "Float64", "velocity", 3, detail::vtk_flatten(p.velocity), enc);
  detail::vtk_data_array(out, "Float64", "angular_velocity", 3, detail::vtk_flatten(p.omega), enc);
  detail::vtk_data_array(out, "Float64", "net_contact_force", 3, detail::vtk_flatten(net_contact_force), enc);
  detail::vtk_data_array(out, "Int32", "coordination_number", 1,
                         std::vector<std::int32_t>(coordination_number.begin(), coordination_number.end()), enc);
  out.append("      </PointData>\n      <Points>\n");
  detail::vtk_data_array(out, "Float64", "Points", 3, detail::vtk_flatten(p.position), enc);
  out.append("      </Points>\n      <Verts>\n");
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t k = 0; k < n; ++k) {
    connectivity[k] = static_cast<std::int64_t>(k);
    offsets[k] = static_cast<std::int64_t>(k + 1);
  }
  detail::vtk_data_array(out, "Int64", "connectivity", 1, connectivity, enc);
  detail::vtk_data_array(out, "Int64", "offsets", 1, offsets, enc);
  out.append("      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
  return out;
}

/// Writes a .vtp file atomically (see vtp_text). Throws OutputError when it cannot.
inline void write_vtp(const std::filesystem::path& file, const ParticleSystem& p,
                      std::span<const Vec3> net_contact_force, std::span<const std::int32_t> coordination_number,
                      VtkEncoding enc = VtkEncoding::base64) {
  detail::vtk_write_atomically(file, vtp_text(p, net_contact_force, coordination_number, enc));
}

/// A ParaView .pvd time series: add() appends a snapshot and rewrites the whole file atomically.
/// File names are stored relative to the .pvd's folder, as ParaView resolves them.
class PvdCollection {
 public:
  struct Entry {
    double time = 0;       ///< simulated time, s
    std::string file;      ///< relative to the .pvd's folder
  };

  explicit PvdCollection(std::filesystem::path pvd_file) : path_(std::move(pvd_file)) {}

  /// Reads a .pvd this class wrote (to continue a resumed run). A missing file gives an empty
  /// collection; a file whose DataSet lines cannot be read throws OutputError.
  static PvdCollection load(const std::filesystem::path& pvd_file) {
    PvdCollection c(pvd_file);
    std::ifstream in(pvd_file);
    if (!in) return c;
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("<DataSet") == std::string::npos) continue;
      const std::string t = attribute(line, "timestep"), f = attribute(line, "file");
      char* end = nullptr;
      const double time = std::strtod(t.c_str(), &end);
      if (t.empty() || *end != '\0' || f.empty())
        throw OutputError("cannot read the DataSet line of " + pvd_file.string() + ": " + line);
      c.entries_.push_back({time, unescape(f)});
    }
    return c;
  }

  const std::filesystem::path& path() const noexcept { return path_; }
  const std::vector<Entry>& entries() const noexcept { return entries_; }

  /// Appends a snapshot (file relative to the .pvd's folder) and rewrites the .pvd. A snapshot
  /// written again (the same file: a run resumed after its final checkpoint redoes its last
  /// files) replaces its entry instead of listing it twice.
  void add(double time, const std::string& file) {
    std::erase_if(entries_, [&](const Entry& e) { return e.file == file; });
    entries_.push_back({time, file});
    write();
  }

  /// Forgets the snapshots later than `time` (a run resumed from an earlier checkpoint writes them
  /// again) and rewrites the .pvd.
  void drop_after(double time) {
    std::erase_if(entries_, [&](const Entry& e) { return e.time > time; });
    write();
  }

  std::string text() const {
    std::string out =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
    for (const Entry& e : entries_) {
      char t[32];
      std::snprintf(t, sizeof t, "%.17g", e.time);
      out.append("    <DataSet timestep=\"")
          .append(t)
          .append("\" group=\"\" part=\"0\" file=\"")
          .append(detail::vtk_escape(e.file))
          .append("\"/>\n");
    }
    out.append("  </Collection>\n</VTKFile>\n");
    return out;
  }

  void write() const { detail::vtk_write_atomically(path_, text()); }

 private:
  static std::string attribute(const std::string& line, const std::string& name) {
    const std::string key = " " + name + "=\"";
    const auto a = line.find(key);
    if (a == std::string::npos) return {};
    const auto b = line.find('"', a + key.size());
    if (b == std::string::npos) return {};
    return line.substr(a + key.size(), b - a - key.size());
  }
  static std::string unescape(std::string s) {
    const std::pair<std::string_view, char> map[] = {{"&quot;", '"'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}};
    for (const auto& [from, to] : map)
      for (auto k = s.find(from); k != std::string::npos; k = s.find(from, k + 1)) s.replace(k, from.size(), 1, to);
    return s;
  }

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace dempack
