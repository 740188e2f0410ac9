// dempack: discrete-element packing of cohesive micro-sized spheres.
//   dempack collide  - one impact of two spheres or a sphere and a wall, as JSON
//   dempack pack     - the packing run of a scenario, to a settled bed with its analysis
//   dempack analyze  - analysis of any packing (dempack's, LIGGGHTS', a text file)
//   dempack bench    - times the solver on a dense or dilute bed
//   dempack study    - a grid of packing scenarios (the paper's 60) with its report
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <dempack/core/error.hpp>
#include <dempack/version.hpp>

#include "commands.hpp"
#include "folder_lock.hpp"
#include "stop_signals.hpp"

namespace {

void usage(std::ostream& os) {
  os << "usage: dempack <command> [flags]\n"
        "commands:\n"
        "  collide   impact of two spheres (or one on a wall); prints JSON\n"
        "  pack      packing run of a scenario (no arguments: the embedded default)\n"
        "  analyze   porosity, coordination, RDF and forces of a packing file\n"
        "  bench     times the solver on a dense or dilute bed; prints JSON\n"
        "  study     a grid of packing scenarios (default: the paper's 60) and its tables and figures\n"
        "  version   prints the version\n"
        "'dempack <command> --help' lists a command's flags.\n";
}

}  // namespace

int main(int argc, char** argv) {
  dempack::cli::ignore_broken_pipes();
  dempack::cli::unblock_stop_signals();
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (command == "collide") return dempack::cli::run_collide(args);
    if (command == "pack") return dempack::cli::run_pack(args);
    if (command == "analyze") return dempack::cli::run_analyze(args);
    if (command == "bench") return dempack::cli::run_bench(args);
    if (command == "study") return dempack::cli::run_study(args);
    if (command == "version" || command == "--version") {
      std::cout << dempack::version_string << "\nbuild: " << dempack::cli::build_id() << "\n";
      return 0;
    }
    if (command == "help" || command == "--help" || command == "-h") {
      usage(std::cout);
      return 0;
    }
    std::cerr << "dempack: unknown command '" << command << "'\n";
    usage(std::cerr);
    return 2;
  } catch (const dempack::cli::FolderInUse& e) {
    std::cerr << "dempack " << command << ": error: " << e.what() << "\n";
    return dempack::cli::folder_in_use_status;
  } catch (const dempack::InputError& e) {
    std::cerr << "dempack " << command << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dempack " << command << ": fatal: " << e.what() << "\n";
    return 1;
  }
}
