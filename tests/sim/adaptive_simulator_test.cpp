// The adaptive simulation loop: samples from the dense output at exactly k/rate,
// clipping for methods without an interpolant, bookkeeping of rejected steps,
// and the two ways an adaptive run fails (step-size underflow, rejection cap).
#include <catch2/catch.hpp>
#include <cmath>

#include "physim/integrators/registry.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/sim/simulator.hpp"

using namespace physim;

namespace {

struct Recorded {
  std::vector<double> times;
  std::vector<VectorXd> states;
  std::vector<output::SolverRow> rows;
};

class MemoryRecorder : public sim::Recorder {
 public:
  Recorded data;
  void sample(const Model&, std::int64_t, double t, const VectorXd& y, const output::Observables&) override {
    data.times.push_back(t);
    data.states.push_back(y);
  }
  void solver_row(const output::SolverRow& row) override { data.rows.push_back(row); }
};

/// A particle on a zero-rest-length spring to a fixed anchor: x(t) = cos(omega t).
scene::SceneDesc oscillator(double stiffness) {
  scene::SceneDesc s;
  s.duration = 3.0;
  s.output.rate = 30.0;
  scene::ParticleDesc anchor, bob;
  anchor.name = "anchor";
  anchor.fixed = true;
  bob.name = "bob";
  bob.position = Vec3(1, 0, 0);
  s.particles = {anchor, bob};
  s.springs.push_back({0, 1, stiffness, 0.0, 0.0});
  return s;
}

sim::SimulationSettings adaptive(const std::string& integrator, double tol) {
  sim::SimulationSettings settings;
  settings.integrator = integrator;
  settings.control = sim::StepControl::kEmbedded;
  settings.dt_given = false;
  settings.rtol = tol;
  settings.atol = tol;
  settings.rate = 30.0;
  settings.duration = 3.0;
  return settings;
}

Recorded run(const scene::SceneDesc& s, const sim::SimulationSettings& settings, sim::RunResult& result) {
  const Model model = scene::build_model(s);
  sim::Simulator simulator(model, scene::initial_state(s, model), settings);
  MemoryRecorder recorder;
  result = simulator.run(&recorder);
  return recorder.data;
}

bool registered(const char* name) { return integrators::find_integrator(name) != nullptr; }

}  // namespace

TEST_CASE("adaptive runs sample exactly at k/rate and follow the solution to the tolerance", "[sim]") {
  const char* name = GENERATE("heun_euler", "bs32", "dopri5", "dop853");
  REQUIRE(registered(name));
  INFO(name);
  const auto s = oscillator(4.0);  // omega = 2 rad/s
  sim::RunResult result;
  const Recorded r = run(s, adaptive(name, 1.0e-8), result);
  REQUIRE(result.status == output::RunStatus::kComplete);
  REQUIRE(r.times.size() == 91);
  // The global error of a tolerance-controlled run is about tol per unit of
  // solution size times the number of oscillation periods (~1 here) times a
  // method-dependent factor of order 10; 1e-6 = 100 tol leaves that margin.
  constexpr double kGlobalTolerance = 1.0e-6;
  for (size_t k = 0; k < r.times.size(); ++k) {
    CHECK(r.times[k] == static_cast<double>(k) / 30.0);
    CHECK(std::abs(r.states[k][3] - std::cos(2.0 * r.times[k])) <= kGlobalTolerance);
  }
  // Rows: one per accepted step, rejections and evaluations accounted for.
  std::int64_t rejected = 0, evaluations = 0;
  for (const auto& row : r.rows) {
    rejected += row.rejected;
    evaluations += row.rhs_evaluations;
    CHECK(row.error_estimate <= 1.0);  // accepted means the weighted error norm was <= 1
  }
  CHECK(static_cast<std::int64_t>(r.rows.size()) == result.stats.accepted_steps);
  CHECK(rejected == result.stats.rejected_steps);
  CHECK(evaluations == result.stats.rhs_evaluations);  // the starting step's are in the first row
  CHECK(r.rows.back().time == 3.0);
  const auto* info = integrators::find_integrator(name);
  if (info->dense_output) {
    // Steps are not clipped to samples: far fewer steps than samples at this tolerance for dop853.
    bool off_grid = false;
    for (const auto& row : r.rows) off_grid = off_grid || std::abs(row.time * 30.0 - std::round(row.time * 30.0)) > 1e-9;
    CHECK(off_grid);
  } else {
    // Without an interpolant every sample time is a step end.
    size_t k = 1;
    for (const auto& row : r.rows) if (k < r.times.size() && row.time == r.times[k]) ++k;
    CHECK(k == r.times.size());
  }
}

TEST_CASE("a stiff scene with a large dt_min stops with a step-size underflow", "[sim]") {
  auto s = oscillator(1.0e12);  // omega = 1e6 rad/s: explicit steps must stay below ~3e-6 s
  sim::SimulationSettings settings = adaptive("dopri5", 1.0e-6);
  settings.dt_min = 1.0e-4;
  sim::RunResult result;
  const Recorded r = run(s, settings, result);
  CHECK(result.status == output::RunStatus::kFailed);
  CHECK(result.exit_code == ExitCode::kNumerical);
  CHECK_THAT(result.reason, Catch::Contains("step-size underflow") && Catch::Contains("solver.dt_min") &&
                                Catch::Contains("particle 'bob'") &&
                                Catch::Contains("stiffest spring, springs[0]") &&
                                Catch::Contains("2/omega = 2e-06 s"));
  for (const auto& y : r.states) CHECK(y.allFinite());
}

TEST_CASE("dt_min bounds accepted steps too: a first dt below it stops the run at t = 0", "[sim][dt_min]") {
  // A harmless oscillator whose every step is accepted: only the bound on the
  // steps the method chooses can stop it (issue 15: steps of 3e-4 s ran with
  // dt_min 1e-2). final_time is where it stopped.
  auto s = oscillator(1.0);
  sim::SimulationSettings settings = adaptive("dopri5", 1.0e-6);
  settings.dt = 3.0e-4;
  settings.dt_given = true;
  settings.dt_min = 1.0e-2;
  sim::RunResult result;
  run(s, settings, result);
  CHECK(result.exit_code == ExitCode::kNumerical);
  CHECK_THAT(result.reason, Catch::Contains("step-size underflow") && Catch::Contains("solver.dt_min = 0.01 s"));
  CHECK(result.stats.final_time == 0.0);
  CHECK(result.stats.accepted_steps == 0);
  // The same run with dt_min below its steps completes.
  settings.dt_min = 1.0e-5;
  sim::RunResult ok;
  run(s, settings, ok);
  CHECK(ok.exit_code == ExitCode::kSuccess);
}

TEST_CASE("too many consecutive rejections stop the run", "[sim]") {
  auto s = oscillator(1.0e12);
  sim::SimulationSettings settings = adaptive("dopri5", 1.0e-6);
  settings.dt_given = true;
  settings.dt = 1.0;  // far too large: each rejection shrinks it by at most 5x
  settings.max_consecutive_rejections = 3;
  sim::RunResult result;
  run(s, settings, result);
  CHECK(result.status == output::RunStatus::kFailed);
  CHECK_THAT(result.reason, Catch::Contains("consecutive rejected steps"));
  CHECK(result.stats.rejected_steps == 4);
}

TEST_CASE("embedded pairs with adaptive: none take every fixed step at their order", "[sim]") {
  // The order p of the propagated solution: halving dt divides the final error
  // by 2^p. Steps per 0.1 s sample interval are chosen per method so the error
  // (omega h)^p omega T stays far above round-off: heun_euler 2, bs32 3,
  // dopri5 5, dop853 8.
  // dop853's error constant is so small that it needs omega = 10 rad/s (omega h = 0.5).
  struct Case { const char* name; int order; int steps; double stiffness; };
  const Case c = GENERATE(Case{"heun_euler", 2, 40, 4.0}, Case{"bs32", 3, 20, 4.0},
                          Case{"dopri5", 5, 8, 4.0}, Case{"dop853", 8, 2, 100.0});
  INFO(c.name);
  const double omega = std::sqrt(c.stiffness);
  auto s = oscillator(c.stiffness);
  double errors[2];
  for (int k = 0; k < 2; ++k) {
    sim::SimulationSettings settings;
    settings.integrator = c.name;
    settings.control = sim::StepControl::kFixed;
    settings.rate = 10.0;
    settings.duration = 3.0;
    settings.dt = 0.1 / (c.steps << k);
    sim::RunResult result;
    const Recorded r = run(s, settings, result);
    REQUIRE(result.status == output::RunStatus::kComplete);
    REQUIRE(result.stats.accepted_steps == 30 * (c.steps << k));
    errors[k] = std::abs(r.states.back()[3] - std::cos(omega * 3.0));
  }
  constexpr double kOrderTolerance = 0.3;  // two step sizes only, so a little wider than +-0.15
  INFO("errors " << errors[0] << " " << errors[1]);
  CHECK(std::abs(std::log2(errors[0] / errors[1]) - c.order) <= kOrderTolerance);
}

TEST_CASE("a duration snapped to a sample time ends on that sample for every control", "[sim]") {
  // 0.333333333333 * 3 is within the grid's snap of 1, so the last sample is at
  // 1/3 = 0.33333333333333331 s, a little after the duration: the run must end
  // there (and not chase the duration with steps of zero length).
  auto s = oscillator(4.0);
  for (const auto control : {sim::StepControl::kFixed, sim::StepControl::kEmbedded}) {
    sim::SimulationSettings settings = adaptive("dopri5", 1.0e-8);
    settings.control = control;
    settings.dt_given = true;
    settings.rate = 3.0;
    settings.duration = 0.333333333333;
    sim::RunResult result;
    const Recorded r = run(s, settings, result);
    CHECK(result.status == output::RunStatus::kComplete);
    REQUIRE(r.times.size() == 2);
    CHECK(r.times.back() == 1.0 / 3.0);
    CHECK(result.stats.final_time == 1.0 / 3.0);
  }
}
