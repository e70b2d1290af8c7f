#pragma once
// Runs inline YAML scenes through the loader, build_model and the Simulator,
// keeping every sample, solver row and collision event.
#include <string>
#include <vector>

#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/scene_settings.hpp"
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

/// The Simulator settings `physim run` derives from a scene, on one thread.
inline sim::SimulationSettings settings_of(const scene::SceneDesc& scene) {
  return sim::settings_from_scene(scene, 1);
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
