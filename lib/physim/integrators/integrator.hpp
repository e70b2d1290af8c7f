#pragma once
/// The integrator interface: methods see only a state vector and a derivative
/// function, never particles (DESIGN.md section 1).
#include <functional>
#include <limits>
#include <memory>
#include <string_view>

#include "physim/core/sparse.hpp"
#include "physim/core/status.hpp"
#include "physim/core/types.hpp"
#include "physim/integrators/internals_archive.hpp"

namespace physim::integrators {

/// f(t, y): fills dydt (already sized like y) and reports trouble.
using DerivativeFn = std::function<Status(double t, const VectorXd& y, VectorXd& dydt)>;

/// Force-level linearisation at (t, y) for implicit methods (Baraff & Witkin
/// 1998), for second-order systems y = [q | v] only. Fills the applied force
/// f [N] (size position_size) and the Jacobians df/dq and df/dv (square,
/// position_size, symmetric, sparse). Forces that provide no Jacobian (e.g. all
/// pairs interactions) still appear in f and are thereby treated explicitly.
using LinearisationFn = std::function<Status(double t, const VectorXd& y, VectorXd& force,
                                             SparseMatrix& dfdq, SparseMatrix& dfdv)>;

/// The system an integrator advances.
struct OdeSystem {
  DerivativeFn derivative;
  /// Optional (implicit methods): see LinearisationFn.
  LinearisationFn linearisation;
  /// Inverse mass per position coordinate [1/kg] (size position_size) for
  /// implicit methods; 0 marks a fixed coordinate.
  VectorXd inverse_mass;
  /// Second-order structure, used by the symplectic methods: when > 0, y holds
  /// positions q in [0, position_size) and velocities v in
  /// [position_size, 2 position_size), and the derivative's first half is v.
  /// 0 means "no such split"; symplectic methods then refuse the system.
  Index position_size = 0;
  /// Optional (symplectic_euler): the whole step v += h a(x, v), x += h v in
  /// one fused pass, bit for bit what `derivative` and the update would give
  /// (dynamics::fused_symplectic_euler_step). Returns false, with y unchanged,
  /// when it cannot take this step; the generic step then runs. Sets `finite`
  /// to whether every component of the new y is finite.
  std::function<bool(double h, VectorXd& y, bool& finite)> fused_symplectic_euler;
};

/// Outcome of one call to Integrator::step (odeint's success/fail, Drake's DoStep).
struct StepResult {
  Status status;              ///< not ok: y and t are unchanged
  bool accepted = true;       ///< false: rejected by error control (y, t unchanged)
  double h_taken = 0.0;       ///< [s] step actually taken (0 when rejected)
  double h_next = 0.0;        ///< [s] suggested next step
  double error_norm = 0.0;    ///< weighted RMS error estimate; 0 for methods without one
  int rhs_evaluations = 0;    ///< derivative evaluations spent in this call
  /// The step itself tested every component of the new y: 1 all finite, 0 not;
  /// -1 not tested (the caller's check runs). Only a step that writes all of y
  /// (the fused symplectic Euler pass) sets it.
  int finite_checked = -1;
};

/// Error control of adaptive methods: weighted RMS norm of the error estimate
/// with weights 1 / (atol + rtol max(|y0_i|, |y1_i|)) (SUNDIALS nvwrmsnorm,
/// Hairer's DOPRI5), and Hairer's step-size controller.
struct ErrorControl {
  double rtol = 1.0e-6;
  double atol = 1.0e-9;
  double safety = 0.9;       ///< h_new = h * safety * (1/err)^(1/(q+1)) ...
  double min_factor = 0.2;   ///< ... bounded below by min_factor * h
  double max_factor = 10.0;  ///< ... and above by max_factor * h
  double pi_beta = 0.04;     ///< PI stabilisation exponent (Hairer's beta); 0: plain I control
  double dt_max = std::numeric_limits<double>::infinity();  ///< [s] largest step proposed
};

class Integrator {
 public:
  virtual ~Integrator() = default;

  /// Registry name, e.g. "rk4".
  virtual std::string_view name() const = 0;
  /// Global order of accuracy p: halving h divides the error by about 2^p.
  virtual int order() const = 0;

  /// Advances (t, y) by h. Fixed-step methods always take exactly h.
  /// On a non-ok status t and y are unchanged.
  virtual StepResult step(const OdeSystem& system, double& t, double h, VectorXd& y) = 0;

  /// Forgets anything cached from previous steps (e.g. a derivative reused by
  /// first-same-as-last). Call after changing y outside step().
  virtual void reset() {}

  // --- Adaptive methods. Fixed-step methods keep the defaults. ---

  /// True when step() estimates its error and may reject (accepted = false,
  /// h_next smaller); h_next is then the controller's proposal.
  virtual bool is_adaptive() const { return false; }
  /// Sets tolerances and controller constants. Ignored by fixed-step methods.
  virtual void set_error_control(const ErrorControl& /*control*/) {}
  /// The method's own controller defaults (Hairer's per-code values: DOP853 uses
  /// safety 0.9, factors [0.333, 6], beta 0), to start from before setting rtol,
  /// atol and dt_max; ErrorControl{} (DOPRI5's values) for every other method.
  virtual ErrorControl default_error_control() const { return {}; }
  /// A starting step for an adaptive method (Hairer's HINIT), at most h_max.
  /// The derivative evaluations it spends are returned in `evaluations`.
  virtual double initial_step(const OdeSystem& /*system*/, double /*t*/, const VectorXd& /*y*/,
                              double h_max, int& evaluations) {
    evaluations = 0;
    return h_max;
  }
  /// True when, after an accepted step from t0 to t1, dense_output(t) gives
  /// y(t) for any t in [t0, t1] to the method's interpolation order.
  virtual bool has_dense_output() const { return false; }
  /// y(t) from the last accepted step's interpolant. Precondition:
  /// has_dense_output() and t within that step.
  virtual void dense_output(double /*t*/, VectorXd& /*y*/) const {}
  /// Component of y with the largest weighted error in the last attempted
  /// step, or -1 when unknown (names "the fastest component" on underflow).
  virtual Index worst_component() const { return -1; }

  // --- Checkpoints. Stateless methods keep the defaults. ---

  /// Appends what the next step depends on beyond (t, y): controller memory, a
  /// cached first stage, a warm start. restore_internals() on a fresh instance of
  /// the same method with the same error control then continues bit for bit,
  /// derivative counts included.
  virtual void save_internals(InternalsArchive& /*archive*/) const {}
  /// Reads what save_internals() wrote. @throws std::runtime_error for a record
  /// written by another method.
  virtual void restore_internals(InternalsArchive& /*archive*/) {}
};

}  // namespace physim::integrators
