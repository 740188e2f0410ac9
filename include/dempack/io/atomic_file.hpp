#pragma once
// Replacing a file so that a reader (or a run killed meanwhile) sees the old contents or the new,
// never a part: the bytes go to "<path>.tmp", are flushed to disk, and the temporary is renamed
// over `path` (rename is atomic within a file system, POSIX).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include <unistd.h>

namespace dempack::io {

/// Writes `bytes` to `path` atomically. `what` names the file in errors ("checkpoint", "summary").
/// `tmp_suffix` names the temporary: a file that two processes may write at once (each the same
/// bytes) needs one of its own per process.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view bytes, std::string_view what,
                                  std::string_view tmp_suffix = ".tmp") {
  const std::filesystem::path tmp = path.string() + std::string(tmp_suffix);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + std::string(what) + " " + tmp.string());
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0 &&
                  ::fsync(::fileno(f)) == 0;
  std::fclose(f);
  if (!ok) throw std::runtime_error("writing " + std::string(what) + " " + tmp.string() + " failed (disk full?)");
  std::filesystem::rename(tmp, path);
}

}  // namespace dempack::io
