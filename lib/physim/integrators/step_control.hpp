#pragma once
/// What every adaptive method shares: the weighted RMS error norm, Hairer's
/// step-size controller, his starting-step algorithm HINIT, and the key that
/// says whether a cached start-of-step derivative still belongs to (t, y).
///
/// Everything here follows E. Hairer's codes dopri5.f and dop853.f (version of
/// October 2009) operation by operation, so that physim's DOPRI5 reproduces his
/// step and evaluation counts exactly (tests/integrators/arenstorf_test.cpp).
/// Reference: E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary Differential
/// Equations I, 2nd ed., Springer 1993: section II.4 (automatic step size
/// control, starting step size), section IV.2 (the PI "Lund" stabilisation).
#include <algorithm>
#include <cmath>
#include <limits>

#include "physim/integrators/integrator.hpp"

namespace physim::integrators {

/// Error scale of one component, sk = atol + rtol max(|y0|, |y1|) (same units as y).
inline double error_scale(double y0, double y1, const ErrorControl& control) {
  return control.atol + control.rtol * std::max(std::abs(y0), std::abs(y1));
}

/// A weighted error and the component that dominates it.
struct WeightedError {
  double norm = 0.0;  ///< dimensionless; <= 1 means "within tolerance"
  Index worst = -1;   ///< component with the largest |e_i| / sk_i, -1 for an empty vector
};

/// The loop of weighted_rms_norm(), for a loop that forms the error as it goes:
/// add() every component in index order, then result().
class WeightedRmsNorm {
 public:
  /// Component i: error e, start y0, end y1.
  void add(Index i, double e, double y0, double y1, const ErrorControl& control) {
    const double scaled = e / error_scale(y0, y1, control);
    sum_ += scaled * scaled;
    // A NaN component is the worst one: nothing compares larger afterwards.
    const double magnitude =
        std::isnan(scaled) ? std::numeric_limits<double>::infinity() : std::abs(scaled);
    // Selects, not a branch: which component is the largest so far depends on the
    // data, and a mispredicted branch would stall the step's critical path.
    const bool larger = magnitude > largest_;
    largest_ = larger ? magnitude : largest_;
    worst_ = larger ? i : worst_;
  }
  /// The norm over n components (0 and worst -1 for n = 0).
  WeightedError result(Index n) const {
    if (n == 0) return {};
    return {std::sqrt(mean(sum_, n)), worst_};
  }
  /// sum / n. For n a power of two, sum * (1/n) instead: both are the correctly
  /// rounded value of the same real number sum 2^-k (IEEE 754), so the bits are
  /// equal for every sum, and a multiplication is a fraction of a division's
  /// latency (a Kepler orbit has n = 4).
  static double mean(double sum, Index n) {
    const double count = static_cast<double>(n);
    if ((n & (n - 1)) == 0) return sum * (1.0 / count);
    return sum / count;
  }

 private:
  double sum_ = 0.0;
  double largest_ = -1.0;
  Index worst_ = -1;
};

/// Weighted RMS norm of an error estimate e between the step's start y0 and end y1:
///   err = sqrt( (1/n) sum_i (e_i / sk_i)^2 ),  sk_i = atol + rtol max(|y0_i|, |y1_i|)
/// (Hairer's DOPRI5; SUNDIALS' nvwrmsnorm with the weights taken at both ends).
/// Summed in index order like his loop, so the rounding is his too.
WeightedError weighted_rms_norm(const VectorXd& error, const VectorXd& y0, const VectorXd& y1,
                                const ErrorControl& control);

/// Hairer's step-size controller (dopri5.f / dop853.f, "computation of hnew"):
///
///   fac11 = err^expo1,  expo1 = 1/(q+1) - w beta   (q: order of the error estimate, w = 0.75)
///   fac   = fac11 / facold^beta                           (PI "Lund" stabilisation)
///   fac   = max(1/max_factor, min(1/min_factor, fac / safety))
///   h_new = h / fac
/// accepted (err <= 1): facold = max(err, 1e-4); h_new = min(h_new, dt_max); and if
///   the previous attempt was rejected, h_new = min(h_new, h) (no growth right after
///   a rejection);
/// rejected: h_new = h / min(1/min_factor, fac11 / safety) (no PI term, never grows).
///
/// facold starts at 1e-4 (Hairer's initialisation), so the first step's PI term is
/// (1e-4)^-beta = 1.445 for beta = 0.04. The divisions and the order of the
/// operations are his, so the proposals are bit for bit those of his codes.
class StepSizeController {
 public:
  /// The outcome of one attempt, computed without changing the controller.
  struct Decision {
    bool accepted = false;
    double h_next = 0.0;      ///< [s] proposed next step
    double facold = 1.0e-4;   ///< the controller's memory after this attempt
    bool rejected = false;    ///< the "reject" flag after this attempt
  };

  /// error_order: q of the error estimate, which scales as h^(q+1)
  /// (4 for DOPRI5, 7 for DOP853's combined estimator, p for step doubling).
  /// beta_weight: w in expo1 = 1/(q+1) - w beta (Hairer: 0.75 in DOPRI5, 0.2 in DOP853).
  /// use_pi: false ignores ErrorControl::pi_beta (plain I control, beta = 0).
  explicit StepSizeController(int error_order, double beta_weight = 0.75, bool use_pi = true);

  /// Sets tolerances and constants; keeps the memory (facold, reject flag).
  void set_control(const ErrorControl& control);
  const ErrorControl& control() const { return control_; }

  /// Decides an attempt of step h [s] whose error norm is err (NaN counts as a
  /// rejection with the largest allowed shrink). Does not change the controller:
  /// pass the result to commit() once the step is final.
  Decision decide(double h, double err) const;
  /// Makes `decision` the controller's memory.
  void commit(const Decision& decision) {
    facold_ = decision.facold;
    rejected_ = decision.rejected;
  }
  /// Records an attempt abandoned on a recoverable derivative failure: the next
  /// accepted step may not grow beyond its own size (like a rejection).
  void note_failed_attempt() { rejected_ = true; }

  /// The memory (facold, reject flag), for checkpoints.
  void save(InternalsArchive& archive) const {
    archive.put(facold_);
    archive.put_flag(rejected_);
  }
  void restore(InternalsArchive& archive) {
    facold_ = archive.get();
    rejected_ = archive.get_flag();
  }

  /// Forgets the memory: facold = 1e-4, no previous rejection.
  void reset() {
    facold_ = kInitialFacold;
    rejected_ = false;
  }

 private:
  static constexpr double kInitialFacold = 1.0e-4;

  /// facold^beta, computed once per value of facold: a run of accepted steps
  /// whose errors stay below 1e-4 (facold = 1e-4 each time), and the accepted
  /// attempt after a rejection (facold unchanged), reuse it.
  double facold_power() const;
  void forget_facold_power() { facold_power_of_ = std::numeric_limits<double>::quiet_NaN(); }

  int error_order_;
  double beta_weight_;
  bool use_pi_;
  ErrorControl control_;
  double beta_ = 0.0;            ///< PI exponent in use
  double exponent_ = 0.0;        ///< expo1
  double inverse_min_ = 5.0;     ///< facc1 = 1 / min_factor
  double inverse_max_ = 0.1;     ///< facc2 = 1 / max_factor
  double facold_ = kInitialFacold;
  bool rejected_ = false;
  // The cache of facold_power(): pow(facold_power_of_, beta_). NaN: empty (it
  // equals no facold).
  mutable double facold_power_of_ = std::numeric_limits<double>::quiet_NaN();
  mutable double facold_power_ = 1.0;
};

/// Hairer's starting step HINIT (dopri5.f, dop853.f) for forward integration:
///   sk = atol + rtol |y0_i|, dnf = sum (f0_i/sk)^2, dny = sum (y0_i/sk)^2 (sums, not means)
///   h0 = 1e-6 if dnf <= 1e-10 or dny <= 1e-10, else 0.01 sqrt(dny/dnf);  h0 = min(h0, h_max)
///   one explicit Euler step: f1 = f(t + h0, y0 + h0 f0)
///   der2 = sqrt(sum ((f1_i - f0_i)/sk)^2) / h0,  der12 = max(|der2|, sqrt(dnf))
///   h1 = max(1e-6, 1e-3 h0) if der12 <= 1e-15, else (0.01 / der12)^(1/iord)
///   h  = min(100 h0, h1, h_max)
/// iord is the exponent of the error estimate, q + 1 (5 for DOPRI5, 8 for DOP853).
/// f0 = f(t, y0) is given (the caller keeps it as the first step's first stage);
/// this makes the one evaluation at the Euler point, in y_scratch and f_scratch
/// (both sized like y0). On a failed evaluation `status` is that failure and the
/// result is min(1e-6, h_max): the first step then meets the failure itself and
/// reports it through its StepResult.
double hairer_initial_step(const OdeSystem& system, double t, const VectorXd& y0,
                           const VectorXd& f0, int iord, double h_max,
                           const ErrorControl& control, VectorXd& y_scratch,
                           VectorXd& f_scratch, Status& status);

/// The (t, y) a cached derivative f(t, y) belongs to. A method reuses its cached
/// start-of-step derivative (first-same-as-last, or the first stage of a rejected
/// attempt) only when the next step starts at exactly that t and y, compared
/// bitwise (O(n) per step): a collision impulse applied to y between steps is then
/// picked up without reset(). CAUTION: a change of the derivative function itself
/// (another system, edited parameters) cannot be detected; call reset().
class DerivativeKey {
 public:
  bool matches(double t, const VectorXd& y) const {
    return valid_ && t == t_ && y.size() == y_.size() && y == y_;
  }
  /// Records (t, y); copies into storage sized on the first call only.
  void store(double t, const VectorXd& y) {
    t_ = t;
    y_ = y;
    valid_ = true;
  }
  void invalidate() { valid_ = false; }

  /// Validity, t and y, for checkpoints.
  void save(InternalsArchive& archive) const {
    archive.put_flag(valid_);
    archive.put(t_);
    archive.put(y_);
  }
  void restore(InternalsArchive& archive) {
    valid_ = archive.get_flag();
    t_ = archive.get();
    archive.get(y_);
  }

 private:
  double t_ = 0.0;  ///< [s]
  VectorXd y_;
  bool valid_ = false;
};

/// Factor applied to h after a recoverable derivative failure: the attempt is
/// rejected with h_next = h / 4 (the simulator's own fallback factor too).
inline constexpr double kRecoverableFailureShrink = 0.25;

/// Finishes an attempt of step h [s] that a derivative failure (result.status)
/// ended, with t and y untouched: not accepted, nothing taken. A fatal failure
/// proposes h again; a recoverable one proposes kRecoverableFailureShrink h, reports
/// an infinite error norm, clears `worst` (-1: unknown) and tells `controller` that
/// the next accepted step may not grow.
StepResult abandon_attempt(StepResult result, double h, StepSizeController& controller,
                           Index& worst);

}  // namespace physim::integrators
