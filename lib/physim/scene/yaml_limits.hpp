#pragma once
/// Private to scene/: the limits that keep hostile YAML from exhausting the
/// stack, the memory or the time of the loader (yaml-cpp 0.7's known traps).
///
/// - Size: a scene file above kMaxSceneBytes is refused before it is read
///   (yaml-cpp's tree takes about 80 bytes of memory per byte of text, see
///   sim/resources.hpp), and a read stops there for pipes and devices too
///   (`physim validate /dev/zero` ends).
/// - Nesting: yaml-cpp 0.7 stops its recursive parser at depth 2000 with
///   DeepRecursion, whose message is "bad file"; the loader reports it as a
///   nesting error at its place. Scenes nest five levels deep.
/// - Aliases: `&a [x, x]`, `&b [*a, *a]`, ... share one subtree in yaml-cpp but
///   every walk over the tree expands them: ten levels of ten make 10^10 nodes
///   from 300 bytes (the "billion laughs"). The loader counts the nodes a walk
///   would visit, aliases expanded, and refuses the document past a budget of
///   kNodesPerByte nodes per byte of text (plus a constant): without aliases a
///   node takes at least one byte, so no alias-free file ever reaches it.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

#include "physim/scene/scene_size.hpp"

namespace physim::scene {

inline constexpr std::size_t kMaxSceneBytes = 32u * 1024u * 1024u;
inline constexpr std::size_t kNodesPerByte = 2;
inline constexpr std::size_t kNodeBudgetBase = 1024;

/// The node budget of a document of `text_bytes` bytes.
inline std::size_t node_budget(std::size_t text_bytes) { return kNodesPerByte * text_bytes + kNodeBudgetBase; }

/// Counts the nodes of `root` as a walk visits them (aliases expanded),
/// iteratively, stopping once `budget` is passed. Returns the count (at most
/// budget + 1) and, when past the budget, the node where it was passed.
std::size_t count_nodes(const YAML::Node& root, std::size_t budget, YAML::Mark& where);

/// What the generators and lists of the tree `root` will make (scene_size.hpp).
SceneCounts count_scene(const YAML::Node& root);

}  // namespace physim::scene
