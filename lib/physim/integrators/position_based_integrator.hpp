#pragma once
/// Position-based time stepping (Müller et al. 2007, "Position Based Dynamics";
/// Macklin, Müller & Chentanez 2016, "XPBD"; Macklin et al. 2019, "Small Steps
/// in Physics Simulation"). Each step of h is split into `substeps` substeps of
/// h_s = h / substeps, each of which
///
///   1. predicts:   v <- v + h_s a(t, x, v)   (a from the forces that are not
///                  constraints: gravity, drag, all-pairs interactions)
///                  p <- x + h_s v
///   2. projects p onto the constraints (PositionProjector, implemented in pbd/)
///   3. updates:    v <- (p - x) / h_s,  x <- p   (coordinates with inverse mass
///                  0 keep their velocity: they move kinematically)
///   4. corrects velocities when the projector has a velocity pass (contact
///      restitution, pbd/contact_projector.hpp)
///
/// Rigid bodies (y = [x | v | bodies], pbd/body_projector.hpp) are predicted by
/// the projector after step 1 and get their velocities, contact velocity pass
/// and momenta in step 4.
///
/// This is not a first-order ODE method: the constraints act only through the
/// projection, which the Simulator binds (set_projector). Without a projector
/// the step is symplectic Euler in `substeps` substeps (PBD with nothing to
/// project), which is what registry-level tests see.
#include <string>
#include <string_view>

#include "physim/integrators/integrator.hpp"

namespace physim::integrators {

/// Moves predicted positions onto the constraints (step 2 above).
class PositionProjector {
 public:
  virtual ~PositionProjector() = default;
  /// `x_start`: positions at the start of the substep, `p`: predicted positions
  /// (both 3 N, particle-major), projected in place; h [s] is the substep.
  virtual void project(double h, const double* x_start, double* p) = 0;
  /// Whether correct_velocities() has anything to do (contacts with restitution).
  virtual bool has_velocity_pass() const { return false; }
  /// After the velocity update of a substep: `v_start` the velocities at the
  /// substep's start (before the kick), `y` = [x; v] the updated state (3 N + 3 N).
  virtual void correct_velocities(const double* /*v_start*/, double* /*y*/) {}
  /// Length of the rigid-body blocks of y that the projector advances itself
  /// (0: none; y is then [x | v] only). With bodies y = [x | v | bodies].
  virtual Index body_state_size() const { return 0; }
  /// With bodies, after the particles' kick and drift of a substep h: predict
  /// the body blocks of y from the derivative `dydt` at the substep's start
  /// (pbd/body_projector.hpp). `x_start` as in project(); y stays bound to the
  /// projector until correct_velocities() of the same substep.
  virtual void predict_bodies(double /*h*/, const VectorXd& /*dydt*/, VectorXd& /*y*/, const double* /*x_start*/) {}
};

class PositionBasedIntegrator final : public Integrator {
 public:
  /// `name` is "pbd" or "xpbd": the projector decides what differs.
  explicit PositionBasedIntegrator(std::string_view name) : name_(name) {}

  std::string_view name() const override { return name_; }
  /// First order in h for the unconstrained motion (symplectic Euler).
  int order() const override { return 1; }
  StepResult step(const OdeSystem& system, double& t, double h, VectorXd& y) override;

  /// Substeps per step, >= 1.
  void set_substeps(int substeps) { substeps_ = substeps; }
  /// The projection (not owned; may be null).
  void set_projector(PositionProjector* projector) { projector_ = projector; }

 private:
  std::string name_;
  int substeps_ = 1;
  PositionProjector* projector_ = nullptr;
  VectorXd dydt_;     ///< derivative buffer, sized once
  VectorXd x_start_;  ///< positions at the start of the substep
  VectorXd v_start_;  ///< velocities at the start of the substep (for the projector's velocity pass)
};

}  // namespace physim::integrators
