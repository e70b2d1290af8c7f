#pragma once
/// Checkpoints and interruption of a run.
///
/// A checkpoint is taken at a boundary where everything written so far is
/// final: after a sample, for fixed steps (a sample time is a step's end), and
/// after an accepted step whose samples are all written, for adaptive methods.
/// It holds what the rest of the run depends on (output::CheckpointRecord):
/// t and y in float64, the step and sample counters and totals, the next step
/// an adaptive method would attempt, the energy watch's reference values and the
/// integrator's internals (Integrator::save_internals: controller memory, the
/// first-same-as-last stage, a warm start). A run resumed from it repeats
/// exactly the operations the uninterrupted run would have done, so every
/// sample and solver row is bit for bit the same, derivative counts included.
///
/// Periodic checkpoints are due every `every` seconds of *simulated* time (at the
/// first boundary at or after each multiple): they then fall at points of the
/// call sequence fixed by the scene, so the output stays byte-identical from
/// run to run (a wall-clock schedule would not). An interrupt (the app's signal
/// flag) is honoured at the next boundary: checkpoint, then stop with status
/// interrupted and exit code 75.
#include <csignal>

namespace physim::sim {

struct CheckpointPolicy {
  /// [s] simulated time between periodic checkpoints; 0: none.
  double every = 0.0;
  /// Set asynchronously (a signal handler); nonzero stops the run at the next
  /// boundary after a checkpoint. Null: never interrupted.
  const volatile std::sig_atomic_t* interrupt = nullptr;
};

}  // namespace physim::sim
