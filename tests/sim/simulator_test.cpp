// The simulation loop: its time grid, analytic values through the whole
// pipeline, conservation with internal forces, thread-count independence, and
// the numerical-failure path.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "physim/scene/build_model.hpp"
#include "physim/sim/simulator.hpp"
#include "support/random_systems.hpp"

using namespace physim;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Recorded {
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  std::vector<VectorXd> states;
  std::vector<output::Observables> observables;
  std::vector<output::SolverRow> rows;
};

class MemoryRecorder : public sim::Recorder {
 public:
  Recorded data;
  void sample(const Model&, std::int64_t step, double t, const VectorXd& y,
              const output::Observables& o) override {
    data.steps.push_back(step);
    data.times.push_back(t);
    data.states.push_back(y);
    data.observables.push_back(o);
  }
  void solver_row(const output::SolverRow& row) override { data.rows.push_back(row); }
};

sim::SimulationSettings settings_for(const scene::SceneDesc& s, int threads = 1) {
  sim::SimulationSettings settings;
  settings.integrator = s.solver.integrator;
  settings.dt = s.solver.dt;
  settings.rate = s.output.rate;
  settings.duration = s.duration;
  settings.threads = threads;
  return settings;
}

Recorded run(const scene::SceneDesc& s, sim::RunResult* result = nullptr, int threads = 1) {
  const Model model = scene::build_model(s);
  sim::Simulator simulator(model, scene::initial_state(s, model), settings_for(s, threads));
  MemoryRecorder recorder;
  const sim::RunResult r = simulator.run(&recorder);
  if (result != nullptr) *result = r;
  return recorder.data;
}

scene::SceneDesc two_mass_oscillator() {
  scene::SceneDesc s;
  s.duration = 2.0;
  s.solver = {.integrator = "rk4", .dt = 1.0e-3};
  s.output.rate = 50.0;
  scene::ParticleDesc a, b;
  a.name = "a";
  a.position = Vec3(-0.55, 0, 0);
  a.mass = 0.5;
  b.name = "b";
  b.position = Vec3(0.55, 0, 0);
  b.mass = 0.5;
  s.particles = {a, b};
  s.springs.push_back({0, 1, 100.0, 0.0, 1.0});
  return s;
}

}  // namespace

TEST_CASE("samples land exactly on k/rate and steps divide the interval", "[sim]") {
  auto s = two_mass_oscillator();
  s.output.rate = 60.0;
  s.solver.dt = 3.0e-3;  // does not divide 1/60: rounded down to 1/60/6
  s.duration = 0.5;
  sim::RunResult result;
  const Recorded r = run(s, &result);
  const sim::TimeGrid grid = sim::make_time_grid(settings_for(s));
  CHECK(grid.steps_per_interval == 6);
  CHECK(grid.dt_effective == (1.0 / 60.0) / 6.0);
  REQUIRE(r.times.size() == 31);
  for (size_t k = 0; k < r.times.size(); ++k) {
    CHECK(r.times[k] == static_cast<double>(k) / 60.0);
    CHECK(r.steps[k] == static_cast<std::int64_t>(6 * k));
  }
  CHECK(result.stats.accepted_steps == 180);
  CHECK(result.stats.rhs_evaluations == 4 * 180);
  CHECK(r.rows.size() == 180);
}

TEST_CASE("a duration that is not a multiple of 1/rate ends with a sample at the duration", "[sim]") {
  auto s = two_mass_oscillator();
  s.output.rate = 10.0;
  s.solver.dt = 0.01;
  s.duration = 0.25;
  const Recorded r = run(s);
  REQUIRE(r.times.size() == 4);  // 0, 0.1, 0.2 and 0.25
  CHECK(r.times[2] == 0.2);
  CHECK(r.times.back() == 0.25);
  CHECK(r.steps.back() == 25);
}

TEST_CASE("the two-mass oscillator follows its analytic solution", "[sim]") {
  // Each mass moves as x(t) = +-(0.5 + 0.05 cos(omega t)) with omega = sqrt(2 k / m) = 20 rad/s.
  const auto s = two_mass_oscillator();
  const Recorded r = run(s);
  const double omega = std::sqrt(2.0 * 100.0 / 0.5);
  // rk4's global error ~ T omega^5 h^4 / 120 * amplitude: 2 * 20^5 * 1e-12 / 120 * 0.05 ~ 3e-9 m.
  constexpr double kRk4PositionTolerance = 1.0e-8;
  for (size_t k = 0; k < r.times.size(); ++k) {
    const double expected = 0.5 + 0.05 * std::cos(omega * r.times[k]);
    CHECK(std::abs(r.states[k][3] - expected) <= kRk4PositionTolerance);
    CHECK(std::abs(r.states[k][0] + expected) <= kRk4PositionTolerance);
  }
  // Energy: 1/2 k (2 * 0.05)^2 = 0.5 J throughout (rk4's energy error is of the same relative order).
  for (const auto& o : r.observables) CHECK(std::abs(o.total_energy - 0.5) <= 1.0e-7);
}

TEST_CASE("internal forces conserve total momentum to round-off", "[sim]") {
  auto s = test::random_particles(40, 9);
  test::add_random_springs(s);
  s.gravitation = scene::GravitationDesc{0.1, 0.05};
  s.coulomb = scene::CoulombDesc{0.1, 0.05};
  s.duration = 0.5;
  s.solver = {.integrator = GENERATE(as<std::string>{}, "rk4", "verlet"), .dt = 1.0e-3};
  s.output.rate = 10.0;
  const Recorded r = run(s);
  const Vec3 p0 = r.observables.front().linear_momentum;
  double scale = 0.0;  // |p| of the particles, the size of what is being summed
  for (const auto& p : s.particles) scale += p.mass * p.velocity.norm();
  // Each step changes P by the rounding of the force sums (n eps max|f| h per
  // stage) and of the velocity updates (n eps |p|); over `steps` steps:
  const double steps = static_cast<double>(r.steps.back());
  const double bound = 4.0 * steps * static_cast<double>(s.particles.size()) * kEps * scale;
  for (const auto& o : r.observables) CHECK((o.linear_momentum - p0).norm() <= bound);
}

TEST_CASE("1 and 2 threads give bit-identical trajectories", "[sim]") {
  auto s = test::random_particles(300, 13);
  s.gravitation = scene::GravitationDesc{1.0e-3, 0.05};
  s.duration = 0.05;
  s.output.rate = 100.0;
  s.solver = {.integrator = "rk4", .dt = 2.0e-3};
  const Recorded one = run(s, nullptr, 1);
  const Recorded two = run(s, nullptr, 2);
  REQUIRE(one.states.size() == two.states.size());
  for (size_t k = 0; k < one.states.size(); ++k) CHECK(one.states[k] == two.states[k]);
}

TEST_CASE("a fixed particle stays put while its spring pulls", "[sim]") {
  auto s = two_mass_oscillator();
  s.particles[0].fixed = true;
  s.gravity = Vec3(0, 0, -9.81);
  const Recorded r = run(s);
  for (const auto& y : r.states) CHECK(y.segment(0, 3) == s.particles[0].position);
}

TEST_CASE("a step beyond the stability limit is refused before the run starts", "[sim]") {
  auto s = two_mass_oscillator();
  // omega = 2000 rad/s with dt = 1e-2: omega dt = 20, far beyond rk4's stability limit (2.8).
  s.springs[0].stiffness = 1.0e6;
  s.solver = {.integrator = "rk4", .dt = 1.0e-2};
  s.duration = 100.0;
  s.output.rate = 10.0;
  sim::RunResult result;
  const Recorded r = run(s, &result);
  CHECK(result.status == output::RunStatus::kFailed);
  CHECK(result.exit_code == ExitCode::kNumerical);
  CHECK_THAT(result.reason, Catch::Contains("unstable step") && Catch::Contains("stiffest spring, springs[0]") &&
                                Catch::Contains("omega*dt = 20") && Catch::Contains("2/omega = 0.001 s"));
  CHECK(r.states.size() == 1);  // only t = 0: nothing diverged was written
  CHECK(result.stats.accepted_steps == 0);
}

TEST_CASE("the stability check passes steps inside the limit", "[sim]") {
  // rk4 is stable up to omega dt = 2.83: at 2.5 the mode decays, the run completes.
  auto s = two_mass_oscillator();
  s.springs[0].stiffness = 1.0e6;  // omega = 2000 rad/s
  s.solver = {.integrator = "rk4", .dt = 2.5 / 2000.0};
  s.output.rate = 800.0;           // one step per sample
  s.duration = 1.0;
  sim::RunResult result;
  run(s, &result);
  CHECK(result.status == output::RunStatus::kComplete);
}

TEST_CASE("a non-finite state stops the run with status failed and exit code 5", "[sim]") {
  // Two gravitating particles on top of each other, unsoftened: 1/r^2 at r = 0.
  auto s = test::random_particles(2);
  s.particles[1].position = s.particles[0].position;
  s.gravitation = scene::GravitationDesc{1.0, 0.0};
  s.solver = {.integrator = "rk4", .dt = 1.0e-3};
  sim::RunResult result;
  const Recorded r = run(s, &result);
  CHECK(result.status == output::RunStatus::kFailed);
  CHECK(result.exit_code == ExitCode::kNumerical);
  CHECK_THAT(result.reason, Catch::Contains("non-finite") && Catch::Contains("particle 'p0'") &&
                                Catch::Contains("softening") && Catch::Contains("solver.dt"));
  CHECK(result.stats.final_time < s.duration);
  // Every sample handed over before the failure is finite.
  CHECK(!r.states.empty());
  for (const auto& y : r.states) CHECK(y.allFinite());
}

TEST_CASE("the energy watch stops a collapse that gains energy before it overflows", "[sim]") {
  // Two unsoftened point masses falling onto each other with fixed steps: near
  // the collision the step is far too large, the pair flies apart with energy
  // from nowhere, and the watch stops it at the first sample that shows it.
  auto s = test::random_particles(2);
  s.particles[0].position = Vec3(-0.5, 0, 0);
  s.particles[1].position = Vec3(0.5, 1.0e-3, 0);
  for (auto& p : s.particles) {
    p.velocity.setZero();
    p.mass = 1.0;
  }
  s.gravitation = scene::GravitationDesc{1.0, 0.0};
  s.solver = {.integrator = "rk4", .dt = 1.0e-2};
  s.output.rate = 10.0;
  s.duration = 5.0;
  sim::RunResult result;
  const Recorded r = run(s, &result);
  CHECK(result.status == output::RunStatus::kFailed);
  CHECK_THAT(result.reason, Catch::Contains("divergence") && Catch::Contains("total energy rose"));
  // What was written before is the honest part of the run: energy within rk4's
  // error of the initial -G m m / r = -1 J (well under the watch's threshold).
  for (const auto& o : r.observables) CHECK(std::abs(o.total_energy + 1.0) < 0.5);
}
