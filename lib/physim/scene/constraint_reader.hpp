#pragma once
/// Reading and checking `constraints:` and the solver's constraint keys
/// (private to scene/; called by the SceneValidator of scene_loader.cpp).
#include <functional>
#include <string>
#include <vector>

#include "physim/scene/rigid_body_reader.hpp"
#include "physim/scene/scene_desc.hpp"
#include "physim/scene/yaml_reader.hpp"

namespace physim::scene {

/// A constraint must hold at t = 0 within this fraction of its length scale
/// (radius, length; 1 m for planes and pins, or the distance to their point if
/// larger), and its velocity constraint C' = 0 within this fraction of
/// max(1 m/s, the particle's speed). 1e-6 admits positions typed to about seven
/// significant digits; whatever remains is removed by the feedback (or the
/// projection) in the first few feedback time constants.
inline constexpr double kStartTolerance = 1.0e-6;

/// Resolves a particle reference (name or index) at `path`; -1 after reporting.
using ParticleResolver =
    std::function<int(const YAML::Node& ref, const YAML::Mark& mark, const std::string& path)>;

/// Reads `solver.constraint_feedback` and `solver.constraint_projection`.
/// "[x, y, z]" with 9 significant digits: a point or axis in a diagnostic.
std::string format_vec3(const Vec3& v);

void read_constraint_solver_keys(DiagnosticSink& sink, MapReader& solver, SolverDesc& out);

/// Reads the `constraints` list at `path` into desc.constraints; particles
/// (desc.particles) must be read already. `position_ok[i]`: particle i has a
/// valid position, so geometry can be checked against it. A pin's `particle`
/// and a distance's ends may be rigid-body points {body, anchor} (`bodies`,
/// read before).
void read_constraints(DiagnosticSink& sink, const Field& field, const std::string& path,
                      const ParticleResolver& resolve, const std::vector<bool>& position_ok,
                      SceneDesc& desc, const BodyIndex& bodies);

}  // namespace physim::scene
