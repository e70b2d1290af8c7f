#pragma once
/// Exceptions for user-facing failures outside the inner loop. The library never
/// prints and never exits: app/ maps these to messages and exit codes.
#include <stdexcept>
#include <string>
#include <vector>

namespace physim {

/// One problem found in user input, located in its source.
struct Diagnostic {
  std::string file;     ///< file name as given, or "--set" for command-line overrides
  int line = 0;         ///< 1-based; 0 when unknown
  int column = 0;       ///< 1-based; 0 when unknown
  std::string path;     ///< field path such as "particles[3].mass"; empty for syntax errors
  std::string message;  ///< what is wrong, e.g. "must be > 0 (got -1)"
  std::string hint;     ///< how to fix it; may be empty

  /// "FILE:LINE:COL: error: PATH: MESSAGE" and, when present, "\n  hint: HINT".
  std::string format() const;
};

/// Invalid scene (exit code 3): carries every problem found in one file, up to a cap.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Bad command-line usage found by the library (exit code 2), e.g. an override
/// path that names nothing.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A resource limit (exit code 6): an input too large to handle, a run that
/// would exceed the memory or the disk. The message says the limit and the size.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// File-system or HDF5 failure (exit code 4). The message names the path.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace physim
