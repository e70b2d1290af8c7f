// The generic suite every registered integrator runs (Drake's typed suites, odeint's
// mpl::vector): observed convergence order, failure propagation, honest evaluation
// counts, refusal of unsuitable systems, and quadrature exactness.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "integrators/integrator_test_support.hpp"
#include "physim/integrators/registry.hpp"
#include "support/analytic_systems.hpp"

namespace {

using physim::Status;
using physim::StatusCode;
using physim::VectorXd;
using physim::integrators::IntegratorInfo;
using physim::integrators::OdeSystem;
using physim::integrators::registry;
using physim::integrators::StepResult;
using physim::testing::HarmonicOscillator;
using physim::testing::kExactnessTolerance;
using physim::testing::quadrature_error;
using physim::testing::observed_order;
using physim::testing::PolynomialRate;
using physim::testing::run_fixed_steps;

const IntegratorInfo& any_registered() {
  return registry()[GENERATE(Catch::Generators::range(std::size_t{0}, registry().size()))];
}

// Implicit entries need OdeSystem::linearisation, which these test systems lack:
// they run their own suite (tests/implicit/). Position-based entries need the
// second-order split and a Model's constraints: tests/pbd/.
bool needs_linearisation(const IntegratorInfo& info) { return info.implicit || info.position_based; }

// Error control so loose that an adaptive method accepts every step of the fixed
// sizes used here: their error estimates are below ~1 (|y| <= ~1 and h <= 0.5), so
// with rtol = atol = 1e6 every weighted error norm is below ~1e-6.
constexpr double kLooseTolerance = 1.0e6;

// A fresh instance for fixed-step use: adaptive methods get the loose control
// above, so that step() takes exactly the h it is given (the generic suite's
// assumption); their proposals h_next are ignored.
std::unique_ptr<physim::integrators::Integrator> make_for_fixed_steps(const IntegratorInfo& info) {
  auto integrator = info.make();
  if (integrator->is_adaptive()) {
    physim::integrators::ErrorControl loose = integrator->default_error_control();
    loose.rtol = kLooseTolerance;
    loose.atol = kLooseTolerance;
    integrator->set_error_control(loose);
  }
  return integrator;
}

// Observed order: errors at h, h/2, h/4 give two ratios, each of which must be
// within this of the nominal order. An error e(h) = C h^p (1 + c h + ...) gives
// log2(e(h)/e(h/2)) = p + log2((1 + c h) / (1 + c h/2)) ~ p + c h / (2 ln 2), so
// 0.15 allows c h up to about 0.2 at the coarsest step.
constexpr double kOrderTolerance = 0.15;

// The oscillator runs for 2 s (a third of a period at omega = 1: long enough for
// the error to build up, short enough that a phase error has not wrapped around).
constexpr double kConvergenceInterval = 2.0;

// The coarsest step is chosen per order so that h0^p ~ kTargetError: then
//  - asymptotic regime: the correction c h above is at most ~0.1 (p = 4, h0 = 0.1,
//    with c ~ omega / 6 for RK4), 0.01 for p = 2 and 1e-4 for p = 1;
//  - well above round-off: the smallest error, C (h0/4)^p ~ C 1e-4 / 4^p, is at
//    least ~4e-7 C with C >= ~0.01 (RK4: C ~ T omega^5 / 120), i.e. >= ~4e-9,
//    far above 1e3 eps |y| ~ 2e-13 and the accumulated rounding n eps |y| <= 2e-11
//    of the longest run (n = 80000 Euler steps). Measured: 4e-9 (rk4, damped).
// CAUTION: for p > 4 (dop853 ...) this rule would drive the finest error towards
// round-off; such methods need a longer interval or a stiffer oscillator here.
constexpr double kTargetError = 1e-4;

// The rule above makes the finest error ~C 1e-4 / 4^p: still above round-off at
// p = 5 (dopri5: measured 3e-11 to 5e-11, a hundred times kRoundOffFloor), not at
// p = 8 (dop853: n0 = 7, and the second ratio measures 4.7 instead of 8 because
// its finest error is round-off).
constexpr int kHighestOrderMeasuredHere = 5;

// Errors below this are round-off, not truncation: 1e3 eps |y| with |y| <= 1.
constexpr double kRoundOffFloor = 1e3 * std::numeric_limits<double>::epsilon();

long coarsest_step_count(int order) {
  const double h0 = std::pow(kTargetError, 1.0 / order);
  return std::lround(std::ceil(kConvergenceInterval / h0));
}

// Endpoint error |y_h(T) - y(T)|_2 of a fresh integrator over [0, T] in `steps` steps.
double endpoint_error(const IntegratorInfo& info, const HarmonicOscillator& oscillator,
                      long steps) {
  const auto integrator = make_for_fixed_steps(info);
  const double h = kConvergenceInterval / static_cast<double>(steps);
  const auto run = run_fixed_steps(*integrator, oscillator.system(), 0.0,
                                   oscillator.initial_state(), h, steps);
  INFO(run.failure);
  REQUIRE(run.ok);
  return (run.y - oscillator.exact_state(run.t)).norm();
}

// Wraps `base`; the `fail_at`-th call (1-based) returns a fatal status. Counts calls.
OdeSystem failing_on_call(const OdeSystem& base, int fail_at, int& calls) {
  OdeSystem system = base;
  system.derivative = [&calls, fail_at, f = base.derivative](double t, const VectorXd& y,
                                                             VectorXd& dydt) {
    ++calls;
    if (calls == fail_at) return Status::fatal("injected failure");
    return f(t, y, dydt);
  };
  return system;
}

}  // namespace

TEST_CASE("every integrator: observed order on the harmonic oscillator", "[integrators]") {
  const IntegratorInfo& info = any_registered();
  if (needs_linearisation(info)) return;
  // kTargetError's rule drives the finest error of an order-8 method to round-off
  // (see the CAUTION there): dop853's order is measured in embedded_pair_test.cpp.
  if (info.order > kHighestOrderMeasuredHere) return;
  // Undamped, and damped (velocity-dependent force: verlet must stay order 2).
  const double damping = GENERATE(0.0, 0.5);
  CAPTURE(info.name, info.order, damping);
  const HarmonicOscillator oscillator{.omega = 1.0, .damping = damping};

  const long n0 = coarsest_step_count(info.order);
  const double e0 = endpoint_error(info, oscillator, n0);
  const double e1 = endpoint_error(info, oscillator, 2 * n0);
  const double e2 = endpoint_error(info, oscillator, 4 * n0);
  const double p01 = observed_order(e0, e1);
  const double p12 = observed_order(e1, e2);
  CAPTURE(n0, e0, e1, e2, p01, p12);

  CHECK(e2 > kRoundOffFloor);
  CHECK(std::abs(p01 - info.order) <= kOrderTolerance);
  CHECK(std::abs(p12 - info.order) <= kOrderTolerance);
}

TEST_CASE("every integrator: a failing derivative leaves t and y unchanged", "[integrators]") {
  const IntegratorInfo& info = any_registered();
  if (needs_linearisation(info)) return;
  // Fail on a fresh integrator, and after one good step (cached data, e.g. verlet's
  // acceleration or a first-same-as-last stage).
  const int warm_up_steps = GENERATE(0, 1);
  CAPTURE(info.name, warm_up_steps);
  const HarmonicOscillator oscillator{.omega = 1.0, .damping = 0.5};
  const OdeSystem good = oscillator.system();
  constexpr double kStep = 0.1;

  // Reference: the same steps with a derivative that never fails.
  const auto reference = make_for_fixed_steps(info);
  double t_reference = 0.0;
  VectorXd y_reference = oscillator.initial_state();
  for (int n = 0; n < warm_up_steps; ++n) reference->step(good, t_reference, kStep, y_reference);
  const double t_before = t_reference;
  const VectorXd y_before = y_reference;
  const int calls_per_step = reference->step(good, t_reference, kStep, y_reference).rhs_evaluations;
  REQUIRE(calls_per_step >= 1);

  // Fail on each of the calls a step makes, in turn.
  for (int fail_at = 1; fail_at <= calls_per_step; ++fail_at) {
    CAPTURE(fail_at);
    const auto integrator = make_for_fixed_steps(info);
    double t = 0.0;
    VectorXd y = oscillator.initial_state();
    for (int n = 0; n < warm_up_steps; ++n) integrator->step(good, t, kStep, y);
    int calls = 0;
    const StepResult failed = integrator->step(failing_on_call(good, fail_at, calls), t, kStep, y);

    CHECK(failed.status.code() == StatusCode::kFatal);
    CHECK(failed.status.message() == "injected failure");
    CHECK_FALSE(failed.accepted);
    CHECK(failed.h_taken == 0.0);
    CHECK(failed.rhs_evaluations == fail_at);
    CHECK(calls == fail_at);
    CHECK(t == t_before);
    CHECK(y == y_before);

    // The integrator is still usable: retrying gives exactly the undisturbed step.
    const StepResult retried = integrator->step(good, t, kStep, y);
    CHECK(retried.status.is_ok());
    CHECK(t == t_reference);
    CHECK(y == y_reference);
  }
}

TEST_CASE("every integrator: step result fields", "[integrators]") {
  const IntegratorInfo& info = any_registered();
  if (needs_linearisation(info)) return;
  CAPTURE(info.name);
  const HarmonicOscillator oscillator{.omega = 2.0, .damping = 0.3};
  int calls = 0;
  // fail_at = 0 never triggers: this only counts the calls.
  const OdeSystem counted = failing_on_call(oscillator.system(), 0, calls);
  // The registry's flag and the instance agree on adaptivity.
  const auto integrator = info.make();
  REQUIRE(integrator->is_adaptive() == info.embedded);
  double t = 0.5;
  VectorXd y = oscillator.initial_state();
  // With the default tolerances (rtol 1e-6, atol 1e-9) this step is too long for
  // the low-order pairs, so adaptive methods both reject and accept here.
  constexpr double kStep = 0.01;
  int accepted = 0;
  for (int n = 0; n < 8; ++n) {
    CAPTURE(n);
    const int calls_before = calls;
    const double t_before = t;
    const VectorXd y_before = y;
    const StepResult result = integrator->step(counted, t, kStep, y);
    CHECK(result.status.is_ok());
    CHECK(result.rhs_evaluations == calls - calls_before);  // counts the calls made
    CHECK(t == t_before + result.h_taken);
    if (!integrator->is_adaptive()) {
      // Methods without error control always take h, suggest h again and report no error.
      CHECK(result.accepted);
      CHECK(result.h_taken == kStep);
      CHECK(result.h_next == kStep);
      CHECK(result.error_norm == 0.0);
    } else if (result.accepted) {
      // Accepted: exactly h, within tolerance, and a positive proposal.
      ++accepted;
      CHECK(result.h_taken == kStep);
      CHECK(result.error_norm <= 1.0);
      CHECK(result.h_next > 0.0);
    } else {
      // Rejected by error control: nothing moved, the proposal is smaller.
      CHECK(result.h_taken == 0.0);
      CHECK(result.error_norm > 1.0);
      CHECK(result.h_next < kStep);
      CHECK(result.h_next > 0.0);
      CHECK(y == y_before);
    }
  }
  // Every adaptive method either accepts 0.01 on this system or rejects it
  // consistently: it always proposes the same smaller step from the same state.
  if (integrator->is_adaptive()) CHECK((accepted == 8 || accepted == 0));
}

TEST_CASE("symplectic integrators: refuse a system without a [q | v] split", "[integrators]") {
  const IntegratorInfo& info = any_registered();
  if (!info.symplectic) return;
  CAPTURE(info.name);
  int calls = 0;
  OdeSystem system = failing_on_call(HarmonicOscillator{}.system(), 0, calls);
  // No split at all, then a split that does not match the size of y.
  const auto [position_size, state_size] =
      GENERATE(std::pair<long, long>{0, 2}, std::pair<long, long>{1, 3},
               std::pair<long, long>{-1, 2});
  CAPTURE(position_size, state_size);
  system.position_size = position_size;

  const auto integrator = info.make();
  double t = 1.0;
  VectorXd y = VectorXd::LinSpaced(state_size, 1.0, 2.0);
  const VectorXd y_before = y;
  const StepResult result = integrator->step(system, t, 0.1, y);

  CHECK(result.status.code() == StatusCode::kFatal);
  CHECK_THAT(result.status.message(),
             Catch::Contains(std::string(info.name)) && Catch::Contains("position_size"));
  CHECK_FALSE(result.accepted);
  CHECK(result.rhs_evaluations == 0);
  CHECK(calls == 0);
  CHECK(t == 1.0);
  CHECK(y == y_before);
}

TEST_CASE("general integrators: y' = polynomial of degree order-1 is integrated exactly",
          "[integrators]") {
  const IntegratorInfo& info = any_registered();
  if (info.symplectic) return;  // y' = g(t) has no [q | v] split
  if (needs_linearisation(info)) return;
  CAPTURE(info.name);
  // An explicit Runge-Kutta method of order p is a quadrature rule of order p on
  // y' = g(t): exact for deg g <= p - 1.
  const std::vector<double> all{0.7, -1.3, 2.1, -0.9, 0.4, 1.2, -0.6, 0.3};
  REQUIRE(static_cast<std::size_t>(info.order) <= all.size());
  const PolynomialRate rate{std::vector<double>(all.begin(), all.begin() + info.order)};

  const auto integrator = make_for_fixed_steps(info);
  const double error = quadrature_error(*integrator, rate);
  CAPTURE(error);
  CHECK(std::abs(error) <= kExactnessTolerance);
}
