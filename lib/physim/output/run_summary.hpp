#pragma once
/// One row of `physim sweep --collect`: how a run ended and what it measured,
/// read from its trajectory (complete or partial).
#include <cstdint>
#include <string>

#include "physim/output/trajectory_writer.hpp"

namespace physim::output {

struct RunSummary {
  TrajectoryInfo info;             ///< status, counts, times (read_trajectory_info)
  std::int64_t rejected_steps = 0;
  double initial_energy = 0.0;     ///< [J] the first sample's total energy (NaN without samples)
  double final_energy = 0.0;       ///< [J] the last sample's
};

/// @throws IoError when the file cannot be opened or is not a physim trajectory.
RunSummary read_run_summary(const std::string& path);

}  // namespace physim::output
