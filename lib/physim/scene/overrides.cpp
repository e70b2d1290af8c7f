#include "physim/scene/overrides.hpp"

#include <charconv>

#include "physim/core/errors.hpp"
#include "physim/scene/did_you_mean.hpp"
#include "physim/scene/scene_keys.hpp"

namespace physim::scene {

namespace {

/// One key of an override path and the list selectors after it: `particles[0]`.
struct PathStep {
  std::string key;
  std::vector<std::string> selectors;
};

/// A split and parsed "PATH=VALUE".
struct ParsedOverride {
  std::string text;
  std::vector<PathStep> steps;
  YAML::Node value;
};

[[noreturn]] void fail(const std::string& text, const std::string& message) {
  throw UsageError("--set " + text + ": " + message);
}

std::vector<PathStep> parse_path(const std::string& text, const std::string& path) {
  const std::string form =
      "malformed path '" + path +
      "' (expected keys separated by '.', each optionally followed by [index] or [name], "
      "e.g. particles[0].mass)";
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (true) {
    // A key: everything up to '.', '[' or the end.
    PathStep step;
    while (i < path.size() && path[i] != '.' && path[i] != '[' && path[i] != ']') step.key += path[i++];
    if (step.key.empty()) fail(text, form);

    // Its selectors: [something] repeated.
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) fail(text, form);
      step.selectors.push_back(path.substr(i + 1, close - i - 1));
      i = close + 1;
    }
    steps.push_back(std::move(step));
    if (i == path.size()) return steps;
    if (path[i] != '.') fail(text, form);
    ++i;
  }
}

ParsedOverride parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) fail(text, "expected PATH=VALUE, e.g. --set solver.dt=1.0e-4");
  ParsedOverride parsed;
  parsed.text = text;
  parsed.steps = parse_path(text, text.substr(0, eq));
  try {
    parsed.value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail(text, "the value is not valid YAML (" + e.msg + ")");
  }
  return parsed;
}

/// The value of the first `key` in the mapping `map`, or an undefined node.
YAML::Node lookup(const YAML::Node& map, const std::string& key) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

std::string quoted_place(const std::string& path) {
  return path.empty() ? "at the top level" : "in '" + path + "'";
}

/// The index `selector` picks in the list `list` (at `path`, items keyed by
/// `items`, which may be null).
std::size_t resolve_selector(const std::string& text, const YAML::Node& list,
                             const std::string& path, const std::string& selector,
                             const KeyTable* items) {
  const std::size_t count = list.size();
  const bool negative = selector.front() == '-';
  const std::string digits = negative ? selector.substr(1) : selector;
  const bool numeric =
      !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;

  // An index.
  if (numeric) {
    std::size_t index = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
    if (negative || ec != std::errc() || end != digits.data() + digits.size() || index >= count) {
      const std::string range =
          count == 0 ? "'" + path + "' is empty"
                     : "'" + path + "' has " + std::to_string(count) + " item" +
                           (count == 1 ? "" : "s") + " (0 to " + std::to_string(count - 1) + ")";
      fail(text, "index " + selector + " out of range: " + range);
    }
    return index;
  }

  // A name, where items have names (falling back to the default "p<index>").
  if (items == nullptr || items->find("name") == nullptr) {
    fail(text, "items of '" + path + "' have no names: select one by index, e.g. " + path + "[0]");
  }
  std::vector<std::string> names;
  for (std::size_t k = 0; k < count; ++k) {
    const YAML::Node item = list[k];
    const YAML::Node name = item.IsMap() ? lookup(item, "name") : YAML::Node();
    names.push_back(name.IsDefined() && name.IsScalar() ? name.Scalar() : std::string("p") + std::to_string(k));
    if (names.back() == selector) return k;
  }
  const std::vector<std::string_view> views(names.begin(), names.end());
  fail(text, "no item named '" + selector + "' in '" + path + "'" + did_you_mean(selector, views));
}

/// The key table of an item of the list described by `spec`.
const KeyTable* item_table(const KeySpec& spec, const YAML::Node& item) {
  if (spec.child == &kInteractionKeys && item.IsMap()) {
    const YAML::Node type = lookup(item, "type");
    return &interaction_keys(type.IsDefined() && type.IsScalar() ? type.Scalar() : "");
  }
  if (spec.child == &kConstraintKeys && item.IsMap()) {
    const YAML::Node type = lookup(item, "type");
    return &constraint_keys(type.IsDefined() && type.IsScalar() ? type.Scalar() : "");
  }
  if (spec.child == &kFieldKeys && item.IsMap()) {
    const YAML::Node type = lookup(item, "type");
    return &field_keys(type.IsDefined() && type.IsScalar() ? type.Scalar() : "");
  }
  return spec.child;
}

void apply_one(YAML::Node& root, const ParsedOverride& o, std::vector<OverrideOrigin>& origins) {
  YAML::Node node;
  node.reset(root);  // CAUTION: Node::operator= would overwrite the tree; reset() rebinds
  const KeyTable* table = &kSceneKeys;
  std::string path;

  for (std::size_t i = 0; i < o.steps.size(); ++i) {
    const PathStep& step = o.steps[i];
    const bool last_step = i + 1 == o.steps.size();

    // The key must be one the format knows, in a mapping.
    if (table == nullptr || !node.IsMap()) fail(o.text, "'" + path + "' is not a mapping");
    const KeySpec* spec = table->find(step.key);
    if (spec == nullptr) {
      fail(o.text, "unknown key '" + step.key + "' " + quoted_place(path) +
                       did_you_mean(step.key, table->supported_names()));
    }
    if (!spec->supported) {
      fail(o.text, "'" + step.key + "' is not supported by this version of physim");
    }
    path = path.empty() ? step.key : path + "." + step.key;
    if (last_step && step.selectors.empty()) {
      node[step.key] = o.value;
      origins.push_back({o.text, path});
      return;
    }

    // Descend into the key, creating a missing solver/output mapping.
    YAML::Node child = lookup(node, step.key);
    if (!child.IsDefined()) {
      if (!step.selectors.empty()) fail(o.text, "'" + path + "' is not in the scene");
      if (spec->shape != KeyShape::kMapping) fail(o.text, "'" + path + "' is not a mapping");
      node[step.key] = YAML::Node(YAML::NodeType::Map);
      child.reset(lookup(node, step.key));
    }
    table = spec->shape == KeyShape::kMapping ? spec->child : nullptr;

    // Then into the selected list items.
    for (std::size_t j = 0; j < step.selectors.size(); ++j) {
      if (!child.IsSequence()) fail(o.text, "'" + path + "' is not a list");
      const KeyTable* items = j == 0 && spec->shape == KeyShape::kList ? spec->child : nullptr;
      const std::size_t index = resolve_selector(o.text, child, path, step.selectors[j], items);
      path = indexed(path, index);
      if (last_step && j + 1 == step.selectors.size()) {
        child[index] = o.value;
        origins.push_back({o.text, path});
        return;
      }
      YAML::Node item = child[index];
      table = items != nullptr ? item_table(*spec, item) : nullptr;
      child.reset(item);
    }
    node.reset(child);
  }
}

}  // namespace

void check_override_syntax(const std::string& text) { parse_override(text); }

std::vector<OverrideOrigin> apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides) {
  std::vector<OverrideOrigin> origins;
  for (const std::string& text : overrides) apply_one(root, parse_override(text), origins);
  return origins;
}

}  // namespace physim::scene
