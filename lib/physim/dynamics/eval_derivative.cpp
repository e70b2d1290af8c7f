#include "physim/dynamics/eval_derivative.hpp"

#include <algorithm>

#include "physim/dynamics/force_kinds.hpp"
#include "physim/forces/spring_force.hpp"
#include "physim/state/state.hpp"

namespace physim::dynamics {

Workspace::Workspace(const Model& model, int threads)
    : force(3, model.particle_count()),
      bodies(model.body_count()),
      pool(threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr) {
  force.setZero();
  if (!model.constraints.empty()) {
    constraints::BodyMasses masses;
    if (model.constraints.has_body_ends()) masses = {model.bodies.inv_mass, model.bodies.inv_inertia};
    constraints = std::make_unique<constraints::ConstraintSolver>(model.constraints, model.particles.inv_mass,
                                                                  std::move(masses));
  }
  spring_runs = forces::SpringRunKernel(model.springs, model.particle_count());
  if (pool && !spring_runs.usable() && model.springs.size() >= forces::kParallelSpringCount) {
    springs = forces::SpringScratch(model.springs, model.particle_count());
  }
}

constraints::BodyKinematics constraint_body_view(const Model& model, const VectorXd& y, const Workspace& ws) {
  const ConstBodyView b(model.layout, y);
  const rigid::BodyScratch& s = ws.bodies;
  return {b.x, ConstPoints(s.velocity.data(), 3, s.velocity.cols()), ConstPoints(s.omega.data(), 3, s.omega.cols()),
          b.L, &s.rotation};
}

Status add_constraint_forces(const Model& model, const VectorXd& y, Workspace& ws) {
  if (!ws.constraints) return Status::ok();
  const ConstParticleView p(model.layout, y);
  if (!model.constraints.has_body_ends()) return ws.constraints->add_constraint_forces({p.x, p.v}, ws.force);
  // Body kinematics, forces and torques are in ws.bodies (accumulate_forces ran first).
  const constraints::BodyKinematics bodies = constraint_body_view(model, y, ws);
  return ws.constraints->add_constraint_forces({p.x, p.v, &bodies}, ws.force, &ws.bodies.force, &ws.bodies.torque);
}

void accumulate_forces(const Model& model, double /*t*/, const VectorXd& y, Workspace& ws) {
  ws.force.setZero();
  for (const ForceKind& kind : force_kinds()) {
    if (kind.present(model)) kind.accumulate(model, y, ws);
  }
}

Status project_constraints(const Model& model, VectorXd& y, Workspace& ws) {
  if (!ws.constraints) return Status::ok();
  ParticleView p(model.layout, y);
  const double scale = std::max(1.0, p.x.cwiseAbs().maxCoeff());
  return ws.constraints->project(p.x, p.v, kProjectionTolerance * scale, kProjectionIterations);
}

Status eval_derivative(const Model& model, double t, const VectorXd& y, VectorXd& dydt,
                       Workspace& ws) {
  accumulate_forces(model, t, y, ws);
  if (Status status = add_constraint_forces(model, y, ws); !status.is_ok()) return status;
  const StateLayout& layout = model.layout;
  const Index n = layout.particle_count;
  dydt.segment(layout.position_offset(), 3 * n) = y.segment(layout.velocity_offset(), 3 * n);
  // a = f / m over raw rows (Eigen's column views did not vectorise this loop).
  double* const a = dydt.data() + layout.velocity_offset();
  const double* const force = ws.force.data();
  const double* const inv_mass = model.particles.inv_mass.data();
  for (Index i = 0; i < n; ++i) {
    const double w = inv_mass[i];
    a[3 * i] = force[3 * i] * w;
    a[3 * i + 1] = force[3 * i + 1] * w;
    a[3 * i + 2] = force[3 * i + 2] * w;
  }
  if (model.body_count() > 0) rigid::write_body_derivative(model, t, y, ws.bodies, dydt);
  return Status::ok();
}

bool can_fuse_symplectic_euler(const Model& model, const Workspace& ws) {
  for (const ForceKind& kind : force_kinds()) {
    if (!kind.fused && kind.present(model)) return false;
  }
  return ws.spring_runs.usable() && ws.spring_runs.built_for(model.springs) && model.constraints.empty() &&
         !model.collisions && model.layout.size() == 6 * model.particle_count();
}

bool fused_symplectic_euler_step(const Model& model, double h, VectorXd& y, Workspace& ws, bool* finite) {
  forces::SpringRunKernel::ParticleTerms terms;
  terms.mass = model.particles.mass.data();
  terms.inv_mass = model.particles.inv_mass.data();
  terms.gravity = model.has_gravity ? model.gravity.data() : nullptr;
  terms.drag = model.drag;
  return ws.spring_runs.symplectic_euler_step(h, y.data(), terms, ws.pool.get(), finite);
}

}  // namespace physim::dynamics
