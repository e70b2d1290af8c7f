#include "physim/output/crash_safe_flush.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <initializer_list>

#include "physim/output/h5_handles.hpp"

namespace physim::output {
namespace {

/// The child's exit status when H5Fflush itself failed (an errno is below 256).
constexpr int kFlushFailed = 255;

/// The file descriptor behind an HDF5 file opened with the sec2 driver, or -1.
int file_descriptor(hid_t file) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr) return -1;
  return *static_cast<int*>(handle);
}

/// In the child: makes [0, EOA) real disk space before any metadata is written,
/// so that a full disk fails here, with nothing written, rather than halfway
/// through the flush. HDF5 also refuses to open a file shorter than its EOA, and
/// a chunk of which only the first row is written leaves it so. Returns 0 or an errno.
int reserve_allocated_space(hid_t file) {
  hsize_t size = 0;
  const int fd = file_descriptor(file);
  struct stat st {};
  if (H5Fget_filesize(file, &size) < 0 || fd < 0 || fstat(fd, &st) != 0) return EIO;
  if (static_cast<hsize_t>(st.st_size) >= size) return 0;
  const int error = posix_fallocate(fd, 0, static_cast<off_t>(size));
  if (error == 0) return 0;
  if (error != EOPNOTSUPP && error != EINVAL) return error;
  // A file system without fallocate: at least make the file as long as its EOA.
  return ftruncate(fd, static_cast<off_t>(size)) == 0 ? 0 : errno;
}

}  // namespace

void crash_safe_flush(hid_t file, const std::string& path) {
  const pid_t child = fork();
  if (child == 0) {
    // The child: survive the signals that stop the run, reserve, flush, and
    // leave without atexit handlers (HDF5's would close the file a second time).
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    for (const int signal_number : {SIGINT, SIGTERM, SIGUSR1, SIGHUP}) sigaction(signal_number, &ignore, nullptr);
    if (const int error = reserve_allocated_space(file); error != 0) _exit(error & 0xff);
    _exit(H5Fflush(file, H5F_SCOPE_LOCAL) < 0 ? kFlushFailed : 0);
  }
  if (child > 0) {
    int status = 0;
    pid_t waited = 0;
    do {
      waited = waitpid(child, &status, 0);
    } while (waited < 0 && errno == EINTR);
    const int code = waited == child && WIFEXITED(status) ? WEXITSTATUS(status) : kFlushFailed;
    if (code == kFlushFailed) throw h5::H5CallError("H5Fflush " + path + ": the flushing process failed");
    if (code != 0) throw h5::H5CallError("H5Fflush " + path + ": " + std::strerror(code));
  }
  // After a successful child this rewrites the bytes the child wrote, unchanged
  // (a SIGKILL in the middle leaves the file as the child did), and marks this
  // process's cache clean, so that each flush writes only what changed since
  // the last one. Without a child (fork failed) it is the flush.
  h5::check(H5Fflush(file, H5F_SCOPE_LOCAL), "H5Fflush", path);
}

void abandon_file_writes(hid_t file) {
  const int fd = file_descriptor(file);
  if (fd < 0) return;
  // An anonymous in-memory file under the same number: later writes (the
  // close's metadata) land there, the close succeeds (a failed H5Fclose leaves
  // the file to HDF5's exit handler, which crashes on it), and the number is
  // not reused by another open(). Sparse, so the close's truncation costs nothing.
  const int scratch = memfd_create("physim-abandoned-hdf5", MFD_CLOEXEC);
  if (scratch < 0) return;
  dup2(scratch, fd);
  close(scratch);
}

}  // namespace physim::output
