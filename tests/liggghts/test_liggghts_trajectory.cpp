// Cross-validation against LIGGGHTS 3.8 (Debian's `liggghts`): 1000 steps of the four trajectory
// cases of bench/scripts/compare_liggghts.sh (294 spheres in a box of six walls, random velocities
// and spins; Hertz and Hooke, each with and without sJKR) must give the same positions as
// LIGGGHTS to 1e-9 R. Round-off alone stays below 1e-14 R at 1000 steps (docs/VALIDATION.md); a law difference
// (a wrong constant, sign or arm) moves the first colliding pairs by far more than 1e-9 R.
//
// Where liggghts is not installed the case prints DEMPACK_TEST_SKIPPED, which ctest reports as
// skipped (tests/CMakeLists.txt: SKIP_REGULAR_EXPRESSION), rather than passing silently.
#include <doctest/doctest.h>

#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "support/run_dempack.hpp"

namespace {

using dempack::test::read_text;
using dempack::test::shell_quote;

TEST_CASE("1000 steps of Hertz and Hooke, with and without sJKR, equal LIGGGHTS 3.8 to 1e-9 R") {
  if (std::system("command -v liggghts >/dev/null 2>&1") != 0) {
    std::cout << "DEMPACK_TEST_SKIPPED: liggghts is not installed (apt-get install -y liggghts); "
                 "the cross-validation against LIGGGHTS did not run\n";
    MESSAGE("DEMPACK_TEST_SKIPPED: liggghts is not installed");
    return;
  }
  std::string out = "liggghts_trajectory_";
  out.append(std::to_string(::getpid()));
  std::string cmd = shell_quote(std::string(DEMPACK_SOURCE_DIR).append("/bench/scripts/compare_liggghts.sh"));
  cmd.append(" --build ").append(shell_quote(std::string(DEMPACK_BIN_DIR).append("/..")));
  cmd.append(" --out ").append(shell_quote(out));
  cmd.append(" --steps 1000 --tolerance 1e-9 --no-packing > ").append(shell_quote(out + ".log")).append(" 2>&1");
  const int status = std::system(cmd.c_str());
  const std::string log = read_text(out + ".log");
  INFO(log);
  REQUIRE(status == 0);

  // The table itself: four cases, each row `| case | 1000 | dx/R | d omega | omega | rebuilds |`.
  std::istringstream table(read_text(out + "/trajectory.md"));
  std::string line;
  int rows = 0;
  while (std::getline(table, line)) {
    if (line.find("| 1000 |") == std::string::npos) continue;
    std::istringstream cells(line);
    std::string cell, fields[7];
    int k = 0;
    while (std::getline(cells, cell, '|') && k < 7) fields[k++] = cell;
    INFO(line);
    REQUIRE(k == 7);
    const double dx_over_r = std::stod(fields[3]), domega = std::stod(fields[4]), omega = std::stod(fields[5]);
    CHECK(dx_over_r < 1e-9);
    // Spins agree to the same relative level (omega ~ 1e3 rad/s here).
    CHECK(domega < 1e-9 * omega);
    ++rows;
  }
  CHECK(rows == 4);
}

}  // namespace
