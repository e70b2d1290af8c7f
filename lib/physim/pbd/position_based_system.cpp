#include "physim/pbd/position_based_system.hpp"

#include "physim/dynamics/eval_derivative.hpp"

namespace physim::pbd {

namespace {

Model without_springs(const Model& model) {
  Model external = model;
  external.springs = SpringSet{};
  external.tets = TetSet{};  // projected as constraints (tet_projector.hpp)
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
