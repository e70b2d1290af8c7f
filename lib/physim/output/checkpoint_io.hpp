#pragma once
/// Checkpoints in the trajectory file: the group /physim/checkpoint holds
/// everything a run needs to continue from an accepted step exactly as if it
/// had never stopped (sim/checkpoint.hpp says what and why), in float64 and
/// int64 so that nothing is rounded.
///
///   /physim/checkpoint   @time, @h_next, @initial_energy, @final_energy,
///                        @initial_energy_content, @next_checkpoint_time   f64
///                        @sample_rows, @solver_rows, @step, @rejected_steps,
///                        @rhs_evaluations                                  int64
///                        @integrator                                       string
///     state                 f64[n]   the state vector y at @time
///     integrator_internals  f64[m]   integrators::InternalsArchive
///     contact_cache         f64[c]   rigid-body contact warm start (only with body contact)
///
/// The sampled series hold at least @sample_rows rows and /physim/solver at
/// least @solver_rows when a checkpoint is written (it is flushed after them);
/// a resumed run drops the rows beyond.
#include <cstdint>
#include <string>
#include <vector>

namespace physim::output {

struct CheckpointRecord {
  double time = 0.0;                    ///< [s] t of the state
  std::vector<double> state;            ///< y at `time`
  std::int64_t sample_rows = 0;         ///< samples written so far
  std::int64_t solver_rows = 0;         ///< rows of /physim/solver so far
  std::int64_t step = 0;                ///< accepted steps so far
  std::int64_t rejected_steps = 0;      ///< rejected attempts so far
  std::int64_t rhs_evaluations = 0;     ///< derivative evaluations so far
  double h_next = 0.0;                  ///< [s] adaptive runs: the next step to attempt
  double initial_energy = 0.0;          ///< [J] total energy of the first sample
  double final_energy = 0.0;            ///< [J] total energy of the last sample written
  double initial_energy_content = 0.0;  ///< [J] KE + sum |U| at t = 0 (the energy watch)
  double next_checkpoint_time = 0.0;    ///< [s] when the next periodic checkpoint is due
  std::string integrator;               ///< registry name, a consistency check
  std::vector<double> integrator_internals;  ///< integrators::InternalsArchive values
  std::vector<double> contact_cache;  ///< rigid-body contact warm start (BodyContactSolver::save); empty: none
};

/// What `physim run --resume` needs from a partial file.
struct ResumePoint {
  bool has_checkpoint = false;
  CheckpointRecord checkpoint;
  std::string status;                   ///< /physim@status
  std::string scene_sha256;             ///< /parameters@scene_sha256
  std::vector<std::string> overrides;   ///< /parameters@overrides
  std::string physim_version;           ///< /parameters@physim_version
  std::string compiler;                 ///< /parameters@compiler
  double checkpoint_every = 0.0;        ///< [s] /parameters@checkpoint_every (0 when absent)
  std::int64_t file_sample_rows = 0;    ///< rows of the sample clock in the file
  std::int64_t file_solver_rows = 0;    ///< rows of /physim/solver/time in the file
};

/// Reads the provenance and the checkpoint (if any) of a trajectory file.
/// @throws IoError when it cannot be opened or is not a physim trajectory.
ResumePoint read_resume_point(const std::string& path);

}  // namespace physim::output
