#include "physim/integrators/step_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace physim::integrators {

WeightedError weighted_rms_norm(const VectorXd& error, const VectorXd& y0, const VectorXd& y1,
                                const ErrorControl& control) {
  // Sum of squared scaled errors in index order (Hairer's loop), tracking the largest.
  WeightedRmsNorm norm;
  const Index n = error.size();
  for (Index i = 0; i < n; ++i) norm.add(i, error[i], y0[i], y1[i], control);
  return norm.result(n);
}

StepSizeController::StepSizeController(int error_order, double beta_weight, bool use_pi)
    : error_order_(error_order), beta_weight_(beta_weight), use_pi_(use_pi) {
  set_control(control_);
}

void StepSizeController::set_control(const ErrorControl& control) {
  control_ = control;
  beta_ = use_pi_ ? control.pi_beta : 0.0;
  exponent_ = 1.0 / static_cast<double>(error_order_ + 1) - beta_ * beta_weight_;
  inverse_min_ = 1.0 / control.min_factor;
  inverse_max_ = 1.0 / control.max_factor;
  forget_facold_power();
}

double StepSizeController::facold_power() const {
  // pow is a function of its arguments alone: the value kept for the same facold
  // and beta is the value a new call would return.
  if (facold_power_of_ != facold_) {
    facold_power_ = std::pow(facold_, beta_);
    facold_power_of_ = facold_;
  }
  return facold_power_;
}

StepSizeController::Decision StepSizeController::decide(double h, double err) const {
  Decision decision;
  // pow(+0, y) is +0 for every y > 0 (C Annex F, IEEE 754), so a zero error (a
  // step the pair integrates exactly) skips the call with the same result.
  const double fac11 =
      (err == 0.0 && !std::signbit(err) && exponent_ > 0.0) ? 0.0 : std::pow(err, exponent_);
  if (err <= 1.0) {
    // Accepted: PI-stabilised factor within [min_factor, max_factor], then the
    // dt_max bound, then no growth right after a rejection.
    // With beta = 0 (dop853's default, step doubling) facold^beta is pow(x, 0) = 1
    // for every x and fac11 / 1 = fac11 exactly: the pow is skipped, same bits.
    double fac = (beta_ == 0.0) ? fac11 : fac11 / facold_power();
    fac = std::max(inverse_max_, std::min(inverse_min_, fac / control_.safety));
    double h_next = h / fac;
    if (std::abs(h_next) > control_.dt_max) h_next = control_.dt_max;
    if (rejected_) h_next = std::min(h_next, h);
    decision.accepted = true;
    decision.h_next = h_next;
    decision.facold = std::max(err, kInitialFacold);
    decision.rejected = false;
    return decision;
  }
  // Rejected: plain I control, shrinking by at most min_factor.
  // CAUTION: the argument order of std::min matters for err = NaN: min(a, NaN) is a,
  // so a NaN error shrinks by exactly min_factor instead of producing a NaN step.
  decision.accepted = false;
  decision.h_next = h / std::min(inverse_min_, fac11 / control_.safety);
  decision.facold = facold_;
  decision.rejected = true;
  return decision;
}

StepResult abandon_attempt(StepResult result, double h, StepSizeController& controller,
                           Index& worst) {
  result.accepted = false;
  result.h_taken = 0.0;
  result.h_next = h;
  if (result.status.code() == StatusCode::kRecoverable) {
    result.h_next = kRecoverableFailureShrink * h;
    result.error_norm = std::numeric_limits<double>::infinity();
    controller.note_failed_attempt();
    worst = -1;
  }
  return result;
}

double hairer_initial_step(const OdeSystem& system, double t, const VectorXd& y0,
                           const VectorXd& f0, int iord, double h_max,
                           const ErrorControl& control, VectorXd& y_scratch,
                           VectorXd& f_scratch, Status& status) {
  const Index n = y0.size();

  // Norms (sums of squares, as in HINIT) of f0 and y0 with weights from y0 alone.
  double dnf = 0.0;
  double dny = 0.0;
  for (Index i = 0; i < n; ++i) {
    const double sk = control.atol + control.rtol * std::abs(y0[i]);
    const double f_scaled = f0[i] / sk;
    const double y_scaled = y0[i] / sk;
    dnf += f_scaled * f_scaled;
    dny += y_scaled * y_scaled;
  }

  // First guess: an Euler increment of 1% of the solution.
  double h = (dnf <= 1.0e-10 || dny <= 1.0e-10) ? 1.0e-6 : std::sqrt(dny / dnf) * 0.01;
  h = std::min(h, h_max);

  // One explicit Euler step, for an estimate of the second derivative.
  y_scratch = y0 + h * f0;
  status = system.derivative(t + h, y_scratch, f_scratch);
  if (!status.is_ok()) return std::min(1.0e-6, h_max);
  double der2 = 0.0;
  for (Index i = 0; i < n; ++i) {
    const double sk = control.atol + control.rtol * std::abs(y0[i]);
    const double scaled = (f_scratch[i] - f0[i]) / sk;
    der2 += scaled * scaled;
  }
  der2 = std::sqrt(der2) / h;

  // h^iord max(|f0|, |f''|) = 0.01, within 100 times the first guess and h_max.
  const double der12 = std::max(std::abs(der2), std::sqrt(dnf));
  const double h1 = (der12 <= 1.0e-15) ? std::max(1.0e-6, std::abs(h) * 1.0e-3)
                                        : std::pow(0.01 / der12, 1.0 / static_cast<double>(iord));
  return std::min(std::min(100.0 * std::abs(h), h1), h_max);
}

}  // namespace physim::integrators
