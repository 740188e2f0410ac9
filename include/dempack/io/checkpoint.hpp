#pragma once
// Checkpoint files: a versioned header, then the solver's binary state.
//
//   magic "DEMPACK-CKPT\n" (13 bytes) | u64 FNV-1a hash of everything after it (with another
//   starting value: detail::checkpoint_hash_basis) | u32 format version |
//   u32 length + dempack version string | u32 length + model name | u32 length + scenario (TOML text) |
//   u64 step | f64 lowest mean speed after the minimum time | f64 wall seconds so far |
//   (version 2:) u64 consecutive equilibrium checks passed |
//   (version 3:) u32 count + per build (u32 length + text) the programs that ran it |
//   u64 payload length | payload
//
// Version 1 and 2 files are still read: without the equilibrium count they read it as 0, without
// the builds as an empty list (the programs that wrote them are not known).
//
// Written to "<path>.tmp", flushed to disk and renamed, so a run killed while writing leaves the
// previous checkpoint intact. Reading refuses, with a message saying which, a file that is not a checkpoint, one of
// another format version or dempack version, one made with another contact model, and a truncated
// or damaged one.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <dempack/io/atomic_file.hpp>
#include <dempack/version.hpp>

namespace dempack {

/// A checkpoint that cannot be used (wrong file, version, model, or damaged).
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t checkpoint_format_version = 3;

struct Checkpoint {
  std::string dempack_version;
  std::string model_name;
  std::string scenario;        ///< the effective scenario, TOML
  std::uint64_t step = 0;
  double lowest_mean_speed = INFINITY;   ///< m/s, of the run so far (the stop rule's reach)
  double wall_seconds = 0;               ///< wall-clock time of the run so far, all sessions
  std::uint64_t equilibrium_streak = 0;  ///< consecutive equilibrium checks passed (stop rule state)
  /// The programs that ran the run so far, oldest first, each once per change (the caller's
  /// identification, e.g. commit and compiler): one build's resume is bitwise the uninterrupted
  /// run, another's only if it computes the same.
  std::vector<std::string> builds;
  std::string payload;                   ///< Simulation::write_state bytes
};

namespace detail {
inline constexpr char checkpoint_magic[] = "DEMPACK-CKPT\n";
inline constexpr std::size_t checkpoint_magic_size = sizeof(checkpoint_magic) - 1;

/// The hash's starting value. Not FNV-1a's offset basis 14695981039346656037 but that number with
/// its last digit lost, since the first checkpoint format: kept, as the standard one would make
/// every checkpoint written so far read as damaged. The checksum is as strong either way.
inline constexpr std::uint64_t checkpoint_hash_basis = 1469598103934665603ull;

/// FNV-1a's steps (64-bit prime) over `s`, continuing from `h` (the hash of what came before it).
inline std::uint64_t fnv1a(std::string_view s, std::uint64_t h = checkpoint_hash_basis) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

template <class T>
void put(std::ostream& os, T v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof v);
}
inline void put_string(std::ostream& os, const std::string& s) {
  put(os, static_cast<std::uint32_t>(s.size()));
  os.write(s.data(), static_cast<std::streamsize>(s.size()));
}

class Reader {
 public:
  Reader(const std::string& bytes, const std::filesystem::path& path) : b_(bytes), path_(path) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::copy_n(b_.data() + at_, sizeof(T), reinterpret_cast<char*>(&v));
    at_ += sizeof(T);
    return v;
  }
  std::string get_string(std::size_t n) {
    need(n);
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::string get_string() { return get_string(get<std::uint32_t>()); }
  /// Passes over the next `n` bytes; returns their offset.
  std::size_t skip(std::size_t n) {
    need(n);
    at_ += n;
    return at_ - n;
  }

 private:
  void need(std::size_t n) const {
    if (b_.size() - at_ < n)
      throw CheckpointError("checkpoint " + path_.string() + " is truncated (damaged): refusing to resume");
  }
  const std::string& b_;
  std::filesystem::path path_;
  std::size_t at_ = 0;
};
}  // namespace detail

/// Writes `c` to `path` atomically (temporary file flushed to disk, then rename). The payload is
/// hashed and written where it is, not copied: it is most of the run's memory.
inline void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  std::ostringstream fields;
  detail::put(fields, checkpoint_format_version);
  detail::put_string(fields, version_string);
  detail::put_string(fields, c.model_name);
  detail::put_string(fields, c.scenario);
  detail::put(fields, c.step);
  detail::put(fields, c.lowest_mean_speed);
  detail::put(fields, c.wall_seconds);
  detail::put(fields, c.equilibrium_streak);
  detail::put(fields, static_cast<std::uint32_t>(c.builds.size()));
  for (const std::string& b : c.builds) detail::put_string(fields, b);
  detail::put(fields, static_cast<std::uint64_t>(c.payload.size()));
  const std::string head = fields.str();
  std::ostringstream hash;
  detail::put(hash, detail::fnv1a(c.payload, detail::fnv1a(head)));
  const std::string hash_bytes = hash.str();
  io::write_file_atomically(path,
                            {std::string_view(detail::checkpoint_magic, detail::checkpoint_magic_size), hash_bytes,
                             head, c.payload},
                            "checkpoint");
}

/// Reads and verifies a checkpoint. `expected_model`, when not empty, must equal the file's model.
inline Checkpoint read_checkpoint(const std::filesystem::path& path, const std::string& expected_model = "") {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw CheckpointError("cannot open checkpoint " + path.string());
  // Read at once into a string of the file's size: grown as it is read, it would hold up to twice
  // the state.
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(path, ec);
  if (ec) throw CheckpointError("cannot read checkpoint " + path.string() + ": " + ec.message());
  std::string bytes(static_cast<std::size_t>(file_size), '\0');
  if (!is.read(bytes.data(), static_cast<std::streamsize>(bytes.size())) || is.peek() != std::ifstream::traits_type::eof())
    throw CheckpointError("cannot read checkpoint " + path.string() + " (changed while read?)");
  detail::Reader r(bytes, path);
  if (bytes.size() < detail::checkpoint_magic_size ||
      bytes.compare(0, detail::checkpoint_magic_size, detail::checkpoint_magic) != 0)
    throw CheckpointError(path.string() + " is not a dempack checkpoint (bad magic)");
  r.get_string(detail::checkpoint_magic_size);
  const auto hash = r.get<std::uint64_t>();
  if (detail::fnv1a(std::string_view(bytes).substr(detail::checkpoint_magic_size + sizeof hash)) != hash)
    throw CheckpointError("checkpoint " + path.string() + " is damaged or truncated (checksum mismatch): refusing to resume");
  const auto version = r.get<std::uint32_t>();
  if (version < 1 || version > checkpoint_format_version)
    throw CheckpointError("checkpoint " + path.string() + " has format version " + std::to_string(version) +
                          "; this dempack (" + version_string + ") reads versions 1 to " +
                          std::to_string(checkpoint_format_version));
  Checkpoint c;
  c.dempack_version = r.get_string();
  if (c.dempack_version != version_string)
    throw CheckpointError("checkpoint " + path.string() + " was written by dempack " + c.dempack_version +
                          ", this is " + version_string + ": a resumed run would not be bitwise identical");
  c.model_name = r.get_string();
  c.scenario = r.get_string();
  c.step = r.get<std::uint64_t>();
  c.lowest_mean_speed = r.get<double>();
  c.wall_seconds = r.get<double>();
  if (version >= 2) c.equilibrium_streak = r.get<std::uint64_t>();
  if (version >= 3) {
    const auto count = r.get<std::uint32_t>();
    for (std::uint32_t k = 0; k < count; ++k) c.builds.push_back(r.get_string());
  }
  const auto size = r.get<std::uint64_t>();
  if (!expected_model.empty() && c.model_name != expected_model)
    throw CheckpointError("checkpoint " + path.string() + " was written by contact model '" + c.model_name +
                          "', not '" + expected_model + "': refusing to resume");
  // The file's bytes become the payload, in place: no second copy of the state.
  const std::size_t at = r.skip(static_cast<std::size_t>(size));
  bytes.erase(0, at);
  bytes.resize(static_cast<std::size_t>(size));
  c.payload = std::move(bytes);
  return c;
}

}  // namespace dempack
