#include "physim/core/thread_pool.hpp"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "physim/core/cpu_budget.hpp"

namespace physim {

namespace {

/// A spin-wait hint (x86 PAUSE): cheaper for the sibling hardware thread and
/// the memory system than a bare loop.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

}  // namespace

ThreadPool::ThreadPool(int thread_count)
    : claimed_(std::make_unique<std::atomic<bool>[]>(static_cast<std::size_t>(std::max(1, thread_count)))) {
  const int workers = std::max(0, thread_count - 1);
  workers_.reserve(static_cast<size_t>(workers));
  for (int k = 0; k < workers; ++k) workers_.emplace_back([this, k] { worker_loop(k + 1); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    stopping_flag_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  for (auto& worker : workers_) worker.join();
}

void ThreadPool::run(int task_count, const std::function<void(int)>& fn) {
  if (task_count <= 0) return;
  // Serial fast path: no locking when there is nobody to share with.
  if (workers_.empty() || task_count == 1) {
    for (int task = 0; task < task_count; ++task) fn(task);
    return;
  }
  const bool pinned = task_count == thread_count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    task_count_ = task_count;
    next_task_ = pinned ? task_count : 0;  // pinned: nothing to take
    pinned_ = pinned;
    if (pinned) {
      for (int task = 0; task < task_count; ++task) claimed_[static_cast<std::size_t>(task)].store(false, std::memory_order_relaxed);
    }
    unfinished_.store(task_count, std::memory_order_relaxed);
    ++generation_;
    published_.store(generation_, std::memory_order_release);
  }
  wake_.notify_all();
  if (pinned) {
    // Our task, then any a worker has not claimed yet (it is asleep or
    // descheduled on a busy machine: waiting for it would cost far more than
    // the cache it would have saved).
    for (int task = 0; task < task_count; ++task) {
      if (!claimed_[static_cast<std::size_t>(task)].exchange(true, std::memory_order_acq_rel)) {
        fn(task);
        finish_task();
      }
    }
  } else {
    drain();
  }
  // The last task usually ends within microseconds of our own: spin, then block.
  for (int spin = 0; spin < kSpinIterations && unfinished_.load(std::memory_order_acquire) != 0; ++spin) cpu_relax();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return unfinished_.load(std::memory_order_relaxed) == 0; });
  job_ = nullptr;
}

void ThreadPool::finish_task() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (unfinished_.fetch_sub(1, std::memory_order_acq_rel) == 1) done_.notify_all();
}

// Takes tasks until none are left; signals when the last one finishes.
void ThreadPool::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (job_ != nullptr && next_task_ < task_count_) {
    const int task = next_task_++;
    const auto* job = job_;
    lock.unlock();
    (*job)(task);
    lock.lock();
    if (unfinished_.fetch_sub(1, std::memory_order_acq_rel) == 1) done_.notify_all();
  }
}

void ThreadPool::worker_loop(int index) {
  long seen = 0;
  for (;;) {
    // Spin first: the next job often follows within microseconds.
    for (int spin = 0; spin < kSpinIterations && published_.load(std::memory_order_acquire) == seen &&
                       !stopping_flag_.load(std::memory_order_relaxed);
         ++spin) {
      cpu_relax();
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      if (pinned_ && job_ != nullptr) {
        // One task per thread: ours is our index, every run, unless the caller
        // took it because we were late. Claimed under the lock, in the
        // generation we woke for: the caller cannot end this job (and reset
        // the claims for the next) before a claimed task has finished.
        const bool ours = !claimed_[static_cast<std::size_t>(index)].exchange(true, std::memory_order_acq_rel);
        const auto* job = job_;
        lock.unlock();
        if (ours) {
          (*job)(index);
          finish_task();
        }
        continue;
      }
    }
    drain();
  }
}

int resolve_thread_count(int requested) { return requested > 0 ? requested : usable_cpus(); }

void SpinBarrier::arrive_and_wait() {
  const unsigned phase = phase_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == parties_) {
    // The last to arrive resets the count, then opens the next phase.
    arrived_.store(0, std::memory_order_relaxed);
    phase_.store(phase + 1, std::memory_order_release);
    return;
  }
  for (int spin = 0; phase_.load(std::memory_order_acquire) == phase; ++spin) {
    if (spin < ThreadPool::kSpinIterations) {
      cpu_relax();
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace physim
