#include "physim/sim/scene_settings.hpp"

namespace physim::sim {

SimulationSettings settings_from_scene(const scene::SceneDesc& scene, int threads) {
  SimulationSettings settings;
  static_cast<integrators::SolverOptions&>(settings) = scene.solver;
  settings.rate = scene.output.rate;
  settings.duration = scene.duration;
  settings.threads = threads;
  return settings;
}

}  // namespace physim::sim
