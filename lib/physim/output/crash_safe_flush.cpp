#include "physim/output/crash_safe_flush.hpp"

#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <initializer_list>

#include "physim/output/h5_handles.hpp"

namespace physim::output {

void crash_safe_flush(hid_t file, const std::string& path) {
  const pid_t child = fork();
  if (child == 0) {
    // The child: survive the signals that stop the run, flush, leave without
    // running atexit handlers (HDF5's would close the file a second time).
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    for (const int signal_number : {SIGINT, SIGTERM, SIGUSR1, SIGHUP}) sigaction(signal_number, &ignore, nullptr);
    // HDF5 refuses to open a file shorter than the end of its allocated space
    // (its EOA), and a chunk whose first row only is written leaves it so: extend
    // the file to the EOA first (a hole reads as zeros), so that at every moment
    // of the flush the file is at least as long as the superblock says.
    hsize_t size = 0;
    void* handle = nullptr;
    struct stat st {};
    if (H5Fget_filesize(file, &size) < 0 || H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr) _exit(1);
    const int fd = *static_cast<int*>(handle);
    if (fstat(fd, &st) != 0) _exit(1);
    if (static_cast<hsize_t>(st.st_size) < size && ftruncate(fd, static_cast<off_t>(size)) != 0) _exit(1);
    _exit(H5Fflush(file, H5F_SCOPE_LOCAL) < 0 ? 1 : 0);
  }
  if (child > 0) {
    int status = 0;
    pid_t waited = 0;
    do {
      waited = waitpid(child, &status, 0);
    } while (waited < 0 && errno == EINTR);
    (void)waited;
  }
  // Flush here too: after a successful child this rewrites the bytes the child
  // wrote, unchanged (a SIGKILL in the middle leaves the file as the child did),
  // and marks this process's cache clean, so that each flush writes only what
  // changed since the last one. Without a child, or after a failed one, it is
  // the flush, and reports why it fails.
  h5::check(H5Fflush(file, H5F_SCOPE_LOCAL), "H5Fflush", path);
}

}  // namespace physim::output
