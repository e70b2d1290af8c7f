// Sphere pairs through the whole pipeline: head-on and oblique collisions
// against the closed forms, fast pairs that pass through each other within one
// step, and Newton's cradle passing momentum through a touching row.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "collision/collision_test_support.hpp"

using namespace physim;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// a (1 kg, r 0.1) at (-1, offset, 0) moving at v1 along x towards b (3 kg,
/// r 0.2) at (1, 0, 0) moving at v2; restitution e, and friction mu when mu > 0
/// (the scene default 0 otherwise).
std::string two_spheres(const std::string& solver, double e, double offset, double v1, double v2, double mu = 0) {
  char friction[64] = "";
  if (mu > 0) std::snprintf(friction, sizeof friction, ", friction: %.17g", mu);
  char yaml[768];
  std::snprintf(yaml, sizeof yaml,
                "duration: 2.0\nsolver: %s\noutput: {rate: 10}\n"
                "particles:\n"
                "  - {name: a, position: [-1, %.17g, 0], velocity: [%.17g, 0, 0], mass: 1.0, radius: 0.1}\n"
                "  - {name: b, position: [1, 0, 0], velocity: [%.17g, 0, 0], mass: 3.0, radius: 0.2}\n"
                "collisions: {restitution: %.17g%s}\n",
                solver.c_str(), offset, v1, v2, e, friction);
  return yaml;
}

}  // namespace

TEST_CASE("two spheres head-on: closed-form velocities and impact time", "[collision]") {
  const double e = GENERATE(1.0, 0.5, 0.0);
  const auto solver = GENERATE(as<std::string>{}, "{integrator: rk4, dt: 1.0e-2}", "{integrator: dopri5}");
  CAPTURE(e, solver);
  const double m1 = 1.0, m2 = 3.0, v1 = 2.0, v2 = -1.0;
  const test::CollisionRun run = test::run_yaml(two_spheres(solver, e, 0.0, v1, v2));
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  REQUIRE(run.events.size() == 1);
  // Contact when the gap 2 - 0.3 closes at 3 m/s.
  CHECK(run.events[0].t == Approx(1.7 / 3.0).epsilon(1e-12));
  const std::size_t last = run.times.size() - 1;
  const double u1 = (m1 * v1 + m2 * v2 - m2 * e * (v1 - v2)) / (m1 + m2);
  const double u2 = (m1 * v1 + m2 * v2 + m1 * e * (v1 - v2)) / (m1 + m2);
  // Round-off only: straight lines are integrated exactly by both methods.
  CHECK(test::velocity_of(run, last, 0).x() == Approx(u1).margin(16 * kEps));
  CHECK(test::velocity_of(run, last, 1).x() == Approx(u2).margin(16 * kEps));
  // Momentum exactly (to round-off), energy lost (1 - e^2) mu u^2 / 2.
  const Vec3 p0 = run.observables.front().linear_momentum, p1 = run.observables.back().linear_momentum;
  CHECK((p1 - p0).norm() <= 16 * kEps * p0.norm() + 16 * kEps);
  const double lost = run.observables.front().kinetic_energy - run.observables.back().kinetic_energy;
  CHECK(lost == Approx((1 - e * e) * 0.5 * (m1 * m2 / (m1 + m2)) * 9.0).margin(1e-13));
}

TEST_CASE("two spheres oblique: the impulse acts along the line of centres", "[collision]") {
  const double e = GENERATE(1.0, 0.5, 0.0);
  CAPTURE(e);
  const double m1 = 1.0, m2 = 3.0, R = 0.3, b = 0.15;  // impact parameter b < R
  const test::CollisionRun run = test::run_yaml(two_spheres("{integrator: rk4, dt: 1.0e-2}", e, b, 2.0, 0.0));
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  REQUIRE(run.events.size() == 1);
  // At contact the centres are R apart: a at (1 - sqrt(R^2 - b^2), b), so the
  // normal from b to a is n = (-sqrt(R^2 - b^2), b) / R, reached at t = (2 - sqrt(R^2 - b^2)) / 2.
  const double c = std::sqrt(R * R - b * b);
  CHECK(run.events[0].t == Approx((2.0 - c) / 2.0).epsilon(1e-12));
  const Vec3 n(-c / R, b / R, 0.0);
  const Vec3 v1(2.0, 0, 0);
  const double un = v1.dot(n);
  const Vec3 u1 = v1 - (1 + e) * m2 / (m1 + m2) * un * n;
  const Vec3 u2 = (1 + e) * m1 / (m1 + m2) * un * n;
  const std::size_t last = run.times.size() - 1;
  CHECK((test::velocity_of(run, last, 0) - u1).norm() <= 1e-12);
  CHECK((test::velocity_of(run, last, 1) - u2).norm() <= 1e-12);
}

TEST_CASE("two spheres oblique with friction: tangential velocities of Coulomb slip and stick", "[collision]") {
  // The oblique geometry above, e = 0.5, with friction mu on both spheres (the
  // pair's mu is their geometric mean, mu). Closed forms from the two laws,
  // not from impulse.cpp: with n the line of centres at contact, the normal
  // parts are the 1D collision's; along the tangent the pair keeps its
  // momentum (M = m1 + m2), so v1t' = vt_cm + (m2 / M) ut', v2t' = vt_cm -
  // (m1 / M) ut' with vt_cm = m1 v1t / M (b is at rest), and Coulomb's
  // |Jt| = mu Jn, Jn = (1 + e) |un| m1 m2 / M, takes mu (1 + e) |un| off the
  // relative slip ut while that is less than |ut| (slip), else ut' = 0 (stick).
  const double e = 0.5, m1 = 1.0, m2 = 3.0, M = m1 + m2, R = 0.3, b = 0.15;
  const double c = std::sqrt(R * R - b * b);
  const Vec3 n(-c / R, b / R, 0.0);
  const Vec3 v1(2.0, 0, 0);
  const double un = v1.dot(n);      // -2c/R = -1.73 m/s
  const Vec3 ut = v1 - un * n;      // |ut| = 2b/R = 1 m/s
  // mu (1 + e) |un| = 2.6 mu against |ut| = 1: slip below mu = 0.385. mu = 0.2
  // slips; mu = 0.5 sticks, and would slip with half the friction (0.65 < 1).
  const double mu = GENERATE(0.2, 0.5);
  CAPTURE(mu);
  const double taken = mu * (1 + e) * std::abs(un);
  const bool sticks = taken >= ut.norm();
  CHECK(sticks == (mu == 0.5));
  const Vec3 ut_after = sticks ? Vec3::Zero() : Vec3((1.0 - taken / ut.norm()) * ut);
  const Vec3 vt_cm = m1 * ut / M;
  const Vec3 u1 = vt_cm + (m2 / M) * ut_after + (m1 - m2 * e) / M * un * n;
  const Vec3 u2 = vt_cm - (m1 / M) * ut_after + m1 * (1 + e) / M * un * n;

  const test::CollisionRun run = test::run_yaml(two_spheres("{integrator: rk4, dt: 1.0e-2}", e, b, 2.0, 0.0, mu));
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  REQUIRE(run.events.size() == 1);
  CHECK(run.events[0].t == Approx((2.0 - c) / 2.0).epsilon(1e-12));
  // Tolerance: the event is located to a gap of 1e-3 of the contact slop,
  // 1e-13 (1 + |x| + R) < 2.1e-13 m; at the closing speed |un| = 1.73 m/s that
  // is 1.2e-13 s, in which the relative position moves |u| dt < 2.5e-13 m and
  // turns n by at most 2.5e-13 / R = 8e-13 rad; the velocities after depend on
  // n by less than (1 + e + mu (1 + e)) |u| ~ 4 m/s per rad: 3.3e-12 m/s, plus
  // round-off. The straight flight after the impact is exact in rk4.
  const double tol = 1e-11;
  const std::size_t last = run.times.size() - 1;
  CHECK((test::velocity_of(run, last, 0) - u1).norm() <= tol);
  CHECK((test::velocity_of(run, last, 1) - u2).norm() <= tol);
  // The relative tangential velocity after: what is left of the slip, or none.
  const Vec3 rel = test::velocity_of(run, last, 0) - test::velocity_of(run, last, 1);
  CHECK(((rel - rel.dot(n) * n) - ut_after).norm() <= tol);
}

TEST_CASE("fast spheres that would pass through each other within one step collide", "[collision]") {
  // 10 m/s each way with dt = 0.1 s: 1 m per step, over three times the sum of
  // the radii; the end-of-step states never overlap, the swept test sees it.
  const test::CollisionRun run = test::run_yaml(two_spheres("{integrator: rk4, dt: 0.1}", 1.0, 0.05, 10.0, -10.0));
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  REQUIRE(run.events.size() == 1);
  const std::size_t last = run.times.size() - 1;
  CHECK(test::velocity_of(run, last, 0).x() < 0.0);  // bounced back
  CHECK(test::position_of(run, last, 0).x() < test::position_of(run, last, 1).x());
}

TEST_CASE("Newton's cradle passes the striker's momentum through the row", "[collision]") {
  // Five touching spheres (centres 2r apart) and a striker; e = 1, equal masses:
  // the far sphere leaves with the striker's speed and all others stop.
  const auto solver = GENERATE(as<std::string>{}, "{integrator: rk4, dt: 1.0e-3}", "{integrator: dopri5}");
  CAPTURE(solver);
  std::string yaml = "duration: 1.0\nsolver: " + solver + "\noutput: {rate: 10}\nparticles:\n"
                     "  - {name: striker, position: [-0.5, 0, 0], velocity: [1, 0, 0], radius: 0.05}\n";
  for (int k = 0; k < 5; ++k) {
    char row[128];
    std::snprintf(row, sizeof row, "  - {position: [%.17g, 0, 0], radius: 0.05}\n", 0.1 * k);
    yaml += row;
  }
  const test::CollisionRun run = test::run_yaml(yaml);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const std::size_t last = run.times.size() - 1;
  for (Index i = 0; i < 5; ++i) CHECK(test::velocity_of(run, last, i).norm() <= 1e-14);
  CHECK(test::velocity_of(run, last, 5).x() == Approx(1.0).margin(1e-14));
  // The impact: the striker's gap 0.4 closes at 1 m/s.
  CHECK(run.events.front().t == Approx(0.4).epsilon(1e-12));
  CHECK(run.events.size() == 5);
  CHECK(run.observables.back().kinetic_energy == Approx(0.5).epsilon(1e-14));
}
