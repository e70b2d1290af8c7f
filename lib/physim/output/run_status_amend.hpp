#pragma once
/// Correcting a closed trajectory's /physim status after a late failure: the
/// run wrote all its data and closed the file as `complete`, then its sidecar,
/// summary or final rename failed. The file must not claim more than is true,
/// so it is marked failed with the exit code and reason of the run.
#include <string>

#include "physim/core/status.hpp"

namespace physim::output {

/// Sets /physim @status = failed, @exit_code and @failure_reason in the
/// closed trajectory at `path`. @throws IoError with HDF5's reason.
void mark_run_failed(const std::string& path, ExitCode exit_code, const std::string& reason);

}  // namespace physim::output
