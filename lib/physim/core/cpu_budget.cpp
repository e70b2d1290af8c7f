#include "physim/core/cpu_budget.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

namespace physim {
namespace {

/// CPUs in the affinity mask; 0 when it cannot be read.
int affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;
  return CPU_COUNT(&set);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

double cgroup_quota_cpus(const std::string& proc_self_cgroup, const std::filesystem::path& root) {
  // The unified (v2) hierarchy's line: "0::/path/of/the/cgroup".
  std::istringstream lines(proc_self_cgroup);
  std::string line, path;
  while (std::getline(lines, line)) {
    if (line.rfind("0::", 0) == 0) path = line.substr(3);
  }
  double best = INFINITY;
  if (path.empty() || path.front() != '/') return best;
  // cpu.max is "QUOTA PERIOD" or "max PERIOD"; a parent's quota bounds its children.
  for (std::filesystem::path group = path;; group = group.parent_path()) {
    std::istringstream max_line(read_text(root / group.relative_path() / "cpu.max"));
    std::string quota;
    double period = 0.0;
    if (max_line >> quota >> period && quota != "max" && period > 0.0) {
      char* end = nullptr;
      const double q = std::strtod(quota.c_str(), &end);
      if (end != quota.c_str() && q > 0.0) best = std::min(best, q / period);
    }
    if (group == group.root_path()) break;
  }
  return best;
}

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
  const double quota = cgroup_quota_cpus(read_text("/proc/self/cgroup"), "/sys/fs/cgroup");
  if (std::isfinite(quota)) {
    text << "; cgroup cpu.max: " << quota << " CPUs";
    cpus = std::min(cpus, std::max(1, static_cast<int>(std::ceil(quota))));
  }
  if (why != nullptr) *why = text.str();
  return std::max(1, cpus);
}

}  // namespace physim
