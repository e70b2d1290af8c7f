#include "physim/integrators/position_based_integrator.hpp"

#include "physim/integrators/second_order_split.hpp"

namespace physim::integrators {

StepResult PositionBasedIntegrator::step(const OdeSystem& system, double& t, double h, VectorXd& y) {
  StepResult result;
  result.h_next = h;
  const Index n = system.position_size;
  // Rigid bodies follow the particles' [x | v] when the projector advances them.
  const Index body_size = projector_ != nullptr ? projector_->body_state_size() : 0;
  result.status = body_size > 0 && n >= 0 && y.size() == 2 * n + body_size
                      ? Status::ok()
                      : check_second_order_split(name(), system, y);
  if (!result.status.is_ok()) {
    result.accepted = false;
    return result;
  }
  if (dydt_.size() != y.size()) dydt_.resize(y.size());
  if (x_start_.size() != n) x_start_.resize(n);
  const bool velocity_pass = projector_ != nullptr && (projector_->has_velocity_pass() || body_size > 0);
  if (velocity_pass && v_start_.size() != n) v_start_.resize(n);
  const bool kinematic_known = system.inverse_mass.size() == n;

  // CAUTION: a derivative failure after the first substep leaves y part-way
  // through the step; the Simulator ends the run on any failure.
  const double hs = h / substeps_;
  double time = t;
  for (int s = 0; s < substeps_; ++s) {
    // Predict: kick with the non-constraint forces, drift.
    result.status = system.derivative(time, y, dydt_);
    ++result.rhs_evaluations;
    if (!result.status.is_ok()) {
      result.accepted = false;
      return result;
    }
    if (velocity_pass) v_start_ = y.segment(n, n);
    if (projector_ == nullptr) {
      y.segment(n, n) += hs * dydt_.segment(n, n);
      y.head(n) += hs * y.segment(n, n);
    } else {
      // Kick, keep the start, drift: one pass, the same operations as the
      // three vector statements of the branch above.
      double* const q = y.data();
      double* const v = y.data() + n;
      const double* const a = dydt_.data() + n;
      double* const start = x_start_.data();
      for (Index c = 0; c < n; ++c) {
        const double velocity = v[c] + hs * a[c];
        v[c] = velocity;
        start[c] = q[c];
        q[c] = q[c] + hs * velocity;
      }
      if (body_size > 0) projector_->predict_bodies(hs, dydt_, y, x_start_.data());
      // Project, then take the velocity the projection implies.
      projector_->project(hs, x_start_.data(), y.data());
      const double inv_hs = 1.0 / hs;
      for (Index c = 0; c < n; ++c) {
        if (kinematic_known && system.inverse_mass[c] == 0.0) continue;
        y[n + c] = (y[c] - x_start_[c]) * inv_hs;
      }
      if (velocity_pass) projector_->correct_velocities(v_start_.data(), y.data());
    }
    time = s + 1 == substeps_ ? t + h : time + hs;
  }
  t = time;
  result.h_taken = h;
  return result;
}

}  // namespace physim::integrators
