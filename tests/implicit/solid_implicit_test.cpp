// Tetrahedral solids under implicit_euler (the linearisation with the solids'
// projected stiffness and their viscosity): a column hanging from its top face
// stretches by rho g L^2 / (2 E), and an inverted element recovers.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "implicit/implicit_test_support.hpp"
#include "physim/forces/tet_force.hpp"
#include "physim/integrators/implicit_euler_integrator.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

using namespace physim;
using integrators::ImplicitEulerIntegrator;
using testing::ModelSystem;

namespace {

double signed_volume(const ConstPoints& x, const std::array<int, 4>& t) {
  return (x.col(t[1]) - x.col(t[0])).cross(x.col(t[2]) - x.col(t[0])).dot(x.col(t[3]) - x.col(t[0])) / 6.0;
}

}  // namespace

TEST_CASE("solid column hanging from its top face stretches by rho g L^2 / (2 E)", "[solids][implicit]") {
  // nu = 0: no lateral coupling, the continuum solution is 1-D, u(s) = rho g
  // (2 L s - s^2) / (2 E) downwards at depth s, tip u(L) = rho g L^2 / (2 E).
  // The lumped load rho g V / 4 per vertex is the consistent load of linear
  // tets, and every element spans two adjacent z levels, so the interpolant of
  // u is piecewise linear in z alone; the discrete solution differs from it only
  // through elements whose faces cut the vertical lines between the levels,
  // by at most the interpolation error of u over one cell, rho g h^2 / (8 E)
  // (h = L / 8: 1/128 of the tip value). Strains ~ rho g L / E = 1e-4 bound the
  // geometric nonlinearity to 1e-4 of the tip value, below that bound.
  const double rho = 1000.0, g = 9.81, L = 1.0, E = 1.0e8, h = L / 8.0;
  const double tip = rho * g * L * L / (2.0 * E);
  for (const std::string material : {"corotated", "neo_hookean"}) {
    for (const int per_cell : {5, 6}) {
      CAPTURE(material, per_cell);
      const scene::SceneDesc desc = scene::load_scene_text(
          "duration: 1.0\ngravity: [0, 0, -9.81]\nsolid:\n"
          "  - {name: column, lattice: {corner: [0, 0, 0], size: [0.1, 0.1, 1.0], resolution: [1, 1, 8], "
          "tets_per_cell: " + std::to_string(per_cell) + "},\n"
          "     density: 1000.0, material: {model: " + material + ", young: 1.0e8, poisson: 0.0},\n"
          "     pin: {region: {min: [-1, -1, 1.0], max: [1, 1, 1.0]}}}\n",
          "column.yaml");
      ModelSystem s(scene::build_model(desc));
      VectorXd y = scene::initial_state(desc, s.model).y;
      // Static solve: backward Euler with h = 100 s is a Newton step on the static
      // equilibrium per step (the inertia term M / h^2 is 1e-4 of the stiffness).
      ImplicitEulerIntegrator method;
      double t = 0.0;
      for (int step = 0; step < 8; ++step) REQUIRE(method.step(s.system, t, 100.0, y).accepted);
      const ConstParticleView p(s.model.layout, y);
      // The free bottom face (k = 0, z = 0; the top k = 8 is pinned): 4 particles.
      double bottom = 0.0;
      for (Index i = 0; i < 4; ++i) bottom += -(p.x(2, i) - 0.0) / 4.0;
      CAPTURE(bottom, tip);
      CHECK(std::abs(bottom - tip) <= rho * g * h * h / (8.0 * E));
      // Halfway down (k = 4, depth s = L/2): u = rho g (L^2 - L^2/4) / (2 E) = 3/4 tip.
      double middle = 0.0;
      for (Index i = 0; i < 4; ++i) middle += -(p.x(2, 4 * 4 + i) - 0.5) / 4.0;
      CHECK(std::abs(middle - 0.75 * tip) <= rho * g * h * h / (8.0 * E));
    }
  }
}

TEST_CASE("solid: an inverted element recovers without NaN under implicit_euler", "[solids][implicit]") {
  // One cell of 5 tetrahedra, 0.1 m; the corner (0,0,0) pushed to (0.07, 0.07,
  // 0.07), past the plane x + y + z = 0.2 of the central element's opposite face:
  // that element alone is inverted. Free, no gravity, damped (beta = 0.01 s: the
  // slowest mode, omega ~ sqrt(E / rho) / 0.1 m ~ 30 rad/s, decays at beta omega^2 / 2
  // ~ 5 /s, so in 2 s its energy falls by e^-20).
  for (const std::string material : {"corotated", "neo_hookean"}) {
    CAPTURE(material);
    scene::SceneDesc desc = scene::load_scene_text(
        "duration: 1.0\nsolid:\n"
        "  - {name: c, lattice: {corner: [0, 0, 0], size: [0.1, 0.1, 0.1], resolution: [1, 1, 1], tets_per_cell: 5},\n"
        "     material: {model: " + material + ", young: 1.0e4, poisson: 0.3, damping: 0.01}}\n",
        "inverted.yaml");
    desc.particles[0].position = Vec3(0.07, 0.07, 0.07);
    ModelSystem s(scene::build_model(desc));
    VectorXd y = scene::initial_state(desc, s.model).y;
    int inverted = 0;
    for (const auto& t : s.model.tets.vertex) inverted += signed_volume(ConstParticleView(s.model.layout, y).x, t) < 0.0;
    REQUIRE(inverted == 1);
    const double initial = forces::tet_elastic_energy(s.model.tets, ConstParticleView(s.model.layout, y).x);
    ImplicitEulerIntegrator method;
    double t = 0.0;
    for (int step = 0; step < 400; ++step) REQUIRE(method.step(s.system, t, 5.0e-3, y).accepted);
    REQUIRE(y.allFinite());
    const ConstParticleView p(s.model.layout, y);
    for (const auto& t4 : s.model.tets.vertex) CHECK(signed_volume(p.x, t4) > 0.0);
    const double final_energy = forces::tet_elastic_energy(s.model.tets, p.x);
    CAPTURE(initial, final_energy);
    CHECK(final_energy <= 1.0e-6 * initial);
  }
}
