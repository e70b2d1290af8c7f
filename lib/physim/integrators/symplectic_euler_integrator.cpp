#include "physim/integrators/symplectic_euler_integrator.hpp"

#include "physim/integrators/second_order_split.hpp"

namespace physim::integrators {

StepResult SymplecticEulerIntegrator::step(const OdeSystem& system, double& t, double h,
                                           VectorXd& y) {
  StepResult result;
  result.h_next = h;

  // Refuse systems without the [q | v] split the scheme is defined on.
  result.status = check_second_order_split(name(), system, y);
  if (!result.status.is_ok()) {
    result.accepted = false;
    return result;
  }
  const Index p = system.position_size;

  // The fused pass, when the system has one and it can take this step.
  bool finite = false;
  if (system.fused_symplectic_euler && system.fused_symplectic_euler(h, y, finite)) {
    result.finite_checked = finite ? 1 : 0;
    t += h;
    result.h_taken = h;
    result.rhs_evaluations = 1;
    return result;
  }

  // Size the derivative buffer once per state size.
  if (dydt_.size() != y.size()) dydt_.resize(y.size());

  // Acceleration at the start of the step; y stays untouched until it succeeds.
  result.status = system.derivative(t, y, dydt_);
  result.rhs_evaluations = 1;
  if (!result.status.is_ok()) {
    result.accepted = false;
    return result;
  }

  // Kick the velocity, then drift the position with the new velocity.
  y.tail(p) += h * dydt_.tail(p);
  y.head(p) += h * y.tail(p);
  t += h;
  result.h_taken = h;
  return result;
}

}  // namespace physim::integrators
