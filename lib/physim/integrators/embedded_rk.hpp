#pragma once
/// What the explicit embedded Runge-Kutta pairs (heun_euler, bs32, dopri5, dop853)
/// share: stage buffers, the cached first stage and its key, Hairer's controller
/// and HINIT, failure handling, the explicit stage loop over a tableau, the
/// accept/reject decision and the nested dense-output polynomial. A method supplies
/// its tableau (EmbeddedRkMethod), and overrides estimate_error() when its error
/// is not the plain difference h sum (b_i - b^_i) k_i (DOP853),
/// form_dense_output() when its dense output has more than the Hermite terms, and
/// prepare_dense_output() when that needs evaluations of its own (DOP853).
///
/// One attempt of step() from (t_n, y_n) with step h:
///   1. k_0 = f(t_n, y_n), unless the cached first stage belongs to exactly (t_n, y_n)
///   2. k_s = f(t_n + c_s h, y_n + h sum_{j<s} a_sj k_j) for s = 1 .. m-1
///   3. y_{n+1} = y_n + h sum_j b_j k_j; with EndSlope::kInStep, k_m = f(t_n + h, y_{n+1})
///   4. err = estimate_error(), decided by StepSizeController (rejected: return)
///   5. with EndSlope::kAfterAccept, k_m = f(t_n + h, y_{n+1}); prepare_dense_output()
///   6. commit: controller memory, t and y; k_m becomes the next first stage; with a
///      dense output, the step's slopes and ends are kept (the stage buffers are
///      swapped with a second set, not copied), and the first dense_output() in
///      the step forms its terms: a step that serves no sample never forms them.
/// Every sum adds its nonzero terms left to right (slope_sums.hpp), the order of
/// the written-out sums in Hairer's codes, and each stage state is formed as
/// y + h * sum (stage 2 optionally as y + (h a_21) k_1, like dopri5.f), so the
/// bits do not depend on which method drives the loop. A method's stage loop is
/// compiled from its tableau (compile_kernels()): each combination is one loop
/// with the coefficients as constants, inlined between the evaluations.
///
/// Failures: a fatal derivative Status is returned as is (t and y unchanged); a
/// recoverable one rejects the attempt (accepted = false, the Status kept for its
/// message, h_next = h/4, the next accepted step may not grow). A failure in step 5
/// abandons the accepted step the same way, before anything is committed.
///
/// Reference: E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary Differential
/// Equations I, 2nd ed., Springer 1993, sections II.4-II.6, and the codes dopri5.f
/// and dop853.f (Hairer & Wanner, version of 2009).
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include <utility>

#include "physim/integrators/integrator.hpp"
#include "physim/integrators/slope_sums.hpp"
#include "physim/integrators/step_control.hpp"

namespace physim::integrators {

/// Rows of a lower-triangular Butcher matrix stored as a[stage][width]: row s
/// views a_{s, 0..s-1} (at most `width` entries), for EmbeddedRkMethod::a.
template <std::size_t Stages, std::size_t Width>
constexpr std::array<std::span<const double>, Stages> tableau_rows(
    const double (&a)[Stages][Width]) {
  std::array<std::span<const double>, Stages> rows{};
  for (std::size_t s = 0; s < Stages; ++s) rows[s] = std::span<const double>(a[s], std::min(s, Width));
  return rows;
}

/// Where a method takes f(t_n + h, y_{n+1}), stage m (= step_stages).
enum class EndSlope {
  kNone,         ///< not at all; the first stage is cached only for retries (heun_euler)
  kInStep,       ///< before the error estimate, which uses it: FSAL (bs32, dopri5)
  kAfterAccept,  ///< only once the step is accepted (dop853, as in dop853.f)
};

/// The coefficients and constants of an embedded pair. The spans must outlive the
/// integrator (they point at a method's constexpr tables).
struct EmbeddedRkMethod {
  std::span<const double> c;                   ///< node c_s of every stage, stage 0 first
  std::span<const std::span<const double>> a;  ///< row s: a_{s, 0..s-1}, one row per stage
  int step_stages = 0;                         ///< m: stages 0 .. m-1 make the step
  std::span<const double> b;                   ///< solution weights over stages 0 .. m-1
  /// b - b^ over the stages the estimate uses, for the default estimate_error();
  /// empty when the method overrides it.
  std::span<const double> error_weights;
  EndSlope end_slope = EndSlope::kNone;
  int error_order = 1;          ///< q of the estimate (it scales as h^(q+1)), for the controller
  double beta_weight = 0.75;    ///< w in expo1 = 1/(q+1) - w beta (StepSizeController)
  int hinit_order = 2;          ///< HINIT's iord, q + 1
  int dense_terms = 0;          ///< r1..r_N of the dense output; 0: none
  /// Forms stage 2 as y + (h a_21) k_1, the association of dopri5.f's
  /// Y1(I)=Y(I)+H*A21*K1(I), instead of y + h (a_21 k_1); later stages are
  /// y + h (sum) in both.
  bool fold_h_into_a21 = false;
};

/// The most stages a method may have (DOP853's 16).
inline constexpr std::size_t kMaxRkStages = static_cast<std::size_t>(SlopeTerms::kMaxTerms);

class EmbeddedRungeKuttaIntegrator;

namespace detail {

// The nonzero coefficients of method M's row S, of its b and of its b - b^, as
// objects with static storage that the combinations of slope_sums.hpp take as
// template arguments.
template <const EmbeddedRkMethod& M, std::size_t S>
inline constexpr SlopeTerms kRowTerms{M.a[S]};
template <const EmbeddedRkMethod& M>
inline constexpr SlopeTerms kSolutionTerms{M.b};
template <const EmbeddedRkMethod& M>
inline constexpr SlopeTerms kErrorTerms{M.error_weights};

}  // namespace detail

/// A method's stage loop and error estimate compiled from its tableau, with the
/// coefficients as constants and every combination inlined (slope_sums.hpp):
/// made by EmbeddedRungeKuttaIntegrator::compile_kernels().
struct EmbeddedRkKernels {
  /// Forms and evaluates a run of stages of the attempt from (t, y) with step h,
  /// each at y + h sum_j a_sj k_j. False: an evaluation failed (result.status).
  using StagesFn = bool (*)(EmbeddedRungeKuttaIntegrator& pair, const OdeSystem& system,
                            double t, double h, const VectorXd& y, StepResult& result);
  /// error = h sum_j (b - b^)_j k_j and its weighted RMS norm between y0 and y1.
  using ErrorFn = WeightedError (*)(std::span<const VectorXd> k, double h, const VectorXd& y0,
                                    const VectorXd& y1, const ErrorControl& control,
                                    VectorXd& error);

  StagesFn step_stages = nullptr;   ///< stages 1 .. m-1, then y_{n+1} and sum_j b_j k_j
  StagesFn extra_stages = nullptr;  ///< stages m+1 .. N-1; null when there are none
  ErrorFn error = nullptr;          ///< null when the method overrides estimate_error()
};

class EmbeddedRungeKuttaIntegrator : public Integrator {
 public:
  /// Attempts one step of h [s] from (t, y) as described above: on acceptance
  /// advances t and y by h (and keeps what the dense output needs); on rejection
  /// leaves them unchanged and proposes a smaller h_next.
  StepResult step(const OdeSystem& system, double& t, double h, VectorXd& y) final;

  /// Drops the cached first stage, the dense output and the controller's memory.
  void reset() final;

  bool is_adaptive() const final { return true; }
  void set_error_control(const ErrorControl& control) final;
  /// HINIT with the method's iord: 2 evaluations; f(t, y) is kept as the first
  /// step's first stage.
  double initial_step(const OdeSystem& system, double t, const VectorXd& y, double h_max,
                      int& evaluations) final;
  bool has_dense_output() const final { return !dense_.empty(); }
  /// y(theta) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) ...))),
  /// theta = (t - t_n)/h, the factors alternating theta, 1 - theta (Hairer's CONTD5
  /// and CONTD8 form). Precondition: has_dense_output() and an accepted step.
  void dense_output(double t, VectorXd& y) const final;
  Index worst_component() const final { return worst_; }

  /// Controller memory, the cached first stage k_0 and the (t, y) it belongs to.
  /// The dense output is not kept: a checkpoint follows the samples it served.
  void save_internals(InternalsArchive& archive) const final;
  void restore_internals(InternalsArchive& archive) final;

  /// The kernels of method M, a constexpr EmbeddedRkMethod with static storage:
  ///   constexpr EmbeddedRkKernels kKernels =
  ///       EmbeddedRungeKuttaIntegrator::compile_kernels<kMethod>();
  template <const EmbeddedRkMethod& M>
  static constexpr EmbeddedRkKernels compile_kernels();

 protected:
  /// `method` must satisfy: c.size() == a.size() > step_stages >= 1 (stage m exists
  /// unless end_slope is kNone, then c.size() >= step_stages), b.size() == step_stages;
  /// `kernels` = compile_kernels<method>().
  EmbeddedRungeKuttaIntegrator(const EmbeddedRkMethod& method, const EmbeddedRkKernels& kernels);

  /// The weighted error of the attempt whose solution y_new_ was just formed from
  /// y (the step's start) with step h; b_sum = sum b_j k_j (slope units). Default:
  /// error_ = h sum (b - b^)_j k_j in the weighted RMS norm of step_control.hpp.
  virtual WeightedError estimate_error(double h, const VectorXd& y, const VectorXd& b_sum);

  /// Called once an attempt from (t, y) with step h is accepted, before anything is
  /// committed and while the stage slopes hold every stage of the step (stage m
  /// included): the evaluations the dense output needs beyond the step's own
  /// (DOP853's extra stages). False abandons the step; result has the failure's
  /// Status and evaluations. Default: none.
  virtual bool prepare_dense_output(const OdeSystem& system, double t, double h,
                                    const VectorXd& y, StepResult& result);

  /// Forms the dense-output terms r1..r_N (`terms`, sized like y) of an accepted
  /// step from its slopes k (every stage, stage m and extra stages included), its
  /// size h and its ends y0 = y_n, y1 = y_{n+1}. Called by the first
  /// dense_output() in the step. Default: the Hermite terms r1..r4.
  virtual void form_dense_output(std::span<const VectorXd> k, double h, const VectorXd& y0,
                                 const VectorXd& y1, std::span<VectorXd> terms) const;

  /// k_s = f(t + c_s h, state); false (with result.status set) ends the attempt.
  bool evaluate(const OdeSystem& system, double t, double h, int s, const VectorXd& state,
                StepResult& result) {
    const auto stage = static_cast<std::size_t>(s);
    return evaluate_at(system, t + method_.c[stage] * h, stage, state, result);
  }
  /// The stages after stage m (EmbeddedRkKernels::extra_stages), from (t, y) with
  /// step h, e.g. for a dense output.
  bool evaluate_extra_stages(const OdeSystem& system, double t, double h, const VectorXd& y,
                             StepResult& result) {
    return kernels_.extra_stages(*this, system, t, h, y, result);
  }
  /// Every stage slope k_0 .. k_{N-1}, for the combinations of slope_sums.hpp.
  std::span<const VectorXd> slopes() const { return k_; }
  /// r1..r4 of a dense output (form_dense_output()'s arguments) in one pass:
  /// r1 = y_n, r2 = y_{n+1} - y_n, r3 = h k_0 - r2, r4 = (r2 - h k_m) - r3.
  void hermite_terms(std::span<const VectorXd> k, double h, const VectorXd& y0,
                     const VectorXd& y1, std::span<VectorXd> terms) const;

  const ErrorControl& control() const { return controller_.control(); }
  const VectorXd& slope(int s) const { return k_[static_cast<std::size_t>(s)]; }
  const VectorXd& y_new() const { return y_new_; }
  const VectorXd& error() const { return error_; }

 private:
  void resize(Index n);
  /// Turns `result` into that of an attempt a derivative failure ended (abandon_attempt()).
  void abandon(StepResult& result, double h);

  /// k_s = f(t_s, state). The Status is moved into the result only on failure (an
  /// ok result already holds an ok Status).
  bool evaluate_at(const OdeSystem& system, double t_s, std::size_t s, const VectorXd& state,
                   StepResult& result) {
    Status status = system.derivative(t_s, state, k_[s]);
    ++result.rhs_evaluations;
    if (status.is_ok()) return true;
    result.status = std::move(status);
    return false;
  }

  // The stage loop of method M (compile_kernels()): stage S at y + h sum_j a_Sj k_j
  // (stage 1 at y + (h a_10) k_0 with fold_h_into_a21), in y_stage_.
  template <const EmbeddedRkMethod& M, std::size_t S>
  bool stage(const OdeSystem& system, double t, double h, const VectorXd& y, StepResult& result);
  template <const EmbeddedRkMethod& M, std::size_t First, std::size_t... I>
  bool stage_run(const OdeSystem& system, double t, double h, const VectorXd& y,
                 StepResult& result, std::index_sequence<I...>);
  template <const EmbeddedRkMethod& M>
  static bool step_stages(EmbeddedRungeKuttaIntegrator& pair, const OdeSystem& system, double t,
                          double h, const VectorXd& y, StepResult& result);
  template <const EmbeddedRkMethod& M>
  static bool extra_stages(EmbeddedRungeKuttaIntegrator& pair, const OdeSystem& system, double t,
                           double h, const VectorXd& y, StepResult& result);

  EmbeddedRkMethod method_;
  EmbeddedRkKernels kernels_;
  StepSizeController controller_;
  std::vector<VectorXd> k_;  ///< stage slopes; k_[0] belongs to start_key_
  VectorXd y_stage_;         ///< state of the current stage
  VectorXd y_new_;           ///< the solution y_{n+1} of the current attempt
  VectorXd sum_;             ///< sum b_j k_j of the current attempt
  VectorXd error_;           ///< the default estimate's h sum (b - b^)_j k_j
  DerivativeKey start_key_;  ///< the (t, y) that k_[0] is f of
  Index worst_ = -1;

  // Dense output of the last accepted step [t_old_, t_old_ + h_old_]: its slopes
  // and ends, and the terms formed from them on the first dense_output() (mutable:
  // forming them changes no observable state).
  std::vector<VectorXd> dense_slopes_;  ///< the step's k_, swapped in at its commit
  VectorXd dense_y0_;                   ///< y_n
  VectorXd dense_y1_;                   ///< y_{n+1}, swapped with y_new_ at the commit
  mutable std::vector<VectorXd> dense_;  ///< r1..r_N
  mutable bool dense_formed_ = false;    ///< dense_ belongs to the kept step
  double t_old_ = 0.0;                   ///< [s]
  double h_old_ = 0.0;                   ///< [s]
  bool dense_valid_ = false;
};

template <const EmbeddedRkMethod& M, std::size_t S>
inline bool EmbeddedRungeKuttaIntegrator::stage(const OdeSystem& system, double t, double h,
                                                const VectorXd& y, StepResult& result) {
  if constexpr (S == 1 && M.fold_h_into_a21) {
    folded_first_slope_step<detail::kRowTerms<M, 1>>(k_, y, h, y_stage_);
  } else {
    slope_step<detail::kRowTerms<M, S>>(k_, y, h, y_stage_);
  }
  return evaluate_at(system, t + M.c[S] * h, S, y_stage_, result);
}

template <const EmbeddedRkMethod& M, std::size_t First, std::size_t... I>
inline bool EmbeddedRungeKuttaIntegrator::stage_run(const OdeSystem& system, double t, double h,
                                                    const VectorXd& y, StepResult& result,
                                                    std::index_sequence<I...>) {
  return (stage<M, First + I>(system, t, h, y, result) && ...);  // stops at a failure
}

template <const EmbeddedRkMethod& M>
bool EmbeddedRungeKuttaIntegrator::step_stages(EmbeddedRungeKuttaIntegrator& pair,
                                               const OdeSystem& system, double t, double h,
                                               const VectorXd& y, StepResult& result) {
  constexpr auto m = static_cast<std::size_t>(M.step_stages);
  if (!pair.stage_run<M, 1>(system, t, h, y, result, std::make_index_sequence<m - 1>{})) {
    return false;
  }
  slope_step<detail::kSolutionTerms<M>>(pair.k_, y, h, pair.y_new_, pair.sum_);
  return true;
}

template <const EmbeddedRkMethod& M>
bool EmbeddedRungeKuttaIntegrator::extra_stages(EmbeddedRungeKuttaIntegrator& pair,
                                                const OdeSystem& system, double t, double h,
                                                const VectorXd& y, StepResult& result) {
  constexpr std::size_t first = static_cast<std::size_t>(M.step_stages) + 1;
  return pair.stage_run<M, first>(system, t, h, y, result,
                                  std::make_index_sequence<M.a.size() - first>{});
}

template <const EmbeddedRkMethod& M>
constexpr EmbeddedRkKernels EmbeddedRungeKuttaIntegrator::compile_kernels() {
  static_assert(M.a.size() == M.c.size() && M.a.size() <= kMaxRkStages);
  static_assert(M.step_stages >= 1 && M.b.size() == static_cast<std::size_t>(M.step_stages));
  EmbeddedRkKernels kernels;
  kernels.step_stages = &step_stages<M>;
  if constexpr (M.end_slope != EndSlope::kNone &&
                M.a.size() > static_cast<std::size_t>(M.step_stages) + 1) {
    kernels.extra_stages = &extra_stages<M>;
  }
  if constexpr (!M.error_weights.empty()) {
    kernels.error = &scaled_slope_sum_norm<detail::kErrorTerms<M>>;
  }
  return kernels;
}

}  // namespace physim::integrators
