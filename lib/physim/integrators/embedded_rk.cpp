#include "physim/integrators/embedded_rk.hpp"

#include <algorithm>
#include <utility>

#include "physim/core/assert.hpp"

namespace physim::integrators {

EmbeddedRungeKuttaIntegrator::EmbeddedRungeKuttaIntegrator(const EmbeddedRkMethod& method,
                                                           const EmbeddedRkKernels& kernels)
    : method_(method),
      kernels_(kernels),
      controller_(method.error_order, method.beta_weight),
      k_(method.c.size()),
      dense_(static_cast<std::size_t>(method.dense_terms)) {
  if (method.dense_terms > 0) dense_slopes_.resize(method.c.size());
  PHYSIM_DEMAND(method.a.size() == method.c.size());
  PHYSIM_DEMAND(method.step_stages >= 1 && method.b.size() == static_cast<std::size_t>(method.step_stages));
  PHYSIM_DEMAND(method.end_slope == EndSlope::kNone ||
                method.c.size() > static_cast<std::size_t>(method.step_stages));
  // The Hermite terms use k_m, which only a method with an end slope has.
  PHYSIM_DEMAND(method.dense_terms == 0 ||
                (method.dense_terms >= 4 && method.end_slope != EndSlope::kNone));
  // The kernels compile_kernels() makes of this method.
  PHYSIM_DEMAND(kernels.step_stages != nullptr);
  PHYSIM_DEMAND(method.error_weights.empty() == (kernels.error == nullptr));
}

void EmbeddedRungeKuttaIntegrator::resize(Index n) {
  if (y_stage_.size() == n) return;
  for (VectorXd& k : k_) k.resize(n);
  for (VectorXd& k : dense_slopes_) k.resize(n);
  for (VectorXd& r : dense_) r.resize(n);
  for (VectorXd* buffer : {&y_stage_, &y_new_, &sum_, &error_}) buffer->resize(n);
  if (has_dense_output()) {
    dense_y0_.resize(n);
    dense_y1_.resize(n);
  }
  start_key_.invalidate();
  dense_valid_ = false;
}

void EmbeddedRungeKuttaIntegrator::reset() {
  start_key_.invalidate();
  controller_.reset();
  dense_valid_ = false;
  worst_ = -1;
}

void EmbeddedRungeKuttaIntegrator::set_error_control(const ErrorControl& control) {
  controller_.set_control(control);
}

double EmbeddedRungeKuttaIntegrator::initial_step(const OdeSystem& system, double t,
                                                  const VectorXd& y, double h_max,
                                                  int& evaluations) {
  resize(y.size());
  evaluations = 0;

  // f(t, y) becomes the first step's first stage.
  start_key_.invalidate();
  Status status = system.derivative(t, y, k_[0]);
  ++evaluations;
  if (!status.is_ok()) return std::min(1.0e-6, h_max);
  start_key_.store(t, y);

  // HINIT's Euler step uses stage buffers that the first step overwrites anyway.
  const double h = hairer_initial_step(system, t, y, k_[0], method_.hinit_order, h_max,
                                       controller_.control(), y_stage_, k_[1], status);
  ++evaluations;
  return h;
}

void EmbeddedRungeKuttaIntegrator::abandon(StepResult& result, double h) {
  result = abandon_attempt(std::move(result), h, controller_, worst_);
}

WeightedError EmbeddedRungeKuttaIntegrator::estimate_error(double h, const VectorXd& y,
                                                           const VectorXd& /*b_sum*/) {
  return kernels_.error(k_, h, y, y_new_, controller_.control(), error_);
}

bool EmbeddedRungeKuttaIntegrator::prepare_dense_output(const OdeSystem& /*system*/,
                                                        double /*t*/, double /*h*/,
                                                        const VectorXd& /*y*/,
                                                        StepResult& /*result*/) {
  return true;
}

void EmbeddedRungeKuttaIntegrator::form_dense_output(std::span<const VectorXd> k, double h,
                                                     const VectorXd& y0, const VectorXd& y1,
                                                     std::span<VectorXd> terms) const {
  hermite_terms(k, h, y0, y1, terms);
}

void EmbeddedRungeKuttaIntegrator::hermite_terms(std::span<const VectorXd> k, double h,
                                                 const VectorXd& y0, const VectorXd& y1,
                                                 std::span<VectorXd> terms) const {
  // Per component the operations of the four vector expressions
  //   r1 = y0; r2 = y1 - y0; r3 = h * k_0 - r2; r4 = r2 - h * k_m - r3
  // in one loop.
  const double* start = y0.data();
  const double* end = y1.data();
  const double* k0 = k[0].data();
  const double* km = k[static_cast<std::size_t>(method_.step_stages)].data();
  double* r1 = terms[0].data();
  double* r2 = terms[1].data();
  double* r3 = terms[2].data();
  double* r4 = terms[3].data();
  const Index n = y0.size();
  for (Index i = 0; i < n; ++i) {
    const double difference = end[i] - start[i];
    const double start_term = h * k0[i] - difference;
    r1[i] = start[i];
    r2[i] = difference;
    r3[i] = start_term;
    r4[i] = (difference - h * km[i]) - start_term;
  }
}

StepResult EmbeddedRungeKuttaIntegrator::step(const OdeSystem& system, double& t, double h,
                                              VectorXd& y) {
  // Every return names `result`, so it is built in place (a returned copy would
  // move its Status, string and all, on every attempt).
  StepResult result;
  result.h_next = h;
  resize(y.size());
  const int m = method_.step_stages;

  // Stage 0: f(t, y), reused when the last accepted step or initial_step() ended
  // exactly at (t, y), or when retrying a rejected attempt from there.
  if (!start_key_.matches(t, y)) {
    start_key_.invalidate();
    if (!evaluate(system, t, h, 0, y, result)) {
      abandon(result, h);
      return result;
    }
    start_key_.store(t, y);
  }

  // Stages 1 to m-1, the solution, and (FSAL) the slope at the solution.
  if (!kernels_.step_stages(*this, system, t, h, y, result) ||
      (method_.end_slope == EndSlope::kInStep && !evaluate(system, t, h, m, y_new_, result))) {
    abandon(result, h);
    return result;
  }

  // The error estimate and the controller's decision; a rejection is final here.
  const WeightedError error = estimate_error(h, y, sum_);
  worst_ = error.worst;
  result.error_norm = error.norm;
  const StepSizeController::Decision decision = controller_.decide(h, error.norm);
  result.h_next = decision.h_next;
  if (!decision.accepted) {
    controller_.commit(decision);
    result.accepted = false;
    return result;
  }

  // Accepted: the evaluations that only an accepted step needs. Nothing is
  // committed until they all succeed.
  const bool end_slope_failed = method_.end_slope == EndSlope::kAfterAccept &&
                                !evaluate(system, t, h, m, y_new_, result);
  if (end_slope_failed || !prepare_dense_output(system, t, h, y, result)) {
    abandon(result, h);
    return result;
  }

  // Commit. f(t_{n+1}, y_{n+1}) is the next first stage; without it the cached
  // k_0 belongs to the old start and is dropped. A dense output keeps the step's
  // slopes (the two stage sets trade places, so the next attempt writes into the
  // other one and a rejection leaves them intact), y_n and y_{n+1}.
  controller_.commit(decision);
  const auto end_stage = static_cast<std::size_t>(m);
  if (has_dense_output()) {
    dense_slopes_.swap(k_);
    dense_y0_ = y;
    dense_y1_.swap(y_new_);
    y = dense_y1_;
    k_[0] = dense_slopes_[end_stage];  // an end slope exists (constructor)
    t_old_ = t;
    h_old_ = h;
    dense_valid_ = true;
    dense_formed_ = false;
  } else {
    y = y_new_;
    if (method_.end_slope != EndSlope::kNone) k_[0].swap(k_[end_stage]);
  }
  t = t + h;
  if (method_.end_slope == EndSlope::kNone) {
    start_key_.invalidate();
  } else {
    start_key_.store(t, y);
  }
  result.h_taken = h;
  return result;
}

void EmbeddedRungeKuttaIntegrator::dense_output(double t, VectorXd& y) const {
  PHYSIM_ASSERT(dense_valid_);
  if (!dense_formed_) {
    form_dense_output(dense_slopes_, h_old_, dense_y0_, dense_y1_, dense_);
    dense_formed_ = true;
  }
  const double theta = (t - t_old_) / h_old_;
  const double theta1 = 1.0 - theta;
  // Innermost term first: r_j + factor_j (...), factor theta after r1, r3, ... and
  // 1 - theta after r2, r4, ...; per component the same operations, in the same
  // order, as the written-out nested expression.
  const std::size_t last = dense_.size() - 1;
  y = dense_[last];
  for (std::size_t j = last; j-- > 0;) y = dense_[j] + ((j % 2 == 0) ? theta : theta1) * y;
}

}  // namespace physim::integrators

namespace physim::integrators {
namespace {
constexpr double kEmbeddedInternalsTag = 1.0;  ///< InternalsArchive tag of the embedded pairs
}  // namespace

void EmbeddedRungeKuttaIntegrator::save_internals(InternalsArchive& archive) const {
  archive.put(kEmbeddedInternalsTag);
  archive.put(static_cast<double>(method_.step_stages));
  archive.put(static_cast<double>(y_stage_.size()));
  controller_.save(archive);
  start_key_.save(archive);
  archive.put(k_[0]);
  archive.put(static_cast<double>(worst_));
}

void EmbeddedRungeKuttaIntegrator::restore_internals(InternalsArchive& archive) {
  archive.expect(kEmbeddedInternalsTag, "an embedded Runge-Kutta pair");
  archive.expect(static_cast<double>(method_.step_stages), "this embedded pair");
  const double n = archive.get();
  if (n > 0.0) resize(static_cast<Index>(n));  // sizes the buffers; invalidates the key
  controller_.restore(archive);
  start_key_.restore(archive);
  archive.get(k_[0]);
  worst_ = static_cast<Index>(archive.get());
  dense_valid_ = false;
}

}  // namespace physim::integrators
