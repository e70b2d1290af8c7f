#pragma once
/// SIGINT, SIGTERM and SIGUSR1 (what `sbatch --signal=USR1@120` sends two
/// minutes before the time limit) ask a run to checkpoint and stop
/// (sim/checkpoint.hpp). The handler only sets a flag (async-signal-safe);
/// the simulator polls it at its checkpoint boundaries.
#include <csignal>

namespace physim::app {

/// Installs the handlers (once per process) and returns the flag they set.
/// A second signal of the same kind kills the process at once, for a user who
/// does not want to wait, after writing the prepared --summary-json
/// (exit_summary.hpp: prepare_signal_summaries).
const volatile std::sig_atomic_t* install_interrupt_handlers();

/// The signal number that set the flag, 0 when none has arrived.
int interrupt_signal();

}  // namespace physim::app
