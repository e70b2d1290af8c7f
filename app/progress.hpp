#pragma once
/// Progress of a long command on stderr, in one style for `run`, `render` and
/// `study`: on a terminal a live line redrawn in place (`\r`, at most 10 times a
/// second); in a log file or a pipe a plain line every `--progress-interval`
/// seconds; nothing with `--quiet`. Progress never touches what a command
/// writes (the trajectory, frames, tables), only stderr.
///
///   live:  run  30.9 %  t 1.236 / 4 s  1236 steps  5.62e+03 steps/s  ETA 0:00:12
///   lines: physim: progress: run 30.9% t=1.236/4 s steps=1236 rate=5620/s elapsed=0.22 s eta=0.49 s
#include <chrono>
#include <cstdint>
#include <string>

#include "physim/sim/simulator.hpp"

namespace physim::app {

enum class ProgressMode { kOff, kLive, kLines };

/// kOff when quiet, kLive when stderr is a terminal, else kLines.
ProgressMode progress_mode(bool quiet);

/// Default --progress-interval [s] for logs and pipes.
inline constexpr double kDefaultProgressInterval = 10.0;

/// One command's progress: work goes from `start` to `total` in `unit`
/// (simulated seconds, frames, configurations), and `count` counts what was
/// done (steps, frames, runs).
class ProgressMeter {
 public:
  /// `what`: the command ("run"); `count_name`: "steps", "frames", "runs";
  /// `interval`: [s] between plain lines (kLines).
  ProgressMeter(ProgressMode mode, double interval, std::string what, double start, double total,
                std::string unit, std::string count_name);
  ~ProgressMeter();
  ProgressMeter(const ProgressMeter&) = delete;
  ProgressMeter& operator=(const ProgressMeter&) = delete;

  /// Reports `done` (in unit) and `count`; draws when a line is due. Costs one
  /// clock read when nothing is due.
  void update(double done, std::int64_t count);
  /// Ends the live line (clears it); idempotent.
  void finish();
  bool active() const { return mode_ != ProgressMode::kOff; }

 private:
  void draw(double done, std::int64_t count, double elapsed);

  using Clock = std::chrono::steady_clock;
  ProgressMode mode_;
  double interval_;
  std::string what_, unit_, count_name_;
  double start_, total_;
  std::int64_t start_count_ = -1;  ///< the count at the first update (a resumed run's steps so far)
  Clock::time_point began_;
  Clock::time_point next_;
  bool drawn_ = false;
};

/// Passes everything to `inner` (may be null) and reports the run's
/// progress (simulated time, accepted steps) to `meter`.
class ProgressRecorder : public sim::Recorder {
 public:
  ProgressRecorder(sim::Recorder* inner, ProgressMeter& meter, std::int64_t steps_so_far)
      : inner_(inner), meter_(meter), steps_(steps_so_far) {}
  void sample(const Model& model, std::int64_t step, double t, const VectorXd& y,
              const output::Observables& observables) override {
    if (inner_) inner_->sample(model, step, t, y, observables);
    t_ = t;
  }
  void solver_row(const output::SolverRow& row) override {
    if (inner_) inner_->solver_row(row);
    ++steps_;
    t_ = row.time;
    // A clock read per kStride steps: a step costs at least ~0.1 us, a read ~20 ns.
    if (steps_ % kStride == 0) meter_.update(t_, steps_);
  }
  void tick() override {
    if (inner_) inner_->tick();
    meter_.update(t_, steps_);
  }
  void checkpoint(const output::CheckpointRecord& record) override {
    if (inner_) inner_->checkpoint(record);
  }

 private:
  static constexpr std::int64_t kStride = 16;
  sim::Recorder* inner_;
  ProgressMeter& meter_;
  std::int64_t steps_;
  double t_ = 0.0;
};

}  // namespace physim::app
