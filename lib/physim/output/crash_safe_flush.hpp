#pragma once
/// Private to output/: flushing an HDF5 file so that a SIGKILL of the run
/// cannot leave it half-updated.
///
/// HDF5 1.10 updates its metadata in place, one write per object header or
/// B-tree node, superblock included; a process killed between those writes
/// leaves a file whose superblock, chunk index and object headers disagree
/// ("addr overflow", "bad object header version number": h5py cannot open it).
/// Measured with the writer's own settings: 20 SIGKILLs during a run flushing
/// every 10 ms broke the file 3 times out of 4 attempts. HDF5 has no
/// crash-consistent mode in this version (SWMR needs the latest file format,
/// leaves the file marked open after a crash and forbids the attribute writes
/// the writer makes at the end).
///
/// So the flush runs in a forked child process: the child inherits the library
/// state and the file descriptor, writes the dirty metadata with H5Fflush and
/// exits with _exit; the run waits for it. A SIGKILL of the run then cannot stop
/// the flush halfway: the orphaned child completes it. The child ignores
/// SIGINT, SIGTERM and SIGUSR1 (a terminal's Ctrl-C and Slurm's SIGTERM go to
/// the whole process group). Then the run flushes its own cache: that rewrites
/// the bytes the child wrote, unchanged (the same entries serialised from the
/// same state; the writer never allocates file space at flush time,
/// trajectory_writer.cpp, "Determinism"), so a SIGKILL in the middle of it
/// leaves the file as the child left it, and it marks the run's cache clean, so
/// the next flush writes only what changed since. CAUTION: a SIGKILL of the whole
/// process group (the OOM killer takes one process, `kill -9 -PGID` all) can
/// still stop the child; the window is then the flush itself.
///
/// Cost: one fork per flush and the changed metadata written twice (measured in README).
#include <hdf5.h>

#include <string>

namespace physim::output {

/// Flushes `file` out of process, then in process, as described above (only in
/// process when fork fails). The child first reserves the file's allocated
/// space (posix_fallocate up to HDF5's end of allocation), so that a full disk
/// stops the flush before it writes anything: the file keeps its last flushed
/// state. @throws h5::H5CallError naming `path` and the reason ("No space left
/// on device").
void crash_safe_flush(hid_t file, const std::string& path);

/// Before closing a file whose writes failed (or that is closed unfinished):
/// sends every later write of `file` to an anonymous in-memory file, so that
/// the close cannot write half of its metadata over the last flushed state.
/// The file on disk stays as the last successful crash_safe_flush() left it.
void abandon_file_writes(hid_t file);

}  // namespace physim::output
