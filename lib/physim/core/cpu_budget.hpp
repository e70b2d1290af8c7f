#pragma once
/// How many CPUs this process may use: the CPUs of its affinity mask
/// (`taskset`, a Slurm or cgroup cpuset) and, when a cgroup v2 `cpu.max` quota
/// applies to its cgroup or one of its parents, ceil(quota / period), whichever
/// is smaller.
#include <filesystem>
#include <string>

namespace physim {

/// The CPUs this process may run on (>= 1); `why` (may be null) says how that
/// was found: "affinity mask: 2 CPUs; cgroup cpu.max: 1.5 CPUs".
int usable_cpus(std::string* why = nullptr);

/// The smallest cgroup v2 quota, in CPUs (quota/period), of `cpu.max` files on
/// the path from the cgroup named in `proc_self_cgroup` (the text of
/// /proc/self/cgroup; its "0::PATH" line) up to `root` (/sys/fs/cgroup);
/// infinity when none applies ("max", no file, cgroup v1 only).
double cgroup_quota_cpus(const std::string& proc_self_cgroup, const std::filesystem::path& root);

}  // namespace physim
