// Shape matching (pbd/shape_matching_projector.hpp) against truth: a deformed
// lattice goes back to a rigid image of its rest shape, the projection keeps
// the centre of mass (so the step keeps linear momentum) and the angular
// momentum about it, a fraction alpha goes alpha of the way, and a falling
// jelly keeps its shape and falls as a point mass.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "physim/pbd/distance_projector.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/simulator.hpp"

namespace physim {
namespace {

std::string jelly(double matching, const std::string& extra = "") {
  return R"(duration: 0.5
output: {rate: 10}
solver: {integrator: xpbd, dt: 0.01}
)" + extra + R"(soft_body: [{name: j, corner: [0, 0, 1], size: [0.3, 0.2, 0.25], resolution: [4, 3, 3], mass: 2.0,
             model: shape_matching, stiffness: {matching: )" +
         std::to_string(matching) + "}}]\n";
}

/// Largest |d_ab - d_ab^0| over every particle pair: zero for a rigid image of the rest.
double shape_error(const Matrix3Xd& x, const Matrix3Xd& rest) {
  double worst = 0.0;
  for (Index a = 0; a < x.cols(); ++a) {
    for (Index b = a + 1; b < x.cols(); ++b) {
      worst = std::max(worst, std::abs((x.col(a) - x.col(b)).norm() - (rest.col(a) - rest.col(b)).norm()));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("shape matching: one projection restores the rest shape and keeps the momenta", "[pbd][shape_matching]") {
  const scene::SceneDesc s = scene::load_scene_text(jelly(1.0), "test.yaml");
  const Model model = scene::build_model(s);
  REQUIRE(model.shape_matching.size() == 1);
  REQUIRE(model.springs.size() == 0);
  const Index n = model.particle_count();
  const State initial = scene::initial_state(s, model);
  const Matrix3Xd rest = ConstParticleView(model.layout, initial.y).x;

  // A rotated, moved and randomly deformed lattice (deformation ~ 5 cm on 0.3 m).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  Matrix3Xd p = (r * rest).colwise() + Vec3(0.4, -1.0, 0.2);
  for (Index i = 0; i < n; ++i) p.col(i) += Vec3(u(rng), u(rng), u(rng));
  const Matrix3Xd before = p;
  REQUIRE(shape_error(before, rest) > 0.02);

  const auto momenta = [&](const Matrix3Xd& x) {
    Vec3 first = Vec3::Zero();
    for (Index i = 0; i < n; ++i) first += model.particles.mass[static_cast<std::size_t>(i)] * x.col(i);
    return first;
  };
  pbd::DistanceProjector projector(model, pbd::Method::kXpbd, 1, nullptr);
  projector.project(0.01, before.data(), p.data());

  // Rigid to round-off: every distance is a sum of O(1) terms of ~1e-16 each.
  CHECK(shape_error(p, rest) <= 1.0e-13);
  // The centre of mass (sum m p) is kept: with v = (p - x)/h, so is the momentum.
  CHECK((momenta(p) - momenta(before)).norm() <= 1.0e-14 * momenta(before).norm() * 10.0);
  // Angular momentum of the correction about the centre: sum m (p - c) x (g - p) = 0
  // at the optimal rotation (R^T A symmetric).
  const Vec3 c = momenta(before) / 2.0;
  Vec3 torque = Vec3::Zero();
  for (Index i = 0; i < n; ++i) {
    torque += model.particles.mass[static_cast<std::size_t>(i)] * Vec3(before.col(i) - c).cross(Vec3(p.col(i) - before.col(i)));
  }
  CHECK(torque.norm() <= 1.0e-14);

  // alpha = 0.4: each particle goes 0.4 of the way to the same goals.
  const scene::SceneDesc s4 = scene::load_scene_text(jelly(0.4), "test.yaml");
  const Model model4 = scene::build_model(s4);
  Matrix3Xd q = before;
  pbd::DistanceProjector(model4, pbd::Method::kXpbd, 1, nullptr).project(0.01, before.data(), q.data());
  CHECK((q - (before + 0.4 * (p - before))).cwiseAbs().maxCoeff() <= 1.0e-14);
}

TEST_CASE("shape matching: a falling jelly keeps its shape and falls as a point mass", "[pbd][shape_matching]") {
  // No springs, only the cluster: every substep predicts x + h v + h^2 g for
  // every particle (a rigid translation, which the projection leaves), so the
  // centre of mass falls exactly as symplectic Euler's point mass,
  // z_k = z_0 - g h^2 k (k + 1)/2, and the shape stays the rest shape.
  const scene::SceneDesc s = scene::load_scene_text(jelly(0.5, "gravity: [0, 0, -9.81]\n"), "test.yaml");
  const Model model = scene::build_model(s);
  sim::SimulationSettings settings;
  settings.integrator = "xpbd";
  settings.dt = s.solver.dt;
  settings.rate = s.output.rate;
  settings.duration = s.duration;
  settings.substeps = 1;
  settings.iterations = 3;
  settings.threads = 1;
  const State initial = scene::initial_state(s, model);
  sim::Simulator simulator(model, initial, settings);
  REQUIRE(simulator.run(nullptr).exit_code == ExitCode::kSuccess);
  const Matrix3Xd x0 = ConstParticleView(model.layout, initial.y).x;
  const Matrix3Xd x1 = ConstParticleView(model.layout, simulator.state().y).x;
  const double steps = 50.0, h = 0.01;
  const double drop = 9.81 * h * h * steps * (steps + 1.0) / 2.0;
  // 50 steps of round-off on positions of O(1) m.
  CHECK(shape_error(x1, x0) <= 1.0e-12);
  CHECK(x1.row(2).mean() - x0.row(2).mean() == Approx(-drop).epsilon(1e-12));
  CHECK((x1.row(0).mean() - x0.row(0).mean()) == Approx(0.0).margin(1e-12));
}

}  // namespace physim
