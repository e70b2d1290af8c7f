#pragma once
/// A small persistent thread pool for data-parallel loops.
///
/// run(task_count, fn) calls fn(task) for every task in [0, task_count) and
/// returns when all are done. Tasks are handed out dynamically (or pinned, one
/// per thread, when there are as many as threads: see run()), so callers get
/// deterministic results by making each task write only its own output (never
/// by relying on which thread runs it, or in what order).
///
/// Waking a blocked thread costs microseconds (a futex call, then the
/// scheduler), about as much as projecting one colour of a small cloth. So a
/// worker that finishes a job first spins for a while (kSpinIterations pauses:
/// 44 us on the development machine, whose PAUSE takes ~11 ns; less on CPUs
/// with a shorter PAUSE) watching for the next one, and only then blocks;
/// the caller likewise spins before blocking on the last task. Back-to-back
/// runs, such as the eight colours of an XPBD sweep, then start without a
/// system call. Spinning changes only who runs a task, never a result. The
/// price: after every job an idle worker burns up to one spin period of CPU
/// that other processes on a busy node could have used (OpenMP runtimes make
/// the same trade, with longer spins by default).
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace physim {

class ThreadPool {
 public:
  /// `thread_count` >= 1 threads in all, counting the caller of run().
  explicit ThreadPool(int thread_count);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int thread_count() const { return static_cast<int>(workers_.size()) + 1; }

  /// Pause instructions a waiting thread spins through before it blocks.
  static constexpr int kSpinIterations = 4000;

  /// Runs fn(0) .. fn(task_count - 1), the caller taking part. Not reentrant.
  /// With task_count == thread_count() the tasks are pinned: the caller runs
  /// task 0 and worker k task k, every time, so a task that works on the same
  /// range of data run after run finds it in its own core's cache (handed out
  /// dynamically, the ranges swapped cores between runs and the lines with
  /// them). A worker that has not claimed its task by the time the caller is
  /// done with its own (asleep, or descheduled on a busy machine) has it taken
  /// by the caller. Otherwise tasks go to whichever thread is free.
  void run(int task_count, const std::function<void(int)>& fn);

 private:
  void worker_loop(int index);
  void drain();
  void finish_task();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int)>* job_ = nullptr;
  int task_count_ = 0;
  int next_task_ = 0;
  bool pinned_ = false;  ///< the current job has one task per thread (run())
  std::unique_ptr<std::atomic<bool>[]> claimed_;  ///< pinned jobs: task k taken (by worker k, or stolen by the caller)
  std::atomic<int> unfinished_{0};  ///< changed under mutex_; read without it while spinning
  long generation_ = 0;
  std::atomic<long> published_{0};  ///< generation_, for spinning workers
  bool stopping_ = false;
  std::atomic<bool> stopping_flag_{false};
};

/// A barrier for the tasks of one ThreadPool::run(thread_count(), fn) call:
/// every task runs on its own thread there (pinned; the caller takes a late
/// worker's task only after finishing its own, which a task waiting at the
/// barrier never does first), so tasks may wait for each other. Waiters spin (PAUSE), then
/// yield the core after kSpinIterations, so an oversubscribed machine does
/// not starve the task they wait for. Reusable: phase after phase.
class SpinBarrier {
 public:
  explicit SpinBarrier(int parties) : parties_(parties) {}
  /// Returns once all `parties` tasks have arrived; what each wrote before
  /// arriving is visible to all after.
  void arrive_and_wait();

 private:
  const int parties_;
  std::atomic<int> arrived_{0};
  std::atomic<unsigned> phase_{0};
};

/// Threads to use for `requested` (0 means one per CPU this process may use, core/cpu_budget.hpp).
int resolve_thread_count(int requested);

}  // namespace physim
