#include "cpu_budget.hpp"

#include <sched.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace physim::app {
namespace {

/// CPUs in the affinity mask; 0 when it cannot be read.
int affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;
  return CPU_COUNT(&set);
}

/// The smallest cgroup v2 cpu.max quota (quota/period CPUs) on the path from
/// this process's cgroup to the root; infinity when none (or cgroup v1).
double cgroup_quota_cpus() {
  std::ifstream self("/proc/self/cgroup");
  std::string line, path;
  while (std::getline(self, line)) {
    if (line.rfind("0::", 0) == 0) path = line.substr(3);  // the v2 unified hierarchy
  }
  double best = INFINITY;
  if (path.empty()) return best;
  for (;;) {
    std::ifstream max_file("/sys/fs/cgroup" + (path == "/" ? std::string() : path) + "/cpu.max");
    std::string quota;
    double period = 0.0;
    if (max_file >> quota >> period && quota != "max" && period > 0.0) {
      try {
        best = std::min(best, std::stod(quota) / period);
      } catch (const std::exception&) {
      }
    }
    if (path == "/" || path.empty()) break;
    const auto slash = path.find_last_of('/');
    path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
  }
  return best;
}

}  // namespace

int usable_cpus(std::string* why) {
  int cpus = affinity_cpus();
  std::ostringstream text;
  if (cpus > 0) {
    text << "affinity mask: " << cpus << " CPUs";
  } else {
    const unsigned hardware = std::thread::hardware_concurrency();
    cpus = hardware == 0 ? 1 : static_cast<int>(hardware);
    text << "hardware: " << cpus << " threads";
  }
  const double quota = cgroup_quota_cpus();
  if (std::isfinite(quota)) {
    text << "; cgroup cpu.max: " << quota << " CPUs";
    cpus = std::min(cpus, std::max(1, static_cast<int>(std::ceil(quota))));
  }
  if (why != nullptr) *why = text.str();
  return std::max(1, cpus);
}

int capped_thread_count(int requested, bool quiet) {
  std::string why;
  const int cpus = usable_cpus(&why);
  if (requested <= 0) return cpus;
  if (requested <= cpus) return requested;
  static bool noted = false;
  if (!quiet && !noted) {
    std::cerr << "physim: note: --threads " << requested << " capped at " << cpus
              << ", the CPUs this process may use (" << why << ")\n";
    noted = true;
  }
  return cpus;
}

}  // namespace physim::app
