#pragma once
// The dempack subcommands. Each lives in its own source file and returns the process exit status.
#include <string>
#include <vector>

namespace dempack::cli {
int run_collide(const std::vector<std::string>& args);
int run_bench(const std::vector<std::string>& args);
int run_pack(const std::vector<std::string>& args);
int run_analyze(const std::vector<std::string>& args);
int run_study(const std::vector<std::string>& args);
/// The commit, compiler and flags this program was built from (generated: cmake/build_id.cmake).
const char* build_id();
}  // namespace dempack::cli
