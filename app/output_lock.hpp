#pragma once
/// The exclusive lock a run holds on its output (and on its frames directory)
/// for its whole life: taken before any stale file is removed, released after
/// the final rename, the sidecar and the summary. A second run on the same
/// output exits 7 at once, naming the holder.
///
/// Mechanism: flock(2) on a lock file beside the output (`OUT.h5.lock`, or
/// `DIR/.physim.lock` for a frames directory) holding "PID HOST". The kernel
/// drops an flock when the last descriptor of its open file goes, so a run
/// killed by SIGKILL leaves no lock behind (its file may stay; the next run
/// takes it over). The forked flush child (output/crash_safe_flush.hpp)
/// inherits the descriptor, so a lock outlives a killed run until its orphaned
/// flush has finished writing. The holder removes the lock file when it lets
/// go; a taker therefore checks, once locked, that the path still names the
/// file it locked, and starts again if not (otherwise two runs could each lock
/// a different file under one name).
///
/// Rejected alternatives: an O_EXCL lock file (a SIGKILL leaves it behind, and
/// whether its PID is alive says nothing on another host); fcntl locks (not
/// inherited by the flush child, dropped by any close of the file in the
/// process); flock on the `.partial` itself (it is replaced by a rename at
/// creation and at the end, so there would be nothing stable to lock).
/// flock works across NFSv4 clients on Linux (the kernel maps it to byte-range
/// locks); on file systems without locks the lock fails with the system's reason.
#include <string>

namespace physim::app {

/// `OUT.h5` -> `OUT.h5.lock`; `OUT.h5.partial` names the same lock.
std::string output_lock_path(const std::string& output_path);
/// The lock of a frames directory: `DIR/.physim.lock`.
std::string frames_lock_path(const std::string& frames_dir);

class OutputLock {
 public:
  enum class Outcome { kAcquired, kBusy, kError };

  OutputLock() = default;
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  /// Releases the lock (removes the lock file first).
  ~OutputLock();

  /// Tries to take the lock at `lock_path` without waiting. kAcquired: this
  /// object holds it. kBusy: another live process does, `message` names it
  /// ("PID 123 on host node7"). kError: `message` is the system's reason.
  /// `shared`: several shared holders may hold it together (the chunks of
  /// `physim render --range` into one directory), never beside an exclusive one.
  Outcome acquire(const std::string& lock_path, std::string& message, bool shared = false);
  bool held() const { return fd_ >= 0; }
  void release();

 private:
  int fd_ = -1;
  bool shared_ = false;
  std::string path_;
};

/// Whether a live process holds the lock at `lock_path`, without taking it in
/// a way a starting run could notice: true with `holder` set ("PID 123 on host
/// node7") when held; false when there is no lock file or nobody holds it.
bool lock_is_held(const std::string& lock_path, std::string& holder);

/// The status of the trajectory at `path` as it is now: `recorded` (its
/// /physim @status), except "dead" for a file that says "running" while no
/// process holds its lock (a run killed by SIGKILL, a crashed node). `holder`
/// names the live writer of a running file.
std::string live_status(const std::string& path, const std::string& recorded, std::string* holder = nullptr);

/// The message of exit 7: "'OUT.h5' is busy: PID 123 on host node7 is writing it (...)".
std::string busy_message(const std::string& what, const std::string& holder);

}  // namespace physim::app
