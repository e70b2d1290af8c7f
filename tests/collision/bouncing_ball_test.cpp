// The bouncing ball against REFERENCES.md: impacts at t1 (1 + 2 (e + ... + e^n)),
// t1 = sqrt(2 h / g), apex heights e^(2n) h; energy drops by exactly the
// restitution loss at each bounce.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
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

TEST_CASE("bouncing ball, project: apex heights within the bound from the step", "[collision]") {
  // Derivation. project detects the impact at the end of the step that crossed
  // the floor, up to h after the impact, by when the ball falls g*delta faster
  // (delta in [0, h)); it is put back on the floor and leaves at e (s + g delta),
  // then flies exactly (rk4 is exact on the parabola) and lands at that speed.
  // So the impact speeds obey s_0 = sqrt(2 g H) and
  //   e s_n <= s_{n+1} <= e (s_n + g h),
  // and the n-th apex s_n^2 / (2 g) lies between the exact e^(2n) H and
  // the bound from the upper recursion.
  const double h = 1.0e-3;
  const test::CollisionRun run = test::run_yaml(ball_scene("{integrator: rk4, dt: 1.0e-3}", "project"));
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  REQUIRE(run.events.size() >= 10);
  double upper = std::sqrt(2.0 * kG * kH);
  for (int n = 0; n < 10; ++n) {
    upper = kE * (upper + kG * h);
    const sim::CollisionRecord& ev = run.events[static_cast<std::size_t>(n)];
    const double rebound = ev.impulse.z() / 0.5 - ev.normal_speed;
    const double apex = rebound * rebound / (2.0 * kG);
    const double exact = std::pow(kE, 2 * (n + 1)) * kH;
    CAPTURE(n, apex, exact, upper * upper / (2 * kG));
    CHECK(apex >= exact * (1.0 - 1.0e-12));
    CHECK(apex <= upper * upper / (2.0 * kG) * (1.0 + 1.0e-12));
    // The detection is late by less than a step per bounce so far.
    CHECK(ev.t >= impact_time(n) - 1.0e-12);
  }
  // project's price is real: the 10th apex is high by far more than backtrack's 1e-6
  // (7.9% measured at h = 1 ms, since each bounce adds g h of speed).
  const double rebound = run.events[9].impulse.z() / 0.5 - run.events[9].normal_speed;
  CHECK(rebound * rebound / (2.0 * kG) > 1.01 * std::pow(kE, 20) * kH);
}

TEST_CASE("bouncing ball: energy drops by exactly the restitution loss, then it rests", "[collision]") {
  const test::CollisionRun run = test::run_yaml(
      ball_scene("{integrator: rk4, dt: 1.0e-3}", "backtrack"), {"duration=5.0"});
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  // Between impacts the total energy is m g (height of the centre) + KE, which
  // after n bounces is m g (r + e^(2n) H): compare each sample with the number
  // of impacts before it. Tolerance: the impact time is found to ~1e-15 s, and
  // the energy of the ball itself to round-off (rk4 is exact on the parabola).
  const double m = 0.5, r = 0.1;
  std::size_t impacts = 0;
  int checked = 0;
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    while (impacts < run.events.size() && run.events[impacts].t < run.times[k]) ++impacts;
    if (impacts > 12) break;
    const double expected = m * kG * (r + std::pow(kE, 2 * static_cast<int>(impacts)) * kH);
    CHECK(run.observables[k].total_energy == Approx(expected).epsilon(1.0e-9));
    ++checked;
  }
  CHECK(checked > 200);
  // After the accumulation time t1 (1 + e)/(1 - e) = 4.064 s it rests on the floor.
  const double t_rest = std::sqrt(2.0 * kH / kG) * (1.0 + kE) / (1.0 - kE);
  REQUIRE(run.events.back().rests);
  CHECK(run.events.back().t < t_rest);
  CHECK(run.events.back().t > t_rest - 0.01);
  const std::size_t last = run.times.size() - 1;
  CHECK(test::position_of(run, last, 0).z() == r);
  CHECK(test::velocity_of(run, last, 0).z() == 0.0);
  CHECK(run.observables[last].contact_count == 1);
}

TEST_CASE("bouncing ball, project: every impact rests exactly when slower than v_rest + 2 g h", "[collision]") {
  // project sees an impact only at the end of the step that crossed the floor,
  // so its rule (README "Resting contact") is: an impact slower than
  // v_rest + 2 |a_n| h while pressed onto the plane ends in rest, a faster one
  // bounces. Here a_n = -g exactly (gravity alone acts on the flying ball), so
  // each recorded impact's rest flag must equal (speed < v_rest + 2 g h).
  //
  // The impact speeds obey e s_n <= s_(n+1) <= e (s_n + g h) (the derivation
  // above: it leaves at e s_n and lands at that speed, found up to h later).
  // e = 0.6 is chosen so that the rule is decided by the run, not by luck:
  // - the upper recursion u_(n+1) = e (u_n + g h) falls to its fixed point
  //   e g h / (1 - e) = 1.5 g h, below the threshold, so the ball must come to
  //   rest, at an impact no later than the first n with u_n < threshold (with
  //   e = 0.8 the fixed point is 4 g h and the ball may bounce forever);
  // - one bounce keeps e >= (v_rest + g h) / (v_rest + 2 g h) (0.52 at h = 1 ms)
  //   of the speed, so the first impact under the threshold is above
  //   v_rest + g h: a rule with g h for 2 g h would call it a bounce.
  const double e = 0.6;
  const double h = GENERATE(1.0e-3, 2.0e-3);
  CAPTURE(h);
  const double v_rest = 1.0e-3;  // the default collisions.resting_speed
  const double threshold = v_rest + 2.0 * kG * h;
  REQUIRE(e * threshold > v_rest + kG * h);
  char solver[64];
  std::snprintf(solver, sizeof solver, "{integrator: rk4, dt: %.17g}", h);
  const test::CollisionRun run =
      test::run_yaml(ball_scene(solver, "project"), {"planes[0].restitution=0.6", "duration=3.0"});
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  std::size_t rest = run.events.size();
  for (std::size_t k = 0; k < run.events.size(); ++k) {
    const sim::CollisionRecord& ev = run.events[k];
    CAPTURE(k, ev.t, ev.normal_speed, threshold);
    // No impact so close to the threshold that the last bits of h (the sample
    // interval over a whole number of steps) could decide it.
    REQUIRE(std::abs(ev.normal_speed - threshold) > 1.0e-9 * threshold);
    CHECK(ev.rests == (ev.normal_speed < threshold));
    if (ev.rests && rest == run.events.size()) rest = k;
  }
  // It rests at the first impact under the threshold, and that is the last event.
  REQUIRE(rest < run.events.size());
  CHECK(rest == run.events.size() - 1);
  const double t_rest = run.events[rest].t;

  // When: between the exact ball's first impact under the threshold (lower
  // recursion s_n >= e^n s_0, impacts no earlier than the exact ones) and the
  // upper recursion's (each flight at most 2 e u_n / g, each detection at most
  // h late).
  const double s0 = std::sqrt(2.0 * kG * kH), t0 = std::sqrt(2.0 * kH / kG);
  std::size_t n_min = 0;
  double t_min = t0;
  for (double s = s0; s >= threshold; s *= e, ++n_min) t_min += 2.0 * e * s / kG;
  std::size_t n_max = 0;
  double t_max = t0 + h;
  for (double u = s0 + kG * h; u >= threshold; u = e * (u + kG * h), ++n_max) t_max += 2.0 * e * u / kG + h;
  CAPTURE(n_min, n_max, t_min, t_rest, t_max);
  CHECK(rest >= n_min);
  CHECK(rest <= n_max);
  CHECK(t_rest >= t_min * (1.0 - 1.0e-12));
  CHECK(t_rest <= t_max * (1.0 + 1.0e-12));
  // From then on it lies on the floor, held there exactly.
  const double r = 0.1;
  int held = 0;
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    if (run.times[k] <= t_rest) continue;
    CHECK(test::position_of(run, k, 0).z() == r);
    CHECK(test::velocity_of(run, k, 0).z() == 0.0);
    ++held;
  }
  CHECK(held > 10);
}
