#pragma once
/// `--summary-json` for every exit of `physim run` (app/README.md "Run
/// summaries"): a run that ends before its full summary (a usage error, an
/// invalid scene, a refused overwrite, a busy output, a resource limit, an I/O
/// error) still writes one, with the same keys, null where nothing is known,
/// `exit_code` and `failure_reason` (the message printed on stderr).
#include <string>

namespace physim::app {

/// Records `message` as the reason of the run's failure, unless one is
/// recorded already (the first error is the cause; later ones follow from it).
/// print_error() and scene diagnostics call it.
void remember_failure(const std::string& message);
/// The recorded reason; empty when none.
const std::string& remembered_failure();

/// What is known of a run that ended early.
struct EarlyExit {
  int exit_code = 0;
  std::string reason;
  std::string output;  ///< the output it would have written; empty: not known yet
  std::string scene;
  double wall_seconds = 0.0;  ///< NaN: not known (null)
  bool measured = true;       ///< false: peak_memory_bytes is null (rendered before the end)
};

/// The summary of an early exit: the keys of the full summary, null where unknown.
std::string early_summary_json(const EarlyExit& exit);

/// For a command line CLI11 rejects: when argv is `physim run ...` with
/// `--summary-json PATH` (or `--summary-json=PATH`), writes the early summary
/// of exit 2 there; errors writing it are ignored (the usage error is printed).
void write_usage_error_summary(int argc, char** argv, const std::string& message);

/// The summary of a run killed by a repeated signal (the process dies of it,
/// exit status 128 + N in a shell), rendered in advance because a signal
/// handler may not allocate: prepare_signal_summaries() once the run knows its
/// target, scene and output; write_signal_summary(N) from the handler. Stats
/// are null; failure_reason names the signal; the .partial file keeps the
/// status `running` (`physim info` then calls it dead).
void prepare_signal_summaries(const std::string& target, const std::string& scene, const std::string& output);
/// Async-signal-safe (open, write, rename, close): writes the prepared summary of
/// `signal_number`, if any. Errors are ignored: the process is about to die.
void write_signal_summary(int signal_number) noexcept;

/// "complete" for 0, "interrupted" for 75, else "failed".
const char* summary_status(int exit_code);

/// Writes `text` to `target` ("-": stdout; empty: nothing) through
/// `target.partial` and a rename, so a reader never sees half a summary.
/// @throws IoError with the system's reason.
void write_summary_text(const std::string& target, const std::string& text);

}  // namespace physim::app
