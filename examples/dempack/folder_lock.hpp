#pragma once
// One writer per run folder. `dempack pack` holds an exclusive lock on <folder>/.dempack.lock from
// before its first write until it exits, so that a second process started on the same folder (the
// same study started twice, a run left going by a study that was killed, a hand-made `--resume`)
// is refused instead of overwriting the first one's checkpoint and results. The lock is flock(2):
// the kernel releases it when the process ends, however it ends, so a killed run leaves no stale
// lock behind. The file holds the holder's pid, for the message.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

namespace dempack::cli {

inline constexpr const char* folder_lock_file = ".dempack.lock";

class FolderLock {
 public:
  /// The lock of `dir` (which must exist), or nothing when another process holds it.
  static std::optional<FolderLock> try_take(const std::filesystem::path& dir) {
    const std::string file = (dir / folder_lock_file).string();
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(file + ": cannot open the folder's lock file: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK) return std::nullopt;
      throw std::runtime_error(file + ": cannot lock: " + std::strerror(err));
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    const bool noted = ::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
    (void)noted;   // the pid is only for messages: the lock holds either way
    return FolderLock(fd);
  }

  /// Whether another process holds the lock of `dir` now (false for a folder without one).
  static bool held_elsewhere(const std::filesystem::path& dir) {
    if (!std::filesystem::exists(dir / folder_lock_file)) return false;
    return !try_take(dir).has_value();
  }

  /// The pid written by the holder ("" if unreadable): for messages only.
  static std::string holder(const std::filesystem::path& dir) {
    std::ifstream in(dir / folder_lock_file);
    std::string pid;
    in >> pid;
    return pid;
  }

  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);   // releases the lock; the file stays (removing it would race)
  }

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace dempack::cli
