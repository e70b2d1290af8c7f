#pragma once
/// Where a run's frames go: they belong to the run (app/README.md "Running on
/// a farm").
/// - `--frames DIR` on the command line: DIR as given (relative to the working
///   directory, like -o);
/// - the scene's `output.frames.dir`: relative to the output file's directory,
///   so under --output-dir and beside `-o`;
/// - neither: `<OUT stem>_frames/` beside `OUT.h5` (out.h5 -> out_frames/);
/// - one point of a sweep (`run --sweep M --index I`) with a directory given
///   either way: `DIR/<OUT stem>/`, so that the points never share frames.
#include <string>

#include "physim/scene/scene_desc.hpp"

namespace physim::app {

/// The frames directory of a run writing `output_path`; `command_line_dir`
/// is --frames (empty when not given); `sweep_point`: run --sweep.
std::string resolve_frames_dir(const scene::SceneDesc& scene, const std::string& command_line_dir,
                               const std::string& output_path, bool sweep_point);

/// `out.h5` (or `out.h5.partial`) -> `out_frames`, beside it.
std::string default_frames_dir(const std::string& output_path);

}  // namespace physim::app
