// The collision keys through the loader and build_model: defaults, the normal
// and rectangle axes, pair materials, and no collision pass unless the scene
// has planes or at least two spheres.
#include <catch2/catch.hpp>
#include <cmath>

#include "physim/core/errors.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

using namespace physim;

namespace {
Model model_of(const std::string& yaml) { return scene::build_model(scene::load_scene_text(yaml, "inline.yaml", {})); }
}  // namespace

TEST_CASE("no collision pass without planes or two spheres", "[collision]") {
  CHECK_FALSE(model_of("duration: 1\nparticles:\n  - {position: [0, 0, 0], radius: 0.1}\n").collisions);
  CHECK_FALSE(model_of("duration: 1\nparticles:\n  - {position: [0, 0, 0]}\ncollisions: {overshoot: project}\n")
                  .collisions);
  const Model spheres = model_of(
      "duration: 1\nparticles:\n  - {position: [0, 0, 0], radius: 0.1}\n  - {position: [1, 0, 0], radius: 0.1}\n");
  REQUIRE(spheres.collisions);
  CHECK(spheres.collisions->spheres);
  CHECK(spheres.collisions->overshoot == Overshoot::kBacktrack);
  CHECK(spheres.collisions->response == ContactResponse::kImpulse);
  CHECK(spheres.collisions->resting_speed == 1.0e-3);
  const Model plane = model_of("duration: 1\nparticles:\n  - {position: [0, 0, 1]}\nplanes: [{point: [0, 0, 0], normal: [0, 0, 1]}]\n");
  REQUIRE(plane.collisions);
  CHECK_FALSE(plane.collisions->spheres);
}

TEST_CASE("planes: unit normal, defaults, rectangle axes", "[collision]") {
  const Model m = model_of(
      "duration: 1\nparticles:\n  - {position: [0, 0, 5]}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 3]}\n"
      "  - {point: [0, 0, 1], normal: [0, 1, 1], restitution: 0.5, friction: 0.2, size: [2, 4], axis: [1, 0, 1]}\n"
      "collisions: {overshoot: project, response: penalty, stiffness: 2.0e3, damping: 1.5, resting_speed: 0.01}\n");
  REQUIRE(m.planes.size() == 2);
  CHECK(m.planes[0].normal == Vec3(0, 0, 1));
  CHECK(m.planes[0].restitution == 1.0);
  CHECK(m.planes[0].friction == 0.0);
  CHECK_FALSE(m.planes[0].finite);
  const Plane& r = m.planes[1];
  CHECK(r.finite);
  CHECK(r.normal.isApprox(Vec3(0, 1, 1) / std::sqrt(2.0), 1e-15));
  CHECK(std::abs(r.axis_u.dot(r.normal)) <= 1e-15);  // projected into the plane
  CHECK(r.axis_u.isApprox(Vec3(1, -0.5, 0.5).normalized(), 1e-15));
  CHECK(r.axis_v.isApprox(r.normal.cross(r.axis_u), 1e-15));
  CHECK(r.half_u == 1.0);
  CHECK(r.half_v == 2.0);
  CHECK(m.collisions->overshoot == Overshoot::kProject);
  CHECK(m.collisions->response == ContactResponse::kPenalty);
  CHECK(m.collisions->stiffness == 2.0e3);
  CHECK(m.collisions->damping == 1.5);
  CHECK(m.collisions->resting_speed == 0.01);
}

TEST_CASE("pair materials default to collisions.restitution and friction", "[collision]") {
  const Model m = model_of(
      "duration: 1\nparticles:\n  - {position: [0, 0, 0], radius: 0.1, restitution: 0.3, friction: 0.9}\n"
      "  - {position: [1, 0, 0], radius: 0.1}\ncollisions: {restitution: 0.7, friction: 0.4}\n");
  REQUIRE(m.collisions);
  CHECK(m.collisions->restitution == std::vector<double>{0.3, 0.7});
  CHECK(m.collisions->friction == std::vector<double>{0.9, 0.4});
}

TEST_CASE("touching at the start is allowed, overlapping is not", "[collision]") {
  // Centres exactly 2r apart (0.3 - 0.1 is 0.19999999999999998 in binary: within the tolerance).
  CHECK_NOTHROW(model_of("duration: 1\nparticles:\n  - {position: [0.1, 0, 0], radius: 0.1}\n"
                         "  - {position: [0.3, 0, 0], radius: 0.1}\n"));
  CHECK_NOTHROW(model_of("duration: 1\nparticles:\n  - {position: [0, 0, 0.1], radius: 0.1}\n"
                         "planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]\n"));
  CHECK_THROWS_AS(model_of("duration: 1\nparticles:\n  - {position: [0, 0, 0.0999], radius: 0.1}\n"
                           "planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]\n"),
                  SceneError);
  // Behind a finite rectangle is not inside it; beside it neither.
  CHECK_NOTHROW(model_of("duration: 1\nparticles:\n  - {position: [0, 0, -1], radius: 0.1}\n"
                         "  - {position: [5, 0, 0], radius: 0.1}\n"
                         "planes: [{point: [0, 0, 0], normal: [0, 0, 1], size: [1, 1]}]\n"));
}
