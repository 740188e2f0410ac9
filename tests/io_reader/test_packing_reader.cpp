// Reading packings made by other codes: text files (x y z r / id x y z r, '#' comments, a box line)
// and LIGGGHTS dump custom files; malformed input names the file and the line.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include <dempack/io/packing_reader.hpp>

using namespace dempack;
using io::read_packing;

namespace {

io::PackingSource read(const std::string& text, const io::PackingReadOptions& o = {}) {
  std::istringstream is(text);
  return read_packing(is, "packing.txt", o);
}

/// The InputError's field ("packing.txt line N ...") for malformed text.
std::string error_field(const std::string& text, const io::PackingReadOptions& o = {}) {
  try {
    read(text, o);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

std::string error_message(const std::string& text, const io::PackingReadOptions& o = {}) {
  try {
    read(text, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* dump_header =
    "ITEM: TIMESTEP\n"
    "20000\n"
    "ITEM: NUMBER OF ATOMS\n"
    "3\n"
    "ITEM: BOX BOUNDS ff ff ff\n"
    "0 0.006\n"
    "0 0.006\n"
    "-0.001 0.01\n";

}  // namespace

TEST_CASE("reader: text x y z r with a box comment, blank lines and trailing comments") {
  const auto s = read(
      "# made by hand\n"
      "# box 0 1e-3 0 1e-3 0 2e-3\n"
      "\n"
      "1e-4 2e-4 3e-4 5e-5   # first\n"
      "5e-4,5e-4,5e-4,7.5e-5\n");
  CHECK(s.format == "text");
  CHECK(s.box_source == "file");
  REQUIRE(s.packing.size() == 2);
  CHECK(s.packing.box.hi.z() == doctest::Approx(2e-3));
  CHECK(s.packing.position[0].isApprox(Vec3(1e-4, 2e-4, 3e-4)));
  CHECK(s.packing.radius[1] == doctest::Approx(7.5e-5));
  CHECK(s.packing.id == std::vector<std::uint32_t>{0, 1});
  CHECK_FALSE(s.packing.net_contact_force.has_value());
}

TEST_CASE("reader: text id x y z r fx fy fz, a 'box' line, and --box overriding it") {
  const std::string text =
      "box -1 1 -1 1 0 4\n"
      "7 0 0 0.5 0.5 0 0 1e-7\n"
      "3 0 0 1.5 0.5 0 0 2e-7\n";
  const auto s = read(text);
  CHECK(s.packing.id == std::vector<std::uint32_t>{7, 3});
  REQUIRE(s.packing.net_contact_force.has_value());
  CHECK((*s.packing.net_contact_force)[1].z() == doctest::Approx(2e-7));
  CHECK(s.force_source == "file columns fx fy fz");
  io::PackingReadOptions o;
  o.box = Box{Vec3(-2, -2, 0), Vec3(2, 2, 2)};
  const auto t = read(text, o);
  CHECK(t.box_source == "option");
  CHECK(t.packing.box.hi.x() == doctest::Approx(2.0));
}

TEST_CASE("reader: a comment that merely starts with 'box' is free text") {
  const auto s = read("# box of six walls, 6 mm\nbox 0 1 0 1 0 1\n0.5 0.5 0.5 0.1\n");
  CHECK(s.packing.size() == 1);
}

TEST_CASE("reader: malformed text names the line") {
  const std::string box = "box 0 1 0 1 0 1\n";
  // Short line (the layout is fixed by the first data line).
  CHECK(error_field(box + "0.5 0.5 0.5 0.1\n0.2 0.2 0.1\n") == "packing.txt line 3");
  CHECK(error_message(box + "0.5 0.5 0.5 0.1\n0.2 0.2 0.1\n").find("short line") != std::string::npos);
  // Negative radius.
  CHECK(error_field(box + "0.5 0.5 0.5 0.1\n# c\n0.2 0.2 0.2 -0.1\n") == "packing.txt line 4 radius");
  // Centre outside the box.
  CHECK(error_field(box + "0.5 0.5 0.5 0.1\n0.2 1.5 0.2 0.1\n") == "packing.txt line 3 y");
  // Unknown column layout.
  CHECK(error_field(box + "0.5 0.5 0.5 0.1 1 2\n") == "packing.txt line 2");
  CHECK(error_message(box + "0.5 0.5 0.5\n").find("unknown column layout") != std::string::npos);
  // Not a number.
  CHECK(error_field(box + "0.5 0.5 zero 0.1\n") == "packing.txt line 2 z");
  // Duplicate id.
  CHECK(error_message(box + "1 0.5 0.5 0.5 0.1\n1 0.2 0.2 0.2 0.1\n").find("duplicate id (also on line 2)") !=
        std::string::npos);
  // No box at all.
  CHECK(error_message("0.5 0.5 0.5 0.1\n").find("no box") != std::string::npos);
  // A box line with a bad extent.
  CHECK(error_field("box 0 1 1 0 0 1\n0.5 0.5 0.5 0.1\n") == "packing.txt line 1 box");
}

TEST_CASE("reader: LIGGGHTS dump custom with radius and forces, gravity can be subtracted") {
  const std::string text = std::string(dump_header) +
                           "ITEM: ATOMS id type x y z vx vy vz fx fy fz radius mass\n"
                           "2 1 0.001 0.001 0.0001 0 0 0 0 0 3e-7 0.0001 2e-8\n"
                           "1 1 0.002 0.001 0.0001 0 0 0 0 0 1e-7 0.0001 2e-8\n"
                           "3 1 0.003 0.001 0.0003 0 0 0 1e-9 0 0 0.0001 2e-8\n";
  const auto s = read(text);
  CHECK(s.format == "liggghts-dump");
  CHECK(s.timestep == 20000);
  CHECK(s.snapshots == 1);
  CHECK(s.packing.box.lo.z() == doctest::Approx(-0.001));
  CHECK(s.packing.id == std::vector<std::uint32_t>{2, 1, 3});
  CHECK(s.packing.radius[2] == doctest::Approx(1e-4));
  REQUIRE(s.packing.net_contact_force.has_value());
  CHECK((*s.packing.net_contact_force)[0].z() == doctest::Approx(3e-7));
  io::PackingReadOptions o;
  o.subtract_gravity = Vec3(0, 0, -10);
  const auto g = read(text, o);
  // f - m g = 3e-7 - 2e-8 * (-10) = 5e-7.
  CHECK((*g.packing.net_contact_force)[0].z() == doctest::Approx(5e-7));
}

TEST_CASE("reader: dump with scaled coordinates and diameters, and the last snapshot is read") {
  const std::string frame1 = std::string(dump_header) +
                             "ITEM: ATOMS id xs ys zs diameter\n"
                             "1 0.5 0.5 0.5 1e-4\n2 0.25 0.5 0.5 1e-4\n3 0.75 0.5 0.5 1e-4\n";
  std::string frame2 = frame1;
  frame2.replace(frame2.find("20000"), 5, "30000");
  frame2.replace(frame2.find("1 0.5 0.5 0.5"), 13, "1 0.5 0.5 0.0");
  const auto s = read(frame1 + frame2);
  CHECK(s.snapshots == 2);
  CHECK(s.timestep == 30000);
  REQUIRE(s.packing.size() == 3);
  CHECK(s.packing.position[0].z() == doctest::Approx(-0.001));   // zs = 0 -> zlo
  CHECK(s.packing.position[1].x() == doctest::Approx(0.0015));
  CHECK(s.packing.radius[0] == doctest::Approx(5e-5));
}

TEST_CASE("reader: malformed dumps name the line") {
  // A short atom line: line 11 (header 8 lines, ATOMS line 9, atoms from line 10).
  const std::string short_line = std::string(dump_header) +
                                 "ITEM: ATOMS id x y z radius\n"
                                 "1 0.001 0.001 0.001 1e-4\n"
                                 "2 0.002 0.001 1e-4\n"
                                 "3 0.003 0.001 0.001 1e-4\n";
  CHECK(error_field(short_line) == "packing.txt line 11");
  // The file ends before all atoms are listed.
  const std::string truncated = std::string(dump_header) + "ITEM: ATOMS id x y z radius\n1 0.001 0.001 0.001 1e-4\n";
  CHECK(error_message(truncated).find("ends where atom 2 of 3") != std::string::npos);
  // No radius column.
  CHECK(error_message(std::string(dump_header) + "ITEM: ATOMS id x y z\n").find("no radius column") !=
        std::string::npos);
  // A particle outside the dump's box.
  const std::string outside = std::string(dump_header) +
                              "ITEM: ATOMS id x y z radius\n"
                              "1 0.001 0.001 0.001 1e-4\n"
                              "2 0.002 0.001 0.02 1e-4\n"
                              "3 0.003 0.001 0.001 1e-4\n";
  CHECK(error_field(outside) == "packing.txt line 11 z");
  // A negative radius.
  const std::string negative = std::string(dump_header) +
                               "ITEM: ATOMS id x y z radius\n"
                               "1 0.001 0.001 0.001 1e-4\n"
                               "2 0.002 0.001 0.001 1e-4\n"
                               "3 0.003 0.001 0.001 -1e-4\n";
  CHECK(error_field(negative) == "packing.txt line 12 radius");
  // A column named twice: which one holds the positions is not known.
  CHECK(error_message(std::string(dump_header) + "ITEM: ATOMS id x y z radius x\n") ==
        "packing.txt line 9 = x: names a column twice: which one holds the values is not known");
  // A count of atoms the file cannot hold (1e300 would overflow a count), refused on its line.
  const std::string huge = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1e300\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n";
  CHECK(error_message(huge) == "packing.txt line 4 = 1e300: more atoms than the file has lines left (4)");
  // Fewer atoms than declared, before the next snapshot: said so, not read as a short line.
  const std::string fewer = std::string(dump_header) +
                            "ITEM: ATOMS id x y z radius\n"
                            "1 0.001 0.001 0.001 1e-4\n"
                            "2 0.002 0.001 0.001 1e-4\n" +
                            dump_header;
  CHECK(error_message(fewer).find("the ATOMS section ends after 2 of the 3 atoms") != std::string::npos);
  // A mass that is not positive (it would turn gravity around when subtracted).
  for (const char* m : {"0", "-5"}) {
    const std::string massless = std::string(dump_header) +
                                 "ITEM: ATOMS id x y z radius mass\n"
                                 "1 0.001 0.001 0.001 1e-4 1e-9\n"
                                 "2 0.002 0.001 0.001 1e-4 " + m + "\n"
                                 "3 0.003 0.001 0.001 1e-4 1e-9\n";
    CHECK(error_field(massless) == "packing.txt line 11 mass");
  }
}

TEST_CASE("reader: a text file with two box lines is refused, naming both") {
  CHECK(error_message("box 0 1 0 1 0 1\nbox 0 2 0 2 0 2\n0.5 0.5 0.5 0.1\n") ==
        "packing.txt line 2 = box 0 2 0 2 0 2: a second box line (the first is packing.txt line 1): give one");
  CHECK(error_field("# box 0 1 0 1 0 1\n0.5 0.5 0.5 0.1\nbox 0 1 0 1 0 1\n") == "packing.txt line 3");
}
