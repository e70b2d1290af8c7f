#pragma once
/// XPBD stepping straight through PositionBasedSystem (no Simulator, no output),
/// shared by the thread-count determinism tests of tests/pbd.
#include "physim/integrators/position_based_integrator.hpp"
#include "physim/pbd/position_based_system.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

#include <catch2/catch.hpp>

namespace physim::pbd_test {

/// The state after `steps` XPBD steps of 2 ms (2 substeps, `iterations` sweeps)
/// on `threads` threads, with parallel_minimum 1: every colour (and the plane
/// pass) goes through the pool, however small, so a thread-count difference
/// would show in the bits.
inline VectorXd step_xpbd(const scene::SceneDesc& s, const Model& model, int iterations, int threads, int steps) {
  pbd::PositionBasedSystem system(model, pbd::Method::kXpbd, iterations, threads, 1);
  integrators::PositionBasedIntegrator stepper("xpbd");
  stepper.set_substeps(2);
  stepper.set_projector(&system.projector());
  integrators::OdeSystem ode;
  ode.position_size = model.layout.position_size();
  ode.derivative = [&system](double t, const VectorXd& y, VectorXd& dydt) {
    return system.external_derivative(t, y, dydt);
  };
  State state = scene::initial_state(s, model);
  for (int step = 0; step < steps; ++step) {
    const integrators::StepResult r = stepper.step(ode, state.t, 2.0e-3, state.y);
    REQUIRE(r.status.is_ok());
  }
  return state.y;
}

}  // namespace physim::pbd_test
