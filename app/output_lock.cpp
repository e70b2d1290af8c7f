#include "output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <thread>

namespace physim::app {
namespace {

constexpr std::string_view kPartialSuffix = ".partial";

/// How long a taker retries a lock that is held before it reports "busy":
/// `physim info` probes a lock by holding it shared for microseconds, which
/// must not make a starting run fail. 50 ms is far above such a probe and
/// still "at once" for a job scheduler.
constexpr auto kBusyRetryFor = std::chrono::milliseconds(50);
constexpr auto kRetryEvery = std::chrono::milliseconds(2);

std::string system_reason(int error) { return std::strerror(error); }

/// "PID 123 on host node7" from the holder's "123 node7\n", or what is known.
std::string describe_holder(int fd) {
  // A holder writes its line right after it takes the lock: wait a moment
  // for it rather than report an unknown holder.
  for (int attempt = 0; attempt < 25; ++attempt) {
    char buffer[512];
    const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
    if (n > 0) {
      std::string text(buffer, static_cast<std::size_t>(n));
      while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
      const std::size_t space = text.find(' ');
      if (space == std::string::npos) return "PID " + text;
      return "PID " + text.substr(0, space) + " on host " + text.substr(space + 1);
    }
    std::this_thread::sleep_for(kRetryEvery);
  }
  return "a process that has not written its PID";
}

std::string this_process() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown");
  return std::to_string(static_cast<long long>(getpid())) + ' ' + host + '\n';
}

}  // namespace

std::string output_lock_path(const std::string& output_path) {
  std::string base = output_path;
  if (base.size() > kPartialSuffix.size() &&
      base.compare(base.size() - kPartialSuffix.size(), kPartialSuffix.size(), kPartialSuffix) == 0) {
    base.resize(base.size() - kPartialSuffix.size());
  }
  return base + ".lock";
}

std::string frames_lock_path(const std::string& frames_dir) {
  return (std::filesystem::path(frames_dir) / ".physim.lock").string();
}

OutputLock::OutputLock(OutputLock&& other) noexcept
    : fd_(other.fd_), shared_(other.shared_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    shared_ = other.shared_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

OutputLock::~OutputLock() { release(); }

void OutputLock::release() {
  if (fd_ < 0) return;
  // Unlinked while still locked, so a taker that opened the old file sees,
  // once it has the lock, that the path no longer names it (acquire()). A
  // shared holder unlinks only when it can make its lock exclusive: the last
  // one out (the conversion may let another taker in first; then it is theirs).
  if (!shared_ || flock(fd_, LOCK_EX | LOCK_NB) == 0) unlink(path_.c_str());
  close(fd_);
  fd_ = -1;
}

OutputLock::Outcome OutputLock::acquire(const std::string& lock_path, std::string& message, bool shared) {
  release();
  const auto give_up_at = std::chrono::steady_clock::now() + kBusyRetryFor;
  for (;;) {
    const int fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      message = "cannot create lock '" + lock_path + "': " + system_reason(errno);
      return Outcome::kError;
    }
    if (flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
      const int error = errno;
      if (error != EWOULDBLOCK) {
        close(fd);
        message = "cannot lock '" + lock_path + "': " + system_reason(error);
        return Outcome::kError;
      }
      if (std::chrono::steady_clock::now() < give_up_at) {
        close(fd);
        std::this_thread::sleep_for(kRetryEvery);
        continue;
      }
      message = describe_holder(fd);
      close(fd);
      return Outcome::kBusy;
    }
    // Locked: is it still the file the path names? (The previous holder
    // removes its lock file as it lets go.)
    struct stat locked {}, named {};
    if (fstat(fd, &locked) != 0 || stat(lock_path.c_str(), &named) != 0 || locked.st_ino != named.st_ino ||
        locked.st_dev != named.st_dev) {
      close(fd);
      continue;
    }
    const std::string line = this_process();
    if (ftruncate(fd, 0) != 0 || pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
      const int error = errno;
      unlink(lock_path.c_str());
      close(fd);
      message = "cannot write lock '" + lock_path + "': " + system_reason(error);
      return Outcome::kError;
    }
    fd_ = fd;
    shared_ = shared;
    path_ = lock_path;
    return Outcome::kAcquired;
  }
}

bool lock_is_held(const std::string& lock_path, std::string& holder) {
  const int fd = open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // no lock file: no live run
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (held) holder = describe_holder(fd);
  close(fd);  // drops the shared lock, if it was taken
  return held;
}

std::string live_status(const std::string& path, const std::string& recorded, std::string* holder) {
  if (recorded != "running") return recorded;
  std::string who;
  if (!lock_is_held(output_lock_path(path), who)) {
    // Gone meanwhile: the run ended and renamed it, not dead.
    std::error_code error;
    return std::filesystem::exists(path, error) ? "dead" : recorded;
  }
  if (holder != nullptr) *holder = who;
  return recorded;
}

std::string busy_message(const std::string& what, const std::string& holder) {
  return "'" + what + "' is busy: " + holder +
         " holds its lock (another run of the same output is going on; exit 7: retry when it has ended, "
         "or give this run another -o)";
}

}  // namespace physim::app
