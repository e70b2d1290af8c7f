// Tetrahedral solids under xpbd (pbd/tet_projector.hpp): with more substeps
// the motion converges to the ODE solution of the same lattice and material.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "implicit/implicit_test_support.hpp"
#include "physim/integrators/position_based_integrator.hpp"
#include "physim/integrators/rk4_integrator.hpp"
#include "physim/pbd/position_based_system.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

using namespace physim;

namespace {

/// A 0.1 x 0.1 x 0.4 m column of 4 cells (20 tetrahedra), E = 1e6 Pa, nu = 0.3,
/// hanging from its pinned top face, released undeformed under gravity.
scene::SceneDesc column(const std::string& integrator) {
  return scene::load_scene_text(
      "duration: 1.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: " + integrator + ", dt: 1.0e-3}\nsolid:\n"
      "  - {name: c, lattice: {corner: [0, 0, 0], size: [0.1, 0.1, 0.4], resolution: [1, 1, 4], tets_per_cell: 5},\n"
      "     material: {model: neo_hookean, young: 1.0e6, poisson: 0.3},\n"
      "     pin: {region: {min: [-1, -1, 0.4], max: [1, 1, 0.4]}}}\n",
      "column.yaml");
}

/// Mean z of the free bottom face (k = 0) [m].
double tip(const Model& model, const VectorXd& y) {
  const ConstParticleView p(model.layout, y);
  return (p.x(2, 0) + p.x(2, 1) + p.x(2, 2) + p.x(2, 3)) / 4.0;
}

constexpr double kDuration = 0.02;  ///< [s] about half the first mode's period

/// xpbd with `substeps` substeps of one sweep per 1 ms step.
double xpbd_tip(int substeps) {
  const scene::SceneDesc desc = column("xpbd");
  const Model model = scene::build_model(desc);
  pbd::PositionBasedSystem system(model, pbd::Method::kXpbd, 1, 1);
  integrators::PositionBasedIntegrator stepper("xpbd");
  stepper.set_substeps(substeps);
  stepper.set_projector(&system.projector());
  integrators::OdeSystem ode;
  ode.position_size = model.layout.position_size();
  ode.derivative = [&system](double t, const VectorXd& y, VectorXd& dydt) {
    return system.external_derivative(t, y, dydt);
  };
  State state = scene::initial_state(desc, model);
  for (int step = 0; step < 20; ++step) REQUIRE(stepper.step(ode, state.t, 1.0e-3, state.y).status.is_ok());
  REQUIRE(state.y.allFinite());
  return tip(model, state.y);
}

}  // namespace

TEST_CASE("solid under xpbd: more substeps converge to the ODE solution", "[solids][pbd]") {
  // Reference: rk4 at 1e-5 s (the stiffest mode, omega ~ 2 c / (0.1 m / sqrt 3)
  // ~ 2e3 rad/s, has omega h = 0.02: its error is ~1e-9 of the motion).
  const scene::SceneDesc desc = column("rk4");
  testing::ModelSystem s(scene::build_model(desc));
  VectorXd y = scene::initial_state(desc, s.model).y;
  integrators::Rk4Integrator rk4;
  double t = 0.0;
  for (int step = 0; step < 2000; ++step) REQUIRE(rk4.step(s.system, t, 1.0e-5, y).accepted);
  const double reference = tip(s.model, y);
  const double drop = 0.0 - reference;  // the tip has moved down by about the static stretch
  CAPTURE(reference);
  // The static stretch is about rho g L^2 / (2 E) ~ 0.8 mm; at t = 0.02 s the tip is near its lowest.
  REQUIRE(drop > 3.0e-4);
  // XPBD with small steps is first order in the substep (Macklin et al. 2019,
  // "Small steps"): the error should fall about 4x per 4x substeps. The
  // constraints' energy differs from the ODE model's at third order in the
  // strain (no log term): a floor of ~strain (2e-3) x drop, far below the bounds.
  const double e4 = std::abs(xpbd_tip(4) - reference), e16 = std::abs(xpbd_tip(16) - reference),
               e64 = std::abs(xpbd_tip(64) - reference);
  CAPTURE(e4, e16, e64, drop);
  CHECK(e16 < 0.5 * e4);
  CHECK(e64 < 0.5 * e16);
  CHECK(e64 < 0.05 * drop);
}
