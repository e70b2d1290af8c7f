// Rigid bodies against planes (collision/body_plane_contact.hpp): Coulomb
// friction turning sliding into rolling at the analytic time and speed, a
// bouncing ball's apex heights, and boxes and other shapes coming to rest.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "constraints/constraint_test_support.hpp"
#include "physim/collision/body_contact_solver.hpp"
#include "physim/collision/body_plane_contact.hpp"

namespace physim::collision {
namespace {

using constraint_test::load;
using constraint_test::run;
using constraint_test::Sample;

TEST_CASE("a sliding sphere rolls at 5/7 v0 from t = 2 v0 / (7 mu g)", "[rigid][collision]") {
  // Resting on the plane, each step's normal impulse is M g h (it cancels the
  // speed gravity added) and friction takes at most mu M g h: the discrete
  // Coulomb friction of the continuous law, so v = v0 - mu g t and
  // omega r = (5/2) mu g t hold at every sample to rounding, until they meet.
  const double v0 = 2.0, mu = 0.2, g = 9.81, r = 0.1;
  const std::string yaml =
      "duration: 1.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 100}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.2}\n"
      "rigid_bodies:\n  - {name: ball, shape: sphere, size: 0.1, mass: 1.0, position: [0, 0, 0.1], velocity: [2.0, 0, 0]}\n";
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double t_roll = 2 * v0 / (7 * mu * g);
  for (const Sample& sample : out.samples) {
    const ConstBodyView b(s.model->layout, sample.y);
    const double v = b.P(0, 0) / 1.0;
    const double spin = rigid::angular_velocity(*s.model, sample.y, 0).y() * r;
    // Rounding of ~1000 impulse updates on values of order 1: 1e-12.
    if (sample.t < t_roll - 1e-3) {
      CHECK(v == Approx(v0 - mu * g * sample.t).margin(1e-12));
      CHECK(spin == Approx(2.5 * mu * g * sample.t).margin(1e-12));
    } else if (sample.t > t_roll + 1e-3) {
      CHECK(v == Approx(5.0 / 7.0 * v0).margin(1e-12));
      CHECK(spin == Approx(5.0 / 7.0 * v0).margin(1e-12));
    }
    // Stays on the plane: it settles into the contact solver's slop (no deeper
    // than one step's fall g h^2/2 below it, what the integrator adds before the
    // position pass) and never rises above its resting height.
    CHECK(b.x(2, 0) <= 0.1);
    CHECK(b.x(2, 0) >= 0.1 - kLinearSlop - 0.5 * g * 1e-6);
  }
}

TEST_CASE("a ball bounces to e^2 of its drop height", "[rigid][collision]") {
  // Dropped with its bottom 1 m above the floor, e = 0.5: apex 0.25 m after the first
  // bounce. The impact is found at the end of a step (not located inside it): the
  // impact speed v_i = 4.43 m/s is off by at most g h, which moves the apex
  // e^2 v_i g h / g = e^2 v_i h; and the ball leaves from up to v_i h inside
  // the floor, of which the position iterations remove 3/4 (two sweeps of
  // half). Together at most (1 + e^2) v_i h = 5.5 mm.
  const std::string yaml =
      "duration: 1.4\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 1000}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5}\n"
      "rigid_bodies:\n  - {name: ball, shape: sphere, size: 0.1, mass: 1.0, position: [0, 0, 1.1]}\n";
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double t_impact = std::sqrt(2.0 / 9.81);
  double apex = 0.0;
  for (const Sample& sample : out.samples) {
    if (sample.t > t_impact + 0.01) apex = std::max(apex, ConstBodyView(s.model->layout, sample.y).x(2, 0) - 0.1);
  }
  INFO("apex " << apex << " m");
  CHECK(apex == Approx(0.25).margin((1 + 0.25) * std::sqrt(2 * 9.81) * 1e-3));
}

TEST_CASE("dropped bodies come to rest on the floor without sinking", "[rigid][collision]") {
  // A box dropped flat, a box dropped tilted and spinning, a capsule and a cylinder
  // dropped tilted, e = 0.5, mu = 0.5: every bounce slower than kBodyBounceSpeed is
  // inelastic and friction stops the sliding, so all end at rest.
  const std::string yaml =
      "duration: 3.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 100}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}\n"
      "rigid_bodies:\n"
      "  - {name: flat, shape: box, size: [0.4, 0.3, 0.2], mass: 2.0, position: [0, 0, 0.6]}\n"
      "  - {name: tilted, shape: box, size: [0.4, 0.3, 0.2], mass: 2.0, position: [2, 0, 0.6],\n"
      "     orientation: [0.9659258262890683, 0.1830127018922193, 0.1830127018922193, 0.0], angular_velocity: [0, 0, 1]}\n"
      "  - {name: pill, shape: capsule, size: [0.05, 0.3], mass: 1.0, position: [3, 0, 0.6],\n"
      "     orientation: [0.9238795325112867, 0.3826834323650898, 0, 0]}\n"
      "  - {name: can, shape: cylinder, size: [0.1, 0.3], mass: 1.0, position: [4, 0, 0.6],\n"
      "     orientation: [0.9238795325112867, 0.3826834323650898, 0, 0]}\n";
  // rk4 at fixed steps, and dopri5 whose adaptive steps are capped at solver.dt
  // with bodies and planes (contact is resolved at step ends).
  for (const char* integrator : {"rk4", "dopri5"}) {
    INFO(integrator);
    const auto s = load(yaml, {std::string("solver.integrator=") + integrator});
    const auto out = run(s);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    // Resting: each step gravity adds g h and the contact impulse removes it before
    // the sample, so a body at rest samples at zero velocity to rounding (measured
    // 1.5e-13 J for the four); the bar is 1e-8 J, from t = 2 s on.
    for (const Sample& sample : out.samples) {
      if (sample.t >= 2.0) CHECK(sample.observables.kinetic_energy < 1e-8);
    }
    // Not sunk: every support point at most the slop plus one step's fall
    // g h^2 / 2 = 4.9e-6 m below the floor (the position iterations leave the
    // slop, collision/body_contact_solver.hpp), and not above it by more than that.
    const double sink = kLinearSlop + 0.5 * 9.81 * 1e-6;
    const Sample& last = out.samples.back();
    for (Index k = 0; k < s.model->body_count(); ++k) {
      std::array<Vec3, rigid::kMaxSupportPoints> points;
      const int count = support_points(*s.model, last.y, k, Vec3::UnitZ(), points.data());
      double lowest = 1e9;
      for (int c = 0; c < count; ++c) lowest = std::min(lowest, points[static_cast<std::size_t>(c)].z());
      CHECK(lowest > -sink);
      CHECK(lowest < sink);
    }
    // The flat box rests on its face: centre at half its height.
    CHECK(ConstBodyView(s.model->layout, last.y).x(2, 0) == Approx(0.1).margin(sink));
  }
}

}  // namespace
}  // namespace physim::collision
