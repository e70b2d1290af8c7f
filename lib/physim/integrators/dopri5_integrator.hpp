#pragma once
/// Dormand-Prince 5(4) with first-same-as-last, Hairer's step-size control and
/// Shampine's 4th-order dense output: physim's default adaptive method.
///
/// Butcher tableau (Dormand & Prince 1980; Hairer, Norsett & Wanner, table II.5.2):
///
///   0    |
///   1/5  | 1/5
///   3/10 | 3/40        9/40
///   4/5  | 44/45      -56/15       32/9
///   8/9  | 19372/6561 -25360/2187  64448/6561 -212/729
///   1    | 9017/3168  -355/33      46732/5247  49/176   -5103/18656
///   1    | 35/384      0           500/1113    125/192  -2187/6784    11/84
///   -----+------------------------------------------------------------------------
///   b    | 35/384      0           500/1113    125/192  -2187/6784    11/84     0
///   b^   | 5179/57600  0           7571/16695  393/640  -92097/339200 187/2100  1/40
///
/// y_{n+1} uses b (order 5; local extrapolation); the error estimate is
/// h sum (b_i - b^_i) k_i, the difference to the embedded 4th-order solution, so it
/// scales as h^5 (q = 4, controller exponent 1/5 - 0.75 beta). The last row equals
/// b: the 7th stage is f(t_{n+1}, y_{n+1}), which is the first stage of the next step
/// (FSAL): 6 evaluations per step, 7 for a step that does not start where the last
/// accepted one (or initial_step()) ended, 6 again after a rejection.
///
/// Dense output (Hairer's CONTD5, Shampine 1986), theta = (t - t_n)/h in [0, 1]:
///   y(theta) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5)))
///   r1 = y_n, r2 = y_{n+1} - y_n, r3 = h k1 - r2, r4 = r2 - h k7 - r3,
///   r5 = h sum d_i k_i
/// 4th order (interpolation error O(h^5) inside a step), continuous, free (no extra
/// evaluations), and exact at both ends up to rounding.
///
/// Error control as in dopri5.f: weighted RMS norm with sk = atol + rtol
/// max(|y_n|, |y_{n+1}|), StepSizeController (step_control.hpp) with Hairer's
/// defaults safety 0.9, factors in [0.2, 10], beta = 0.04, facold = 1e-4 at the
/// start; initial_step() is his HINIT with iord = 5. Driven like his DOPRI5 (see
/// tests/integrators/arenstorf_test.cpp) it reproduces his evaluation, step,
/// acceptance and rejection counts exactly, and, with his association for stage 2
/// (y + (h a21) k1; the other stages are y + h (sum)), his end state to the 16
/// digits he prints.
///
/// Derivative failures: a fatal Status is returned as is (t and y unchanged); a
/// recoverable one rejects the attempt (accepted = false, the Status kept for its
/// message, h_next = h/4, and the next accepted step may not grow).
///
/// Reference: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta
/// formulae", J. Comp. Appl. Math. 6 (1980); L. F. Shampine, "Some practical
/// Runge-Kutta formulas", Math. Comp. 46 (1986); E. Hairer, S. P. Norsett,
/// G. Wanner, Solving Ordinary Differential Equations I, 2nd ed., Springer 1993,
/// sections II.4-II.6, and the code dopri5.f (Hairer & Wanner, version of 2009).
#include "physim/integrators/embedded_rk.hpp"

namespace physim::integrators {

class Dopri5Integrator final : public EmbeddedRungeKuttaIntegrator {
 public:
  Dopri5Integrator();

  std::string_view name() const override { return "dopri5"; }
  int order() const override { return 5; }

  /// The last attempt's error estimate h sum (b_i - b^_i) k_i (units of y), for tests.
  const VectorXd& error_estimate() const { return error(); }

 private:
  /// The Hermite terms r1..r4, then r5 = h sum d_i k_i.
  void form_dense_output(std::span<const VectorXd> k, double h, const VectorXd& y0,
                         const VectorXd& y1, std::span<VectorXd> terms) const override;
};

}  // namespace physim::integrators
