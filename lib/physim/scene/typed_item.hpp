#pragma once
/// Items of the typed lists (`constraints`, `interactions`): mappings whose
/// `type` chooses the keys they may have (private to scene/).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "physim/scene/scene_keys.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

/// What a typed list calls its items, and what they may be.
struct TypedList {
  std::string_view noun;            ///< "constraint": "unknown constraint type 'x'"
  std::string_view with_article;    ///< "a constraint": "expected a constraint mapping"
  std::string_view example;         ///< the hint for an item that is no mapping
  std::vector<std::string_view> types;  ///< the known types, in the order hints list them
  const KeyTable& (*keys)(std::string_view type);  ///< the keys of an item of that type
};

/// Reads the item at `item_path` of a typed list: peeks at its `type` to choose
/// the key table, then reads the mapping. Reports an item that is not a
/// mapping, a missing, empty or non-string type (MapReader's messages), and an
/// unknown type with a did-you-mean; then returns nothing. Else returns the
/// item's reader, and its type in `type`.
std::optional<MapReader> read_typed_item(DiagnosticSink& sink, const YAML::Node& item, const std::string& item_path,
                                         const TypedList& list, std::string& type);

}  // namespace physim::scene
