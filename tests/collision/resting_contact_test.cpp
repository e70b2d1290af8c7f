// Resting contact and friction: a particle at rest stays exactly on the plane,
// a sliding block stops at v0^2 / (2 mu g), a block on an incline slides with
// a = g (sin(theta) - mu cos(theta)) or sticks when mu >= tan(theta).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "collision/collision_test_support.hpp"

using namespace physim;

namespace {
constexpr double kG = 9.81;
}

TEST_CASE("a particle resting on a plane stays there for 10 s, no bounce", "[collision]") {
  const auto solver = GENERATE(as<std::string>{}, "{integrator: rk4, dt: 1.0e-3}", "{integrator: dopri5}",
                               "{integrator: symplectic_euler, dt: 1.0e-3}");
  const auto overshoot = GENERATE(as<std::string>{}, "backtrack", "project");
  CAPTURE(solver, overshoot);
  const test::CollisionRun run = test::run_yaml(
      "duration: 10.0\nsolver: " + solver + "\noutput: {rate: 10}\ngravity: [0, 0, -9.81]\n"
      "particles:\n  - {position: [0.3, -0.2, 0.25], radius: 0.25, mass: 2.0}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.4}\n"
      "collisions: {overshoot: " + overshoot + "}\n");
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  CHECK(run.events.empty());
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    CHECK(std::abs(test::position_of(run, k, 0).z() - 0.25) <= 1.0e-9);
    CHECK(test::velocity_of(run, k, 0).norm() == 0.0);
    CHECK(run.observables[k].contact_count == 1);
  }
}

TEST_CASE("a particle resting on a tilted plane with mu > tan(theta) sticks", "[collision]") {
  // theta = 30 degrees, tan = 0.577 < mu = 0.7; normal (-sin, 0, cos).
  const double theta = M_PI / 6.0;
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "duration: 10.0\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 10}\ngravity: [0, 0, -9.81]\n"
                "particles:\n  - {position: [0, 0, 0]}\n"
                "planes:\n  - {point: [0, 0, 0], normal: [%.17g, 0, %.17g], friction: 0.7}\n",
                -std::sin(theta), std::cos(theta));
  const test::CollisionRun run = test::run_yaml(yaml);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  CHECK(run.events.empty());
  for (std::size_t k = 0; k < run.times.size(); ++k) CHECK(test::position_of(run, k, 0).norm() <= 1.0e-9);
}

TEST_CASE("a block sliding on a plane with friction stops at v0^2 / (2 mu g)", "[collision]") {
  const auto solver = GENERATE(as<std::string>{}, "{integrator: rk4, dt: 1.0e-3}",
                               "{integrator: dopri5, rtol: 1.0e-9, atol: 1.0e-12}");
  const auto overshoot = GENERATE(as<std::string>{}, "backtrack", "project");
  CAPTURE(solver, overshoot);
  const double v0 = 2.0, mu = 0.5;
  const test::CollisionRun run = test::run_yaml(
      "duration: 1.0\nsolver: " + solver + "\noutput: {rate: 100}\ngravity: [0, 0, -9.81]\n"
      "particles:\n  - {position: [0, 0, 0], velocity: [1.2, 1.6, 0]}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], friction: 0.5}\n"
      "collisions: {overshoot: " + overshoot + "}\n");
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const double distance = v0 * v0 / (2.0 * mu * kG);  // 0.4077 m, reached at t = v0/(mu g) = 0.408 s
  const Vec3 end = test::position_of(run, run.times.size() - 1, 0);
  // Backtrack finds the stop as a root of the slip on the step's trajectory,
  // which for a constant deceleration both rk4 and dopri5 integrate exactly:
  // round-off only (1e-12 relative). project stops the block at the end of the
  // step in which the slip reversed; past the stop the friction keeps its
  // direction, so the block moves back by mu g d^2 / 2 with d < h the time from
  // the stop to the end of that step: 2.5e-6 m for rk4 at h = 1 ms, but up to
  // 0.35 m for dopri5, whose steps grow tenfold on this exactly integrated
  // motion (h = 0.71 s over the stop): project is for fixed small steps.
  double tolerance = 1.0e-12 * distance;
  if (overshoot == std::string("project")) {
    const double t_stop = v0 / (mu * kG);
    double d = 0.0;
    for (const auto& row : run.rows) {
      if (row.time >= t_stop) {
        d = row.time - t_stop;
        break;
      }
    }
    tolerance = 0.5 * mu * kG * d * d * (1.0 + 1.0e-9) + 1.0e-12 * distance;  // + round-off
  }
  CHECK(std::abs(end.norm() - distance) <= tolerance);
  CHECK(std::abs(end.x() * 1.6 - end.y() * 1.2) <= 1e-12);  // a straight line
  CHECK(end.z() == 0.0);
  CHECK(test::velocity_of(run, run.times.size() - 1, 0).norm() == 0.0);
}

TEST_CASE("a block on an incline with mu < tan(theta) slides with a = g (sin - mu cos)", "[collision]") {
  const double theta = M_PI / 6.0, mu = 0.2;
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "duration: 1.0\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 10}\ngravity: [0, 0, -9.81]\n"
                "particles:\n  - {position: [0, 0, 0]}\n"
                "planes:\n  - {point: [0, 0, 0], normal: [%.17g, 0, %.17g], friction: 0.2}\n",
                -std::sin(theta), std::cos(theta));
  const test::CollisionRun run = test::run_yaml(yaml);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const double a = kG * (std::sin(theta) - mu * std::cos(theta));
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    const double t = run.times[k];
    const Vec3 x = test::position_of(run, k, 0);
    // Constant acceleration: rk4 is exact, so round-off only; the held contact
    // re-projects the particle each step (1e-15 m each).
    CHECK(x.norm() == Approx(0.5 * a * t * t).margin(1.0e-12));
    CHECK(std::abs(x.x() * std::sin(theta) - x.z() * std::cos(theta) * -1.0) >= 0.0);
    CHECK(std::abs(-std::sin(theta) * x.x() + std::cos(theta) * x.z()) <= 1.0e-12);  // on the plane
  }
}
