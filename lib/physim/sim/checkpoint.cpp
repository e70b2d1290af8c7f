// The Simulator's checkpoint and resume members (sim/checkpoint.hpp); the
// loops in simulator.cpp call them at their boundaries.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "physim/core/format.hpp"
#include "physim/collision/body_contact_solver.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::sim {

double Simulator::next_checkpoint_after(double t) const {
  const double every = checkpoint_policy_.every;
  if (!(every > 0.0)) return std::numeric_limits<double>::infinity();
  return (std::floor(t / every) + 1.0) * every;
}

void Simulator::set_checkpoint_policy(const CheckpointPolicy& policy) {
  checkpoint_policy_ = policy;
  next_checkpoint_time_ = next_checkpoint_after(state_.t);
}

void Simulator::resume_from(const output::CheckpointRecord& record) {
  // The record must describe this model and method.
  if (static_cast<Index>(record.state.size()) != state_.y.size()) {
    throw std::runtime_error("the checkpoint's state has " + std::to_string(record.state.size()) +
                             " components, this scene's " + std::to_string(state_.y.size()));
  }
  if (record.integrator != settings_.integrator) {
    throw std::runtime_error("the checkpoint was written by integrator '" + record.integrator +
                             "', this scene uses '" + settings_.integrator + "'");
  }
  const std::int64_t samples = grid_.sample_count();
  if (record.sample_rows < 1 || record.sample_rows >= samples || record.solver_rows != record.step) {
    throw std::runtime_error("the checkpoint's counters (" + std::to_string(record.sample_rows) + " samples, " +
                             std::to_string(record.step) + " steps) do not fit this scene's " +
                             std::to_string(samples) + " samples");
  }

  // State, integrator internals, and where the loops continue.
  state_.t = record.time;
  for (Index i = 0; i < state_.y.size(); ++i) state_.y[i] = record.state[static_cast<std::size_t>(i)];
  integrators::InternalsArchive archive(record.integrator_internals);
  integrator_->restore_internals(archive);
  if (!archive.at_end()) throw std::runtime_error("the checkpoint's integrator internals are longer than expected");
  if (body_contacts_ && !record.contact_cache.empty()) body_contacts_->restore(record.contact_cache);
  initial_energy_content_ = record.initial_energy_content;
  resume_ = record;
  next_checkpoint_time_ = next_checkpoint_after(state_.t);
}

void Simulator::restore_result(RunResult& result) const {
  result.stats.accepted_steps = resume_->step;
  result.stats.rejected_steps = resume_->rejected_steps;
  result.stats.rhs_evaluations = resume_->rhs_evaluations;
  result.stats.final_time = resume_->time;
  result.samples = resume_->sample_rows;
  result.initial_energy = resume_->initial_energy;
  result.final_energy = resume_->final_energy;
}

bool Simulator::checkpoint_boundary(Recorder* recorder, RunResult& result, std::int64_t step, double h_next) {
  const bool interrupted = checkpoint_policy_.interrupt != nullptr && *checkpoint_policy_.interrupt != 0;
  const bool due = state_.t >= next_checkpoint_time_;
  if (!interrupted && !due) return false;

  // Everything the rest of the run depends on (sim/checkpoint.hpp).
  if (recorder != nullptr) {
    output::CheckpointRecord record;
    record.time = state_.t;
    record.state.assign(state_.y.data(), state_.y.data() + state_.y.size());
    record.sample_rows = result.samples;
    record.solver_rows = step;
    record.step = step;
    record.rejected_steps = result.stats.rejected_steps;
    record.rhs_evaluations = result.stats.rhs_evaluations;
    record.h_next = h_next;
    record.initial_energy = result.initial_energy;
    record.final_energy = result.final_energy;
    record.initial_energy_content = initial_energy_content_;
    record.next_checkpoint_time = next_checkpoint_after(state_.t);
    record.integrator = settings_.integrator;
    integrators::InternalsArchive archive;
    integrator_->save_internals(archive);
    record.integrator_internals = archive.values();
    if (body_contacts_) record.contact_cache = body_contacts_->save();
    recorder->checkpoint(record);
  }
  if (due) next_checkpoint_time_ = next_checkpoint_after(state_.t);
  if (!interrupted) return false;

  result.status = output::RunStatus::kInterrupted;
  result.exit_code = ExitCode::kInterrupted;
  result.reason = "interrupted by a signal at t = " + format_number(state_.t) + " s (step " + std::to_string(step) +
                  ", " + std::to_string(result.samples) + " samples); a checkpoint was written";
  result.stats.final_time = state_.t;
  return true;
}

}  // namespace physim::sim
