#include "exit_summary.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <utility>

#include "json_writer.hpp"
#include "physim/core/errors.hpp"
#include "physim/sim/resources.hpp"

namespace physim::app {
namespace {

std::string& failure_slot() {
  static std::string reason;
  return reason;
}

/// Prepared summaries, by signal number; the paths as C strings for the handler.
struct SignalSummaries {
  std::array<std::string, 65> text;
  std::string target;
  std::string partial;
};

SignalSummaries& signal_summaries() {
  static SignalSummaries s;
  return s;
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

void prepare_signal_summaries(const std::string& target, const std::string& scene, const std::string& output) {
  SignalSummaries& s = signal_summaries();
  s.target = target;
  s.partial = target + ".partial";
  if (target.empty()) return;
  for (const auto& [number, name] : {std::pair{SIGINT, "SIGINT"}, std::pair{SIGTERM, "SIGTERM"},
                                     std::pair{SIGHUP, "SIGHUP"}, std::pair{SIGUSR1, "SIGUSR1"}}) {
    EarlyExit exit;
    exit.exit_code = 128 + number;
    exit.reason = std::string("killed by a repeated ") + name + " before its checkpoint; '" + output +
                  ".partial' holds the samples of its last flush";
    exit.output = output + ".partial";
    exit.scene = scene;
    exit.wall_seconds = std::nan("");
    exit.measured = false;
    s.text[static_cast<std::size_t>(number)] = early_summary_json(exit) + '\n';
  }
}

void write_signal_summary(int signal_number) noexcept {
  SignalSummaries& s = signal_summaries();
  if (signal_number <= 0 || signal_number >= static_cast<int>(s.text.size()) || s.target.empty()) return;
  const std::string& text = s.text[static_cast<std::size_t>(signal_number)];
  if (text.empty()) return;
  if (s.target == "-") {
    write_all(STDOUT_FILENO, text);
    return;
  }
  // A regular file through its .partial and a rename, like write_summary_text().
  struct stat info {};
  const bool special = stat(s.target.c_str(), &info) == 0 && !S_ISREG(info.st_mode);
  const char* path = special ? s.target.c_str() : s.partial.c_str();
  const int fd = open(path, O_WRONLY | O_CREAT | (special ? 0 : O_TRUNC) | O_CLOEXEC, 0644);
  if (fd < 0) return;
  write_all(fd, text);
  close(fd);
  if (!special) rename(s.partial.c_str(), s.target.c_str());
}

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
  json.key("peak_memory_bytes").value(exit.measured ? sim::peak_resident_bytes() : unknown);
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
