#pragma once
// Runs inline YAML scenes through the loader, build_model and the Simulator,
// keeping every sample, solver row and collision event.
#include <string>
#include <vector>

#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::test {

struct CollisionRun {
  sim::RunResult result;
  std::vector<double> times;
  std::vector<VectorXd> states;
  std::vector<output::Observables> observables;
  std::vector<output::SolverRow> rows;
  std::vector<sim::CollisionRecord> events;
  Model model;
};

class CollisionRecorder : public sim::Recorder {
 public:
  explicit CollisionRecorder(CollisionRun& run) : run_(run) {}
  void sample(const Model&, std::int64_t, double t, const VectorXd& y, const output::Observables& o) override {
    run_.times.push_back(t);
    run_.states.push_back(y);
    run_.observables.push_back(o);
  }
  void solver_row(const output::SolverRow& row) override { run_.rows.push_back(row); }

 private:
  CollisionRun& run_;
};

/// The Simulator settings `physim run` derives from a scene (app/commands.cpp).
inline sim::SimulationSettings settings_of(const scene::SceneDesc& scene) {
  sim::SimulationSettings settings;
  const scene::SolverDesc& solver = scene.solver;
  settings.integrator = solver.integrator;
  switch (solver.adaptive) {
    case scene::AdaptiveMode::kNone: settings.control = sim::StepControl::kFixed; break;
    case scene::AdaptiveMode::kDoubling: settings.control = sim::StepControl::kDoubling; break;
    case scene::AdaptiveMode::kEmbedded: settings.control = sim::StepControl::kEmbedded; break;
  }
  settings.dt = solver.dt;
  settings.dt_given = solver.dt_given;
  settings.rtol = solver.rtol;
  settings.atol = solver.atol;
  settings.dt_min = solver.dt_min;
  settings.dt_max = solver.dt_max;
  settings.rate = scene.output.rate;
  settings.duration = scene.duration;
  settings.threads = 1;
  return settings;
}

inline CollisionRun run_yaml(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  const scene::SceneDesc scene = scene::load_scene_text(yaml, "inline.yaml", overrides);
  CollisionRun run;
  run.model = scene::build_model(scene);
  sim::Simulator simulator(run.model, scene::initial_state(scene, run.model), settings_of(scene));
  simulator.set_collision_log(&run.events);
  CollisionRecorder recorder(run);
  run.result = simulator.run(&recorder);
  return run;
}

inline Vec3 position_of(const CollisionRun& run, std::size_t sample, Index particle) {
  return ConstParticleView(run.model.layout, run.states[sample]).x.col(particle);
}
inline Vec3 velocity_of(const CollisionRun& run, std::size_t sample, Index particle) {
  return ConstParticleView(run.model.layout, run.states[sample]).v.col(particle);
}

}  // namespace physim::test
