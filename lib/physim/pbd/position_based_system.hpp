#pragma once
/// What a position-based run needs besides the integrator: the forces that are
/// not constraints (gravity, drag, all-pairs interactions: the Model without its
/// springs) and the projector of the springs as constraints, with the contacts
/// of planes and particle spheres (contact_projector.hpp). The Simulator makes
/// one for pbd and xpbd and binds it to the PositionBasedIntegrator.
#include <memory>

#include "physim/core/status.hpp"
#include "physim/dynamics/workspace.hpp"
#include "physim/model/model.hpp"
#include "physim/pbd/distance_projector.hpp"

namespace physim::pbd {

class PositionBasedSystem {
 public:
  /// `threads` >= 1 for the projection and the external forces; see
  /// DistanceProjector for `parallel_minimum`.
  PositionBasedSystem(const Model& model, Method method, int iterations, int threads,
                      int parallel_minimum = DistanceProjector::kDefaultParallelMinimum);

  /// dy/dt of the unconstrained motion: dx = v, dv = f_external / m.
  Status external_derivative(double t, const VectorXd& y, VectorXd& dydt);
  DistanceProjector& projector() { return *projector_; }

 private:
  Model external_;  ///< the model without springs and bending hinges
  dynamics::Workspace workspace_;
  std::unique_ptr<DistanceProjector> projector_;
};

}  // namespace physim::pbd
