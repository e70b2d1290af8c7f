#include "physim/integrators/step_doubling_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "physim/integrators/registry.hpp"

namespace physim::integrators {
namespace {

std::unique_ptr<Integrator> checked_base(std::unique_ptr<Integrator> base) {
  if (base == nullptr) throw std::invalid_argument("step doubling needs a base method");
  if (base->is_adaptive()) {
    throw std::invalid_argument("step doubling needs a fixed-step method; '" +
                                std::string(base->name()) +
                                "' has its own error estimate (use adaptive: embedded)");
  }
  return base;
}

}  // namespace

StepDoublingIntegrator::StepDoublingIntegrator(std::unique_ptr<Integrator> base, bool extrapolate)
    : base_(checked_base(std::move(base))),
      extrapolate_(extrapolate),
      base_order_(base_->order()),
      richardson_(std::ldexp(1.0, base_order_) - 1.0),
      controller_(base_order_, 0.75, /*use_pi=*/false) {}

void StepDoublingIntegrator::resize(Index n) {
  if (y_one_.size() == n) return;
  for (VectorXd* buffer : {&y_one_, &y_half_, &error_, &f0_, &f1_}) buffer->resize(n);
  base_end_.invalidate();
}

void StepDoublingIntegrator::reset() {
  base_->reset();
  base_end_.invalidate();
  controller_.reset();
  worst_ = -1;
}

void StepDoublingIntegrator::set_error_control(const ErrorControl& control) {
  controller_.set_control(control);
}

namespace {
constexpr double kStepDoublingInternalsTag = 4.0;  ///< InternalsArchive tag of step doubling
}  // namespace

void StepDoublingIntegrator::save_internals(InternalsArchive& archive) const {
  archive.put(kStepDoublingInternalsTag);
  archive.put(static_cast<double>(y_one_.size()));
  controller_.save(archive);
  base_end_.save(archive);
  archive.put(static_cast<double>(worst_));
  base_->save_internals(archive);
}

void StepDoublingIntegrator::restore_internals(InternalsArchive& archive) {
  archive.expect(kStepDoublingInternalsTag, "step doubling");
  const double n = archive.get();
  if (n > 0.0) resize(static_cast<Index>(n));  // sizes the buffers; invalidates the key
  controller_.restore(archive);
  base_end_.restore(archive);
  worst_ = static_cast<Index>(archive.get());
  base_->restore_internals(archive);
}

double StepDoublingIntegrator::initial_step(const OdeSystem& system, double t, const VectorXd& y,
                                            double h_max, int& evaluations) {
  resize(y.size());
  evaluations = 1;
  Status status = system.derivative(t, y, f0_);
  if (!status.is_ok()) return std::min(1.0e-6, h_max);
  const double h = hairer_initial_step(system, t, y, f0_, base_order_ + 1, h_max,
                                       controller_.control(), y_one_, f1_, status);
  ++evaluations;
  return h;
}

StepResult StepDoublingIntegrator::abandon(StepResult result, double h) {
  return abandon_attempt(std::move(result), h, controller_, worst_);
}

StepResult StepDoublingIntegrator::step(const OdeSystem& system, double& t, double h, VectorXd& y) {
  StepResult result;
  result.h_next = h;
  resize(y.size());

  // Runs one base step on (t_sub, y_sub); false ends the attempt (t and y untouched).
  const auto base_step = [&](double& t_sub, double h_sub, VectorXd& y_sub) {
    const StepResult sub = base_->step(system, t_sub, h_sub, y_sub);
    result.rhs_evaluations += sub.rhs_evaluations;
    result.status = sub.status;
    return sub.status.is_ok();
  };

  // One step of h. The base's caches are only valid where its last step ended.
  if (!base_end_.matches(t, y)) base_->reset();
  base_end_.invalidate();
  double t_one = t;
  y_one_ = y;
  if (!base_step(t_one, h, y_one_)) return abandon(result, h);

  // Two steps of h/2 from the same start: its caches belong to (t + h, y1) now.
  base_->reset();
  const double half = 0.5 * h;
  double t_half = t;
  y_half_ = y;
  if (!base_step(t_half, half, y_half_)) return abandon(result, h);
  if (!base_step(t_half, half, y_half_)) return abandon(result, h);
  base_end_.store(t_half, y_half_);

  // Richardson's estimate of y2's local error; the result (extrapolated or not).
  error_ = (y_half_ - y_one_) / richardson_;
  if (extrapolate_) y_one_ = y_half_ + error_;  // y_one_ is free now: the result
  const VectorXd& y_new = extrapolate_ ? y_one_ : y_half_;
  const WeightedError error = weighted_rms_norm(error_, y, y_new, controller_.control());
  worst_ = error.worst;
  result.error_norm = error.norm;
  const StepSizeController::Decision decision = controller_.decide(h, error.norm);
  controller_.commit(decision);
  result.h_next = decision.h_next;
  if (!decision.accepted) {
    result.accepted = false;
    return result;
  }

  // Accepted: t advances by exactly h (t_half may differ from t + h in the last bit).
  y = y_new;
  t = t + h;
  result.h_taken = h;
  return result;
}

std::unique_ptr<Integrator> make_step_doubling(std::string_view base_name, bool extrapolate) {
  return std::make_unique<StepDoublingIntegrator>(make_integrator(base_name), extrapolate);
}

}  // namespace physim::integrators
