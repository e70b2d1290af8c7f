#include "overwrite_policy.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <vector>

#include "physim/core/errors.hpp"
#include "physim/core/status.hpp"
#include "physim/output/checkpoint_io.hpp"
#include "physim/output/trajectory_writer.hpp"

namespace physim::app {
namespace {

namespace fs = std::filesystem;

bool exists(const std::string& path) {
  std::error_code error;
  return fs::symlink_status(path, error).type() != fs::file_type::not_found && !error;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  return fs::equivalent(a, b, error) && !error;
}

bool is_physim_output(const std::string& path) {
  try {
    output::read_trajectory_info(path);
    return true;
  } catch (const IoError&) {
    return false;
  }
}

/// A sidecar physim writes: XDMF whose data are in HDF5 files.
bool is_physim_sidecar(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.rfind("<?xml", 0) == 0 && head.find("<Xdmf") != std::string::npos &&
         head.find("Format=\"HDF\"") != std::string::npos;
}

int refuse(std::string& message, const std::string& text) {
  message = text;
  return to_int(ExitCode::kUsage);
}

}  // namespace

bool is_physim_frame_name(const std::string& name) {
  constexpr std::string_view kPrefix = "frame_";
  if (name.rfind(kPrefix, 0) != 0) return false;
  std::size_t i = kPrefix.size();
  const std::size_t digits_start = i;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
  if (i - digits_start < 6) return false;
  std::string rest = name.substr(i);
  if (rest.size() > 8 && rest.compare(rest.size() - 8, 8, ".partial") == 0) rest.resize(rest.size() - 8);
  if (rest == ".png" || rest == ".exr") return true;
  // A pass: ".depth.png", ".alpha.png", ...
  if (rest.size() < 6 || rest[0] != '.' || rest.compare(rest.size() - 4, 4, ".png") != 0) return false;
  for (std::size_t k = 1; k + 4 < rest.size(); ++k) {
    if (!std::islower(static_cast<unsigned char>(rest[k])) && rest[k] != '_') return false;
  }
  return true;
}

int check_overwrite(const RunFiles& files, const std::string& scene_path, Clobber clobber, bool resuming,
                    std::string& message) {
  // A directory in the way: the run could not finish whatever the flags.
  for (const std::string* path : {&files.output, &files.partial, &files.sidecar}) {
    std::error_code error;
    if (fs::is_directory(*path, error)) {
      message = "cannot create '" + *path + "': Is a directory";
      return to_int(ExitCode::kIo);
    }
  }
  const std::string force_hint = "; pass --force to replace it, or choose another -o";

  // The scene itself, under any of the names the run writes.
  for (const std::string* path : {&files.output, &files.partial, &files.sidecar}) {
    if (exists(*path) && same_file(*path, scene_path) && clobber != Clobber::kForce) {
      return refuse(message, "'" + *path + "' is the scene file '" + scene_path +
                                 "': the run would replace it with its output" + force_hint);
    }
  }

  if (clobber == Clobber::kNever) {
    for (const std::string* path : {&files.output, &files.sidecar}) {
      if (exists(*path)) return refuse(message, "'" + *path + "' exists and --no-clobber replaces nothing");
    }
    if (!resuming && exists(files.partial)) {
      return refuse(message, "'" + files.partial + "' exists and --no-clobber replaces nothing");
    }
    if (!resuming && !files.frames_dir.empty()) {
      std::error_code error;
      for (const auto& entry : fs::directory_iterator(files.frames_dir, error)) {
        if (is_physim_frame_name(entry.path().filename().string())) {
          return refuse(message, "'" + files.frames_dir + "' holds frames of an earlier run (" +
                                     entry.path().filename().string() + ") and --no-clobber replaces nothing");
        }
      }
    }
    return 0;
  }
  if (clobber == Clobber::kForce) return 0;

  if (exists(files.output) && !is_physim_output(files.output)) {
    return refuse(message, "'" + files.output + "' exists and is not a physim output" + force_hint);
  }
  if (exists(files.sidecar) && !is_physim_sidecar(files.sidecar)) {
    return refuse(message, "'" + files.sidecar + "' exists and is not the XDMF sidecar physim writes" + force_hint);
  }
  if (!resuming && exists(files.partial)) {
    output::ResumePoint point;
    try {
      point = output::read_resume_point(files.partial);
    } catch (const IoError&) {
      // Not readable as a physim file: a dead run's file killed while it was
      // being created is never left under this name (it is created as
      // .partial.creating), so this is someone else's file.
      return refuse(message, "'" + files.partial + "' exists and is not a physim output" + force_hint);
    }
    if (point.has_checkpoint && point.status != "failed" && point.status != "complete") {
      return refuse(message, "'" + files.partial + "' is an interrupted run with a checkpoint (status " +
                                 point.status + ", t = " + std::to_string(point.checkpoint.time) +
                                 " s): continue it with --resume " + files.partial +
                                 ", or pass --force to discard it and start again");
    }
  }
  return 0;
}

int remove_physim_frames(const std::string& dir, std::string& message) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) return 0;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (!is_physim_frame_name(entry.path().filename().string())) continue;
    std::error_code removed;
    fs::remove(entry.path(), removed);
    if (removed) {
      message = "cannot remove the earlier frame '" + entry.path().string() + "': " + removed.message();
      return to_int(ExitCode::kIo);
    }
  }
  if (error) {
    message = "cannot list '" + dir + "': " + error.message();
    return to_int(ExitCode::kIo);
  }
  return 0;
}

int remove_previous_run(const RunFiles& files, bool resuming, std::string& message) {
  // The sidecar first: a kill in between leaves a trajectory without its sidecar, not the reverse.
  std::vector<std::string> stale = {files.sidecar, files.output};
  if (!resuming) stale.push_back(files.partial);
  for (const std::string& path : stale) {
    std::error_code error;
    fs::remove(path, error);
    if (error) {
      message = "cannot remove the earlier '" + path + "': " + error.message();
      return to_int(ExitCode::kIo);
    }
  }
  if (!resuming && !files.frames_dir.empty()) return remove_physim_frames(files.frames_dir, message);
  return 0;
}

}  // namespace physim::app
