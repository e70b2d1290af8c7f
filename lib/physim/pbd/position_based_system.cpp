#include "physim/pbd/position_based_system.hpp"

#include "physim/dynamics/eval_derivative.hpp"

namespace physim::pbd {

namespace {

/// The model without what the projector takes as constraints: springs and bending hinges.
Model without_springs(const Model& model) {
  Model external = model;
  external.springs = SpringSet{};
  external.tets = TetSet{};  // projected as constraints (tet_projector.hpp)
  external.dihedral_bending = HingeSet{};
  external.isometric_bending = HingeSet{};
  return external;
}

}  // namespace

PositionBasedSystem::PositionBasedSystem(const Model& model, Method method, int iterations, int threads,
                                         int parallel_minimum)
    : external_(without_springs(model)),
      workspace_(external_, threads),
      projector_(std::make_unique<DistanceProjector>(model, method, iterations, workspace_.pool.get(),
                                                     parallel_minimum)) {}

Status PositionBasedSystem::external_derivative(double t, const VectorXd& y, VectorXd& dydt) {
  return dynamics::eval_derivative(external_, t, y, dydt, workspace_);
}

}  // namespace physim::pbd
