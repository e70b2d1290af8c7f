#include "physim/sim/scene_settings.hpp"

namespace physim::sim {

SimulationSettings settings_from_scene(const scene::SceneDesc& scene, int threads) {
  SimulationSettings settings;
  const scene::SolverDesc& solver = scene.solver;
  settings.integrator = solver.integrator;
  switch (solver.adaptive) {
    case scene::AdaptiveMode::kNone: settings.control = StepControl::kFixed; break;
    case scene::AdaptiveMode::kDoubling: settings.control = StepControl::kDoubling; break;
    case scene::AdaptiveMode::kEmbedded: settings.control = StepControl::kEmbedded; break;
  }
  settings.dt = solver.dt;
  settings.dt_given = solver.dt_given;
  settings.rtol = solver.rtol;
  settings.atol = solver.atol;
  settings.dt_min = solver.dt_min;
  settings.dt_max = solver.dt_max;
  settings.extrapolate = solver.extrapolate;
  settings.substeps = solver.substeps;
  settings.iterations = solver.iterations;
  settings.contact_iterations = solver.contact_iterations;
  settings.rate = scene.output.rate;
  settings.duration = scene.duration;
  settings.threads = threads;
  return settings;
}

}  // namespace physim::sim
