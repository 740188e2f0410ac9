// `dempack bench --tile NX NY`, run as a program from the build tree: the dense bed repeated side
// by side is the same bed per particle (depth, listed pairs and contacts per sphere), at NX NY
// times the size, and bad tilings are refused before any work.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>
#include <fstream>
#include <vector>

#include <dempack/core/json.hpp>

#include "support/run_dempack.hpp"

namespace {

dempack::json::Value bench(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"--steps", "20", "--threads", "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = dempack::test::run_dempack("bench", args);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  return dempack::json::parse(r.out);
}

double number(const dempack::json::Value& v, std::initializer_list<std::string_view> path) {
  const auto* x = v.find_path(path);
  REQUIRE(x != nullptr);
  return x->number();
}

}  // namespace

TEST_CASE("bench --tile: the dense bed repeated 2 x 3 times has its contacts per sphere") {
  const auto one = bench({});
  const auto same = bench({"--tile", "1", "1"});
  const auto six = bench({"--tile", "2", "3"});
  // --tile 1 1 is the bed itself, bit for bit.
  CHECK(same.find("state_checksum")->string() == one.find("state_checksum")->string());
  const double n = number(one, {"particles"});
  CHECK(number(six, {"particles"}) == 6 * n);
  // Inside, the copies are the bed; only the seams differ: spheres near them see a few more
  // listed neighbours, and the spheres that touched a seam's walls lose those contacts (two such
  // spheres rarely face each other closely enough to touch instead).
  const double listed = number(one, {"listed_pairs_per_particle"});
  const double pairs = number(one, {"contacts", "pairs_per_particle"});
  CHECK(number(six, {"listed_pairs_per_particle"}) / listed >= 1.0);
  CHECK(number(six, {"listed_pairs_per_particle"}) / listed < 1.03);
  CHECK(number(six, {"contacts", "pairs_per_particle"}) / pairs >= 1.0);
  CHECK(number(six, {"contacts", "pairs_per_particle"}) / pairs < 1.02);
  // Of the copies' 24 side walls, 10 remain: the wall contacts of the 14 inner ones are gone.
  const double walls = number(one, {"contacts", "walls"});
  CHECK(number(six, {"contacts", "walls"}) < 6 * walls - 0.2 * walls);
  CHECK(number(six, {"contacts", "walls"}) > 6 * walls - 1.0 * walls);
  // A seam joins two wall overlaps: no overlap much beyond the bed's own.
  CHECK(number(six, {"max_overlap_ratio"}) < 2.5 * number(one, {"max_overlap_ratio"}));
  CHECK(number(six, {"peak_rss_bytes"}) > number(one, {"peak_rss_bytes"}));
  const auto* tile = six.find("tile");
  REQUIRE(tile != nullptr);
  REQUIRE(tile->is_array());
  REQUIRE(tile->array().size() == 2);
  CHECK(tile->array()[0].number() == 2);
  CHECK(tile->array()[1].number() == 3);
}

TEST_CASE("bench --tile refuses a count that is not a whole number in [1, 1000], naming it") {
  for (const auto& [nx, ny, field] : std::vector<std::array<std::string, 3>>{
           {"0", "2", "--tile NX"}, {"2", "1.5", "--tile NY"}, {"2", "1001", "--tile NY"}, {"-3", "1", "--tile NX"}}) {
    CAPTURE(nx);
    CAPTURE(ny);
    const auto r = dempack::test::run_dempack("bench", {"--steps", "1", "--tile", nx, ny});
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(field) != std::string::npos);
  }
  const auto r = dempack::test::run_dempack("bench", {"--make-dense-bed", "x.txt", "--tile", "2", "2"});
  CHECK(r.status == 2);
  CHECK(r.err.find("--tile") != std::string::npos);
}

TEST_CASE("bench refuses a bed no run should start from, and a dt above the stable limit, naming them") {
  // Two spheres overlapping by half a radius; one sphere wider than its box; one half in a wall; a dt of 1e-3 s.
  std::ofstream("overlapping_bed.txt") << "box 0 0.004 0 0.004 0 0.004\n0.001 0.001 0.001 0.0001\n0.00115 0.001 0.001 0.0001\n";
  std::ofstream("wide_bed.txt") << "box 0 0.0001 0 0.004 0 0.004\n0.00005 0.002 0.002 0.0001\n";
  std::ofstream("wall_bed.txt") << "box 0 0.004 0 0.004 0 0.004\n0.00005 0.002 0.002 0.0001\n";   // half in the x = 0 wall
  std::ofstream("fine_bed.txt") << "box 0 0.004 0 0.004 0 0.004\n0.001 0.001 0.001 0.0001\n0.0013 0.001 0.001 0.0001\n";
  const struct {
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {{"--state", "overlapping_bed.txt"}, "overlap by 0.5 of the smaller radius"},
      {{"--state", "wide_bed.txt"}, "wider than the box"},
      {{"--state", "wall_bed.txt"}, "overlaps the lower x wall by 0.5 of its radius"},
      {{"--state", "fine_bed.txt", "--dt", "1e-3"}, "--dt = 1e-3"},
      {{"--state", "fine_bed.txt", "--seed", "7"}, "--seed = 7: only used with --state dilute"},
      {{"--state", "fine_bed.txt", "--set", "model.vdw_cutoff_factor=-5"}, "model.vdw_cutoff_factor = -5"},
      {{"--state", "fine_bed.txt", "--cohesion", "jkr", "--set", "model.keep_history_until_rebuild=true"},
       "model.keep_history_until_rebuild = true"},
      {{"--state", "fine_bed.txt", "--dump", "no_such_folder/d.txt"}, "--dump = no_such_folder/d.txt: cannot be written"},

  };
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--steps", "1", "--threads", "1"});
    const auto r = dempack::test::run_dempack("bench", args);
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(c.expect) != std::string::npos);
  }
  // Output files that cannot be written are refused before the work (the settling takes minutes).
  for (const char* flag : {"--write-start", "--make-dense-bed"}) {
    const auto r = dempack::test::run_dempack("bench", {flag, "no_such_folder/bed.txt"});
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(std::string(flag) + " = no_such_folder/bed.txt: cannot be written") != std::string::npos);
  }
  const auto ok = dempack::test::run_dempack("bench", {"--state", "fine_bed.txt", "--steps", "1", "--threads", "1"});
  CHECK(ok.status == 0);
  const auto allowed = dempack::test::run_dempack(
      "bench", {"--state", "fine_bed.txt", "--dt", "1e-6", "--allow-large-dt", "--steps", "1", "--threads", "1"});
  CHECK(allowed.status == 0);
}
