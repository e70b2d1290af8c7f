// The thread pool after the spin-then-block change: every task of every run
// runs exactly once, results of back-to-back runs (the spinning path) and of
// runs after the workers went to sleep (the blocking path) are complete when
// run() returns, and destroying a pool whose workers spin or sleep returns.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>
#include <vector>

#include "physim/core/thread_pool.hpp"

namespace physim {

namespace {

// Runs `runs` jobs of `tasks` tasks; each task adds its index + 1 to its slot.
// After every run the caller checks all slots, so a task still running when
// run() returned, or one run twice or never, would show.
bool run_jobs(ThreadPool& pool, int runs, int tasks) {
  std::vector<long> slot(static_cast<std::size_t>(tasks), 0);
  for (int r = 0; r < runs; ++r) {
    pool.run(tasks, [&slot](int task) { slot[static_cast<std::size_t>(task)] += task + 1; });
    for (int t = 0; t < tasks; ++t) {
      if (slot[static_cast<std::size_t>(t)] != static_cast<long>(r + 1) * (t + 1)) return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("thread pool: back-to-back and sleeping runs each run every task once", "[core]") {
  for (const int threads : {2, 3, 4}) {
    CAPTURE(threads);
    ThreadPool pool(threads);
    CHECK(run_jobs(pool, 20000, threads));      // workers spinning between runs
    CHECK(run_jobs(pool, 2000, 3 * threads + 1));  // more tasks than threads
    for (int nap = 0; nap < 3; ++nap) {
      // Long enough for every worker to stop spinning and block.
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      CHECK(run_jobs(pool, 3, threads));
    }
  }
  {
    ThreadPool pool(2);
    CHECK(run_jobs(pool, 1, 2));
  }  // destroyed while its worker spins
  {
    ThreadPool pool(2);
    CHECK(run_jobs(pool, 1, 2));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }  // destroyed while its worker sleeps
}

TEST_CASE("thread pool: pinned runs run every task once whether a worker is early, late or asleep", "[core]") {
  // task_count == thread_count: worker k runs task k, or the caller takes it
  // when the worker has not claimed it yet. Naps of 0 .. 60 us put the worker
  // anywhere between spinning, going to sleep and waking when the next run is
  // published: every task must still run exactly once per run, never a task
  // of a run that has already returned.
  for (const int threads : {2, 3}) {
    CAPTURE(threads);
    ThreadPool pool(threads);
    bool ok = true;
    for (int round = 0; round < 300 && ok; ++round) {
      std::this_thread::sleep_for(std::chrono::microseconds((round * 7) % 61));
      ok = run_jobs(pool, 5, threads);
    }
    CHECK(ok);
  }
}

TEST_CASE("spin barrier: no task passes a phase before every task has finished the one before", "[core]") {
  // Each task writes its slot of phase k, waits, then reads every slot of
  // phase k: a task released early would read a slot not yet written. Phase
  // after phase, so a barrier that does not reset would show too; with the
  // workers asleep first (the blocking path of run()) and spinning.
  constexpr int kPhases = 1000;
  for (const int threads : {2, 3}) {
    CAPTURE(threads);
    ThreadPool pool(threads);
    for (int nap = 0; nap < 2; ++nap) {
      std::this_thread::sleep_for(std::chrono::milliseconds(nap * 20));
      SpinBarrier barrier(threads);
      std::vector<long> slot(static_cast<std::size_t>(threads), -1);
      std::vector<int> wrong(static_cast<std::size_t>(threads), 0);
      pool.run(threads, [&](int task) {
        for (int phase = 0; phase < kPhases; ++phase) {
          slot[static_cast<std::size_t>(task)] = phase;
          barrier.arrive_and_wait();
          for (const long seen : slot) wrong[static_cast<std::size_t>(task)] += seen != phase ? 1 : 0;
          barrier.arrive_and_wait();  // nobody writes phase + 1 before all have read phase
        }
      });
      for (const int w : wrong) CHECK(w == 0);
    }
  }
}

}  // namespace physim
