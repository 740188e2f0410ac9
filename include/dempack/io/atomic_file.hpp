#pragma once
// Replacing a file so that a reader (or a run killed meanwhile) sees the old contents or the new,
// never a part: the bytes go to "<path>.tmp", are flushed to disk, and the temporary is renamed
// over `path` (rename is atomic within a file system, POSIX), and the folder flushed after it.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace dempack::io {

/// The temporary's suffix for a file that several processes may write at once: ".<pid>.tmp".
inline std::string process_tmp_suffix() {
  // Appended, not "." + std::to_string(...): GCC 12 warns (-Wrestrict) on that form, falsely.
  std::string suffix(1, '.');
  suffix.append(std::to_string(::getpid())).append(".tmp");
  return suffix;
}

/// The file that a temporary named `name` replaces ("a.tmp" and "a.<pid>.tmp" give "a"), or ""
/// when `name` is not one: a kill between write and rename leaves it behind.
inline std::string atomic_target_name(std::string_view name) {
  constexpr std::string_view tmp = ".tmp";
  if (name.size() <= tmp.size() || !name.ends_with(tmp)) return "";
  std::string_view target = name.substr(0, name.size() - tmp.size());
  const auto dot = target.rfind('.');
  if (dot != std::string_view::npos && dot + 1 < target.size() &&
      target.find_first_not_of("0123456789", dot + 1) == std::string_view::npos)
    target = target.substr(0, dot);
  return std::string(target);
}

namespace detail {

/// Flushes the folder entry of `path` to disk: the rename is only durable (through a power loss,
/// not just a kill) once the folder is. Best effort: some file systems refuse to sync a folder,
/// and the file's own bytes are on disk already.
inline void sync_folder_of(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace detail

/// Writes the concatenation of `pieces` to `path` atomically, without joining them in memory (a
/// checkpoint's state is most of the process's memory). `what` names the file in errors
/// ("checkpoint", "summary"). `tmp_suffix` names the temporary: a file that two processes may
/// write at once (each the same bytes) needs one of its own per process (process_tmp_suffix()).
inline void write_file_atomically(const std::filesystem::path& path, std::initializer_list<std::string_view> pieces,
                                  std::string_view what, std::string_view tmp_suffix = ".tmp") {
  const std::filesystem::path tmp = path.string() + std::string(tmp_suffix);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + std::string(what) + " " + tmp.string() + ": " + std::strerror(errno));
  // The first failure's errno says why (ENOSPC, EDQUOT, EIO, EFBIG, ...).
  bool ok = true;
  int why = 0;
  const auto step = [&](bool done) {
    if (ok && !done) why = errno;
    ok = ok && done;
  };
  for (std::string_view p : pieces)
    if (ok) step(std::fwrite(p.data(), 1, p.size(), f) == p.size());
  if (ok) step(std::fflush(f) == 0);
  if (ok) step(::fsync(::fileno(f)) == 0);
  step(std::fclose(f) == 0);
  // A failed write leaves no temporary behind: on a full disk a partial checkpoint is most of it.
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error((ok ? "renaming " : "writing ") + std::string(what) + " " + tmp.string() + " failed: " +
                             (ok ? ec.message() : std::string(why != 0 ? std::strerror(why) : "an I/O error")));
  }
  detail::sync_folder_of(path);
}

/// Writes `bytes` to `path` atomically.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view bytes, std::string_view what,
                                  std::string_view tmp_suffix = ".tmp") {
  write_file_atomically(path, {bytes}, what, tmp_suffix);
}

}  // namespace dempack::io
