#include "thread_cap.hpp"

#include <iostream>
#include <string>

#include "physim/core/cpu_budget.hpp"

namespace physim::app {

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
