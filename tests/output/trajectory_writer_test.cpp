#include "physim/output/trajectory_writer.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "output/h5_test_reader.hpp"
#include "output/trajectory_fixture.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/version.hpp"

namespace fs = std::filesystem;
using namespace physim;
using namespace physim::output;
using namespace physim::output::test;

namespace {

constexpr int kParticles = 3;
constexpr int kSamples = 5;
constexpr int kRowsPerSample = 2;
constexpr int kRows = kSamples * kRowsPerSample;

/// Writes the standard small run into `path` and finishes it with `status`.
void write_small_run(const std::string& path, const ParticleTopology& topology,
                     RunStatus status = RunStatus::kComplete) {
  TrajectoryWriter writer(path, small_run_info(), topology);
  play(writer, script(kSamples, kRowsPerSample), static_cast<int>(topology.mass.size()));
  writer.finish(status, ExitCode::kSuccess, "", final_stats(kSamples, kRows));
}

const std::vector<std::string> kSeries = {
    "/particles/points/position/step", "/particles/points/position/time",
    "/particles/points/position/value", "/particles/points/velocity/value",
    "/observables/kinetic_energy/value", "/observables/potential_energy/value",
    "/observables/total_energy/value", "/observables/linear_momentum/value",
    "/observables/angular_momentum/value", "/physim/solver/time", "/physim/solver/dt",
    "/physim/solver/error_estimate", "/physim/solver/rejected", "/physim/solver/rhs_evaluations"};

}  // namespace

TEST_CASE("the trajectory holds the H5MD skeleton with values and units", "[output]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_small_run(path, make_topology(kParticles, true, true, true));
  Reader file(path);

  SECTION("h5md metadata") {
    CHECK(file.attribute_int32s("/h5md", "version") == std::vector<std::int32_t>{1, 1});
    bool variable = true;
    CHECK(file.attribute_string("/h5md/author", "name", &variable) == "physim");
    CHECK_FALSE(variable);  // H5MD asks for fixed-length strings here
    CHECK(file.attribute_string("/h5md/creator", "name") == "physim");
    CHECK(file.attribute_string("/h5md/creator", "version") == kVersion);
    CHECK(file.attribute_int("/particles/points/box", "dimension") == 3);
    CHECK(file.attribute_strings("/particles/points/box", "boundary") ==
          std::vector<std::string>{"none", "none", "none"});
  }

  SECTION("positions and velocities") {
    CHECK(file.dims("/particles/points/position/value") == std::vector<hsize_t>{kSamples, kParticles, 3});
    CHECK(file.int64s("/particles/points/position/step") == std::vector<std::int64_t>{0, 10, 20, 30, 40});
    CHECK(file.type("/particles/points/position/step") == std::pair{H5T_INTEGER, std::size_t{8}});
    const std::vector<double> time = file.doubles("/particles/points/position/time");
    REQUIRE(time.size() == kSamples);
    for (int i = 0; i < kSamples; ++i) CHECK(time[i] == 0.1 * i);
    const std::vector<double> x = file.doubles("/particles/points/position/value");
    const std::vector<double> v = file.doubles("/particles/points/velocity/value");
    for (int i = 0; i < kSamples; ++i) {
      for (int k = 0; k < kParticles; ++k) {
        for (int c = 0; c < 3; ++c) {
          CHECK(x[(i * kParticles + k) * 3 + c] == sample_coordinate(i, k, c, false));
          CHECK(v[(i * kParticles + k) * 3 + c] == sample_coordinate(i, k, c, true));
        }
      }
    }
    CHECK(file.attribute_string("/particles/points/position/value", "unit") == "m");
    CHECK(file.attribute_string("/particles/points/velocity/value", "unit") == "m s-1");
    CHECK(file.attribute_string("/particles/points/position/time", "unit") == "s");
    // velocity shares the clock of position through hard links (H5MD 1.1)
    CHECK(file.address("/particles/points/velocity/step") == file.address("/particles/points/position/step"));
    CHECK(file.address("/particles/points/velocity/time") == file.address("/particles/points/position/time"));
  }

  SECTION("time-independent particle data and springs") {
    CHECK(file.doubles("/particles/points/mass") == std::vector<double>{1.0, 2.0, 3.0});
    CHECK(file.attribute_string("/particles/points/mass", "unit") == "kg");
    CHECK(file.strings("/particles/points/name") == std::vector<std::string>{"p0", "p1", "p2"});
    CHECK(file.doubles("/particles/points/radius") == std::vector<double>{0.05, 0.1, 0.05 * 3});
    CHECK(file.attribute_string("/particles/points/radius", "unit") == "m");
    CHECK(file.doubles("/particles/points/charge") == std::vector<double>{-1.5, -0.5, 0.5});
    CHECK(file.attribute_string("/particles/points/charge", "unit") == "C");
    CHECK(file.dims("/connectivity/springs") == std::vector<hsize_t>{2, 2});
    CHECK(file.type("/connectivity/springs") == std::pair{H5T_INTEGER, std::size_t{4}});
    CHECK(file.int32s("/connectivity/springs") == std::vector<std::int32_t>{0, 1, 1, 2});
    CHECK(file.attribute_reference_target("/connectivity/springs", "particles_group") == "/particles/points");
  }

  SECTION("observables share the sample clock") {
    for (const char* name : {"kinetic_energy", "potential_energy", "total_energy"}) {
      const std::string group = std::string("/observables/") + name;
      CHECK(file.dims(group + "/value") == std::vector<hsize_t>{kSamples});
      CHECK(file.attribute_string(group + "/value", "unit") == "J");
      CHECK(file.address(group + "/step") == file.address("/particles/points/position/step"));
      CHECK(file.address(group + "/time") == file.address("/particles/points/position/time"));
    }
    CHECK(file.dims("/observables/linear_momentum/value") == std::vector<hsize_t>{kSamples, 3});
    CHECK(file.attribute_string("/observables/linear_momentum/value", "unit") == "kg m s-1");
    CHECK(file.attribute_string("/observables/angular_momentum/value", "unit") == "kg m+2 s-1");
    const std::vector<double> kinetic = file.doubles("/observables/kinetic_energy/value");
    const std::vector<double> total = file.doubles("/observables/total_energy/value");
    const std::vector<double> angular = file.doubles("/observables/angular_momentum/value");
    for (int i = 0; i < kSamples; ++i) {
      CHECK(kinetic[i] == sample_observables(i).kinetic_energy);
      CHECK(total[i] == sample_observables(i).total_energy);
      for (int c = 0; c < 3; ++c) CHECK(angular[3 * i + c] == sample_observables(i).angular_momentum[c]);
    }
    CHECK(file.doubles("/observables/potential_energy/value")[4] == -8.0);
    CHECK(file.doubles("/observables/linear_momentum/value")[3 * 4 + 2] == 12.0);
  }

  SECTION("run status and solver log") {
    CHECK(file.attribute_string("/physim", "status") == "complete");
    CHECK(file.attribute_int("/physim", "exit_code") == 0);
    CHECK(file.attribute_string("/physim", "failure_reason").empty());
    CHECK(file.attribute_double("/physim", "final_time") == final_stats(kSamples, kRows).final_time);
    CHECK(file.attribute_int("/physim", "accepted_steps") == kRows);
    CHECK(file.attribute_int("/physim", "rejected_steps") == 7);
    CHECK(file.attribute_int("/physim", "rhs_evaluations") == 4 * kRows);
    const std::vector<double> time = file.doubles("/physim/solver/time");
    const std::vector<double> dt = file.doubles("/physim/solver/dt");
    const std::vector<double> error = file.doubles("/physim/solver/error_estimate");
    const std::vector<std::int32_t> rejected = file.int32s("/physim/solver/rejected");
    const std::vector<std::int32_t> rhs = file.int32s("/physim/solver/rhs_evaluations");
    REQUIRE(time.size() == kRows);
    REQUIRE(rhs.size() == kRows);
    for (int j = 0; j < kRows; ++j) {
      CHECK(time[j] == solver_row(j).time);
      CHECK(dt[j] == solver_row(j).dt);
      CHECK(error[j] == solver_row(j).error_estimate);
      CHECK(rejected[j] == solver_row(j).rejected);
      CHECK(rhs[j] == solver_row(j).rhs_evaluations);
    }
    CHECK(file.attribute_string("/physim/solver/time", "unit") == "s");
    CHECK(file.attribute_string("/physim/solver/dt", "unit") == "s");
  }

  SECTION("parameters record the scene and the build") {
    const RunInfo info = small_run_info();
    bool variable = false;
    CHECK(file.attribute_string("/parameters", "scene_yaml", &variable) == info.scene_text);
    CHECK(variable);
    CHECK(file.attribute_string("/parameters", "scene_sha256") == sha256_hex(info.scene_text));
    CHECK(file.attribute_string("/parameters", "scene_name") == "demo");
    CHECK(file.attribute_string("/parameters", "scene_path") == "scenes/demo.yaml");
    CHECK(file.attribute_strings("/parameters", "overrides") == info.overrides);
    CHECK(file.attribute_string("/parameters", "integrator") == "rk4");
    CHECK(file.attribute_double("/parameters", "dt") == 0.01);
    CHECK(file.attribute_double("/parameters", "rate") == 10.0);
    CHECK(file.attribute_double("/parameters", "duration") == 1.0);
    CHECK(file.attribute_string("/parameters", "physim_version") == kVersion);
    CHECK(file.attribute_string("/parameters", "build_type") == kBuildType);
    CHECK(file.attribute_string("/parameters", "compiler") == kCompiler);
  }

  SECTION("every time series is chunked with an unlimited first dimension") {
    for (const std::string& series : kSeries) {
      INFO(series);
      CHECK(file.layout(series) == H5D_CHUNKED);
      CHECK(file.max_dims(series)[0] == H5S_UNLIMITED);
    }
  }
}

TEST_CASE("only what the scene has is written", "[output]") {
  TempDir dir;

  SECTION("no springs, radii or charges") {
    const std::string path = dir.file("plain.h5");
    write_small_run(path, make_topology(2, false, false, false));
    Reader file(path);
    CHECK_FALSE(file.exists("/connectivity"));
    CHECK_FALSE(file.exists("/particles/points/radius"));
    CHECK_FALSE(file.exists("/particles/points/charge"));
    CHECK(file.exists("/particles/points/mass"));
  }

  SECTION("no particles: observables carry the clock") {
    const std::string path = dir.file("empty.h5");
    write_small_run(path, make_topology(0, false, false, false));
    Reader file(path);
    CHECK_FALSE(file.exists("/particles"));
    CHECK(file.int64s("/observables/kinetic_energy/step") == std::vector<std::int64_t>{0, 10, 20, 30, 40});
    CHECK(file.address("/observables/total_energy/time") == file.address("/observables/kinetic_energy/time"));
    CHECK(file.dims("/physim/solver/dt") == std::vector<hsize_t>{kRows});
  }

  SECTION("no overrides: an empty list") {
    const std::string path = dir.file("no_overrides.h5");
    RunInfo info = small_run_info();
    info.overrides.clear();
    TrajectoryWriter writer(path, info, make_topology(1, false, false, false));
    writer.finish(RunStatus::kComplete, ExitCode::kSuccess, "", {});
    Reader file(path);
    CHECK(file.attribute_strings("/parameters", "overrides").empty());
    CHECK(file.dims("/particles/points/position/value") == std::vector<hsize_t>{0, 1, 3});
  }
}

TEST_CASE("the file is written as .partial and renamed when complete", "[output]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  const std::string partial = path + ".partial";
  // A stale partial file and an old result are both in the way.
  std::ofstream(partial) << "stale";
  std::ofstream(path) << "old result";

  TrajectoryWriter writer(path, small_run_info(), make_topology(2, false, false, false));
  CHECK(writer.partial_path() == partial);
  CHECK(writer.final_path() == path);
  CHECK(file_bytes(path) == "old result");
  // Readable from the start: the constructor flushed the layout. (Read a copy:
  // HDF5 would hand this process the writer's open file instead of the disk.)
  fs::copy_file(partial, dir.file("copy.h5"));
  CHECK(Reader(dir.file("copy.h5")).attribute_string("/physim", "status") == "running");

  play(writer, script(3, 1), 2);
  writer.finish(RunStatus::kComplete, ExitCode::kSuccess, "", final_stats(3, 3));
  CHECK_FALSE(fs::exists(partial));
  Reader file(path);
  CHECK(file.attribute_string("/physim", "status") == "complete");
  CHECK(file.dims("/particles/points/position/value") == std::vector<hsize_t>{3, 2, 3});
}

TEST_CASE("a failed or interrupted run keeps its .partial file and data", "[output]") {
  const auto [status, exit_code, name] =
      GENERATE(std::tuple{RunStatus::kFailed, ExitCode::kNumerical, "failed"},
               std::tuple{RunStatus::kInterrupted, ExitCode::kInterrupted, "interrupted"});
  TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    TrajectoryWriter writer(path, small_run_info(), make_topology(2, false, false, false));
    play(writer, script(4, 3), 2);
    writer.finish(status, exit_code, "non-finite state at t = 0.3 s", final_stats(4, 12));
  }
  CHECK_FALSE(fs::exists(path));
  Reader file(path + ".partial");
  CHECK(file.attribute_string("/physim", "status") == name);
  CHECK(file.attribute_int("/physim", "exit_code") == to_int(exit_code));
  CHECK(file.attribute_string("/physim", "failure_reason") == "non-finite state at t = 0.3 s");
  CHECK(file.dims("/particles/points/velocity/value") == std::vector<hsize_t>{4, 2, 3});
  CHECK(file.dims("/physim/solver/rhs_evaluations") == std::vector<hsize_t>{12});
}

TEST_CASE("a writer destroyed without finish() keeps status running and every row", "[output]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  {
    TrajectoryWriter writer(path, small_run_info(), make_topology(2, false, false, false));
    play(writer, script(3, 5), 2);
  }
  Reader file(path + ".partial");
  CHECK(file.attribute_string("/physim", "status") == "running");
  CHECK(file.int64s("/particles/points/position/step") == std::vector<std::int64_t>{0, 10, 20});
  CHECK(file.dims("/physim/solver/time") == std::vector<hsize_t>{15});
  CHECK(file.doubles("/physim/solver/time").back() == solver_row(14).time);
}

TEST_CASE("after flush() the file on disk holds every row so far", "[output]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  const std::string snapshot = dir.file("snapshot.h5");
  WriterOptions options;
  options.flush_interval_seconds = 1e9;
  TrajectoryWriter writer(path, small_run_info(), make_topology(2, false, false, false), options);

  // A copy of the bytes on disk, taken while the writer keeps the file open,
  // is a complete HDF5 file with the right extents and values.
  const auto check_snapshot = [&](int samples, int rows) {
    fs::copy_file(writer.partial_path(), snapshot, fs::copy_options::overwrite_existing);
    Reader file(snapshot);
    CHECK(file.attribute_string("/physim", "status") == "running");
    CHECK(file.dims("/particles/points/position/value") == std::vector<hsize_t>{hsize_t(samples), 2, 3});
    CHECK(file.dims("/observables/linear_momentum/value") == std::vector<hsize_t>{hsize_t(samples), 3});
    CHECK(file.dims("/physim/solver/error_estimate") == std::vector<hsize_t>{hsize_t(rows)});
    const std::vector<double> x = file.doubles("/particles/points/position/value");
    CHECK(x.back() == sample_coordinate(samples - 1, 1, 2, false));
    CHECK(file.doubles("/physim/solver/time").back() == solver_row(rows - 1).time);
  };

  SECTION("explicit flush") {
    play(writer, script(3, 4), 2);
    writer.flush();
    check_snapshot(3, 12);
    // More rows into the same chunks, then into new ones.
    for (int i = 3; i < 150; ++i) write_sample(writer, i, 2);
    for (int j = 12; j < 300; ++j) writer.write_solver_row(solver_row(j));
    writer.flush();
    check_snapshot(150, 300);
  }

  SECTION("flush_if_due with a zero interval flushes every time") {
    TrajectoryWriter eager(dir.file("eager.h5"), small_run_info(), make_topology(2, false, false, false),
                           WriterOptions{0.0});
    play(eager, script(2, 3), 2);
    eager.flush_if_due();
    fs::copy_file(eager.partial_path(), snapshot, fs::copy_options::overwrite_existing);
    Reader file(snapshot);
    CHECK(file.dims("/particles/points/position/step") == std::vector<hsize_t>{2});
    CHECK(file.dims("/physim/solver/dt") == std::vector<hsize_t>{6});
  }
}

TEST_CASE("a 200 KB scene text round-trips exactly", "[output]") {
  TempDir dir;
  const std::string path = dir.file("big.h5");
  RunInfo info = small_run_info();
  info.scene_text.clear();
  for (int line = 0; info.scene_text.size() < 200 * 1024; ++line) {
    info.scene_text += "  - {name: \"p" + std::to_string(line) + " \xc3\xa9\", position: [" +
                       std::to_string(line) + ", 0, 1], mass: 1.0}  # \xe2\x9c\x93\n";
  }
  info.scene_sha256.clear();  // the writer computes it when absent
  {
    TrajectoryWriter writer(path, info, make_topology(1, false, false, false));
    writer.finish(RunStatus::kComplete, ExitCode::kSuccess, "", {});
  }
  Reader file(path);
  CHECK(file.attribute_string("/parameters", "scene_yaml") == info.scene_text);
  CHECK(file.attribute_string("/parameters", "scene_sha256") == sha256_hex(info.scene_text));
}
