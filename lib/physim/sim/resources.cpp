#include "physim/sim/resources.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "physim/integrators/registry.hpp"

namespace physim::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// The process before any scene data: code, libraries, allocator arenas. Measured:
/// the two-particle tools/bench/tiny.yaml run peaks at 10.6 MiB resident with HDF5
/// linked statically (PHYSIM_STATIC_HDF5), 17.0 MiB with Debian's shared libhdf5
/// and the 30 libraries it maps; the renderer is a module loaded only for frames
/// (63 MiB while physim linked OSMesa). With kWriterBytes this keeps the estimate
/// above the measured peak in both builds (tests/e2e/test_resources.py).
constexpr double kFixedBytes = 11.0 * 1024 * 1024;
/// Frames: the render module with OSMesa, libLLVM, llvmpipe's threads and its
/// compiled shaders. Measured: a 64 x 48 frames run peaks 79 MiB above the same
/// run without frames; rounded up by 10%.
constexpr double kFramesFixedBytes = 88.0 * 1024 * 1024;
/// Per supersampled pixel of a frame: colour and depth buffers, the read-back,
/// llvmpipe's tiles, the image and its PNG. Measured: 1280 x 720 at samples 2
/// (3.7 Mpx) peaks 59 MiB above 64 x 48, 16.9 bytes per pixel; rounded up.
constexpr double kBytesPerFramePixel = 20.0;
constexpr double kBytesPerSceneByte = 100.0;
constexpr double kWriterBytes = 16.0 * 1024 * 1024;

/// State-sized vectors a method keeps (its registry row; an unknown name: generous).
double state_vectors(const std::string& integrator) {
  const integrators::IntegratorInfo* info = integrators::find_integrator(integrator);
  return info != nullptr ? info->state_vectors : 32;
}

}  // namespace

ResourceEstimate estimate_resources(const ResourceInputs& in) {
  ResourceEstimate e;
  const double n = 6.0 * in.particles;
  const double vectors = state_vectors(in.integrator) + (in.doubling ? 6.0 : 0.0) + 2.0 /* state, scratch */;
  const double per_particle = 96.0 + 48.0 + 24.0 * (1.0 + (in.pairwise ? in.threads : 0.0));
  double per_spring = 40.0;
  const integrators::IntegratorInfo* method = integrators::find_integrator(in.integrator);
  if (method != nullptr && method->implicit) per_spring += 36.0 * 3.0 * 12.0 + 36.0 * 8.0;
  e.memory_bytes = kFixedBytes + kWriterBytes + kBytesPerSceneByte * in.scene_bytes + in.particles * per_particle + 8.0 * n * vectors + in.springs * per_spring;
  if (in.frame_pixels > 0.0) e.memory_bytes += kFramesFixedBytes + kBytesPerFramePixel * in.frame_pixels;

  const double sample_bytes = in.particles * 48.0 + 104.0;
  e.output_bytes = 98304.0 + in.scene_bytes + in.samples * sample_bytes + in.solver_rows * 32.0 +
                   in.particles * 80.0 + in.springs * 8.0;
  return e;
}

double machine_memory_bytes() {
  double bytes = kInfinity;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) bytes = static_cast<double>(pages) * static_cast<double>(page);
  // A container's limit (cgroup v2, then v1); "max" means none.
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream file(path);
    double limit = 0.0;
    if (file >> limit && limit > 0.0) bytes = std::min(bytes, limit);
  }
  return bytes;
}

double free_disk_bytes(const std::string& directory) {
  struct statvfs fs {};
  if (statvfs(directory.empty() ? "." : directory.c_str(), &fs) != 0) return kInfinity;
  return static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
}

double peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kilobytes = 0.0;
      if (status >> kilobytes) return kilobytes * 1024.0;
      break;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return std::nan("");
}

std::string format_bytes(double bytes) {
  if (!std::isfinite(bytes)) return "unbounded";
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 6) {
    bytes /= 1000.0;
    ++unit;
  }
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.3g %s", bytes, units[unit]);
  return buffer;
}

}  // namespace physim::sim
