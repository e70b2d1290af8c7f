#include "physim/scene/yaml_limits.hpp"

#include <vector>

namespace physim::scene {

std::size_t count_nodes(const YAML::Node& root, std::size_t budget, YAML::Mark& where) {
  // Depth-first with an explicit stack: the depth of the tree never reaches the C++ stack.
  std::vector<YAML::Node> pending{root};
  std::size_t count = 0;
  while (!pending.empty()) {
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (++count > budget) {
      where = node.Mark();
      return count;
    }
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) pending.push_back(item);
    } else if (node.IsMap()) {
      for (const auto& entry : node) {
        pending.push_back(entry.first);
        pending.push_back(entry.second);
      }
    }
  }
  return count;
}

}  // namespace physim::scene
