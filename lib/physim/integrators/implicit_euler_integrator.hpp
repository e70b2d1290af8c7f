#pragma once
/// Linearised backward Euler (Baraff & Witkin 1998) for second-order systems
/// M q'' = f(t, q, v) stored as y = [q | v], with one linearisation per step.
///
/// The scheme. Backward Euler takes the end-of-step force:
///   v1 = v0 + h M^-1 f(q1, v1),   q1 = q0 + h v1.
/// Replacing f(q1, v1) by its first-order Taylor expansion about (q0, v0), with
/// K = df/dq, D = df/dv at (t0, q0, v0), q1 - q0 = h (v0 + dv) and dv = v1 - v0,
///   f(q1, v1) ~ f0 + h K (v0 + dv) + D dv,
/// turns the nonlinear solve into one linear one:
///   (M - h D - h^2 K) dv = h (f0 + h K v0),   v1 = v0 + dv,   q1 = q0 + h v1.
///
/// Fixed coordinates. With W = M^-1 (diagonal, 0 on fixed coordinates) and
/// S = W^(1/2), dv = S z where
///   A z = b,   A = I - h S D S - h^2 S K S,   b = h S (f0 + h K v0).
/// For a free coordinate this is the system above multiplied by S on both sides
/// (S M S = I); on a fixed one the row of A is the identity's and b is 0, so
/// z = 0 and dv = 0 exactly: a fixed particle keeps its velocity (DESIGN.md).
/// When D and K are symmetric negative semidefinite (springs with the compression
/// clamp, drag; see dynamics/linearisation.hpp), A is symmetric with eigenvalues
/// >= 1, so conjugate gradients applies and the solve error obeys
/// |z - z_exact| <= |b - A z| (the residual bounds the error, as lambda_min >= 1).
///
/// Order 1: dv = h M^-1 f0 + O(h^2) whatever K and D are, so the local error is
/// O(h^2) and the method is first order even with the approximate Jacobians used
/// (no damper position term, clamped compression). No error estimate.
///
/// Artificial damping. On the undamped oscillator x'' = -omega^2 x (a linear
/// spring, for which the linearisation is exact) one step maps u = (omega x, v) by
/// u1 = (I + s J)^-1 u0 with s = omega h and J the rotation by 90 degrees; as
/// |(I + s J) u|^2 = (1 + s^2) |u|^2, the energy (v^2 + omega^2 x^2) / 2 is multiplied
/// by exactly 1 / (1 + s^2) per step (amplitude by 1 / sqrt(1 + s^2)), whatever the
/// state, and by (1 + s^2)^(-2 pi / s) per period of 2 pi / s steps: about
/// 1 - 2 pi s for small s (6% per period at s = 0.01, 46% at s = 0.1). The phase
/// advances by atan(s) per step instead of s. So the method is stable for any
/// stiffness and step, and never gains energy on linear undamped systems, but
/// it visibly damps every mode with omega h not small: use it for stiff springs
/// whose fast oscillation is not wanted, not for accurate orbits.
/// CAUTION: with nonlinear forces one linearisation per step is a single Newton
/// step of backward Euler, and it can gain energy when a step moves particles by
/// a sizeable fraction of a spring length (the scale of the geometric
/// nonlinearity). Measured on the stiff chain test (ks = 1e9 N/m, h = 1e-2 s):
/// speeds of 1 m/s (h |v| = 10% of a spring) grew the energy 70- to 1100-fold
/// in a single step (initial displacements of 1e-3 to 1e-5 m); 1e-2 m/s (0.1%)
/// never increased it.
///
/// The linear solve: Eigen's ConjugateGradient (Lower | Upper, diagonal
/// preconditioner). b is first scaled by a power of two (exact) to |b|_max in
/// [0.5, 1), so that its norms neither underflow nor overflow; the solve starts
/// from the previous step's z when that beats z = 0 (|b - A z| < |b|), and stops
/// when CG's recursively updated residual satisfies |b - A z| <= tolerance |b|.
/// The default tolerance 1e-10: by the bound above the solve then moves dv by at
/// most 1e-10 of |S (h f0 + h^2 K v0)|, far below the method's own O(omega h)
/// relative error per step for omega h > 1e-9, and it bounds the momentum error
/// of internal forces (which the exact solve conserves) by sqrt(total mass)
/// 1e-10 |b| per step. Measured on the 64 x 64 grid of the benchmark at
/// h = 1e-2: 1e-8 saves 17% of the iterations, 1e-12 costs 44% more. A solve
/// that does not converge returns a recoverable Status naming the iterations and
/// the residual; t, y and the warm start are then unchanged.
///
/// Cost: CG's iterations grow with the condition number of A, up to
/// 1 + (omega_max h)^2, which the diagonal preconditioner does not reduce when
/// masses and springs are uniform (it does absorb disparate masses). Measured
/// (benchmark, 64 x 64 grid, k = 1e6 N/m): 708 and 965 iterations per step at
/// h = 1e-3 and 1e-2 (omega_max h = 181 and 1807); at h = 1e-2 about as fast as
/// verlet at its stable step (within 15%), twice as fast as rk4 at its own.
///
/// Allocation: the system matrix is assembled into storage reused across steps
/// (slot maps into its value array, rebuilt only when the Jacobians' sparsity
/// pattern changes). CAUTION: Eigen's CG allocates its four work vectors (size
/// position_size) in every solve; they are small next to the matrix.
///
/// Preconditions: system.position_size > 0 and y.size() == 2 position_size,
/// system.linearisation set, system.inverse_mass of size position_size;
/// otherwise step() returns a fatal Status and leaves t and y unchanged.
/// rhs_evaluations counts linearisation calls (1 per step); system.derivative is
/// not used.
///
/// Reference: D. Baraff, A. Witkin, "Large Steps in Cloth Simulation", SIGGRAPH
/// 1998 (the linear system above is their implicit step; their modified CG
/// likewise holds the dv of constrained particles); E. Hairer,
/// G. Wanner, Solving Ordinary Differential Equations II, 2nd ed., Springer 1996,
/// section IV.7 (Rosenbrock-type methods: this is the linearly implicit Euler method).
#include <vector>

#include <Eigen/IterativeLinearSolvers>

#include "physim/integrators/integrator.hpp"

namespace physim::integrators {

/// Settings of the linear solve.
struct ImplicitEulerSettings {
  /// Relative residual |b - A z| / |b| at which CG stops (see the file comment).
  double cg_tolerance = 1.0e-10;
  /// Iteration cap of CG; 0 means 4 position_size + 1000. In exact arithmetic CG
  /// needs at most position_size iterations, but rounding slows it down when A is
  /// badly conditioned: the stiff chain test (60 unknowns, cond(A) ~ 1e8) takes
  /// 200-1000 iterations.
  Index cg_max_iterations = 0;
};

/// What the last linear solve did.
struct LinearSolveReport {
  Index iterations = 0;            ///< CG iterations
  double relative_residual = 0.0;  ///< |b - A z| / |b| as CG reports it (0 when b = 0)
  double rhs_norm = 0.0;           ///< |b|
  bool pattern_rebuilt = false;    ///< the system matrix pattern was (re)built
};

class ImplicitEulerIntegrator final : public Integrator {
 public:
  ImplicitEulerIntegrator() = default;
  explicit ImplicitEulerIntegrator(const ImplicitEulerSettings& settings) : settings_(settings) {}

  std::string_view name() const override { return "implicit_euler"; }
  int order() const override { return 1; }

  /// Advances (t, y) by exactly h [s] with one call of system.linearisation.
  /// On a non-ok linearisation, a non-converged solve (recoverable) or an
  /// unsuitable system (fatal), t and y are unchanged and the status is returned.
  StepResult step(const OdeSystem& system, double& t, double h, VectorXd& y) override;

  /// Drops the warm start (the next solve starts from z = 0).
  void reset() override { z_.setZero(); }

  /// The warm start z (the last accepted solve's solution).
  void save_internals(InternalsArchive& archive) const override;
  void restore_internals(InternalsArchive& archive) override;

  void set_settings(const ImplicitEulerSettings& settings) { settings_ = settings; }
  const ImplicitEulerSettings& settings() const { return settings_; }
  const LinearSolveReport& last_solve() const { return last_solve_; }
  /// How often the system matrix pattern was built (1 for a fixed topology).
  long matrix_rebuilds() const { return matrix_rebuilds_; }

 private:
  using Solver = Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                                          Eigen::DiagonalPreconditioner<double>>;

  void rebuild_system_matrix(Index size);
  void fill_system_matrix(double h);

  ImplicitEulerSettings settings_;
  LinearSolveReport last_solve_;

  VectorXd force_;        ///< f0 [N]
  SparseMatrix dfdq_;     ///< K [N/m]
  SparseMatrix dfdv_;     ///< D [N s/m]
  VectorXd scale_;        ///< S = sqrt(inverse mass) [kg^-1/2]
  VectorXd stiff_v_;      ///< K v0 [N/s]
  VectorXd rhs_;          ///< b, scaled by a power of two for the solve
  VectorXd guess_;        ///< the warm start, scaled like rhs_
  VectorXd residual_;     ///< b - A guess
  VectorXd z_;            ///< last accepted solution: the warm start
  VectorXd z_trial_;      ///< this step's solution until accepted

  SparseMatrix system_;   ///< A, pattern = diagonal + pattern(D) + pattern(K)
  std::vector<Index> diagonal_slots_;  ///< value index in A of (i, i)
  std::vector<Index> dfdv_slots_;      ///< value index in A of D's k-th stored entry
  std::vector<Index> dfdq_slots_;      ///< value index in A of K's k-th stored entry
  std::vector<int> dfdv_outer_, dfdv_inner_;  ///< D's pattern when A was built
  std::vector<int> dfdq_outer_, dfdq_inner_;  ///< K's pattern when A was built
  long matrix_rebuilds_ = 0;

  Solver solver_;
};

}  // namespace physim::integrators
