#pragma once
// One writer per run folder. `dempack pack` holds an exclusive lock on <folder>/.dempack.lock from
// before its first write until it exits, so that a second process started on the same folder (the
// same study started twice, a run left going by a study that was killed, a hand-made `--resume`)
// is refused instead of overwriting the first one's checkpoint and results. The lock is flock(2):
// the kernel releases it when the process ends, however it ends, so a killed run leaves no stale
// lock behind. The file holds the holder's pid, for the message. Where no lock can be had (a file
// system without flock, a read-only folder), the run goes on without one, with a warning.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <dempack/core/error.hpp>

namespace dempack::cli {

inline constexpr const char* folder_lock_file = ".dempack.lock";

/// The exit status of a `dempack pack` refused because another process runs in its folder
/// (EX_TEMPFAIL: try again once it has ended), so that a study tells it from a failed run.
inline constexpr int folder_in_use_status = 75;

/// A folder another process is running in: refused like bad input, with its own exit status.
class FolderInUse : public InputError {
 public:
  using InputError::InputError;
};

class FolderLock {
 public:
  /// Tries to take the lock of `dir` (which must exist). taken(): this object holds it until it
  /// is destroyed; held_elsewhere(): another process has it; neither: no lock can be had here,
  /// and unavailable() says why.
  static FolderLock try_take(const std::filesystem::path& dir) {
    const std::string file = (dir / folder_lock_file).string();
    int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    // flock needs no write access: a folder we may not write can still be locked through an
    // existing lock file.
    if (fd < 0 && (errno == EACCES || errno == EROFS || errno == EPERM)) fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return FolderLock(file + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK) return FolderLock(held_tag{});
      return FolderLock(file + ": the file system gives no lock (" + std::strerror(err) + ")");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    const bool noted = ::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
    (void)noted;   // the pid is only for messages: the lock holds either way
    return FolderLock(fd);
  }

  /// Whether another process holds the lock of `dir` now (false for a folder without a lock file,
  /// or where no lock can be had).
  static bool held_elsewhere(const std::filesystem::path& dir) {
    if (!std::filesystem::exists(dir / folder_lock_file)) return false;
    return try_take(dir).held_elsewhere();
  }

  /// The pid written by the holder ("" if unreadable): for messages only.
  static std::string holder(const std::filesystem::path& dir) {
    std::ifstream in(dir / folder_lock_file);
    std::string pid;
    in >> pid;
    return pid;
  }

  bool taken() const noexcept { return fd_ >= 0; }
  bool held_elsewhere() const noexcept { return held_; }
  const std::string& unavailable() const noexcept { return why_; }

  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_), held_(o.held_), why_(std::move(o.why_)) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);   // releases the lock; the file stays (removing it would race)
  }

 private:
  struct held_tag {};
  explicit FolderLock(int fd) : fd_(fd) {}
  explicit FolderLock(held_tag) : held_(true) {}
  explicit FolderLock(std::string why) : why_(std::move(why)) {}
  int fd_ = -1;
  bool held_ = false;
  std::string why_;
};

}  // namespace dempack::cli
