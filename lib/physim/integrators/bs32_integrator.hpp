#pragma once
/// Bogacki-Shampine 3(2) with first-same-as-last (MATLAB's ode23), Hairer's
/// step-size control and a cubic Hermite dense output.
///
/// Butcher tableau (Bogacki & Shampine 1989):
///
///   0   |
///   1/2 | 1/2
///   3/4 | 0     3/4
///   1   | 2/9   1/3   4/9
///   ----+----------------------
///   b   | 2/9   1/3   4/9   0
///   b^  | 7/24  1/4   1/3   1/8
///
/// y_{n+1} uses b (order 3; local extrapolation); the error estimate
/// h sum (b_i - b^_i) k_i is the difference to the embedded 2nd-order solution,
/// O(h^3) (q = 2, controller exponent 1/3 - 0.75 beta). The last row equals b, so
/// the 4th stage is f(t_{n+1}, y_{n+1}), the next step's first stage (FSAL): 3
/// evaluations per step, 4 for a step that does not start where the last accepted
/// one (or initial_step()) ended, 3 again after a rejection.
///
/// Dense output: the cubic Hermite interpolant of y_n, y_{n+1} and the FSAL slopes
/// k1 = f(t_n, y_n), k4 = f(t_{n+1}, y_{n+1}), theta = (t - t_n)/h:
///   y(theta) = r1 + theta (r2 + (1 - theta) (r3 + theta r4)),
///   r1 = y_n, r2 = y_{n+1} - y_n, r3 = h k1 - r2, r4 = r2 - h k4 - r3
/// (the first four terms of Hairer's CONTD5 form). 3rd order: interpolation error
/// O(h^4) inside a step, the order of the method itself; no extra evaluations.
///
/// Error control and failures as in Dopri5Integrator: Hairer's controller with the
/// ErrorControl defaults (safety 0.9, factors [0.2, 10], beta 0.04), HINIT with
/// iord = 3; a fatal derivative Status is returned with t and y unchanged, a
/// recoverable one rejects the attempt with h_next = h/4.
///
/// Reference: P. Bogacki, L. F. Shampine, "A 3(2) pair of Runge-Kutta formulas",
/// Appl. Math. Lett. 2 (1989); L. F. Shampine, M. W. Reichelt, "The MATLAB ODE
/// suite", SIAM J. Sci. Comput. 18 (1997); E. Hairer, S. P. Norsett, G. Wanner,
/// Solving Ordinary Differential Equations I, 2nd ed., Springer 1993, sections
/// II.4 and II.6 (Hermite interpolation as dense output).
#include "physim/integrators/embedded_rk.hpp"

namespace physim::integrators {

class Bs32Integrator final : public EmbeddedRungeKuttaIntegrator {
 public:
  Bs32Integrator();

  std::string_view name() const override { return "bs32"; }
  int order() const override { return 3; }

  /// The last attempt's error estimate h sum (b_i - b^_i) k_i (units of y), for tests.
  const VectorXd& error_estimate() const { return error(); }
};

}  // namespace physim::integrators
