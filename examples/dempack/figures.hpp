#pragma once
// Figures beside the numbers: `dempack pack`, `analyze` and `study` end by running
// scripts/dempack_plot.py (copied next to the program at build time) on their output folder when
// Python's matplotlib is present, and otherwise say how to install it and run the script by hand.
// A figure that cannot be drawn never fails the run: the numbers are already on disk.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace dempack::cli {

/// The folder of the running program (/proc/self/exe), where the build puts dempack_plot.py.
inline std::filesystem::path program_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  return std::filesystem::path(std::string(buf, static_cast<std::size_t>(n))).parent_path();
}

inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The Python that has matplotlib: $DEMPACK_PYTHON, Debian's /usr/bin/python3 (where apt installs
/// python3-matplotlib, even when another python3 comes first on PATH), or python3; "" if none has.
inline std::string python_with_matplotlib() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("DEMPACK_PYTHON")) candidates.emplace_back(env);
  candidates.emplace_back("/usr/bin/python3");
  candidates.emplace_back("python3");
  for (const auto& py : candidates) {
    const std::string probe = quoted(py) + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return py;
  }
  return {};
}

/// The plotting script: $DEMPACK_PLOT_SCRIPT, else dempack_plot.py beside the program.
inline std::filesystem::path plot_script() {
  if (const char* env = std::getenv("DEMPACK_PLOT_SCRIPT")) return env;
  return program_dir() / "dempack_plot.py";
}

/// Runs `python3 dempack_plot.py <kind> <dir>` (kind: run | study); the script prints what it wrote.
/// Returns whether the figures were drawn.
inline bool make_figures(const std::string& kind, const std::filesystem::path& dir) {
  const std::filesystem::path script = plot_script();
  if (!std::filesystem::exists(script)) {
    std::cerr << "dempack: figures skipped: no " << script.string() << " (scripts/dempack_plot.py in the source tree)\n";
    return false;
  }
  const std::string python = python_with_matplotlib();
  if (python.empty()) {
    std::cerr << "dempack: figures skipped: Python's matplotlib is not installed (Debian: apt-get install "
                 "python3-matplotlib); then run: /usr/bin/python3 " << script.string() << " " << kind << " "
              << dir.string() << "\n";
    return false;
  }
  const std::string cmd = quoted(python) + " " + quoted(script.string()) + " " + kind + " " + quoted(dir.string()) + " 1>&2";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "dempack: warning: the figures of " << dir.string() << " could not be drawn; the numbers are written\n";
    return false;
  }
  return true;
}

/// Where numbers were written and the figures not drawn again, a figure left in dir/figures by an
/// earlier report shows older numbers than the tables beside it: say so, and how to redraw them.
/// Nothing is deleted (the figures may be all a user has of an earlier state).
inline void warn_if_figures_older(const std::string& kind, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::size_t figures = 0;
  for (const auto& e : fs::directory_iterator(dir / "figures", ec))
    figures += e.path().extension() == ".png" || e.path().extension() == ".svg";
  if (figures == 0) return;
  std::cerr << "dempack: warning: " << (dir / "figures").string() << "/ holds " << figures
            << " figure files drawn for an earlier report, not for these numbers; redraw them with: /usr/bin/python3 "
            << plot_script().string() << " " << kind << " " << dir.string() << "\n";
}

}  // namespace dempack::cli
