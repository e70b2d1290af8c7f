#include "physim/dynamics/eval_derivative.hpp"

#include <algorithm>

#include "physim/forces/pairwise_force.hpp"
#include "physim/forces/spring_force.hpp"
#include "physim/forces/uniform_forces.hpp"
#include "physim/state/state.hpp"

namespace physim::dynamics {

namespace {

/// Below this many springs the serial pass is faster than waking the pool twice
/// (measured with tools/bench/cloth_bench: a 64 x 64 cloth, 16 002 springs, ran
/// slower on 2 threads than on 1).
/// Both passes give the same bits (spring_force.hpp), so this changes no result.
constexpr Index kParallelSprings = 16384;

}  // namespace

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
  if (pool && !spring_runs.usable() && model.springs.size() >= kParallelSprings) {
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
  const ConstParticleView p(model.layout, y);
  Matrix3Xd& f = ws.force;
  f.setZero();
  if (model.has_gravity) forces::accumulate_gravity(model.particles, model.gravity, f);
  if (model.drag > 0.0) forces::accumulate_drag(model.drag, p.v, f);
  // The scratch belongs to the model the workspace was made for. Every spring
  // path gives the serial loop's bits (spring_runs.hpp, spring_force.hpp).
  if (ws.spring_runs.usable() && ws.spring_runs.built_for(model.springs) &&
      ws.spring_runs.accumulate(p.x.data(), p.v.data(), f.data(), ws.pool.get())) {
    // done
  } else if (ws.pool && model.springs.size() >= kParallelSprings &&
      ws.springs.active.size() == static_cast<std::size_t>(model.springs.size())) {
    forces::accumulate_springs_parallel(model.springs, p.x, p.v, f, ws.springs, *ws.pool);
  } else if (model.springs.size() > 0) {
    forces::accumulate_springs(model.springs, p.x, p.v, f);
  }
  if (model.gravitation) {
    forces::accumulate_pairwise(*model.gravitation, model.particles.mass, p.x, f, ws.gravitation,
                                ws.pool.get());
  }
  if (model.coulomb) {
    forces::accumulate_pairwise(*model.coulomb, model.particles.charge, p.x, f, ws.coulomb,
                                ws.pool.get());
  }
  // Rigid bodies: their forces, and those of body springs on particles.
  if (model.body_count() > 0) {
    rigid::compute_kinematics(model, y, ws.bodies);
    rigid::accumulate_body_forces(model, y, ws.bodies, f);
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
  if (model.body_count() > 0) rigid::write_body_derivative(model, y, ws.bodies, dydt);
  return Status::ok();
}

bool can_fuse_symplectic_euler(const Model& model, const Workspace& ws) {
  return ws.spring_runs.usable() && ws.spring_runs.built_for(model.springs) && model.body_count() == 0 &&
         model.constraints.empty() && !model.gravitation && !model.coulomb && !model.collisions &&
         model.layout.size() == 6 * model.particle_count();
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
