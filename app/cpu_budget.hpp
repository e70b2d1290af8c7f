#pragma once
/// How many threads a run may use: the CPUs of the process's affinity mask
/// (`taskset`, a Slurm or cgroup cpuset) and, when a cgroup v2 `cpu.max`
/// quota applies, ceil(quota / period), whichever is smaller.
#include <string>

namespace physim::app {

/// The CPUs this process may run on (>= 1), with how that was found in `why`
/// ("affinity mask: 2 CPUs; cgroup cpu.max: 1.5 CPUs").
int usable_cpus(std::string* why = nullptr);

/// --threads N as used: 0 -> usable_cpus(); N above usable_cpus() -> capped,
/// with one note on stderr per process unless `quiet`.
int capped_thread_count(int requested, bool quiet);

}  // namespace physim::app
