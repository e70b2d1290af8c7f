// Byte-identical output whatever the flush timing, and the writer's cost.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

#include "output/h5_test_reader.hpp"
#include "output/trajectory_fixture.hpp"
#include "physim/output/trajectory_writer.hpp"
#include "support/sanitizers.hpp"

using namespace physim;
using namespace physim::output;
using namespace physim::output::test;

namespace {

constexpr double kNever = 1e9;  // [s] a flush interval no test reaches

/// Offset of the first differing byte, or -1 when the files are identical.
long first_difference(const std::string& a, const std::string& b) {
  const std::size_t common = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < common; ++i) {
    if (a[i] != b[i]) return static_cast<long>(i);
  }
  return a.size() == b.size() ? -1 : static_cast<long>(common);
}

/// Plays `calls` into `path`, then finishes; `after_call` decides flushes.
std::string write_run(const std::string& path, const std::vector<Call>& calls, int particles,
                      double flush_interval,
                      const std::function<void(TrajectoryWriter&, std::size_t)>& after_call) {
  TrajectoryWriter writer(path, small_run_info(), make_topology(particles, true, false, true),
                          WriterOptions{flush_interval});
  play(writer, calls, particles, [&](std::size_t index) { after_call(writer, index); });
  const int samples = calls.empty() ? 0 : calls.back().sample + 1;
  writer.finish(RunStatus::kComplete, ExitCode::kSuccess, "", final_stats(samples, 0));
  return file_bytes(path);
}

}  // namespace

TEST_CASE("file bytes do not depend on when flushes happen", "[output][determinism]") {
  // small_run_info() expects 11 samples and 100 steps, so chunks hold 64
  // sample rows and 100 solver rows: 4500 samples and 9000 solver rows fill
  // 70 and 90 chunks per dataset, enough to split every chunk-index B-tree.
  TempDir dir;
  constexpr int kParticles = 5;
  const std::vector<Call> calls = script(4500, 2);

  const std::string never =
      write_run(dir.file("never.h5"), calls, kParticles, kNever, [](TrajectoryWriter&, std::size_t) {});

  // Under the sanitizers the two sections that flush at (nearly) every one of
  // the 13 500 calls are left out: each flush forks the test process, about
  // 6 ms there, 12 min for the two. The irregular flushes (about 800, at the
  // chunk edges too) run the same writer code under ASan and UBSan.
  const bool flush_every_call = !physim::test::under_sanitizers();
  if (flush_every_call) SECTION("flush_if_due after every call with a zero interval") {
    const std::string every = write_run(dir.file("every.h5"), calls, kParticles, 0.0,
                                        [](TrajectoryWriter& w, std::size_t) { w.flush_if_due(); });
    CHECK(first_difference(never, every) == -1);
  }

  SECTION("explicit flushes at irregular points") {
    // A linear congruential sequence picks about one call in 23, plus calls
    // right after rows that open a chunk and right before rows that close one.
    std::uint32_t state = 12345;
    const std::string irregular = write_run(
        dir.file("irregular.h5"), calls, kParticles, kNever, [&](TrajectoryWriter& w, std::size_t index) {
          state = state * 1664525u + 1013904223u;
          const Call& call = calls[index];
          const bool chunk_edge = (call.sample >= 0 && (call.sample % 64 == 0 || call.sample % 64 == 62)) ||
                                  (call.solver_row >= 0 && call.solver_row % 100 == 0);
          if (state % 23 == 0 || chunk_edge) w.flush();
        });
    CHECK(first_difference(never, irregular) == -1);
  }

  if (flush_every_call) SECTION("flush_if_due with a real interval, as a long run does") {
    const std::string timed = write_run(dir.file("timed.h5"), calls, kParticles, 0.002,
                                        [](TrajectoryWriter& w, std::size_t) { w.flush_if_due(); });
    CHECK(first_difference(never, timed) == -1);
  }
}

TEST_CASE("rows larger than a chunk are split and stay deterministic", "[output][determinism]") {
  // 43691 particles make a 1 MiB + 24 B row: each sample spans two chunks.
  TempDir dir;
  constexpr int kParticles = 43691;
  const std::vector<Call> calls = script(6, 1);
  const std::string never =
      write_run(dir.file("never.h5"), calls, kParticles, kNever, [](TrajectoryWriter&, std::size_t) {});
  const std::string every = write_run(dir.file("every.h5"), calls, kParticles, 0.0,
                                      [](TrajectoryWriter& w, std::size_t) { w.flush_if_due(); });
  CHECK(first_difference(never, every) == -1);

  Reader file(dir.file("never.h5"));
  CHECK(file.dims("/particles/points/velocity/value") == std::vector<hsize_t>{6, kParticles, 3});
  const std::vector<double> v = file.doubles("/particles/points/velocity/value");
  CHECK(v[(5 * kParticles + kParticles - 1) * 3 + 2] == sample_coordinate(5, kParticles - 1, 2, true));
}

TEST_CASE("two identical runs give identical bytes", "[output][determinism]") {
  // HDF5 timestamps have one-second resolution: runs 1.1 s apart would differ
  // if any object recorded one.
  TempDir first_dir, second_dir;
  const std::vector<Call> calls = script(200, 3);
  const auto no_flush = [](TrajectoryWriter&, std::size_t) {};
  const std::string first = write_run(first_dir.file("run.h5"), calls, 4, kNever, no_flush);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const std::string second = write_run(second_dir.file("run.h5"), calls, 4, kNever, no_flush);
  CHECK(first_difference(first, second) == -1);
}

TEST_CASE("writing a tiny run is cheap", "[output][bench]") {
  // 61 samples of 2 particles and 1000 solver rows, creation to rename; the
  // best of several runs, so a busy machine does not make the test flaky.
  TempDir dir;
  const ParticleTopology topology = make_topology(2, false, false, true);
  RunInfo info = small_run_info();
  info.rate = 60.0;
  info.duration = 1.0;
  info.dt = 0.001;
  double best_ms = 1e9;
  for (int attempt = 0; attempt < 7; ++attempt) {
    const std::string path = dir.file("tiny" + std::to_string(attempt) + ".h5");
    const auto start = std::chrono::steady_clock::now();
    {
      TrajectoryWriter writer(path, info, topology);
      for (int i = 0; i < 61; ++i) {
        write_sample(writer, i, 2);
        for (int j = 0; j < 1000 * (i + 1) / 61 - 1000 * i / 61; ++j) {
          writer.write_solver_row(solver_row(j));
        }
        writer.flush_if_due();
      }
      writer.finish(RunStatus::kComplete, ExitCode::kSuccess, "", final_stats(61, 1000));
    }
    const std::chrono::duration<double, std::milli> elapsed = std::chrono::steady_clock::now() - start;
    best_ms = std::min(best_ms, elapsed.count());
    REQUIRE(Reader(path).dims("/physim/solver/time") == std::vector<hsize_t>{1000});
  }
  std::printf("tiny run (61 samples x 2 particles, 1000 solver rows): best %.3f ms\n", best_ms);
#ifdef NDEBUG
  CHECK(best_ms < 5.0);
#endif
}
