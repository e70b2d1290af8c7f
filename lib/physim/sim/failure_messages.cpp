#include "physim/sim/failure_messages.hpp"

#include <algorithm>
#include <sstream>

#include "physim/core/format.hpp"

namespace physim::sim::failure {

std::string at_time(double t, std::string_view message) {
  return "at t = " + format_number(t) + " s: " + std::string(message);
}

std::string divergence(double t, double e0, double e1, std::string_view stiffness_hint, bool has_bodies) {
  return "divergence at t = " + format_number(t) + " s: the total energy rose from " + format_number(e0) +
         " J to " + format_number(e1) + " J with nothing to supply it; hint: " + std::string(stiffness_hint) +
         (has_bodies ? "reduce solver.dt or use an adaptive method (implicit_euler does not take rigid bodies)"
                     : "reduce solver.dt or use implicit_euler or an adaptive method");
}

std::string step_underflow(double t, double h, double dt_min, std::string_view fastest,
                           std::string_view stiffness_hint, double rtol, double atol) {
  return "step-size underflow at t = " + format_number(t) + " s: the step fell to " + format_number(h) +
         " s, below solver.dt_min = " + format_number(dt_min) + " s" + std::string(fastest) + "; hint: " +
         std::string(stiffness_hint) + "use implicit_euler for stiff springs, or loosen solver.rtol/atol (now " +
         format_number(rtol) + "/" + format_number(atol) + ")";
}

std::string consecutive_rejections(int rejected, double t, double h, std::string_view fastest,
                                   std::string_view stiffness_hint) {
  return std::to_string(rejected) + " consecutive rejected steps at t = " + format_number(t) + " s (last step " +
         format_number(h) + " s)" + std::string(fastest) + "; hint: " + std::string(stiffness_hint) +
         "use implicit_euler or loosen solver.rtol/atol";
}

std::string collision_stall(std::int64_t limit, double t) {
  return "more than " + std::to_string(limit) + " collision events at t = " + format_number(t) +
         " s without progress in time; hint: raise collisions.resting_speed so that slow bounces come to rest, "
         "or use response: penalty";
}

std::string collision_events_in_one_step(std::int64_t limit) {
  return "more than " + std::to_string(limit) +
         " collision events in one step; hint: raise collisions.resting_speed so that slow bounces come to rest, "
         "reduce solver.dt, or use response: penalty";
}

std::string non_finite(std::string_view component, double t, std::int64_t step, std::string_view stiffness_hint,
                       bool unsoftened, double dt, bool has_bodies) {
  std::ostringstream out;
  out << "non-finite " << component << " at t = " << format_number(t) << " s, step " << step
      << "; hint: " << stiffness_hint;
  if (stiffness_hint.empty() && unsoftened) {
    out << "two particles may have met under an unsoftened 1/r^2 interaction (set interactions[].softening); ";
  }
  out << "reduce solver.dt (now " << format_number(dt)
      << (has_bodies ? " s) or use an adaptive method (dopri5 sizes its steps to the stiffest spring; "
                       "implicit_euler and the symplectic methods do not take rigid bodies)"
                     : " s) or use another integrator (implicit_euler is stable for stiff springs; verlet and "
                       "symplectic_euler stay bounded on oscillations)");
  return out.str();
}

std::string stiffest_spring(int source_index, std::string_view a, std::string_view b) {
  return "the stiffest spring, springs[" + std::to_string(source_index) + "] between '" + std::string(a) +
         "' and '" + std::string(b) + "'";
}

std::string stiffness_hint(std::string_view subject, double omega) {
  return std::string(subject) + ", has omega = " + format_number(omega) +
         " rad/s, so explicit methods need dt below about 2/omega = " + format_number(2.0 / omega) + " s; ";
}

std::string unstable_step(std::string_view integrator, double dt, std::string_view subject, double omega,
                          double growth, double log10_growth, double steps) {
  std::ostringstream out;
  out << "unstable step: " << integrator << " with dt = " << format_number(dt) << " s amplifies the mode of "
      << subject << " (omega = " << format_number(omega) << " rad/s, omega*dt = " << format_number(omega * dt)
      << ") by " << format_number(growth) << " per step, about 10^" << format_number(std::min(log10_growth, 1e300))
      << " over the run's " << format_number(steps) << " steps; hint: explicit methods need dt below about 2/omega = "
      << format_number(2.0 / omega) << " s: reduce solver.dt, use an adaptive method, or implicit_euler";
  return out.str();
}

}  // namespace physim::sim::failure
