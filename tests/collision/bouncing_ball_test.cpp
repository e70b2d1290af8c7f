// The bouncing ball against REFERENCES.md: impacts at t1 (1 + 2 (e + ... + e^n)),
// t1 = sqrt(2 h / g), apex heights e^(2n) h; energy drops by exactly the
// restitution loss at each bounce.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "collision/collision_test_support.hpp"

using namespace physim;

namespace {

constexpr double kG = 9.81;
constexpr double kH = 1.0;  // [m] drop height of the ball's bottom
constexpr double kE = 0.8;

std::string ball_scene(const std::string& solver, const std::string& overshoot) {
  return "duration: 3.7\n"
         "solver: " + solver + "\n"
         "output: {rate: 100}\n"
         "gravity: [0, 0, -9.81]\n"
         "particles:\n  - {name: ball, position: [0, 0, 1.1], mass: 0.5, radius: 0.1}\n"
         "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.8}\n"
         "collisions: {overshoot: " + overshoot + "}\n";
}

/// Analytic n-th impact time (n = 0 first).
double impact_time(int n) {
  const double t1 = std::sqrt(2.0 * kH / kG);
  double sum = 0.0;
  for (int k = 1; k <= n; ++k) sum += std::pow(kE, k);
  return t1 * (1.0 + 2.0 * sum);
}

}  // namespace

TEST_CASE("bouncing ball, backtrack: impact times and apex heights", "[collision]") {
  const auto solver = GENERATE(as<std::string>{}, "{integrator: rk4, dt: 1.0e-3}",
                               "{integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}",
                               "{integrator: verlet, dt: 1.0e-3}", "{integrator: heun_euler}");
  CAPTURE(solver);
  const test::CollisionRun run = test::run_yaml(ball_scene(solver, "backtrack"));
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  REQUIRE(run.events.size() >= 10);
  for (int n = 0; n < 10; ++n) {
    const sim::CollisionRecord& ev = run.events[static_cast<std::size_t>(n)];
    CAPTURE(n, ev.t, ev.normal_speed);
    CHECK(std::abs(ev.t - impact_time(n)) <= 1.0e-6 * impact_time(n));
    // The apex after the n-th impact from the rebound speed: e^(2(n+1)) h.
    const double rebound = ev.impulse.z() / 0.5 - ev.normal_speed;
    const double apex = rebound * rebound / (2.0 * kG);
    CHECK(std::abs(apex - std::pow(kE, 2 * (n + 1)) * kH) <= 1.0e-6 * std::pow(kE, 2 * (n + 1)) * kH);
  }
}

TEST_CASE("debug dopri5", "[debug]") {
  const test::CollisionRun run = test::run_yaml(ball_scene("{integrator: dopri5, rtol: 1.0e-8, atol: 1.0e-10}", "backtrack"));
  std::printf("%s\n", run.result.reason.c_str());
  for (std::size_t k = 0; k < std::min<std::size_t>(run.events.size(), 5); ++k) std::printf("%.17g %g %g\n", run.events[k].t, run.events[k].normal_speed, run.events[k].impulse.z());
  for (std::size_t k = 0; k < std::min<std::size_t>(run.rows.size(), 30); ++k) std::printf("row %.17g %g %d\n", run.rows[k].time, run.rows[k].dt, run.rows[k].impulses);
}
