#pragma once
/// Reading `fields:` (private to scene/; called by the SceneValidator of
/// scene_loader.cpp). The keys of each field type are tables here too.
#include <string>

#include "physim/scene/scene_desc.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

/// Reads the `fields` list at `path` into desc.fields.
void read_fields(DiagnosticSink& sink, const Field& field, const std::string& path, SceneDesc& desc);

}  // namespace physim::scene
