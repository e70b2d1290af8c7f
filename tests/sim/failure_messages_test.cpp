// The wording of every numerical-failure reason (sim/failure_messages.hpp):
// each names where it happened, the numbers that matter, and the scene key that
// fixes it. Scripts grep these reasons out of summaries, so their text is pinned.
#include <catch2/catch.hpp>

#include "physim/sim/failure_messages.hpp"

using namespace physim::sim;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

TEST_CASE("failure messages: a lower layer's failure is placed in time", "[sim][failure]") {
  CHECK(failure::at_time(0.25, "constraint Jacobian is singular") == "at t = 0.25 s: constraint Jacobian is singular");
}

TEST_CASE("failure messages: divergence names both energies and the fix for the scene", "[sim][failure]") {
  const std::string particles = failure::divergence(1.5, 2.0, 4000.0, "", false);
  CHECK(particles ==
        "divergence at t = 1.5 s: the total energy rose from 2 J to 4000 J with nothing to supply it; hint: "
        "reduce solver.dt or use implicit_euler or an adaptive method");
  // With rigid bodies implicit_euler is not offered (it does not take them).
  const std::string bodies = failure::divergence(1.5, 2.0, 4000.0, "SPRING; ", true);
  CHECK_THAT(bodies, Contains("hint: SPRING; reduce solver.dt or use an adaptive method"));
  CHECK_THAT(bodies, !Contains("use implicit_euler or"));
}

TEST_CASE("failure messages: step-size underflow gives dt_min, the step and the tolerances", "[sim][failure]") {
  const std::string m = failure::step_underflow(0.125, 1.0e-13, 1.0e-12, "; the fastest-changing component is X", "",
                                                1.0e-6, 1.0e-9);
  CHECK(m ==
        "step-size underflow at t = 0.125 s: the step fell to 1e-13 s, below solver.dt_min = 1e-12 s; the "
        "fastest-changing component is X; hint: use implicit_euler for stiff springs, or loosen solver.rtol/atol "
        "(now 1e-06/1e-09)");
}

TEST_CASE("failure messages: rejections in a row give their count and the last step", "[sim][failure]") {
  const std::string m = failure::consecutive_rejections(101, 2.0, 3.0e-5, "", "");
  CHECK_THAT(m, StartsWith("101 consecutive rejected steps at t = 2 s (last step 3e-05 s)"));
  CHECK_THAT(m, Contains("loosen solver.rtol/atol"));
}

TEST_CASE("failure messages: collision stalls name the limit and collisions.resting_speed", "[sim][failure]") {
  CHECK_THAT(failure::collision_stall(100000, 0.5),
             StartsWith("more than 100000 collision events at t = 0.5 s without progress in time") &&
                 Contains("collisions.resting_speed"));
  CHECK_THAT(failure::collision_events_in_one_step(100000),
             StartsWith("more than 100000 collision events in one step") && Contains("collisions.resting_speed") &&
                 Contains("reduce solver.dt"));
}

TEST_CASE("failure messages: a non-finite state names the component, the step and the dt in use",
          "[sim][failure]") {
  const std::string m = failure::non_finite("velocity of particle 'b' (index 1)", 0.5, 42, "", false, 1.0e-3, false);
  CHECK(m ==
        "non-finite velocity of particle 'b' (index 1) at t = 0.5 s, step 42; hint: reduce solver.dt (now 0.001 s) or "
        "use another integrator (implicit_euler is stable for stiff springs; verlet and symplectic_euler stay "
        "bounded on oscillations)");
  // An unsoftened inverse-square law is suspected only when no spring explains it.
  CHECK_THAT(failure::non_finite("x", 0.5, 42, "", true, 1.0e-3, false), Contains("interactions[].softening"));
  CHECK_THAT(failure::non_finite("x", 0.5, 42, "SPRING; ", true, 1.0e-3, false), !Contains("softening"));
  CHECK_THAT(failure::non_finite("x", 0.5, 42, "", false, 1.0e-3, true),
             Contains("implicit_euler and the symplectic methods do not take rigid bodies"));
}

TEST_CASE("failure messages: the stiffest spring's hint gives omega and the stable step 2/omega", "[sim][failure]") {
  const std::string subject = failure::stiffest_spring(3, "a", "b");
  CHECK(subject == "the stiffest spring, springs[3] between 'a' and 'b'");
  CHECK(failure::stiffness_hint(subject, 1000.0) ==
        "the stiffest spring, springs[3] between 'a' and 'b', has omega = 1000 rad/s, so explicit methods need dt "
        "below about 2/omega = 0.002 s; ");
}

TEST_CASE("failure messages: an unstable fixed step gives omega dt, the growth and the bound", "[sim][failure]") {
  const std::string m = failure::unstable_step("rk4", 0.01, "the stiffest spring", 1000.0, 3.5, 545.0, 1000.0);
  CHECK_THAT(m, StartsWith("unstable step: rk4 with dt = 0.01 s amplifies the mode of the stiffest spring (omega = "
                           "1000 rad/s, omega*dt = 10) by 3.5 per step, about 10^545 over the run's 1000 steps"));
  CHECK_THAT(m, Contains("dt below about 2/omega = 0.002 s"));
}
