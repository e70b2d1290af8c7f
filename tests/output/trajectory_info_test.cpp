// read_trajectory_info() round trips and the writer's I/O errors.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "output/h5_test_reader.hpp"
#include "output/trajectory_fixture.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/version.hpp"
#include "physim/output/trajectory_writer.hpp"

namespace fs = std::filesystem;
using namespace physim;
using namespace physim::output;
using namespace physim::output::test;
using Catch::Matchers::Contains;

TEST_CASE("read_trajectory_info summarises a complete file", "[output]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    TrajectoryWriter writer(path, small_run_info(), make_topology(3, false, false, true));
    play(writer, script(6, 2), 3);
    writer.finish(RunStatus::kComplete, ExitCode::kSuccess, "", final_stats(6, 12));
  }
  const TrajectoryInfo info = read_trajectory_info(path);
  CHECK(info.path == path);
  CHECK(info.status == "complete");
  CHECK(info.exit_code == 0);
  CHECK(info.failure_reason.empty());
  CHECK(info.scene_name == "demo");
  CHECK(info.scene_sha256 == sha256_hex(small_run_info().scene_text));
  CHECK(info.integrator == "rk4");
  CHECK(info.physim_version == kVersion);
  CHECK(info.overrides == small_run_info().overrides);
  CHECK(info.particle_count == 3);
  CHECK(info.spring_count == 2);
  CHECK(info.sample_count == 6);
  CHECK(info.first_time == 0.0);
  CHECK(info.last_time == 0.1 * 5);
  CHECK(info.accepted_steps == 12);
  CHECK(info.rhs_evaluations == 48);
  CHECK(info.final_time == final_stats(6, 12).final_time);
  CHECK(info.groups == std::vector<std::string>{
                           "/", "/connectivity", "/h5md", "/h5md/author", "/h5md/creator",
                           "/h5md/modules", "/h5md/modules/units",
                           "/observables", "/observables/angular_momentum",
                           "/observables/kinetic_energy", "/observables/linear_momentum",
                           "/observables/potential_energy", "/observables/total_energy",
                           "/parameters", "/particles", "/particles/points",
                           "/particles/points/box", "/particles/points/position",
                           "/particles/points/velocity", "/physim", "/physim/solver"});
}

TEST_CASE("read_trajectory_info reads failed and unfinished runs", "[output]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");

  SECTION("failed") {
    {
      TrajectoryWriter writer(path, small_run_info(), make_topology(1, false, false, false));
      play(writer, script(2, 1), 1);
      writer.finish(RunStatus::kFailed, ExitCode::kNumerical, "step size underflow", final_stats(2, 2));
    }
    const TrajectoryInfo info = read_trajectory_info(path + ".partial");
    CHECK(info.status == "failed");
    CHECK(info.exit_code == 5);
    CHECK(info.failure_reason == "step size underflow");
    CHECK(info.spring_count == 0);
  }

  SECTION("still running: totals come from the solver log on disk") {
    TrajectoryWriter writer(path, small_run_info(), make_topology(2, false, false, false));
    play(writer, script(4, 3), 2);
    writer.flush();
    // A copy of the bytes on disk, as another process would see them.
    const std::string copy = dir.file("copy.h5");
    fs::copy_file(writer.partial_path(), copy);
    const TrajectoryInfo info = read_trajectory_info(copy);
    CHECK(info.status == "running");
    CHECK(info.sample_count == 4);
    CHECK(info.accepted_steps == 12);
    int rhs = 0;
    for (int j = 0; j < 12; ++j) rhs += solver_row(j).rhs_evaluations;
    CHECK(info.rhs_evaluations == rhs);
    CHECK(info.final_time == 0.1 * 3);  // the last sample, later than the last step (0.012 s)
  }
}

TEST_CASE("read_trajectory_info rejects missing and foreign files", "[output]") {
  TempDir dir;
  const std::string missing = dir.file("missing.h5");
  CHECK_THROWS_MATCHES(read_trajectory_info(missing), IoError, Catch::Message([&] {
                         return "cannot open '" + missing + "': No such file or directory";
                       }()));

  const std::string foreign = dir.file("foreign.h5");
  H5Fclose(H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  CHECK_THROWS_WITH(read_trajectory_info(foreign), Contains("not a physim trajectory"));

  const std::string text = dir.file("text.h5");
  std::ofstream(text) << "not hdf5";
  CHECK_THROWS_WITH(read_trajectory_info(text), Contains("cannot open '" + text + "'"));
}

TEST_CASE("the writer reports I/O failures as IoError naming the path", "[output]") {
  TempDir dir;
  const RunInfo info = small_run_info();
  const ParticleTopology topology = make_topology(2, false, false, false);

  SECTION("missing directory") {
    const std::string path = dir.file("missing/run.h5");
    CHECK_THROWS_MATCHES(TrajectoryWriter(path, info, topology), IoError, Catch::Message([&] {
                           return "cannot create '" + path + ".partial': No such file or directory";
                         }()));
  }

  SECTION("the output path is a directory") {
    const std::string path = dir.file("taken");
    fs::create_directory(path);
    CHECK_THROWS_MATCHES(TrajectoryWriter(path, info, topology), IoError,
                         Catch::Message("cannot create '" + path + "': Is a directory"));
  }

  SECTION("unwritable directory") {
    if (geteuid() == 0) return;  // root ignores permission bits
    const fs::path locked = dir.path() / "locked";
    fs::create_directory(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string path = (locked / "run.h5").string();
    CHECK_THROWS_WITH(TrajectoryWriter(path, info, topology),
                      Contains("cannot create '" + path + ".partial'") && Contains("Permission denied"));
  }

  SECTION("a write that fails midway (file size limit)") {
    // Samples of 4000 particles are 96 KB each and are written through at
    // once; the process may not grow files past 2 MiB. The limit raises
    // SIGXFSZ, which is ignored so that write() fails with EFBIG instead.
    const ParticleTopology big = make_topology(4000, false, false, false);
    rlimit saved{};
    getrlimit(RLIMIT_FSIZE, &saved);
    const auto old_handler = signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved;
    limited.rlim_cur = 2 * 1024 * 1024;
    std::string message;
    {
      TrajectoryWriter writer(dir.file("full.h5"), info, big);
      setrlimit(RLIMIT_FSIZE, &limited);
      try {
        for (int i = 0; i < 100; ++i) write_sample(writer, i, 4000);
        writer.flush();
      } catch (const IoError& error) {
        message = error.what();
      }
      setrlimit(RLIMIT_FSIZE, &saved);
    }
    signal(SIGXFSZ, old_handler);
    INFO(message);
    CHECK_THAT(message, Contains("cannot write '" + dir.file("full.h5.partial") + "'") &&
                            Contains("File too large"));
  }
}
