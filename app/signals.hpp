#pragma once
/// SIGINT, SIGTERM, SIGHUP and SIGUSR1 (what `sbatch --signal=USR1@120` sends
/// two minutes before the time limit) ask a run to checkpoint and stop
/// (sim/checkpoint.hpp). The handler only sets a flag (async-signal-safe);
/// the simulator polls it at its checkpoint boundaries.
///
/// Repeated signals. Job runners repeat their signal before they kill (GNU
/// parallel's default: TERM, TERM 200 ms later, TERM, then KILL), so a second
/// SIGTERM, SIGHUP or SIGUSR1 changes nothing: the run still checkpoints at its
/// next boundary (SIGKILL stays the way to stop it at once). A second SIGINT
/// (Ctrl-C pressed again by a user who does not want to wait) kills at once
/// (after writing the prepared --summary-json, exit_summary.hpp),
/// except while a checkpoint or the final status is being written: then it
/// takes effect when that write is complete, so the file always holds a whole
/// checkpoint.
#include <csignal>

#include "physim/sim/simulator.hpp"

namespace physim::app {

/// Installs the handlers (once per process) and returns the flag they set.
const volatile std::sig_atomic_t* install_interrupt_handlers();

/// The signal number that set the flag, 0 when none has arrived.
int interrupt_signal();

/// While one exists, a second SIGINT is held back (see above); the outermost
/// one's destructor delivers it.
class CriticalWrite {
 public:
  CriticalWrite();
  ~CriticalWrite();
  CriticalWrite(const CriticalWrite&) = delete;
  CriticalWrite& operator=(const CriticalWrite&) = delete;
};

/// Passes everything to `inner` and holds a CriticalWrite around checkpoints.
class CriticalCheckpointRecorder : public sim::Recorder {
 public:
  explicit CriticalCheckpointRecorder(sim::Recorder* inner) : inner_(inner) {}
  void sample(const Model& model, std::int64_t step, double t, const VectorXd& y,
              const output::Observables& observables) override {
    inner_->sample(model, step, t, y, observables);
  }
  void solver_row(const output::SolverRow& row) override { inner_->solver_row(row); }
  void tick() override { inner_->tick(); }
  void checkpoint(const output::CheckpointRecord& record) override {
    const CriticalWrite critical;
    inner_->checkpoint(record);
  }

 private:
  sim::Recorder* inner_;
};

}  // namespace physim::app
