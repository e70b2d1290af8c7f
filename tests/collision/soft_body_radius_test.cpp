// soft_body particle_radius: the generated lattice particles are
// spheres, like cloth and rope particles with a radius. Under rk4 they collide
// two-way with rigid bodies (the body contact solver) and with planes and each
// other (the event pass); under xpbd the planes and particle spheres are
// inequality constraints of the projection. Each test checks the distance of
// every particle centre to what it rests on against the radius.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "constraints/constraint_test_support.hpp"
#include "pbd/xpbd_stepping.hpp"
#include "physim/collision/body_contact_solver.hpp"

namespace physim::collision {
namespace {

using constraint_test::load;
using constraint_test::run;
using constraint_test::Sample;

constexpr double kG = 9.81;

/// Round-off of an XPBD contact projection at scene scale 1 m (as in
/// tests/pbd/contact_test.cpp): the last correction lands on the contact to a
/// few ulps; 1e-12 m is 4500 ulps of 1 m and still far below a missed contact,
/// whose depth is a substep's motion (1e-5 m and up).
constexpr double kRoundOff = 1.0e-12;

/// The smallest `distance(centre) - radius` over every particle of every sample.
template <class Distance>
double closest_gap(const Model& m, const std::vector<Sample>& samples, Distance distance) {
  double closest = std::numeric_limits<double>::infinity();
  for (const Sample& sample : samples) {
    const ConstParticleView p(m.layout, sample.y);
    for (Index i = 0; i < m.particle_count(); ++i) {
      const double r = m.particles.radius[static_cast<std::size_t>(i)];
      closest = std::min(closest, distance(Vec3(p.x.col(i)), sample.y) - r);
    }
  }
  return closest;
}

TEST_CASE("soft_body particle_radius reaches every generated particle", "[generators][coupling]") {
  const auto s = load(
      "duration: 0.1\n"
      "soft_body:\n"
      "  - {name: a, corner: [0, 0, 1], size: [0.2, 0.2, 0.2], resolution: [2, 3, 2], stiffness: {structural: 10},"
      " particle_radius: 0.03}\n"
      "  - {name: b, corner: [1, 0, 1], size: [0.2, 0.2, 0.2], resolution: [2, 2, 2], stiffness: {structural: 10}}\n");
  const std::vector<double>& r = s.model->particles.radius;
  REQUIRE(r.size() == 12 + 8);
  CHECK(std::all_of(r.begin(), r.begin() + 12, [](double x) { return x == 0.03; }));
  CHECK(std::all_of(r.begin() + 12, r.end(), [](double x) { return x == 0.0; }));  // default: points
  // Two spheres per lattice edge would overlap only at 2r >= 0.1 m (the y
  // spacing 0.2/2): the loader let 0.03 through, so none start in contact.
  REQUIRE(s.model->collisions.has_value());
}

TEST_CASE("rk4: a jelly cube of spheres dropped on a resting box stays on its top and pushes it", "[rigid][contact][coupling]") {
  // A 0.4 m crate rests on the floor (top at z = 0.4); a 3 x 3 x 3 jelly, 0.2 m
  // wide, of spheres r = 0.02 m falls onto it from 0.1 m above its top (bottom
  // sphere surfaces at 0.48 m), like scenes/cloth_on_ball.yaml with a soft body.
  // Bound on a sphere's penetration into the top at a sample, as for the single
  // particle on a box: each of the two stacked contacts (floor-crate,
  // crate-sphere) may keep the slop plus one step's fall g h^2 / 2.
  const std::string yaml =
      "duration: 1.5\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 100}\n"
      "collisions: {restitution: 0.0, friction: 0.5}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}\n"
      "rigid_bodies:\n"
      "  - {name: crate, shape: box, size: [0.4, 0.4, 0.4], mass: 5.0, position: [0, 0, 0.2], friction: 0.5}\n"
      "soft_body:\n"
      "  - {name: jelly, corner: [-0.1, -0.1, 0.5], size: [0.2, 0.2, 0.2], resolution: [3, 3, 3], mass: 0.2,\n"
      "     stiffness: {structural: 500, shear: 200}, damping: 0.5, particle_radius: 0.02}\n";
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& m = *s.model;
  const double h = s.settings.dt, top = 0.4;
  const double tolerance = 2 * (kLinearSlop + 0.5 * kG * h * h);

  // Above the top plane of the crate (the jelly stays within its 0.4 m square).
  const double gap = closest_gap(m, out.samples, [&](const Vec3& x, const VectorXd&) { return x.z() - top; });
  INFO("closest approach to the crate's top " << gap << " m, bound -" << tolerance << " m");
  CHECK(gap >= -tolerance);

  // At the end it rests there: the bottom layer (k = 0, indices 0 .. 8) sits at
  // top + r within the tolerance, and no particle moves faster than one step of
  // gravity g h.
  const ConstParticleView p(m.layout, out.samples.back().y);
  for (Index i = 0; i < 9; ++i) CHECK(p.x(2, i) == Approx(top + 0.02).margin(tolerance));
  for (Index i = 0; i < m.particle_count(); ++i) CHECK(Vec3(p.v.col(i)).norm() < kG * h);
  // Two-way: the crate took the jelly's weight without lifting off or sinking
  // into the floor by more than its own contact's share of the tolerance.
  const ConstBodyView b(m.layout, out.samples.back().y);
  CHECK(b.x(2, 0) == Approx(0.2).margin(tolerance / 2));
}

// A 4 x 4 x 4 jelly of spheres r = 0.03 m (spacing 0.1 m), 1 kg, 0.4 m up, as
// the point jelly of tests/pbd/contact_test.cpp, over `ground`; xpbd with 4
// substeps and 10 iterations, a sample after every step.
std::string sphere_jelly_scene(const char* duration, const std::string& ground) {
  return std::string("duration: ") + duration +
         "\nsolver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 10}\noutput: {rate: 500}\n"
         "gravity: [0, 0, -9.81]\n" +
         ground +
         "soft_body:\n"
         "  - {name: jelly, corner: [-0.15, -0.15, 0.4], size: [0.3, 0.3, 0.3], resolution: [4, 4, 4], mass: 1.0,\n"
         "     stiffness: {structural: 2000, shear: 1000}, damping: 1.0, particle_radius: 0.03}\n";
}

const std::string kFloor = "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}\n";
// A fixed particle sphere R = 0.2 m at the origin.
const std::string kBallParticle =
    "collisions: {friction: 0.3}\nparticles: [{name: ball, position: [0, 0, 0], radius: 0.2, fixed: true}]\n";

TEST_CASE("xpbd: a jelly cube of spheres rests on a floor at its radius and never below it", "[pbd][coupling]") {
  const auto s = load(sphere_jelly_scene("3.0", kFloor));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& m = *s.model;
  const double gap = closest_gap(m, out.samples, [](const Vec3& x, const VectorXd&) { return x.z(); });
  INFO("closest approach to the floor " << gap << " m");
  CHECK(gap >= -kRoundOff);
  // The bottom layer (indices 0 .. 15) rests on the floor at r: within one
  // substep's gravity kick g h_s^2 (h_s = 0.5 ms) above it, as the point jelly.
  const ConstParticleView p(m.layout, out.samples.back().y);
  const double kick = kG * 0.5e-3 * 0.5e-3;
  for (Index i = 0; i < 16; ++i) CHECK(p.x(2, i) - 0.03 < kick);
  CHECK(out.samples.back().observables.contact_count == 16);
}

TEST_CASE("xpbd: a jelly cube of spheres on a fixed ball: no sphere inside it after any step", "[pbd][coupling]") {
  // The jelly falls onto the fixed ball (R = 0.2 m) from 0.2 m above its top,
  // and each jelly-ball pair is the inequality
  // |x - c| - (R + r) >= 0.
  constexpr double kBall = 0.2;
  const auto s = load(sphere_jelly_scene("1.0", kBallParticle));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& m = *s.model;
  double deepest = std::numeric_limits<double>::infinity(), lowest_bottom = 1.0;
  for (const Sample& sample : out.samples) {
    const ConstParticleView p(m.layout, sample.y);
    for (Index i = 1; i < m.particle_count(); ++i) deepest = std::min(deepest, p.x.col(i).norm() - (kBall + 0.03));
    lowest_bottom = std::min(lowest_bottom, p.x.row(2).segment(1, 16).minCoeff());
  }
  CAPTURE(deepest, lowest_bottom);
  CHECK(deepest >= -kRoundOff);
  // It did land on the ball: the bottom layer came down to the ball's top
  // (0.2 m) plus r, within 1 cm, from 0.4 m.
  CHECK(lowest_bottom < kBall + 0.03 + 0.01);
  const ConstParticleView p(m.layout, out.samples.back().y);
  CHECK(p.x.col(0) == Vec3::Zero());  // the fixed ball never moved
}

TEST_CASE("xpbd: a jelly cube of spheres gives the same bits on 1 and 2 threads", "[pbd][coupling]") {
  // As the point jelly and the cloth in tests/pbd/contact_test.cpp, with the
  // jelly's own sphere pairs in the projection too (parallel_minimum 1: every
  // colour goes through the pool).
  for (const std::string& ground : {kFloor, kBallParticle}) {
    const scene::SceneDesc s = scene::load_scene_text(sphere_jelly_scene("1.0", ground), "test.yaml");
    const Model model = scene::build_model(s);
    const VectorXd serial = pbd_test::step_xpbd(s, model, 6, 1, 300);
    const VectorXd parallel = pbd_test::step_xpbd(s, model, 6, 2, 300);
    REQUIRE(serial.allFinite());
    CHECK(std::memcmp(serial.data(), parallel.data(), sizeof(double) * static_cast<std::size_t>(serial.size())) == 0);
  }
}

}  // namespace
}  // namespace physim::collision
