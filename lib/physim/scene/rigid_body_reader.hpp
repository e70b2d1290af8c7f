#pragma once
/// Reading and checking `rigid_bodies:` and the rigid-body ends of springs
/// (private to scene/; called by the SceneValidator of scene_loader.cpp).
#include <map>
#include <string>
#include <vector>

#include "physim/collision/shape_pairs.hpp"
#include "physim/scene/scene_desc.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

/// An initial orientation may differ from a unit quaternion by this much in |q|:
/// 1e-6 admits quaternions typed to about seven significant digits (cos 30 deg =
/// 0.8660254); the loader then normalises them. Anything further off is refused
/// rather than silently reinterpreted.
inline constexpr double kUnitQuaternionTolerance = 1.0e-6;

/// What the validator learnt about the bodies, for spring ends.
struct BodyIndex {
  std::map<std::string, std::size_t> by_name;
  std::vector<bool> shape_ok;     ///< the shape is known
  std::vector<bool> position_ok;  ///< position and orientation valid: anchors can be placed
};

/// Reads the `rigid_bodies` list at `path` into desc.rigid_bodies.
void read_rigid_bodies(DiagnosticSink& sink, const Field& field, const std::string& path, SceneDesc& desc,
                       BodyIndex& index);

/// Reads a spring end given as a mapping {body, anchor} at `path`: the body
/// index (-1 after reporting) and the body-frame anchor.
int read_body_end(DiagnosticSink& sink, const YAML::Node& end, const std::string& path, const SceneDesc& desc,
                  const BodyIndex& index, Vec3& anchor);

/// The world point of the body-frame `anchor` of body `body` at t = 0.
Vec3 initial_world_point(const RigidBodyDesc& body, const Vec3& anchor);

/// Refuses two shapes that may meet but have no narrow-phase function in `pairs`
/// (collision/shape_pairs.hpp): every two bodies, and each body with the
/// particles when a particle has a radius. Reported at the `shape` of the body
/// that completes the pair, once per pair of shapes. `bodies`: the
/// `rigid_bodies` list; bodies whose shape is unknown are skipped.
void check_shape_pairs(DiagnosticSink& sink, const YAML::Node& bodies, const SceneDesc& desc, const BodyIndex& index,
                       const collision::ShapePairTable& pairs);

/// With rigid bodies: refuses the integrators that assume y = [x | v]
/// (symplectic, implicit and position-based ones) and bodies that start inside
/// a plane (particle spheres collide with bodies: collision/body_contact_solver.hpp),
/// and pairs of shapes the narrow phase cannot collide (check_shape_pairs).
void check_rigid_scene(DiagnosticSink& sink, const MapReader& top, const SceneDesc& desc, const BodyIndex& index);

}  // namespace physim::scene
