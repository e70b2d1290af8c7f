#pragma once
/// Step doubling: any fixed-step method of order p made adaptive, the course's
/// "pas de temps adaptatifs" (Witkin & Baraff's "adaptive stepsizes") generalised
/// from Euler to order p and to Hairer's weighted error norm.
///
/// From the same start (t_n, y_n), with the base method Phi:
///   y1 = Phi(t_n, y_n, h)                       one step of h
///   y2 = Phi(Phi(t_n, y_n, h/2), h/2)            two steps of h/2
///   error = (y2 - y1) / (2^p - 1)                Richardson: y(t_n + h) - y2 + O(h^(p+2)),
///                                                i.e. minus y2's local error
///   err   = weighted RMS norm of error           (step_control.hpp; y_n and the result)
///   accepted when err <= 1: the result is y2 (the more accurate one), or with local
///   extrapolation y2 + error (order p + 1).
///   h_new = h / max(1/max_factor, min(1/min_factor, err^(1/(p+1)) / safety)),
/// i.e. Hairer's controller with exponent 1/(p+1) and no PI term (pi_beta is
/// ignored): the course's (tol/e)^(1/2) for Euler, with a safety factor and
/// growth/shrink bounds; no growth right after a rejection; dt_max as for the pairs.
///
/// Cost: three base steps per attempt (Euler: 3 evaluations, RK4: 12; a base with
/// a start-of-step cache such as verlet can need one more). No dense output: a
/// driver clips its steps to the sample times. order() is p, or p + 1 with local
/// extrapolation; the error estimate is that of y2 either way (q = p).
///
/// Base caches: the base's reset() is called before it restarts from y_n for the
/// half steps, and before a step that does not start where the base's last step
/// ended (after an extrapolation, a rejection, or a change of y between steps).
///
/// Failures: a fatal Status of the base is returned with t and y unchanged; a
/// recoverable one rejects the attempt with h_next = h/4 (and no growth after it).
///
/// Reference: A. Witkin, D. Baraff, "Differential Equation Basics", Physically Based
/// Modeling, SIGGRAPH 2001 course notes ("Adaptive stepsizes"); E. Hairer,
/// S. P. Norsett, G. Wanner, Solving Ordinary Differential Equations I, 2nd ed.,
/// Springer 1993, section II.4 (Richardson extrapolation, step-size selection).
#include <memory>
#include <string_view>

#include "physim/integrators/integrator.hpp"
#include "physim/integrators/step_control.hpp"

namespace physim::integrators {

class StepDoublingIntegrator final : public Integrator {
 public:
  /// Wraps `base`, a fixed-step (not adaptive) method of order p >= 1.
  /// extrapolate: return y2 + (y2 - y1)/(2^p - 1) instead of y2 (order p + 1).
  /// @throws std::invalid_argument for a null or adaptive base.
  explicit StepDoublingIntegrator(std::unique_ptr<Integrator> base, bool extrapolate = false);

  /// The base method's registry name (the scene's `solver.integrator`).
  std::string_view name() const override { return base_->name(); }
  int order() const override { return extrapolate_ ? base_order_ + 1 : base_order_; }

  /// Attempts one step of h [s] from (t, y) as three base steps (h, h/2, h/2):
  /// on acceptance t advances by exactly h; on rejection t and y are unchanged.
  StepResult step(const OdeSystem& system, double& t, double h, VectorXd& y) override;

  /// Resets the base method and the controller's memory.
  void reset() override;

  bool is_adaptive() const override { return true; }
  void set_error_control(const ErrorControl& control) override;
  /// HINIT with iord = p + 1 (the error estimate scales as h^(p+1)): 2 evaluations.
  double initial_step(const OdeSystem& system, double t, const VectorXd& y, double h_max,
                      int& evaluations) override;
  Index worst_component() const override { return worst_; }

  /// Controller memory, where the base's last step ended, and the base's own internals.
  void save_internals(InternalsArchive& archive) const override;
  void restore_internals(InternalsArchive& archive) override;

  const Integrator& base() const { return *base_; }
  bool extrapolates() const { return extrapolate_; }
  /// The last attempt's error estimate (y2 - y1)/(2^p - 1) (units of y; minus the local
  /// error of y2 to leading order), for tests.
  const VectorXd& error_estimate() const { return error_; }

 private:
  void resize(Index n);
  StepResult abandon(StepResult result, double h);

  std::unique_ptr<Integrator> base_;
  bool extrapolate_;
  int base_order_;
  double richardson_;              ///< 2^p - 1
  StepSizeController controller_;  ///< q = p, no PI term
  VectorXd y_one_;                 ///< one step of h
  VectorXd y_half_;                ///< two steps of h/2
  VectorXd error_;                 ///< last error estimate
  VectorXd f0_, f1_;               ///< HINIT's derivatives
  DerivativeKey base_end_;         ///< where the base's last step ended
  Index worst_ = -1;
};

/// Step doubling around the registered fixed-step method `base_name`.
/// @throws std::invalid_argument for an unknown name or an adaptive method
/// (those have their own error estimate: `adaptive: embedded`).
std::unique_ptr<Integrator> make_step_doubling(std::string_view base_name, bool extrapolate);

}  // namespace physim::integrators
