#pragma once
/// Reading and checking `joints:` (private to scene/; called by the
/// SceneValidator of scene_loader.cpp after the rigid bodies).
#include <string>

#include "physim/scene/rigid_body_reader.hpp"
#include "physim/scene/scene_desc.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

/// Two axes of a universal joint count as orthogonal when the cosine of their
/// angle is at most this: 1e-6, axes typed to about seven significant digits
/// (as kStartTolerance, constraint_reader.hpp). The loader then makes a2
/// exactly normal to a1.
inline constexpr double kAxisOrthogonalityTolerance = 1.0e-6;

/// Reads the `joints` list at `path` into desc.joints; the rigid bodies must
/// be read already (`bodies`). Located errors: an unknown body, a joint of a
/// body with itself or of the world with itself, the world first, a missing,
/// zero or non-finite axis, axes of a universal joint that are not orthogonal,
/// an axis given to a kind that has none, initial velocities that break the
/// joint, duplicate names, and an integrator without constraint forces or
/// solver.constraint_projection (which moves particles only).
void read_joints(DiagnosticSink& sink, const Field& field, const std::string& path, SceneDesc& desc,
                 const BodyIndex& bodies);

}  // namespace physim::scene
