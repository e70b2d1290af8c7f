// core/cpu_budget: the cgroup v2 quota from /proc/self/cgroup and cpu.max files,
// on a fake hierarchy in a temporary directory (the test machine's own cgroups
// may be v1 or unlimited).
#include "physim/core/cpu_budget.hpp"

#include <sched.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "physim/core/thread_pool.hpp"

namespace fs = std::filesystem;
using physim::cgroup_quota_cpus;

namespace {

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

struct FakeRoot {
  fs::path root = fs::temp_directory_path() / ("physim_cgroup_" + std::to_string(::getpid()));
  FakeRoot() { fs::remove_all(root); }
  ~FakeRoot() { fs::remove_all(root); }
};

}  // namespace

TEST_CASE("cgroup quota: the smallest cpu.max on the way to the root", "[core]") {
  const FakeRoot fake;
  write(fake.root / "cpu.max", "max 100000\n");
  write(fake.root / "farm" / "cpu.max", "300000 100000\n");        // 3 CPUs for the farm
  write(fake.root / "farm" / "job7" / "cpu.max", "150000 100000\n");  // 1.5 for the job
  const std::string self = "12:memory:/farm/job7\n0::/farm/job7\n";
  CHECK(cgroup_quota_cpus(self, fake.root) == 1.5);
  // A child without a limit of its own is bound by its parent.
  write(fake.root / "farm" / "job7" / "cpu.max", "max 100000\n");
  CHECK(cgroup_quota_cpus(self, fake.root) == 3.0);
  // The process in the root cgroup: the root's own file.
  CHECK(std::isinf(cgroup_quota_cpus("0::/\n", fake.root)));
  write(fake.root / "cpu.max", "50000 100000\n");
  CHECK(cgroup_quota_cpus("0::/\n", fake.root) == 0.5);
}

TEST_CASE("cgroup quota: none under cgroup v1, without files, or on garbage", "[core]") {
  const FakeRoot fake;
  CHECK(std::isinf(cgroup_quota_cpus("4:cpu,cpuacct:/job\n1:name=systemd:/\n", fake.root)));  // v1 only
  CHECK(std::isinf(cgroup_quota_cpus("0::/nowhere\n", fake.root)));                          // no cpu.max
  write(fake.root / "x" / "cpu.max", "lots 0\n");
  CHECK(std::isinf(cgroup_quota_cpus("0::/x\n", fake.root)));
  CHECK(std::isinf(cgroup_quota_cpus("", fake.root)));
}

TEST_CASE("usable CPUs follow the affinity mask", "[core]") {
  cpu_set_t set;
  CPU_ZERO(&set);
  REQUIRE(sched_getaffinity(0, sizeof set, &set) == 0);
  std::string why;
  const int cpus = physim::usable_cpus(&why);
  CHECK(cpus >= 1);
  CHECK(cpus <= CPU_COUNT(&set));  // a cgroup quota can only lower it
  CHECK(why.find("affinity mask: " + std::to_string(CPU_COUNT(&set)) + " CPUs") == 0);
  CHECK(physim::resolve_thread_count(0) == cpus);
}
