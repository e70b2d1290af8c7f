#pragma once
/// f(t, y) = dy/dt for a Model: the one function integrators call (MuJoCo's mj_forward).
#include "physim/core/status.hpp"
#include "physim/dynamics/workspace.hpp"
#include "physim/model/model.hpp"

namespace physim::dynamics {

/// Total applied force [N] on every particle at state y, into ws.force.
/// Runs only the force kinds the model has, one call per kind, in the order of
/// force_kinds() (dynamics/force_kinds.hpp).
void accumulate_forces(const Model& model, double t, const VectorXd& y, Workspace& ws);

/// Adds the constraint forces Q_c = J^T lambda for the applied forces in ws.force
/// (constraints/constraint_solver.hpp); ok and nothing when the model has none.
Status add_constraint_forces(const Model& model, const VectorXd& y, Workspace& ws);

/// The bodies as the constraint rows see them at y; ws.bodies must hold
/// rigid::compute_kinematics at y.
constraints::BodyKinematics constraint_body_view(const Model& model, const VectorXd& y, const Workspace& ws);

/// Post-step projection onto the constraint manifold (solver.constraint_projection):
/// positions onto C = 0 to kProjectionTolerance, then velocities onto C' = 0
/// (ConstraintSolver::project). ok and nothing without constraints.
Status project_constraints(const Model& model, VectorXd& y, Workspace& ws);

/// Position tolerance of the projection [m], relative to max(1 m, max |x|):
/// 1e-12 is about 5000 ulps of a coordinate of order 1, reached by the second
/// Gauss-Newton iteration from a drift of 1e-6 (the iteration converges
/// quadratically); kProjectionIterations bounds the work if it cannot be met.
inline constexpr double kProjectionTolerance = 1.0e-12;
inline constexpr int kProjectionIterations = 5;

/// dydt = [v | (F + Q_c)/m], Q_c only when the model has constraints, then for
/// rigid bodies [P/M | 1/2 omega (x) q | F | tau] (rigid/body_dynamics.hpp). Returns ok
/// unless the constraint solve fails (a singular J W J^T): other non-finite
/// values are caught after each step by the simulator, at one chokepoint.
Status eval_derivative(const Model& model, double t, const VectorXd& y, VectorXd& dydt,
                       Workspace& ws);

/// Whether `model` can take fused_symplectic_euler_step(): particles whose
/// force kinds all allow the fused step (ForceKind::fused: gravity, drag and
/// springs) and whose springs form runs (forces/spring_runs.hpp); no
/// constraints, bodies or collisions.
bool can_fuse_symplectic_euler(const Model& model, const Workspace& ws);

/// One symplectic Euler step, v += h f(x, v)/m then x += h v, with the force
/// evaluation fused into the kick and drift (one pass over the particles after
/// the spring pass, instead of seven): the same bits as eval_derivative()
/// followed by SymplecticEulerIntegrator's update. ws.force is not written.
/// false, with y unchanged, when the fused pass cannot take this step (a
/// spring of length 0): the caller then runs the generic step. With `finite`,
/// also whether every component of the new y is finite (the model's y is
/// particles only, and every component is written).
bool fused_symplectic_euler_step(const Model& model, double h, VectorXd& y, Workspace& ws,
                                 bool* finite = nullptr);

}  // namespace physim::dynamics
