#pragma once
/// Status of a numerical operation (CVODE's contract) and the process exit codes.
#include <string>
#include <utility>

namespace physim {

/// Outcome of a derivative evaluation or a step, returned, never thrown, from the
/// inner loop. `kRecoverable` lets an adaptive stepper retry with a smaller step;
/// `kFatal` stops the run.
enum class StatusCode { kOk, kRecoverable, kFatal };

class Status {
 public:
  Status() = default;
  static Status ok() { return {}; }
  static Status recoverable(std::string message) {
    return Status(StatusCode::kRecoverable, std::move(message));
  }
  static Status fatal(std::string message) { return Status(StatusCode::kFatal, std::move(message)); }

  bool is_ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

/// Process exit codes, the external contract of DESIGN.md section 2.
enum class ExitCode : int {
  kSuccess = 0,
  kInternal = 1,
  kUsage = 2,
  kInvalidScene = 3,
  kIo = 4,
  kNumerical = 5,
  kResource = 6,
  kBusy = 7,  ///< another live run holds the output's lock; retry later
  kInterrupted = 75,
};

inline int to_int(ExitCode code) { return static_cast<int>(code); }

}  // namespace physim
