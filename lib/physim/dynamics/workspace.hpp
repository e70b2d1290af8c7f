#pragma once
/// Workspace: scratch buffers for the derivative, sized once, with no meaning
/// between evaluations (Drake's derivs0_, MuJoCo's mjData scratch).
#include <memory>

#include "physim/constraints/constraint_solver.hpp"
#include "physim/core/thread_pool.hpp"
#include "physim/dynamics/linearisation.hpp"
#include "physim/forces/pairwise_force.hpp"
#include "physim/forces/spring_force.hpp"
#include "physim/forces/spring_runs.hpp"
#include "physim/model/model.hpp"
#include "physim/rigid/body_dynamics.hpp"

namespace physim::dynamics {

struct Workspace {
  /// `threads` >= 1 threads for the parallel force kinds (1 = serial).
  Workspace(const Model& model, int threads);

  Matrix3Xd force;                    ///< [N] accumulator, 3 x N
  forces::PairwiseScratch gravitation;
  forces::PairwiseScratch coulomb;
  forces::SpringScratch springs;      ///< parallel spring pass; sized only with a pool and many springs
  forces::SpringRunKernel spring_runs;  ///< the run-organised spring pass (usable() when the springs form runs)
  rigid::BodyScratch bodies;          ///< rigid-body kinematics and accumulators; empty without bodies
  LinearisationScratch linearisation;  ///< Jacobian triplets for implicit methods
  std::unique_ptr<ThreadPool> pool;   ///< null when serial
  /// Pattern, factorisation and scratch of the constraint solve; null without constraints.
  std::unique_ptr<constraints::ConstraintSolver> constraints;
};

}  // namespace physim::dynamics
