// The checkpoint file, byte for byte as its header comment lays it out (io/checkpoint.hpp): what
// a resumed run reads must be what was written, and the checksum must cover everything after
// itself. The payload is written and read without copies, so its bytes are checked at the end of
// the file, after the fields.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <dempack/io/checkpoint.hpp>
#include <dempack/version.hpp>

using namespace dempack;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

template <class T>
void put(std::string& bytes, T v) {
  bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_string(std::string& bytes, const std::string& s) {
  put(bytes, static_cast<std::uint32_t>(s.size()));
  bytes += s;
}

/// The magic, then the file's FNV-1a of `rest`, then `rest`: a checkpoint of any layout, sealed.
std::string sealed(const std::string& rest) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : rest) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::string bytes = "DEMPACK-CKPT\n";
  put(bytes, h);
  return bytes + rest;
}

template <class T>
T at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

}  // namespace

TEST_CASE("a checkpoint file is magic, FNV-1a of the rest, the fields, then the payload, and reads back") {
  Checkpoint c;
  c.model_name = "hertz/history/none/cdt";
  c.scenario = "name = \"ckpt\"\n";
  c.step = 123456;
  c.lowest_mean_speed = 2.5e-7;
  c.wall_seconds = 42.25;
  c.equilibrium_streak = 2;
  c.builds = {"1234abc; GNU 12.2.0", "5678def (modified); GNU 12.2.0"};
  c.payload = std::string("state\0bytes", 11) + std::string(100000, 'x');
  const std::filesystem::path file = "checkpoint_layout.bin";
  write_checkpoint(file, c);
  const std::string bytes = slurp(file);
  REQUIRE(bytes.size() > 13 + 8);
  CHECK(bytes.compare(0, 13, "DEMPACK-CKPT\n") == 0);
  // FNV-1a's steps, 64 bit, computed here from their definition, from the file's starting value
  // (not the standard offset basis 14695981039346656037: checkpoint.hpp says why).
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 21; k < bytes.size(); ++k) {
    h ^= static_cast<unsigned char>(bytes[k]);
    h *= 1099511628211ull;
  }
  CHECK(at<std::uint64_t>(bytes, 13) == h);
  std::size_t o = 21;
  CHECK(at<std::uint32_t>(bytes, o) == checkpoint_format_version);
  o += 4;
  for (const std::string& s : {std::string(version_string), c.model_name, c.scenario}) {
    REQUIRE(at<std::uint32_t>(bytes, o) == s.size());
    CHECK(bytes.compare(o + 4, s.size(), s) == 0);
    o += 4 + s.size();
  }
  CHECK(at<std::uint64_t>(bytes, o) == c.step);
  CHECK(at<double>(bytes, o + 8) == c.lowest_mean_speed);
  CHECK(at<double>(bytes, o + 16) == c.wall_seconds);
  CHECK(at<std::uint64_t>(bytes, o + 24) == c.equilibrium_streak);
  o += 32;
  REQUIRE(at<std::uint32_t>(bytes, o) == c.builds.size());
  o += 4;
  for (const std::string& s : c.builds) {
    REQUIRE(at<std::uint32_t>(bytes, o) == s.size());
    CHECK(bytes.compare(o + 4, s.size(), s) == 0);
    o += 4 + s.size();
  }
  CHECK(at<std::uint64_t>(bytes, o) == c.payload.size());
  CHECK(bytes.size() == o + 8 + c.payload.size());
  CHECK(bytes.compare(o + 8, c.payload.size(), c.payload) == 0);

  const Checkpoint back = read_checkpoint(file, c.model_name);
  CHECK(back.dempack_version == version_string);
  CHECK(back.model_name == c.model_name);
  CHECK(back.scenario == c.scenario);
  CHECK(back.step == c.step);
  CHECK(back.lowest_mean_speed == c.lowest_mean_speed);
  CHECK(back.wall_seconds == c.wall_seconds);
  CHECK(back.equilibrium_streak == c.equilibrium_streak);
  CHECK(back.builds == c.builds);
  CHECK(back.payload == c.payload);
  CHECK(!std::filesystem::exists("checkpoint_layout.bin.tmp"));

  // One byte of the payload changed: the checksum no longer matches.
  std::string damaged = bytes;
  damaged[damaged.size() - 5] = 'y';
  std::ofstream(file, std::ios::binary) << damaged;
  CHECK_THROWS_WITH_AS(read_checkpoint(file), doctest::Contains("checksum mismatch"), CheckpointError);
  // Cut short inside the payload: refused by the checksum; and with a checksum made to match,
  // by the payload length, which then runs past the end.
  const std::string cut = bytes.substr(0, bytes.size() - 1);
  std::ofstream(file, std::ios::binary) << cut;
  CHECK_THROWS_WITH_AS(read_checkpoint(file), doctest::Contains("checksum mismatch"), CheckpointError);
  std::string resealed = cut;
  std::uint64_t h2 = 1469598103934665603ull;
  for (std::size_t k = 21; k < resealed.size(); ++k) {
    h2 ^= static_cast<unsigned char>(resealed[k]);
    h2 *= 1099511628211ull;
  }
  std::memcpy(resealed.data() + 13, &h2, sizeof h2);
  std::ofstream(file, std::ios::binary) << resealed;
  CHECK_THROWS_WITH_AS(read_checkpoint(file), doctest::Contains("truncated"), CheckpointError);
  std::filesystem::remove(file);
}

TEST_CASE("checkpoints of formats 1 and 2 (before the builds were recorded) still read, with no builds") {
  const std::string payload = "old state";
  // Their layouts by hand: the fields up to the equilibrium count (format 2; format 1 has none),
  // then the payload.
  const auto old_format = [&](std::uint32_t version, std::uint64_t streak) {
    std::string rest;
    put(rest, version);
    put_string(rest, version_string);
    put_string(rest, "hooke/history/sjkr/cdt");
    put_string(rest, "name = \"old\"\n");
    put(rest, std::uint64_t{4000});
    put(rest, 3.0e-6);
    put(rest, 17.5);
    if (version >= 2) put(rest, streak);
    put(rest, static_cast<std::uint64_t>(payload.size()));
    return rest + payload;
  };
  const std::filesystem::path file = "checkpoint_old_format.bin";
  for (const std::uint32_t version : {1u, 2u}) {
    CAPTURE(version);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << sealed(old_format(version, 2));
    const Checkpoint back = read_checkpoint(file, "hooke/history/sjkr/cdt");
    CHECK(back.scenario == "name = \"old\"\n");
    CHECK(back.step == 4000);
    CHECK(back.lowest_mean_speed == 3.0e-6);
    CHECK(back.wall_seconds == 17.5);
    CHECK(back.equilibrium_streak == (version >= 2 ? 2u : 0u));   // format 1: read as 0
    CHECK(back.builds.empty());
    CHECK(back.payload == payload);
  }

  // A format this dempack does not know yet is refused by name, not misread.
  std::string future = old_format(2, 0);
  const std::uint32_t v = checkpoint_format_version + 1;
  std::memcpy(future.data(), &v, sizeof v);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << sealed(future);
  const std::string refusal = "format version " + std::to_string(v);
  CHECK_THROWS_WITH_AS(read_checkpoint(file), doctest::Contains(refusal.c_str()), CheckpointError);
  std::filesystem::remove(file);
}
