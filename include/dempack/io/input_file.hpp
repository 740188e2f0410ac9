#pragma once
// Opening a file the user named (a scenario, a study, a bed, a velocities file) as bad input when
// it cannot be read. A folder is refused by name: on Linux an ifstream opens a folder and reads it
// as an empty file, so that `dempack pack runs/default` would otherwise run the defaults.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include <dempack/core/error.hpp>

namespace dempack::io {

/// `path` opened for reading, or InputError(field, path, ...): "is a folder, not a KIND" or
/// "cannot open the KIND". `kind` names what was expected, e.g. "scenario file".
inline std::ifstream open_input_file(std::string_view field, const std::filesystem::path& path, std::string_view kind,
                                     std::ios::openmode mode = std::ios::in) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(field, path.string(), "is a folder, not a " + std::string(kind));
  std::ifstream in(path, mode);
  if (!in) throw InputError(field, path.string(), "cannot open the " + std::string(kind));
  return in;
}

}  // namespace dempack::io
