#pragma once
/// Every reason a run gives for a numerical failure (exit code 5), in one place:
/// what went wrong, where (time, step, the component or spring concerned) and
/// a hint naming the scene key that fixes it. The Simulator gathers the facts;
/// these functions only word them, so each message is unit tested
/// (tests/sim/failure_messages_test.cpp) without running a failing simulation.
#include <cstdint>
#include <string>
#include <string_view>

namespace physim::sim::failure {

/// "at t = T s: MESSAGE": a failure reported by a lower layer (a Status).
std::string at_time(double t, std::string_view message);

/// The energy watch: the total energy rose from e0 to e1 with nothing to supply it.
/// `stiffness_hint` is stiffest_spring_hint() or empty.
std::string divergence(double t, double e0, double e1, std::string_view stiffness_hint, bool has_bodies);

/// An adaptive step fell below solver.dt_min. `fastest` is "; the fastest-changing
/// component is the ..." or empty.
std::string step_underflow(double t, double h, double dt_min, std::string_view fastest,
                           std::string_view stiffness_hint, double rtol, double atol);

/// More than solver's limit of rejected adaptive steps in a row.
std::string consecutive_rejections(int rejected, double t, double h, std::string_view fastest,
                                   std::string_view stiffness_hint);

/// An adaptive run whose steps all ended at the same instant, at a collision event.
std::string collision_stall(std::int64_t limit, double t);

/// A fixed step that held more collision events than `limit`.
std::string collision_events_in_one_step(std::int64_t limit);

/// A non-finite component of the state. `component` names it ("velocity of
/// particle 'b' (index 1)"); `unsoftened` when an unsoftened 1/r^2 law may be the cause.
std::string non_finite(std::string_view component, double t, std::int64_t step, std::string_view stiffness_hint,
                       bool unsoftened, double dt, bool has_bodies);

/// "the stiffest spring, springs[K] between 'A' and 'B'".
std::string stiffest_spring(int source_index, std::string_view a, std::string_view b);

/// The hint part about the stiffest spring: "SUBJECT, has omega = W rad/s, so
/// explicit methods need dt below about 2/omega = D s; ".
std::string stiffness_hint(std::string_view subject, double omega);

/// A fixed-step run that would amplify its stiffest spring mode beyond recovery.
std::string unstable_step(std::string_view integrator, double dt, std::string_view subject, double omega,
                          double growth, double log10_growth, double steps);

}  // namespace physim::sim::failure
