#include "resume.hpp"

#include "commands.hpp"
#include "physim/core/errors.hpp"
#include "physim/core/sha256.hpp"
#include "physim/core/status.hpp"
#include "physim/core/version.hpp"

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

}  // namespace physim::app
