#include "frames_location.hpp"

#include <filesystem>

namespace physim::app {
namespace {

namespace fs = std::filesystem;

/// `out.h5.partial` -> `out`: the run's name, without its extensions.
std::string run_stem(const std::string& output_path) {
  fs::path name = fs::path(output_path).filename();
  if (name.extension() == ".partial") name = name.stem();
  if (name.extension() == ".h5") name = name.stem();
  return name.string();
}

}  // namespace

std::string default_frames_dir(const std::string& output_path) {
  return (fs::path(output_path).parent_path() / (run_stem(output_path) + "_frames")).string();
}

std::string resolve_frames_dir(const scene::SceneDesc& scene, const std::string& command_line_dir,
                               const std::string& output_path, bool sweep_point) {
  const std::string scene_dir = scene.output.frames ? scene.output.frames->dir : std::string();
  if (command_line_dir.empty() && scene_dir.empty()) return default_frames_dir(output_path);
  // The loader allows only relative scene directories without '..'.
  fs::path dir = command_line_dir.empty() ? fs::path(output_path).parent_path() / scene_dir : fs::path(command_line_dir);
  if (sweep_point) dir /= run_stem(output_path);
  return dir.string();
}

}  // namespace physim::app
