#include "physim/scene/typed_item.hpp"

#include <algorithm>

#include "physim/scene/did_you_mean.hpp"

namespace physim::scene {

std::optional<MapReader> read_typed_item(DiagnosticSink& sink, const YAML::Node& item, const std::string& item_path,
                                         const TypedList& list, std::string& type) {
  type.clear();
  if (!item.IsMap()) {
    sink.error(item.Mark(), item_path,
               "expected " + std::string(list.with_article) + " mapping, got " + describe(item),
               std::string(list.example));
    return std::nullopt;
  }

  // The type chooses the keys; peek at it before reading the mapping.
  for (auto it = item.begin(); it != item.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == "type" && it->second.IsScalar()) {
      type = it->second.Scalar();
      break;
    }
  }
  std::optional<MapReader> r(std::in_place, sink, item, item_path, list.keys(type));
  type.clear();
  if (!r->string("type", type) || type.empty()) return std::nullopt;
  if (std::find(list.types.begin(), list.types.end(), type) == list.types.end()) {
    const std::string noun(list.noun);
    sink.error(r->find("type")->mark(), r->path_of("type"),
               "unknown " + noun + " type '" + type + "'" + did_you_mean(type, list.types),
               noun + " types: " + join_names(list.types));
    return std::nullopt;
  }
  return r;
}

}  // namespace physim::scene
