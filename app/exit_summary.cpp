#include "exit_summary.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "json_writer.hpp"
#include "physim/core/errors.hpp"
#include "physim/sim/resources.hpp"

namespace physim::app {
namespace {

std::string& failure_slot() {
  static std::string reason;
  return reason;
}

}  // namespace

void remember_failure(const std::string& message) {
  if (failure_slot().empty()) failure_slot() = message;
}

const std::string& remembered_failure() { return failure_slot(); }

const char* summary_status(int exit_code) {
  if (exit_code == 0) return "complete";
  if (exit_code == 75) return "interrupted";
  return "failed";
}

std::string early_summary_json(const EarlyExit& exit) {
  const double unknown = std::nan("");
  JsonWriter json;
  json.begin_object().key("status").value(summary_status(exit.exit_code)).key("exit_code").value(exit.exit_code);
  json.key("output");
  if (exit.output.empty()) json.null(); else json.value(exit.output);
  json.key("scene").value(exit.scene);
  for (const char* key : {"integrator", "adaptive"}) json.key(key).null();
  for (const char* key : {"dt", "threads", "accepted_steps", "rejected_steps", "rhs_evaluations", "samples",
                          "final_time"}) {
    json.key(key).value(unknown);
  }
  json.key("wall_seconds").value(exit.wall_seconds);
  for (const char* key : {"initial_energy", "final_energy", "relative_energy_drift", "estimated_memory_bytes",
                          "estimated_output_bytes"}) {
    json.key(key).value(unknown);
  }
  json.key("peak_memory_bytes").value(sim::peak_resident_bytes());
  json.key("failure_reason").value(exit.reason.empty() ? std::string("exit code ") + std::to_string(exit.exit_code)
                                                      : exit.reason);
  json.end_object();
  return json.str();
}

void write_usage_error_summary(int argc, char** argv, const std::string& message) {
  if (argc < 2 || std::string_view(argv[1]) != "run") return;
  std::string target;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--summary-json" && i + 1 < argc) target = argv[i + 1];
    else if (arg.rfind("--summary-json=", 0) == 0) target = std::string(arg.substr(15));
  }
  if (target.empty()) return;
  EarlyExit exit;
  exit.exit_code = 2;
  exit.reason = message;
  try {
    write_summary_text(target, early_summary_json(exit));
  } catch (const IoError&) {
  }
}

void write_summary_text(const std::string& target, const std::string& text) {
  if (target.empty()) return;
  if (target == "-") {
    std::cout << text << '\n' << std::flush;
    return;
  }
  // A terminal, a pipe or /dev/stderr is written as it is; a file through a rename.
  std::error_code status_error;
  const auto type = std::filesystem::status(target, status_error).type();
  if (type != std::filesystem::file_type::not_found && type != std::filesystem::file_type::regular) {
    std::ofstream file(target, std::ios::binary);
    file << text << '\n';
    file.flush();
    if (!file) throw IoError("cannot write summary '" + target + "': " + std::strerror(errno));
    return;
  }
  const std::string partial = target + ".partial";
  {
    std::ofstream file(partial, std::ios::binary | std::ios::trunc);
    if (!file) throw IoError("cannot write summary '" + target + "': " + std::strerror(errno));
    file << text << '\n';
    file.flush();
    if (!file) {
      const int error = errno;
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw IoError("cannot write summary '" + target + "': " + std::strerror(error));
    }
  }
  std::error_code error;
  std::filesystem::rename(partial, target, error);
  if (error) {
    std::filesystem::remove(partial, error);
    throw IoError("cannot write summary '" + target + "': " + error.message());
  }
}

}  // namespace physim::app
