#pragma once
/// `physim run SCENE --resume OUT.h5.partial`: the checks that make a resumed
/// run the continuation of the interrupted one (sim/checkpoint.hpp).
#include <string>

#include "commands.hpp"
#include "physim/output/checkpoint_io.hpp"
#include "physim/scene/scene_desc.hpp"

namespace physim::app {

/// Reads the checkpoint of `partial_path` and checks that it belongs to
/// `scene` as loaded now: same scene text (SHA-256), same --set overrides,
/// same physim build (bit-identical continuation needs the same binary), a
/// checkpoint present and the rows it covers in the file. Sets `final_path` to
/// the path without ".partial". Returns 0, or the exit code after printing why:
/// 2 (not resumable as asked), 4 (unreadable).
int load_resume_point(const std::string& partial_path, const scene::SceneDesc& scene,
                      output::ResumePoint& point, std::string& final_path);

/// `text` as one POSIX shell word: unchanged when it has only safe characters,
/// else in single quotes (a ' inside as '\'').
std::string shell_quote(const std::string& text);

/// The command that continues an interrupted run, exactly: `given` as the user
/// gave it (before a sweep point filled it in) with --resume `partial`, or, for
/// a sweep point, the same --sweep/--index command (it resumes by itself).
std::string continue_command(const RunOptions& given, const std::string& partial);

/// --resume without --set or --checkpoint-every: takes them from the file
/// (/parameters@overrides, @checkpoint_every), so the run continues as it was
/// started. Returns 0, or the exit code after printing why.
int adopt_stored_options(RunOptions& options);

}  // namespace physim::app
