// The penalty method: a one-sided spring k and damper c along the normal inside
// f(t, y). With c = 0 it is conservative (the spring's energy is part of the
// observables), the deepest penetration solves k d^2/2 - m g d = m v^2/2, and
// an equal-mass head-on pair exchanges velocities like an elastic impulse.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "collision/collision_test_support.hpp"

using namespace physim;

TEST_CASE("penalty floor: energy conserved without damping, penetration as predicted", "[collision]") {
  const double m = 0.5, k = 1.0e5, g = 9.81, h = 1.0;
  const test::CollisionRun run = test::run_yaml(
      "duration: 1.0\nsolver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-12}\noutput: {rate: 10000}\n"
      "gravity: [0, 0, -9.81]\nparticles:\n  - {position: [0, 0, 1.1], mass: 0.5, radius: 0.1}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1]}\n"
      "collisions: {response: penalty, stiffness: 1.0e5, damping: 0}\n");
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  CHECK(run.events.empty());  // no impulses with penalty
  const double e0 = run.observables.front().total_energy;
  double deepest = 0.0;
  int in_contact = 0;
  for (std::size_t s = 0; s < run.times.size(); ++s) {
    // Per-step error rtol = 1e-10 on a run of some 10^3 steps: 1e-6 of E is generous.
    CHECK(run.observables[s].total_energy == Approx(e0).epsilon(1.0e-6));
    deepest = std::max(deepest, 0.1 - test::position_of(run, s, 0).z());
    in_contact += run.observables[s].contact_count;
  }
  const double v2 = 2.0 * g * h;
  const double d_max = (m * g + std::sqrt(m * g * m * g + k * m * v2)) / k;  // 9.9 mm
  // Samples every 0.1 ms on an oscillation of omega = sqrt(k/m) = 447 rad/s miss
  // the peak by at most omega^2 (dt/2)^2 / 2 = 2.5e-4 relative.
  CHECK(deepest <= d_max * (1.0 + 1.0e-9));
  CHECK(deepest >= d_max * (1.0 - 2.5e-4));
  // Contact lasts about pi sqrt(m/k) = 7.0 ms: some 70 samples of 1e-4 s.
  CHECK(in_contact > 60);
  CHECK(in_contact < 80);
}

TEST_CASE("penalty with damping dissipates, and equal spheres exchange velocities without it", "[collision]") {
  const test::CollisionRun damped = test::run_yaml(
      "duration: 1.0\nsolver: {integrator: dopri5, rtol: 1.0e-9}\noutput: {rate: 100}\n"
      "gravity: [0, 0, -9.81]\nparticles:\n  - {position: [0, 0, 1.1], mass: 0.5, radius: 0.1}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1]}\n"
      "collisions: {response: penalty, stiffness: 1.0e5, damping: 20}\n");
  REQUIRE(damped.result.exit_code == ExitCode::kSuccess);
  CHECK(damped.observables.back().total_energy < 0.9 * damped.observables.front().total_energy);

  const test::CollisionRun pair = test::run_yaml(
      "duration: 1.0\nsolver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-12}\noutput: {rate: 10}\n"
      "particles:\n  - {position: [-0.5, 0, 0], velocity: [1, 0, 0], radius: 0.1}\n"
      "  - {position: [0.5, 0, 0], radius: 0.1}\n"
      "collisions: {response: penalty, stiffness: 1.0e4, damping: 0}\n");
  REQUIRE(pair.result.exit_code == ExitCode::kSuccess);
  const std::size_t last = pair.times.size() - 1;
  // A linear spring contact between equal masses is a half period of the
  // relative oscillation: the velocities swap exactly in exact arithmetic;
  // dopri5 at rtol 1e-10 keeps them to about 1e-8.
  CHECK(test::velocity_of(pair, last, 0).norm() <= 1.0e-7);
  CHECK(test::velocity_of(pair, last, 1).x() == Approx(1.0).epsilon(1.0e-7));
}
