#pragma once
/// Memory and output size of a run, estimated from the scene's counts before
/// anything large is allocated, so that an impossible run is refused (exit 6)
/// instead of being killed by the OOM killer or filling the disk hours later.
///
/// Everything is computed in double precision from the scene's numbers, which
/// cannot overflow (a product beyond 1e308 is +inf, which compares as "too
/// much"); nothing is converted to an integer type.
///
/// Memory model (bytes; N particles, S springs, T threads, n = 6 N):
///   fixed          24 MiB  binary, libraries, HDF5 and its metadata cache
///                  (measured: 16.6 MB peak for a 2-particle scene)
///   scene          100 B per byte of YAML: yaml-cpp's node tree, the loader's
///                  copies (measured: 81 B per byte, 163 MB for a 1.8 MB scene)
///   per particle   model 96 + recorder 48 + workspace 24 (1 + T for pairwise kinds)
///                  + 8 n/N (state) x (state vectors of the method, table below)
///   per spring     model 40; implicit_euler also its sparse Jacobians and system
///                  matrix: 36 entries x 3 matrices x 12 B + 36 slot indices x 8 B
///   writer         16 series x 1 MiB of chunk buffer, at most
/// The state vectors per method are counted from its stage, scratch and
/// dense-output buffers (rk4: 4 stages + 2; dopri5: 7 stages + 5 dense + 4, ...).
/// Output model: 96 KiB (measured: 74 kB for a 2-particle scene) + the scene text (kept in /parameters) + samples x
/// (N x 48 + 104) + solver rows x 32 + N x 80 (mass, name and its heap object,
/// radius, charge) + S x 8, where
/// solver rows is exact for fixed steps and, for adaptive ones, the lower bound
/// duration/dt_max (0 when dt_max is unlimited): the check against free disk
/// space never refuses a run that would fit.
#include <string>

namespace physim::sim {

struct ResourceInputs {
  double scene_bytes = 0.0;     ///< size of the scene text
  double particles = 0.0;
  double springs = 0.0;
  bool pairwise = false;        ///< an all-pairs interaction (per-thread force buffers)
  std::string integrator;       ///< registry name
  bool adaptive = false;        ///< doubling or embedded control
  bool doubling = false;        ///< step doubling (its own buffers on top)
  double threads = 1.0;
  double samples = 0.0;         ///< samples the run writes
  double solver_rows = 0.0;     ///< accepted steps, or a lower bound for adaptive runs
  double frame_pixels = 0.0;    ///< frames: pixels drawn per frame (supersampled); 0 without frames
};

struct ResourceEstimate {
  double memory_bytes = 0.0;
  double output_bytes = 0.0;
};

ResourceEstimate estimate_resources(const ResourceInputs& inputs);

/// What the machine offers: physical memory, or the cgroup (container) limit
/// when it is lower; infinity when unknown.
double machine_memory_bytes();

/// Free space for an unprivileged writer in the file system holding `directory`;
/// infinity when unknown.
double free_disk_bytes(const std::string& directory);

/// This process's peak resident memory (VmHWM of /proc/self/status, which, unlike
/// getrusage's ru_maxrss, does not count what the process held before its exec);
/// NaN when unknown.
double peak_resident_bytes();

/// "1.5 GB", "820 MB", "12 kB" (decimal units).
std::string format_bytes(double bytes);

}  // namespace physim::sim
