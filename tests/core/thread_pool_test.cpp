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

}  // namespace physim
