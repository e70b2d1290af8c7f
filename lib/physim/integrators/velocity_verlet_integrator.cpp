#include "physim/integrators/velocity_verlet_integrator.hpp"

#include "physim/integrators/second_order_split.hpp"

namespace physim::integrators {

StepResult VelocityVerletIntegrator::step(const OdeSystem& system, double& t, double h,
                                          VectorXd& y) {
  StepResult result;
  result.h_next = h;

  // Refuse systems without the [q | v] split the scheme is defined on.
  result.status = check_second_order_split(name(), system, y);
  if (!result.status.is_ok()) {
    result.accepted = false;
    return result;
  }
  const Index p = system.position_size;

  // Size the buffers once per state size; a new size invalidates the cache.
  if (y_stage_.size() != y.size()) {
    for (VectorXd* buffer : {&dydt_start_, &dydt_end_, &y_stage_, &y_cache_}) {
      buffer->resize(y.size());
    }
    v_half_.resize(p);
    cache_valid_ = false;
  }

  // Acceleration at the start: reuse the last step's end value if it belongs to (t, y).
  if (!cache_valid_ || t != t_cache_ || y != y_cache_) {
    result.status = system.derivative(t, y, dydt_start_);
    ++result.rhs_evaluations;
    if (!result.status.is_ok()) {
      cache_valid_ = false;
      result.accepted = false;
      return result;
    }
    t_cache_ = t;
    y_cache_ = y;
    cache_valid_ = true;
  }

  // Kick, drift, and predict the end velocity, all in stage buffers.
  const double half_h = 0.5 * h;
  v_half_ = y.tail(p) + half_h * dydt_start_.tail(p);
  y_stage_.head(p) = y.head(p) + h * v_half_;
  y_stage_.tail(p) = v_half_ + half_h * dydt_start_.tail(p);

  // The one evaluation: acceleration at the end of the step.
  const double t_end = t + h;
  result.status = system.derivative(t_end, y_stage_, dydt_end_);
  ++result.rhs_evaluations;
  if (!result.status.is_ok()) {
    result.accepted = false;
    return result;
  }

  // Commit: final kick, then remember the end acceleration for the next step.
  y.head(p) = y_stage_.head(p);
  y.tail(p) = v_half_ + half_h * dydt_end_.tail(p);
  t = t_end;
  dydt_start_.swap(dydt_end_);  // swaps storage, no copy
  t_cache_ = t;
  y_cache_ = y;
  result.h_taken = h;
  return result;
}

namespace {
constexpr double kVerletInternalsTag = 2.0;  ///< InternalsArchive tag of velocity Verlet
}  // namespace

void VelocityVerletIntegrator::save_internals(InternalsArchive& archive) const {
  archive.put(kVerletInternalsTag);
  archive.put_flag(cache_valid_);
  archive.put(t_cache_);
  archive.put(y_cache_);
  archive.put(dydt_start_);
}

void VelocityVerletIntegrator::restore_internals(InternalsArchive& archive) {
  archive.expect(kVerletInternalsTag, "velocity Verlet");
  cache_valid_ = archive.get_flag();
  t_cache_ = archive.get();
  archive.get(y_cache_);
  archive.get(dydt_start_);
  // step() keeps the cache only while the stage buffers have the state's size.
  y_stage_.resize(y_cache_.size());
  dydt_end_.resize(y_cache_.size());
}

}  // namespace physim::integrators
