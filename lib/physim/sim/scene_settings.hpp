#pragma once
/// The Simulator settings a scene asks for: the one mapping from the scene's
/// solver and output keys to SimulationSettings (physim run, physim study, tests).
#include "physim/scene/scene_desc.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::sim {

/// Settings from `scene`, with `threads` (>= 1) threads for the parallel passes.
SimulationSettings settings_from_scene(const scene::SceneDesc& scene, int threads);

}  // namespace physim::sim
