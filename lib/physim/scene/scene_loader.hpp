#pragma once
/// Scene loading: the only yaml-cpp user in physim.
#include <string>
#include <vector>

#include "physim/scene/scene_desc.hpp"
#include "physim/scene/scene_size.hpp"

namespace physim::scene {

/// Most diagnostics reported for one file before the loader stops collecting.
inline constexpr int kMaxDiagnostics = 50;

/// Parses YAML `text` (named `file` in diagnostics), applies `overrides`
/// ("PATH=VALUE", VALUE parsed as YAML) to the tree, then validates strictly.
/// @throws UsageError  an override is malformed or its path names nothing
/// @throws SceneError  with every problem found (up to kMaxDiagnostics)
/// `checks` (optional) run before the tree is built and before the generators
/// expand (scene_size.hpp); what they throw (ResourceError) propagates.
SceneDesc load_scene_text(const std::string& text, const std::string& file,
                          const std::vector<std::string>& overrides = {}, const LoadChecks* checks = nullptr);

/// Reads `path` and calls load_scene_text().
/// @throws IoError     the file cannot be read
/// @throws UsageError, SceneError as load_scene_text()
/// @throws ResourceError the file is above kMaxSceneBytes, or a check refuses it
SceneDesc load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {},
                          const LoadChecks* checks = nullptr);

/// True when `path` (a scene's output.path) is relative and has no ".." segment,
/// so that it stays under the directory it is resolved against.
bool output_path_is_contained(const std::string& path);

}  // namespace physim::scene
