// Atomic file replacement: the temporary's name, which `dempack pack --force` must recognise as
// its own leftover, and a write that replaces the old contents without leaving the temporary.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <unistd.h>

#include <dempack/io/atomic_file.hpp>

using namespace dempack::io;

TEST_CASE("atomic_target_name: name.tmp and name.PID.tmp name their target, other names none") {
  CHECK(atomic_target_name("summary.json.tmp") == "summary.json");
  CHECK(atomic_target_name("scenario.toml.12345.tmp") == "scenario.toml");
  CHECK(atomic_target_name("scenario.toml" + process_tmp_suffix()) == "scenario.toml");
  CHECK(atomic_target_name("run.v2.tmp") == "run.v2");   // a non-numeric part stays in the name
  CHECK(atomic_target_name("a..tmp") == "a.");           // an empty pid is no pid
  CHECK(atomic_target_name(".tmp").empty());
  CHECK(atomic_target_name("summary.json").empty());
  CHECK(atomic_target_name("notes.tmpl").empty());
  // ".<digits>.tmp", the digits this process's id.
  const std::string suffix = process_tmp_suffix();
  REQUIRE(suffix.size() > 5);
  CHECK(suffix.front() == '.');
  CHECK(suffix.compare(suffix.size() - 4, 4, ".tmp") == 0);
  const std::string digits = suffix.substr(1, suffix.size() - 5);
  CHECK(digits.find_first_not_of("0123456789") == std::string::npos);
  CHECK(std::stol(digits) == static_cast<long>(::getpid()));
}

TEST_CASE("write_file_atomically through a process's own temporary replaces the file and leaves none") {
  const std::filesystem::path dir = "atomic_file_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "study.toml";
  write_file_atomically(file, "old\n", "study", process_tmp_suffix());
  write_file_atomically(file, "new contents\n", "study", process_tmp_suffix());
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() == "new contents\n");
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 1);
  CHECK_THROWS_WITH_AS(write_file_atomically(dir / "no" / "such" / "folder", "x", "summary"),
                       doctest::Contains("cannot write summary"), std::runtime_error);
  // A rename that fails (the target is a non-empty folder) leaves no temporary behind.
  std::filesystem::create_directories(dir / "taken" / "inside");
  CHECK_THROWS_WITH_AS(write_file_atomically(dir / "taken", "x", "summary"), doctest::Contains("renaming summary"),
                       std::runtime_error);
  CHECK(!std::filesystem::exists(dir / "taken.tmp"));
  CHECK_THROWS_WITH_AS(write_file_atomically(dir / "no" / "such" / "folder", "x", "summary"),
                       doctest::Contains("No such file or directory"), std::runtime_error);
  // A full disk: the temporary is /dev/full, every write fails with ENOSPC, and the message says so.
  if (std::filesystem::exists("/dev/full")) {
    std::filesystem::create_symlink("/dev/full", dir / "full.bin.tmp");
    const std::string expected =
        "writing checkpoint " + (dir / "full.bin.tmp").string() + " failed: No space left on device";
    CHECK_THROWS_WITH_AS(write_file_atomically(dir / "full.bin", std::string(1 << 16, 'x'), "checkpoint"),
                         doctest::Contains(expected.c_str()), std::runtime_error);
    CHECK(!std::filesystem::exists(dir / "full.bin"));
  }
  std::filesystem::remove_all(dir);
}
