#pragma once
/// Dormand-Prince 8(5,3): the 12-stage 8th-order method of Prince & Dormand with
/// Hairer's combined 5th/3rd-order error estimator and 7th-order dense output,
/// for tight tolerances (rtol below ~1e-7).
///
/// Tableau: Hairer, Norsett & Wanner, section II.6 and the code dop853.f; the
/// coefficients (c, a, b, the error weights and the dense-output weights) are
/// irrational (they involve sqrt(6)) and are given there, and in
/// dop853_integrator.cpp, to 30 digits. Stages 1-12 give
///   y_{n+1} = y_n + h sum b_i k_i            (order 8; local extrapolation)
/// Error estimate (dop853.f), with sk = atol + rtol max(|y_n|, |y_{n+1}|):
///   e5 = sum (b_i - b5_i) k_i   (difference to an embedded 5th-order solution)
///   e3 = sum (b_i - b3_i) k_i   (difference to an embedded 3rd-order solution)
///   E5 = sum (e5_j / sk_j)^2,  E3 = sum (e3_j / sk_j)^2   (over the n components)
///   err = |h| E5 / sqrt(n (E5 + 0.01 E3))
/// For small h, E5 ~ h^10 and E3 ~ h^6, so err ~ h^8: the estimate behaves as a
/// 7th-order one (q = 7, controller exponent 1/8 - 0.2 beta, Hairer's choice), while
/// the 3rd-order term keeps it honest at large h, where the 5th-order difference
/// alone can be accidentally small.
///
/// Evaluations: 11 per attempt (stages 2-12), plus, after an acceptance, f(t_{n+1},
/// y_{n+1}) (the next step's first stage; Hairer's code evaluates it only then, so
/// a rejected attempt costs 11 and an accepted one 12), plus 3 more stages for the
/// dense output when it is on: 15 per accepted step in all. A step that does not
/// start where the last accepted one ended costs one more for f(t_n, y_n).
///
/// Dense output (Hairer's CONTD8), 7th order (interpolation error O(h^8) inside a
/// step), s = (t - t_n)/h, s1 = 1 - s:
///   y(s) = r1 + s (r2 + s1 (r3 + s (r4 + s1 (r5 + s (r6 + s1 (r7 + s r8))))))
///   r1 = y_n, r2 = y_{n+1} - y_n, r3 = h k1 - r2, r4 = r2 - h k13 - r3,
///   r5..r8 = h sum d_i k_i over the 16 stages (k13 = f(t_{n+1}, y_{n+1}), k14-k16
///   the three extra stages).
///
/// Controller defaults are Hairer's for DOP853, not DOPRI5's: safety 0.9, step
/// ratio in [0.333, 6], beta = 0 (default_error_control()). initial_step() is HINIT
/// with iord = 8.
///
/// Derivative failures: a fatal Status is returned as is (t and y unchanged); a
/// recoverable one rejects the attempt (accepted = false, the Status kept for its
/// message, h_next = h/4, and the next accepted step may not grow). A failure in the
/// evaluations after an acceptance abandons the whole step the same way.
///
/// Reference: P. J. Prince, J. R. Dormand, "High order embedded Runge-Kutta
/// formulae", J. Comp. Appl. Math. 7 (1981); E. Hairer, S. P. Norsett, G. Wanner,
/// Solving Ordinary Differential Equations I, 2nd ed., Springer 1993, sections II.6
/// (DOP853, its error estimator and dense output) and II.10 (comparisons), and the
/// code dop853.f (Hairer & Wanner, version of 2009).
#include "physim/integrators/embedded_rk.hpp"

namespace physim::integrators {

class Dop853Integrator final : public EmbeddedRungeKuttaIntegrator {
 public:
  /// dense_output = false skips the 3 extra stages per accepted step (then
  /// has_dense_output() is false and a driver clips steps to sample times).
  explicit Dop853Integrator(bool dense_output = true);

  std::string_view name() const override { return "dop853"; }
  int order() const override { return 8; }

  /// safety 0.9, min_factor 0.333, max_factor 6, pi_beta 0 (dop853.f's WORK(2..5)).
  ErrorControl default_error_control() const override;

  /// The last attempt's difference to the embedded 5th-order solution, h e5 (units of y).
  VectorXd error_estimate_5() const { return h_last_ * e5_; }
  /// The last attempt's difference to the embedded 3rd-order solution, h e3 (units of y).
  VectorXd error_estimate_3() const { return h_last_ * e3_; }

 private:
  /// The combined estimate |h| E5 / sqrt(n (E5 + 0.01 E3)) of the header comment.
  WeightedError estimate_error(double h, const VectorXd& y, const VectorXd& b_sum) override;
  /// Stages 14-16, when the dense output is on.
  bool prepare_dense_output(const OdeSystem& system, double t, double h, const VectorXd& y,
                            StepResult& result) override;
  /// r1..r8: the Hermite terms (from y_n, y_{n+1}, k1 and k13), then r5..r8.
  void form_dense_output(std::span<const VectorXd> k, double h, const VectorXd& y0,
                         const VectorXd& y1, std::span<VectorXd> terms) const override;

  VectorXd e5_;          ///< sum (b_i - b5_i) k_i of the last attempt
  VectorXd e3_;          ///< sum (b_i - b3_i) k_i of the last attempt
  double h_last_ = 0.0;  ///< [s] step of the last attempt
};

}  // namespace physim::integrators
