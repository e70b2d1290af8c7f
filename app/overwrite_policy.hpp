#pragma once
/// What a run may replace (app/README.md "Running on a farm"):
/// - a complete physim output, its `.xmf` sidecar and its frames: replaced by
///   a new run of it (removed when the new run starts, once it holds the lock,
///   so that a failed re-run never leaves the previous result beside its own
///   `.partial` looking current);
/// - a `.partial` without a checkpoint (a dead run's, which cannot be
///   resumed): removed;
/// - a resumable (checkpointed) `.partial`, the scene file itself, and any
///   file that is not a physim output: never, without `--force`;
/// - with `--no-clobber`: nothing at all (a resumed run continues its own file).
/// A directory in the way is an I/O error whatever the flags.
#include <string>

namespace physim::app {

enum class Clobber { kPolicy, kForce, kNever };

/// The files one run writes.
struct RunFiles {
  std::string output;      ///< OUT.h5
  std::string partial;     ///< OUT.h5.partial
  std::string sidecar;     ///< OUT.xmf
  std::string frames_dir;  ///< empty: no frames
};

/// Checks `files` against the policy before anything is removed. `resuming`:
/// the `.partial` is the run's own and is continued. Returns 0, or the exit
/// code (2: refused, 4: a directory in the way) with `message` set.
int check_overwrite(const RunFiles& files, const std::string& scene_path, Clobber clobber, bool resuming,
                    std::string& message);

/// Removes what the previous run of these files left (OUT.h5, OUT.xmf, a
/// stale `.partial` when not `resuming`, and physim frame files in
/// frames_dir, never other files). Call it holding the lock, after
/// check_overwrite(). Returns 0, or 4 with `message` set.
int remove_previous_run(const RunFiles& files, bool resuming, std::string& message);

/// Removes the frame files of an earlier run from `dir` (frame_NNNNNN.png, its
/// passes frame_NNNNNN.PASS.png, frame_NNNNNN.exr and their unfinished
/// `.partial` files); other files stay. Returns 0, or 4 with `message` set.
int remove_physim_frames(const std::string& dir, std::string& message);

/// True for the name of a frame file physim writes (see remove_physim_frames).
bool is_physim_frame_name(const std::string& file_name);

}  // namespace physim::app
