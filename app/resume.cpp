#include "resume.hpp"

#include "commands.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/format.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/status.hpp"
#include "physim/core/version.hpp"
#include "physim/output/checksums.hpp"

namespace physim::app {
namespace {

constexpr std::string_view kPartialSuffix = ".partial";

std::string joined(const std::vector<std::string>& overrides) {
  if (overrides.empty()) return "none";
  std::string text;
  for (const std::string& o : overrides) text += (text.empty() ? "--set " : " --set ") + o;
  return text;
}

int usage(const std::string& message) {
  print_error(message);
  return to_int(ExitCode::kUsage);
}

}  // namespace

int load_resume_point(const std::string& partial_path, const scene::SceneDesc& scene,
                      output::ResumePoint& point, std::string& final_path) {
  const std::string& p = partial_path;
  if (p.size() <= kPartialSuffix.size() || p.compare(p.size() - kPartialSuffix.size(), kPartialSuffix.size(), kPartialSuffix) != 0) {
    return usage("--resume '" + p + "': expected the OUT.h5.partial file of an interrupted run");
  }
  final_path = p.substr(0, p.size() - kPartialSuffix.size());
  try {
    // Every dataset must read back whole and match its checksums: a changed
    // byte in the checkpoint or the rows it covers would otherwise continue
    // into a "complete" file that is silently wrong.
    const output::VerifyReport report = output::verify_file(p);
    if (const auto bad = report.corrupt(); !bad.empty()) {
      print_error("cannot resume '" + p + "': it is corrupt, " + std::to_string(bad.size()) +
                  " dataset(s) fail to read back (" + output::describe_corruption(report) +
                  "); `physim info --verify " + p + "` lists them; start the run again without --resume");
      return to_int(ExitCode::kIo);
    }
    point = output::read_resume_point(p);
  } catch (const IoError& e) {
    print_error(e.what());
    return to_int(ExitCode::kIo);
  }

  const std::string prefix = "cannot resume '" + p + "': ";
  if (point.status == "failed") {
    return usage(prefix + "its run failed (see `physim info " + p + "`); resuming would fail the same way");
  }
  if (!point.has_checkpoint) {
    return usage(prefix + "it has no checkpoint (the run stopped before its first one; --checkpoint-every "
                 "adds periodic ones); run the scene again without --resume");
  }
  const std::string sha = sha256_hex(scene.source_text);
  if (point.scene_sha256 != sha) {
    return usage(prefix + "it was written for another scene text (sha256 " + point.scene_sha256 + ", '" +
                 scene.source_path + "' has " + sha + "); resume with the scene file it was started with");
  }
  if (point.overrides != scene.overrides) {
    return usage(prefix + "it was started with overrides " + joined(point.overrides) + ", not " +
                 joined(scene.overrides) + "; give the same --set options");
  }
  if (point.physim_version != kVersion || point.compiler != kCompiler) {
    return usage(prefix + "it was written by physim " + point.physim_version + " (" + point.compiler +
                 "), this is " + kVersion + " (" + kCompiler +
                 "); a bit-identical continuation needs the same build: start the run again");
  }
  const output::CheckpointRecord& c = point.checkpoint;
  if (point.file_sample_rows < c.sample_rows || point.file_solver_rows < c.solver_rows) {
    print_error(prefix + "the file holds " + std::to_string(point.file_sample_rows) + " samples and " +
                std::to_string(point.file_solver_rows) + " solver rows, fewer than its checkpoint covers (" +
                std::to_string(c.sample_rows) + ", " + std::to_string(c.solver_rows) + "): it is damaged");
    return to_int(ExitCode::kIo);
  }
  return 0;
}

std::string shell_quote(const std::string& text) {
  const bool safe = !text.empty() && text.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,+-@%") ==
                                         std::string::npos;
  if (safe) return text;
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string continue_command(const RunOptions& given, const std::string& partial) {
  std::string command = "physim run " + shell_quote(given.scene_path);
  const auto add = [&](const std::string& option, const std::string& value) {
    command += " " + option + " " + shell_quote(value);
  };
  const bool sweep_point = !given.sweep.empty();
  if (sweep_point) {
    add("--sweep", given.sweep);
    add("--index", std::to_string(given.index));
  } else {
    for (const std::string& o : given.overrides) add("--set", o);
  }
  if (!given.frames_dir.empty()) add("--frames", given.frames_dir);
  if (given.checkpoint_every >= 0.0) add("--checkpoint-every", format_number(given.checkpoint_every));
  if (given.threads != 0) add("--threads", std::to_string(given.threads));
  if (given.flush_interval != RunOptions{}.flush_interval) add("--flush-interval", format_number(given.flush_interval));
  if (given.progress_interval != RunOptions{}.progress_interval) {
    add("--progress-interval", format_number(given.progress_interval));
  }
  if (!given.max_memory.empty()) add("--max-memory", given.max_memory);
  if (!given.summary_json.empty()) add("--summary-json", given.summary_json);
  if (given.quiet) command += " -q";
  if (!sweep_point) add("--resume", partial);
  return command;
}

int adopt_stored_options(RunOptions& options) {
  if (options.resume.empty() || (!options.overrides.empty() && options.checkpoint_every >= 0.0)) return 0;
  output::ResumePoint point;
  try {
    point = output::read_resume_point(options.resume);
  } catch (const IoError&) {
    return 0;  // load_resume_point reports it, after the checksums
  }
  if (options.overrides.empty() && options.sweep.empty()) options.overrides = point.overrides;
  if (options.checkpoint_every < 0.0) options.checkpoint_every = point.checkpoint_every;
  return 0;
}

}  // namespace physim::app
