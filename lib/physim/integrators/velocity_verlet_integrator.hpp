#pragma once
/// Velocity Verlet (Stormer-Verlet, "kick-drift-kick") for second-order systems
/// q'' = a(t, q, v) stored as y = [q | v], with one derivative evaluation per step:
///
///   v_half  = v_n + (h/2) a_n                      kick
///   q_{n+1} = q_n + h v_half                       drift
///   v_pred  = v_half + (h/2) a_n   (= v_n + h a_n)  predicted end velocity
///   a_{n+1} = a(t_n + h, q_{n+1}, v_pred)          the one evaluation
///   v_{n+1} = v_half + (h/2) a_{n+1}               kick
///
/// a is the second half of f(t, [q | v]); the first half of f (= v) is not used.
/// a_{n+1} is kept and used as a_n of the next step (first-same-as-last), so a
/// step costs one evaluation; the first step, and any step that does not start
/// exactly where the previous one ended, costs two.
/// Global order 2 (also with velocity-dependent forces, see below), no error estimate.
///
/// When a depends on (t, q) only, v_pred is never looked at and this is exactly the
/// standard velocity Verlet method: symplectic and, for time-independent a,
/// time-reversible. On x'' = -omega^2 x it conserves v^2 + omega^2 (1 - (omega h)^2/4) x^2
/// exactly, so the relative energy error stays below (omega h)^2 / 4 (tested).
///
/// Why the end-of-step acceleration is evaluated at v_pred, not at v_half:
/// the velocity update is the trapezoidal rule v_{n+1} = v_n + (h/2)(a_n + a~) with
/// a~ = a(t_{n+1}, q_{n+1}, v~) standing in for a at the true end state. The drift
/// gives q_{n+1} = q_n + h v_n + (h^2/2) a_n, correct to O(h^3), so a~ is off by
/// (da/dv)(v~ - v(t_{n+1})) + O(h^3), and that error enters v_{n+1} multiplied by h/2.
///  - v~ = v_half = v(t_{n+1}) - (h/2) a_n + O(h^2): a~ is off by O(h), the local
///    error in v is -(h^2/4)(da/dv) a_n = O(h^2), so the method is only first order
///    globally whenever da/dv != 0 (drag, dampers).
///  - v~ = v_pred = v_n + h a_n = v(t_{n+1}) + O(h^2) (an Euler predictor, as in
///    Heun's method): a~ is off by O(h^2), the local error is O(h^3), order 2.
/// The cached a_{n+1} was evaluated at v_pred, not at v_{n+1}; the two velocities
/// differ by (h/2)(a_n - a_{n+1}) = O(h^2), so reusing it as the next a_n changes
/// the next kick by O(h^3) and keeps order 2 at one evaluation per step.
/// Rejected alternative: a second evaluation at (q_{n+1}, v_{n+1}) for the cache,
/// which doubles the cost and does not raise the order.
///
/// The cache belongs to the end state (t_{n+1}, [q_{n+1} | v_{n+1}]) of the last
/// successful step. step() reuses it only when called with exactly that t and y
/// (compared bitwise, O(n) per step), so a collision impulse applied to y between
/// steps is picked up without reset(). CAUTION: a change of the derivative
/// function itself (other system, edited parameters) cannot be detected: call reset().
///
/// Precondition: system.position_size > 0 and y.size() == 2 position_size; otherwise
/// step() returns a fatal Status and leaves t and y unchanged.
///
/// Reference: E. Hairer, C. Lubich, G. Wanner, Geometric Numerical Integration,
/// 2nd ed., Springer 2006: chapter I.1 (the Stormer-Verlet scheme), chapter VI.3
/// (its symplecticity); and their "Geometric numerical integration illustrated by the
/// Stormer-Verlet method", Acta Numerica 12 (2003).
#include "physim/integrators/integrator.hpp"

namespace physim::integrators {

class VelocityVerletIntegrator final : public Integrator {
 public:
  std::string_view name() const override { return "verlet"; }
  int order() const override { return 2; }

  /// Advances (t, y) by exactly h [s] with one evaluation of system.derivative
  /// (two when the cached acceleration does not belong to (t, y)).
  /// On a non-ok derivative status or a system without a [q | v] split, t and y
  /// are unchanged and the status is returned.
  StepResult step(const OdeSystem& system, double& t, double h, VectorXd& y) override;

  /// Drops the cached end-of-step acceleration.
  void reset() override { cache_valid_ = false; }

  /// The cached start-of-step derivative and the (t, y) it belongs to.
  void save_internals(InternalsArchive& archive) const override;
  void restore_internals(InternalsArchive& archive) override;

 private:
  VectorXd dydt_start_;  ///< f at the start of the step (its tail is a_n)
  VectorXd dydt_end_;    ///< f at (t_n + h, [q_{n+1} | v_pred]) (its tail is a_{n+1})
  VectorXd v_half_;      ///< velocity after the first kick
  VectorXd y_stage_;     ///< [q_{n+1} | v_pred]
  VectorXd y_cache_;     ///< the state dydt_start_ belongs to
  double t_cache_ = 0.0;     ///< [s] the time dydt_start_ belongs to
  bool cache_valid_ = false;  ///< dydt_start_ holds f for (t_cache_, y_cache_)
};

}  // namespace physim::integrators
