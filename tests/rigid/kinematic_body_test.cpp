// Keyframed (kinematic) rigid bodies: they follow their motion exactly, have
// infinite mass in the impulse contact solver, and hand their surface velocity
// to what they touch: a paddle at constant v sends a resting ball off at 2v
// (e = 1), and a box on an accelerating platform rides along below mu g and
// slides at mu g above it.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "collision/collision_test_support.hpp"
#include "physim/core/errors.hpp"
#include "physim/state/state.hpp"

using namespace physim;

namespace {

Vec3 body_position(const test::CollisionRun& run, std::size_t sample, Index body) {
  return ConstBodyView(run.model.layout, run.states[sample]).x.col(body);
}
Vec3 body_velocity(const test::CollisionRun& run, std::size_t sample, Index body) {
  return run.model.bodies.inv_mass[static_cast<std::size_t>(body)] *
         ConstBodyView(run.model.layout, run.states[sample]).P.col(body);
}

/// Keys of x = a t^2 / 2 along x at z, every 0.25 s from -0.5 s to `end` + 0.5 s:
/// on a uniform grid the Catmull-Rom tangents of a parabola are its exact
/// slopes, so the cubic is the parabola itself on every segment from t = 0 on.
std::string parabola_keys(double a, double z, double end) {
  std::ostringstream out;
  out.precision(17);
  out << "[";
  for (double t = -0.5; t <= end + 0.5 + 1e-12; t += 0.25) {
    if (t > -0.5) out << ", ";
    out << "{t: " << t << ", position: [" << 0.5 * a * t * t << ", 0, " << z << "]}";
  }
  out << "]";
  return out.str();
}

std::string platform_scene(double a) {
  return R"(
duration: 1.0
solver: {integrator: rk4, dt: 1.0e-3, contact_iterations: 40}
output: {rate: 10}
gravity: [0, 0, -9.81]
rigid_bodies:
  - {name: platform, shape: box, size: [4, 4, 0.2], mass: 10, position: [0, 0, -0.1], friction: 0.5,
     motion: {interpolation: cubic, keyframes: )" +
         parabola_keys(a, -0.1, 1.0) + R"(}}
  - {name: crate, shape: box, size: [0.2, 0.2, 0.2], mass: 1, position: [0, 0, 0.1], friction: 0.5}
)";
}

}  // namespace

TEST_CASE("kinematic bodies: a paddle at constant v sends a resting ball off at 2v (e = 1)",
          "[rigid][contact][motion]") {
  // The paddle's face starts 0.35 m from the ball and moves at 1 m/s; with
  // infinite paddle mass and e = 1 the ball leaves at 2 m/s and the paddle
  // keeps its speed. No gravity, no friction.
  const std::string yaml = R"(
duration: 1.0
solver: {integrator: rk4, dt: 1.0e-3}
output: {rate: 10}
rigid_bodies:
  - {name: paddle, shape: box, size: [0.1, 1, 1], mass: 1, position: [-0.5, 0, 0], restitution: 1, friction: 0,
     motion: {keyframes: [{t: 0, position: [-0.5, 0, 0]}, {t: 2, position: [1.5, 0, 0]}]}}
  - {name: ball, shape: sphere, size: 0.1, mass: 0.3, position: [0, 0, 0], restitution: 1, friction: 0}
)";
  const test::CollisionRun run = test::run_yaml(yaml);
  REQUIRE(run.result.status == output::RunStatus::kComplete);
  const std::size_t last = run.times.size() - 1;
  REQUIRE(run.times[last] == 1.0);
  // One contact row whose target is -e vn exactly: the ball's speed is 2 m/s to
  // rounding (a few ulps of the 1 m/s relative speed).
  CHECK(std::abs(body_velocity(run, last, 1).x() - 2.0) <= 1.0e-12);
  CHECK(body_velocity(run, last, 1).tail<2>().cwiseAbs().maxCoeff() <= 1.0e-12);
  // The paddle is where its keys say at every sample, bit for bit (x = -0.5 + t
  // to rounding), at 1 m/s, through the impact.
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    CAPTURE(run.times[k]);
    CHECK(body_position(run, k, 0) == run.model.bodies.motion_of(0).at(run.times[k]).position);
    CHECK(std::abs(body_position(run, k, 0).x() - (-0.5 + run.times[k])) <= 1.0e-15);
    CHECK((body_velocity(run, k, 0) - Vec3(1, 0, 0)).cwiseAbs().maxCoeff() <= 1.0e-15);
  }
  // The face meets the ball at t = 0.35 s, when the ball's centre is at 0: at
  // t = 1 it is at 2 (1 - 0.35) = 1.3 m, within two steps' travel at 2 m/s (the
  // contact resolves at the end of the step in which it closes).
  CHECK(std::abs(body_position(run, last, 1).x() - 2.0 * (1.0 - 0.35)) <= 2.0 * 2.0 * 1.0e-3);
}

TEST_CASE("kinematic bodies: a crate rides a platform accelerating below mu g and slides above",
          "[rigid][contact][friction][motion]") {
  const double mu = 0.5, g = 9.81, h = 1.0e-3;
  SECTION("a = 2 m/s^2 < mu g = 4.9 m/s^2: it moves with the platform") {
    const test::CollisionRun run = test::run_yaml(platform_scene(2.0));
    REQUIRE(run.result.status == output::RunStatus::kComplete);
    for (std::size_t k = 1; k < run.times.size(); ++k) {
      const double t = run.times[k];
      CAPTURE(t);
      // The platform is the parabola (the cubic reproduces it: rounding of the keys).
      CHECK(std::abs(body_position(run, k, 0).x() - t * t) <= 1.0e-12);
      CHECK(std::abs(body_velocity(run, k, 0).x() - 2.0 * t) <= 1.0e-12);
      // Static friction sets the crate's velocity to the platform's at each step's
      // end; the solver's sweeps converge it far below 1e-6 m/s.
      CHECK(std::abs(body_velocity(run, k, 1).x() - 2.0 * t) <= 1.0e-6);
      // Its position is the sum of h v(t_k) over the steps, a h^2 N (N + 1) / 2:
      // ahead of a t^2 / 2 by a h t / 2. The bar is twice that.
      CHECK(std::abs(body_position(run, k, 1).x() - t * t) <= 2.0 * h * t);
    }
  }
  SECTION("a = 8 m/s^2 > mu g: it slides, accelerating at mu g") {
    const test::CollisionRun run = test::run_yaml(platform_scene(8.0));
    REQUIRE(run.result.status == output::RunStatus::kComplete);
    for (std::size_t k = 1; k < run.times.size(); ++k) {
      const double t = run.times[k];
      CAPTURE(t);
      CHECK(std::abs(body_velocity(run, k, 0).x() - 8.0 * t) <= 1.0e-12);
      // Each step's friction impulse is mu times the normal impulse m g h, so the
      // crate gains mu g h per step: v = mu g t. The first step's normal impulse
      // also stops the fall of g h (one step): 1 % of mu g t covers it at t >= 0.1.
      CHECK(std::abs(body_velocity(run, k, 1).x() - mu * g * t) <= 0.01 * mu * g * t);
    }
  }
}

TEST_CASE("kinematic bodies: bad motions are located errors", "[rigid][motion][scene]") {
  auto error_of = [](const std::string& yaml) -> std::string {
    try {
      scene::load_scene_text(yaml, "k.yaml", {});
    } catch (const SceneError& e) {
      return e.diagnostics().front().path + ": " + e.diagnostics().front().message;
    }
    return "accepted";
  };
  const std::string body = "duration: 1.0\nrigid_bodies:\n  - {name: p, shape: box, size: [1, 1, 1], mass: 1, ";
  CHECK(error_of(body + "position: [1, 0, 0], motion: {keyframes: [{t: 0, position: [0, 0, 0]}]}}\n") ==
        "rigid_bodies[0].motion: the motion at t = 0 is not the body's position and orientation");
  CHECK(error_of(body + "position: [0, 0, 0], velocity: [1, 0, 0], "
                        "motion: {keyframes: [{t: 0, position: [0, 0, 0]}]}}\n") ==
        "rigid_bodies[0].velocity: a keyframed body's velocities follow its keyframes");
  CHECK(error_of(body + "position: [0, 0, 0], motion: {keyframes: [{t: 1, position: [0, 0, 0]}, "
                        "{t: 0, position: [0, 0, 0]}]}}\n") ==
        "rigid_bodies[0].motion.keyframes[1].t: keyframe times must increase: t = 0 follows t = 1");
  CHECK(error_of("solver: {integrator: xpbd}\n" + body +
                 "position: [0, 0, 0], motion: {keyframes: [{t: 0, position: [0, 0, 0]}]}}\n")
            .rfind("rigid_bodies[0].motion: keyframed bodies are moved by the impulse contact solver", 0) == 0);
  CHECK(error_of(body + "position: [0, 0, 0], motion: {keyframes: [{t: 0, position: [0, 0, 0]}]}}\n"
                        "particles: [{name: q, position: [0, 0, 2]}]\n"
                        "constraints: [{type: distance, between: [q, {body: p}]}]\n")
            .rfind("constraints[0]: rigid body 'p' is keyframed", 0) == 0);
}
