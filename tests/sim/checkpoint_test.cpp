// Checkpoints and resume (sim/checkpoint.hpp): for every integrator and every
// step control it supports, a run interrupted at a boundary and resumed from its
// checkpoint by a fresh Simulator (a new process, in effect) produces exactly
// the samples, solver rows and totals of the uninterrupted run, bit for bit.
// The oracle is the uninterrupted run itself, so the comparison is exact (==):
// any lost internal (controller memory, FSAL stage, warm start, counters) shows
// up as a differing bit or a differing derivative count.
#include <catch2/catch.hpp>
#include <csignal>
#include <optional>
#include <stdexcept>

#include "physim/integrators/registry.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/sim/simulator.hpp"

using namespace physim;

namespace {

struct Sample {
  std::int64_t step;
  double t;
  VectorXd y;
};

/// Keeps everything; raises the interrupt flag once `interrupt_after` samples are in.
class CheckpointRecorder : public sim::Recorder {
 public:
  std::vector<Sample> samples;
  std::vector<output::SolverRow> rows;
  std::vector<output::CheckpointRecord> checkpoints;
  volatile std::sig_atomic_t flag = 0;
  std::int64_t interrupt_after = -1;

  void sample(const Model&, std::int64_t step, double t, const VectorXd& y, const output::Observables&) override {
    samples.push_back({step, t, y});
  }
  void solver_row(const output::SolverRow& row) override { rows.push_back(row); }
  void tick() override {
    if (interrupt_after >= 0 && static_cast<std::int64_t>(samples.size()) >= interrupt_after) flag = 1;
  }
  void checkpoint(const output::CheckpointRecord& record) override { checkpoints.push_back(record); }
};

/// Four beads on damped springs under gravity and drag, one fixed anchor: every
/// force kind whose Jacobian implicit_euler uses, and velocity-dependent forces
/// (Verlet's predicted velocity).
scene::SceneDesc chain() {
  scene::SceneDesc s;
  s.duration = 2.0;
  s.output.rate = 20.0;
  s.gravity = Vec3(0, 0, -9.81);
  s.drag = 0.05;
  for (int i = 0; i < 5; ++i) {
    scene::ParticleDesc p;
    p.name = "bead";
    p.name += std::to_string(i);
    p.position = Vec3(0.3 * i, 0.05 * i * i, 0);
    p.mass = 0.2 + 0.1 * i;
    p.fixed = i == 0;
    s.particles.push_back(p);
    if (i > 0) s.springs.push_back({i - 1, i, 150.0 + 10.0 * i, 0.3, 0.25});
  }
  return s;
}

struct Config {
  std::string integrator;
  sim::StepControl control;
  std::string label() const {
    const char* c = control == sim::StepControl::kFixed ? "fixed" : control == sim::StepControl::kEmbedded ? "embedded" : "doubling";
    return integrator + "/" + c;
  }
};

std::vector<Config> every_config() {
  std::vector<Config> configs;
  for (const auto& info : integrators::registry()) {
    const std::string name(info.name);
    configs.push_back({name, sim::StepControl::kFixed});
    if (info.embedded) {
      configs.push_back({name, sim::StepControl::kEmbedded});
    } else if (name != "implicit_euler" && !info.position_based) {  // the loader's rule: no doubling for these
      configs.push_back({name, sim::StepControl::kDoubling});
    }
  }
  return configs;
}

sim::SimulationSettings settings_for(const Config& config, const scene::SceneDesc& s) {
  sim::SimulationSettings settings;
  settings.integrator = config.integrator;
  settings.control = config.control;
  settings.duration = s.duration;
  settings.rate = s.output.rate;
  settings.dt = 2.0e-3;
  // Adaptive runs: HINIT chooses the first step (its evaluations are counted),
  // and a tolerance loose enough for rejections to occur.
  settings.dt_given = config.control == sim::StepControl::kFixed;
  settings.rtol = settings.atol = 1.0e-5;
  return settings;
}

struct Outcome {
  sim::RunResult result;
  CheckpointRecorder recorder;
};

/// A run from t = 0, or from `resume`, with the given policy knobs.
void run(const Config& config, const std::optional<output::CheckpointRecord>& resume, double every,
         std::int64_t interrupt_after, Outcome& out) {
  const scene::SceneDesc s = chain();
  const Model model = scene::build_model(s);
  sim::Simulator simulator(model, scene::initial_state(s, model), settings_for(config, s));
  out.recorder.interrupt_after = interrupt_after;
  if (resume) simulator.resume_from(*resume);
  simulator.set_checkpoint_policy({every, &out.recorder.flag});
  out.result = simulator.run(&out.recorder);
}

void require_same_sample(const Sample& a, const Sample& b) {
  REQUIRE(a.step == b.step);
  REQUIRE(a.t == b.t);
  REQUIRE(a.y == b.y);  // bitwise: the same operations on the same bits
}

void require_same_row(const output::SolverRow& a, const output::SolverRow& b) {
  REQUIRE(a.time == b.time);
  REQUIRE(a.dt == b.dt);
  REQUIRE(a.error_estimate == b.error_estimate);
  REQUIRE(a.rejected == b.rejected);
  REQUIRE(a.rhs_evaluations == b.rhs_evaluations);
}

/// `first` up to its checkpoint followed by all of `second` equals `whole`.
void require_continuation(const Outcome& whole, const Outcome& first, const output::CheckpointRecord& checkpoint,
                          const Outcome& second) {
  const auto samples = static_cast<std::size_t>(checkpoint.sample_rows);
  const auto rows = static_cast<std::size_t>(checkpoint.solver_rows);
  REQUIRE(first.recorder.samples.size() >= samples);
  REQUIRE(samples + second.recorder.samples.size() == whole.recorder.samples.size());
  REQUIRE(rows + second.recorder.rows.size() == whole.recorder.rows.size());
  for (std::size_t i = 0; i < samples; ++i) require_same_sample(first.recorder.samples[i], whole.recorder.samples[i]);
  for (std::size_t i = 0; i < second.recorder.samples.size(); ++i) {
    require_same_sample(second.recorder.samples[i], whole.recorder.samples[samples + i]);
  }
  for (std::size_t i = 0; i < second.recorder.rows.size(); ++i) {
    require_same_row(second.recorder.rows[i], whole.recorder.rows[rows + i]);
  }
  REQUIRE(second.result.status == output::RunStatus::kComplete);
  REQUIRE(second.result.stats.accepted_steps == whole.result.stats.accepted_steps);
  REQUIRE(second.result.stats.rejected_steps == whole.result.stats.rejected_steps);
  REQUIRE(second.result.stats.rhs_evaluations == whole.result.stats.rhs_evaluations);
  REQUIRE(second.result.stats.final_time == whole.result.stats.final_time);
  REQUIRE(second.result.samples == whole.result.samples);
  REQUIRE(second.result.initial_energy == whole.result.initial_energy);
  REQUIRE(second.result.final_energy == whole.result.final_energy);
}

}  // namespace

TEST_CASE("an interrupted run resumed from its checkpoint equals the uninterrupted run bit for bit",
          "[sim][checkpoint]") {
  for (const Config& config : every_config()) {
    DYNAMIC_SECTION(config.label()) {
      Outcome whole;
      run(config, std::nullopt, 0.0, -1, whole);
      REQUIRE(whole.result.status == output::RunStatus::kComplete);
      REQUIRE(whole.recorder.checkpoints.empty());  // none asked for, none written
      if (config.control != sim::StepControl::kFixed) CHECK(whole.result.stats.rejected_steps >= 0);

      // Interrupt once 7 of the 41 samples are in: one checkpoint, then stop.
      Outcome first;
      run(config, std::nullopt, 0.0, 7, first);
      REQUIRE(first.result.status == output::RunStatus::kInterrupted);
      REQUIRE(first.result.exit_code == ExitCode::kInterrupted);
      REQUIRE(first.recorder.checkpoints.size() == 1);
      const output::CheckpointRecord& checkpoint = first.recorder.checkpoints.front();
      REQUIRE(checkpoint.sample_rows == static_cast<std::int64_t>(first.recorder.samples.size()));
      REQUIRE(checkpoint.solver_rows == static_cast<std::int64_t>(first.recorder.rows.size()));

      Outcome second;
      run(config, checkpoint, 0.0, -1, second);
      require_continuation(whole, first, checkpoint, second);
    }
  }
}

TEST_CASE("periodic checkpoints fall on simulated time and each one resumes exactly", "[sim][checkpoint]") {
  // every = 0.5 s over a 2 s run: due at the first boundary at or after 0.5, 1.0
  // and 1.5 s; none at the end (the run is complete there).
  constexpr double kEvery = 0.5;
  for (const Config& config : {Config{"rk4", sim::StepControl::kFixed}, Config{"dopri5", sim::StepControl::kEmbedded},
                               Config{"implicit_euler", sim::StepControl::kFixed},
                               Config{"verlet", sim::StepControl::kDoubling}}) {
    DYNAMIC_SECTION(config.label()) {
      Outcome whole;
      run(config, std::nullopt, kEvery, -1, whole);
      REQUIRE(whole.result.status == output::RunStatus::kComplete);
      REQUIRE(whole.recorder.checkpoints.size() == 3);
      double previous = 0.0;
      for (std::size_t i = 0; i < whole.recorder.checkpoints.size(); ++i) {
        const output::CheckpointRecord& c = whole.recorder.checkpoints[i];
        const double due = kEvery * static_cast<double>(i + 1);
        CHECK(c.time >= due);
        CHECK(c.time < due + kEvery);  // the first boundary after `due`, not a later one
        CHECK(c.time > previous);
        previous = c.time;
      }
      // Resume from the middle one: a checkpoint need not be the last one written.
      const output::CheckpointRecord& middle = whole.recorder.checkpoints[1];
      Outcome second;
      run(config, middle, kEvery, -1, second);
      require_continuation(whole, whole, middle, second);
      REQUIRE(second.recorder.checkpoints.size() == 1);  // only the one at 1.5 s is still ahead
      REQUIRE(second.recorder.checkpoints[0].time == whole.recorder.checkpoints[2].time);
    }
  }
}

TEST_CASE("a checkpoint from another method or scene is refused", "[sim][checkpoint]") {
  Outcome first;
  run({"dopri5", sim::StepControl::kEmbedded}, std::nullopt, 0.0, 5, first);
  REQUIRE(first.recorder.checkpoints.size() == 1);
  const scene::SceneDesc s = chain();
  const Model model = scene::build_model(s);

  output::CheckpointRecord other_method = first.recorder.checkpoints[0];
  sim::Simulator rk4(model, scene::initial_state(s, model), settings_for({"rk4", sim::StepControl::kFixed}, s));
  REQUIRE_THROWS_WITH(rk4.resume_from(other_method), Catch::Contains("integrator 'dopri5'"));

  // Same name, but internals of another kind (a relabelled bs32 record).
  Outcome bs32;
  run({"bs32", sim::StepControl::kEmbedded}, std::nullopt, 0.0, 5, bs32);
  output::CheckpointRecord relabelled = bs32.recorder.checkpoints.at(0);
  relabelled.integrator = "dopri5";
  sim::Simulator dopri5(model, scene::initial_state(s, model), settings_for({"dopri5", sim::StepControl::kEmbedded}, s));
  REQUIRE_THROWS_WITH(dopri5.resume_from(relabelled), Catch::Contains("not those of this embedded pair"));

  output::CheckpointRecord short_state = first.recorder.checkpoints[0];
  short_state.state.pop_back();
  REQUIRE_THROWS_WITH(dopri5.resume_from(short_state), Catch::Contains("components"));

  // Counters that do not fit this scene's clock: no samples yet, all of its
  // 41 samples already (nothing left to run), or more, or rows that are not
  // one per step.
  for (const std::int64_t rows : {std::int64_t{0}, std::int64_t{41}, std::int64_t{1000}}) {
    output::CheckpointRecord bad_rows = first.recorder.checkpoints[0];
    bad_rows.sample_rows = rows;
    CAPTURE(rows);
    REQUIRE_THROWS_WITH(dopri5.resume_from(bad_rows), Catch::Contains("do not fit this scene's 41 samples"));
  }
  output::CheckpointRecord bad_steps = first.recorder.checkpoints[0];
  bad_steps.solver_rows = bad_steps.step + 1;
  REQUIRE_THROWS_WITH(dopri5.resume_from(bad_steps), Catch::Contains("do not fit"));
}

TEST_CASE("a resumed run's energy watch stops a divergence where the uninterrupted run's does", "[sim][checkpoint]") {
  // Explicit Euler on an undamped spring (k = 100 N/m, m = 1 kg: omega h = 0.1
  // at h = 0.01 s) multiplies the energy by exactly 1 + (omega h)^2 = 1.01 per
  // step: 1.01^70 > 2 (the watch's "gain above half the content" holds from
  // 0.7 s) and 1.01^695 > 1000 (content beyond kEnergyBlowup times its
  // initial value): the watch stops the run at the first sample after 6.94 s.
  // The amplitude grows by 1.01^(1000/2) = 145 over the 10 s, below the
  // predictor's 1e8, so the run is not refused up front. A run resumed from the
  // checkpoint at 2 s (energy 7.3 times the initial) must keep the initial
  // content of the uninterrupted run (it is in the checkpoint) and so stop at
  // the same sample with the same state: with its own content it would see
  // a gain above half the content at once.
  scene::SceneDesc s;
  s.duration = 10.0;
  s.output.rate = 10.0;
  scene::ParticleDesc anchor, bob;
  anchor.name = "anchor";
  anchor.fixed = true;
  bob.name = "bob";
  bob.mass = 1.0;
  // 0.01 m beyond the rest length 1 m: the amplitude grows at most 1000^(1/2)
  // = 32 times before the watch, to 0.32 m, so the spring stays linear
  // (the bob never reaches the anchor).
  bob.position = Vec3(1.01, 0, 0);
  s.particles = {anchor, bob};
  s.springs.push_back({0, 1, 100.0, 0.0, 1.0});
  const Model model = scene::build_model(s);
  sim::SimulationSettings settings;
  settings.integrator = "euler";
  settings.control = sim::StepControl::kFixed;
  settings.duration = s.duration;
  settings.rate = s.output.rate;
  settings.dt = 1.0e-2;
  settings.dt_given = true;

  auto run_from = [&](const std::optional<output::CheckpointRecord>& resume, Outcome& out) {
    sim::Simulator simulator(model, scene::initial_state(s, model), settings);
    if (resume) simulator.resume_from(*resume);
    simulator.set_checkpoint_policy({2.0, &out.recorder.flag});
    out.result = simulator.run(&out.recorder);
  };
  Outcome whole;
  run_from(std::nullopt, whole);
  REQUIRE(whole.result.status == output::RunStatus::kFailed);
  REQUIRE_THAT(whole.result.reason, Catch::Contains("divergence"));
  // The first sample after 695 steps (6.95 s): the energy watch, not a guess.
  CHECK(whole.result.stats.final_time == Approx(7.0).margin(1e-9));
  REQUIRE(whole.recorder.checkpoints.size() == 3);  // at 2, 4 and 6 s
  const output::CheckpointRecord& at_2s = whole.recorder.checkpoints.front();
  REQUIRE(at_2s.time == Approx(2.0).margin(1e-12));

  Outcome resumed;
  run_from(at_2s, resumed);
  REQUIRE(resumed.result.status == output::RunStatus::kFailed);
  CHECK(resumed.result.reason == whole.result.reason);
  CHECK(resumed.result.stats.final_time == whole.result.stats.final_time);
  REQUIRE(static_cast<std::size_t>(at_2s.sample_rows) + resumed.recorder.samples.size() ==
          whole.recorder.samples.size());
  require_same_sample(resumed.recorder.samples.back(), whole.recorder.samples.back());
}
