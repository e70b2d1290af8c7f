// Body-body and body-plane contact through the one contact solver
// (collision/body_contact_solver.hpp), run through the whole pipeline:
// stacking, rest, closed-form impacts, conservation, dominoes, a 100-body pile.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "constraints/constraint_test_support.hpp"
#include "support/sanitizers.hpp"
#include "physim/collision/body_contact_solver.hpp"
#include "physim/collision/body_narrow_phase.hpp"
#include "physim/rigid/body_dynamics.hpp"
#include "physim/rigid/quaternion.hpp"

namespace physim::collision {
namespace {

using constraint_test::load;
using constraint_test::read_scene_file;
using constraint_test::run;
using constraint_test::Sample;

constexpr double kG = 9.81;

Vec3 total_momentum(const Model& model, const VectorXd& y) {
  const ConstBodyView b(model.layout, y);
  Vec3 p = Vec3::Zero();
  for (Index k = 0; k < model.body_count(); ++k) p += b.P.col(k);
  return p;
}

Vec3 angular_momentum_about_origin(const Model& model, const VectorXd& y) {
  const ConstBodyView b(model.layout, y);
  Vec3 l = Vec3::Zero();
  for (Index k = 0; k < model.body_count(); ++k) l += b.L.col(k) + Vec3(b.x.col(k)).cross(Vec3(b.P.col(k)));
  return l;
}

ShapePose pose_of(const Model& model, const VectorXd& y, Index k) {
  const ConstBodyView b(model.layout, y);
  ShapePose p;
  p.shape = model.bodies.shape[static_cast<std::size_t>(k)];
  p.x = b.x.col(k);
  p.rotation = rigid::unit_quaternion(b.q.col(k)).toRotationMatrix();
  return p;
}

/// Deepest penetration [m] of any body pair and of any body into a plane at y.
double deepest_penetration(const Model& model, const VectorXd& y) {
  double deepest = 0.0;
  std::array<ContactPoint, kMaxManifoldPoints> points;
  for (Index a = 0; a < model.body_count(); ++a) {
    for (Index b = a + 1; b < model.body_count(); ++b) {
      const int n = collide_shapes(pose_of(model, y, a), pose_of(model, y, b), 0.0, points.data());
      for (int k = 0; k < n; ++k) deepest = std::max(deepest, points[static_cast<std::size_t>(k)].depth);
    }
    for (const Plane& plane : model.planes) {
      std::array<Vec3, rigid::kMaxSupportPoints> support;
      const int n = support_points(model, y, a, plane.normal, support.data());
      for (int k = 0; k < n; ++k) deepest = std::max(deepest, -plane.normal.dot(support[static_cast<std::size_t>(k)] - plane.point));
    }
  }
  return deepest;
}

TEST_CASE("a stack of ten boxes stands for 10 s", "[rigid][contact]") {
  // scenes/ten_box_stack.yaml: 0.4 m crates face on face, dt = 2 ms. The issue's
  // bar: the top box drifts less than 1 mm. What to expect: every contact
  // settles into at most the slop (10 contacts x 2e-5 m = 0.2 mm down), and the
  // residual of 20 unconverged sweeps moves the top box sideways by a fraction
  // of a millimetre (measured 0.48 mm in x and y, 0.07 mm in z).
  const auto s = load(read_scene_file("ten_box_stack.yaml"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Vec3 top0 = ConstBodyView(s.model->layout, out.samples.front().y).x.col(9);
  double drift = 0.0;
  for (const Sample& sample : out.samples) {
    drift = std::max(drift, (Vec3(ConstBodyView(s.model->layout, sample.y).x.col(9)) - top0).norm());
  }
  INFO("top box drift " << drift << " m");
  CHECK(drift < 1e-3);
  CHECK(out.samples.back().t == Approx(10.0));
  // Standing still at the end: the 1e-8 J rest bar (measured 4e-12 J).
  CHECK(out.samples.back().observables.kinetic_energy < 1e-8);
  CHECK(deepest_penetration(*s.model, out.samples.back().y) < kLinearSlop + 0.5 * kG * 4e-6);
}

TEST_CASE("a box dropped flat comes to rest without sinking", "[rigid][contact]") {
  // Dropped 0.3 m onto a floor with e = 0.5: bounces above the bounce threshold,
  // then rests. Rest: kinetic energy below 1e-8 J from t = 1.5 s on, at every
  // sample; sinking: no deeper than the slop plus one step's fall g h^2/2.
  const std::string yaml =
      "duration: 3.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 2.0e-3}\noutput: {rate: 100}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}\n"
      "rigid_bodies:\n  - {name: crate, shape: box, size: [0.4, 0.3, 0.2], mass: 2.0, position: [0, 0, 0.4]}\n";
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double h = 2e-3;
  double bounced = 0.0;
  for (const Sample& sample : out.samples) {
    if (sample.t > 0.3 && sample.t < 0.6) bounced = std::max(bounced, ConstBodyView(s.model->layout, sample.y).P(2, 0));
    if (sample.t >= 1.5) CHECK(sample.observables.kinetic_energy < 1e-8);
    CHECK(deepest_penetration(*s.model, sample.y) <= kLinearSlop + 0.5 * kG * h * h);
  }
  CHECK(bounced > 0.0);  // it did bounce (the test is not about a box placed at rest)
  CHECK(ConstBodyView(s.model->layout, out.samples.back().y).x(2, 0) == Approx(0.1).margin(kLinearSlop + 0.5 * kG * h * h));
}

/// m1 = 1 kg (restitution ea) at 1 m/s meets m2 = 2 kg (restitution eb) at
/// -0.5 m/s along x, no gravity, no planes; the pair's restitution is expected to
/// be e. Newton's law of restitution with momentum conservation gives
///   v1' = (m1 v1 + m2 v2 + m2 e (v2 - v1)) / (m1 + m2), v2' likewise.
/// One contact point: the sequential impulses solve it exactly in the first
/// sweep, so the velocities agree to rounding (1e-12 m/s). Nothing moves off
/// the line of centres and nothing spins.
void check_head_on(double ea, double eb, double e) {
  std::ostringstream yaml;
  yaml << "duration: 1.0\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 10}\n"
       << "rigid_bodies:\n"
       << "  - {name: a, shape: sphere, size: 0.1, mass: 1.0, position: [-0.3, 0, 0], velocity: [1.0, 0, 0],"
       << " restitution: " << ea << ", friction: 0.0}\n"
       << "  - {name: b, shape: sphere, size: 0.15, mass: 2.0, position: [0.3, 0, 0], velocity: [-0.5, 0, 0],"
       << " restitution: " << eb << ", friction: 0.0}\n";
  const auto s = load(yaml.str());
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double m1 = 1, m2 = 2, v1 = 1, v2 = -0.5;
  const double v1e = (m1 * v1 + m2 * v2 + m2 * e * (v2 - v1)) / (m1 + m2);
  const double v2e = (m1 * v1 + m2 * v2 + m1 * e * (v1 - v2)) / (m1 + m2);
  const ConstBodyView b(s.model->layout, out.samples.back().y);
  CHECK(b.P(0, 0) / m1 == Approx(v1e).margin(1e-12));
  CHECK(b.P(0, 1) / m2 == Approx(v2e).margin(1e-12));
  CHECK(b.P.block(1, 0, 2, 2).norm() < 1e-15);
  CHECK(b.L.norm() < 1e-15);
}

TEST_CASE("two spheres head on match the closed form for e = 1, 0.5, 0", "[rigid][contact]") {
  for (double e : {1.0, 0.5, 0.0}) {
    INFO("e = " << e);
    check_head_on(e, e, e);
  }
}

TEST_CASE("two spheres of different restitution bounce with the larger one", "[rigid][contact]") {
  // e_a = 0.2 and e_b = 0.8: the pair's restitution is the larger, 0.8 (the
  // mixing rule of Box2D's b2MixRestitution, as for particle pairs), in both
  // orders of the bodies.
  for (const bool swapped : {false, true}) {
    INFO("swapped = " << swapped);
    check_head_on(swapped ? 0.8 : 0.2, swapped ? 0.2 : 0.8, 0.8);
  }
}

TEST_CASE("a sphere resting on a box on the floor stays put", "[rigid][contact]") {
  // A ball dropped 0.1 m onto the centre of a crate's top: both at rest by 1 s;
  // the ball sits at the top (z = 0.4 + r) to the slop plus g h^2/2 per contact.
  const std::string yaml =
      "duration: 2.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 2.0e-3}\noutput: {rate: 100}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}\n"
      "rigid_bodies:\n"
      "  - {name: crate, shape: box, size: [0.4, 0.4, 0.4], density: 500.0, position: [0, 0, 0.2]}\n"
      "  - {name: ball, shape: sphere, size: 0.1, density: 500.0, position: [0, 0, 0.6]}\n";
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double tolerance = 2 * (kLinearSlop + 0.5 * kG * 4e-6);
  for (const Sample& sample : out.samples) {
    if (sample.t >= 1.0) CHECK(sample.observables.kinetic_energy < 1e-8);
  }
  const ConstBodyView b(s.model->layout, out.samples.back().y);
  CHECK(b.x(2, 1) == Approx(0.5).margin(tolerance));
  // Dropped on the centre line: no reason to roll. What moves it sideways is
  // rounding of the crate's friction patch (its centroid lever, the slip
  // direction): measured 1.5e-8 m over the 2 s; bar 1e-7 m, a millionth of
  // the ball.
  CHECK(Vec3(b.x.col(1)).head<2>().norm() < 1e-7);
}

TEST_CASE("body-body impacts keep momentum and never gain energy", "[rigid][contact]") {
  // No gravity and no planes, so only the contact changes P, L and E. Cases: a
  // spinning box hitting a tilted box off-centre, a capsule hitting a box edge,
  // a sphere glancing off a cylinder; with e = 0, 0.5, 1 and mu = 0, 0.6.
  //  - P: impulses are equal and opposite, so total P is kept to rounding
  //    (1e-12 of |P| ~ 1 N s);
  //  - L about the origin: kept by the impulses (equal and opposite at one
  //    point), but bodies that took an impulse restart from the step's start
  //    with the new velocities and the position pass moves them by at most the
  //    penetration: sum |dx| |P| <= 2 (v_rel h) |P| = 2 * 2 m/s * 1 ms * 2 N s.
  //  - E: each impulse pair is dissipative or (e = 1) conservative; the kinetic
  //    energy after may not exceed the one before by more than rounding (but
  //    see the e = 1 exception below).
  const char* bodies[] = {
      "  - {name: a, shape: box, size: [0.4, 0.3, 0.2], mass: 1.0, position: [-0.5, 0.05, 0.02], velocity: [1.5, 0, 0],"
      " angular_velocity: [0, 1, 3]}\n"
      "  - {name: b, shape: box, size: [0.3, 0.3, 0.3], mass: 2.0, position: [0.2, 0, 0],"
      " orientation: [0.9238795325112867, 0.0, 0.0, 0.3826834323650898], velocity: [-0.5, 0, 0]}\n",
      "  - {name: a, shape: capsule, size: [0.05, 0.3], mass: 0.7, position: [-0.5, 0, 0.1],"
      " orientation: [0.7071067811865476, 0.7071067811865476, 0, 0], velocity: [2.0, 0, 0]}\n"
      "  - {name: b, shape: box, size: [0.3, 0.3, 0.3], mass: 2.0, position: [0.2, 0, 0],"
      " orientation: [0.9238795325112867, 0.0, 0.0, 0.3826834323650898]}\n",
      "  - {name: a, shape: sphere, size: 0.1, mass: 0.5, position: [-0.5, 0.12, 0], velocity: [2.0, 0, 0]}\n"
      "  - {name: b, shape: cylinder, size: [0.1, 0.4], mass: 1.5, position: [0.0, 0, 0],"
      " orientation: [0.9238795325112867, 0.3826834323650898, 0, 0], angular_velocity: [0, 0, 2]}\n",
  };
  for (const char* pair : bodies) {
    for (double e : {0.0, 0.5, 1.0}) {
      for (double mu : {0.0, 0.6}) {
        std::string text = pair;
        const std::string material = ", restitution: " + std::to_string(e) + ", friction: " + std::to_string(mu);
        for (std::size_t at = text.find('}'); at != std::string::npos; at = text.find('}', at + material.size() + 1)) {
          text.insert(at, material);
        }
        INFO(text);
        const auto s = load("duration: 1.0\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 100}\n"
                            "rigid_bodies:\n" + text);
        const auto out = run(s);
        REQUIRE(out.result.exit_code == ExitCode::kSuccess);
        const Vec3 p0 = total_momentum(*s.model, out.samples.front().y);
        const Vec3 l0 = angular_momentum_about_origin(*s.model, out.samples.front().y);
        const double e0 = out.samples.front().observables.kinetic_energy;
        double worst_p = 0.0, worst_l = 0.0, gain = 0.0;
        for (const Sample& sample : out.samples) {
          worst_p = std::max(worst_p, (total_momentum(*s.model, sample.y) - p0).norm());
          worst_l = std::max(worst_l, (angular_momentum_about_origin(*s.model, sample.y) - l0).norm());
          gain = std::max(gain, sample.observables.kinetic_energy - e0);
        }
        const double e_end = out.samples.back().observables.kinetic_energy;
        INFO("P drift " << worst_p << ", L drift " << worst_l << ", energy gain " << gain << ", E " << e0 << " -> " << e_end);
        CHECK(worst_p < 1e-12);
        CHECK(worst_l < 2 * 2.0 * 1e-3 * 2.0);
        // Rounding: 1e-12 of E. At e = 1 without friction, Newton's per-point
        // targets -e v_n on a box bouncing at several points at once gain a
        // little (measured 6.8e-6 of E, the one case above rounding): the
        // solver's documented limitation, bounded here at 1e-5 so that any
        // growth shows.
        CHECK(gain < (e == 1.0 && mu == 0.0 ? 1e-5 : 1e-12) * e0);
        // The bodies did meet (otherwise nothing here is tested): energy changed
        // (e < 1 or friction), or the momenta were exchanged.
        const ConstBodyView b(s.model->layout, out.samples.back().y);
        const ConstBodyView b0(s.model->layout, out.samples.front().y);
        CHECK((Vec3(b.P.col(0)) - Vec3(b0.P.col(0))).norm() > 0.1);
      }
    }
  }
}

TEST_CASE("dominoes topple one after the other and all end down", "[rigid][contact]") {
  // scenes/dominoes.yaml: 12 dominoes 12 cm apart, the first tipped. Each must
  // pass 30 degrees of tilt after the one before it, and every one must end
  // leaning on the next or lying (tilt > 60 degrees; lying on the next one at
  // 12 cm spacing and 20 cm height leans at about 80 degrees).
  const auto s = load(read_scene_file("dominoes.yaml"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Index n = s.model->body_count();
  REQUIRE(n == 12);
  auto tilt = [&](const VectorXd& y, Index k) {
    const Vec3 axis = rigid::unit_quaternion(ConstBodyView(s.model->layout, y).q.col(k)) * Vec3::UnitZ();
    return std::acos(std::clamp(axis.z(), -1.0, 1.0)) * 180.0 / M_PI;
  };
  std::vector<double> fell(static_cast<std::size_t>(n), -1.0);
  for (const Sample& sample : out.samples) {
    for (Index k = 0; k < n; ++k) {
      if (fell[static_cast<std::size_t>(k)] < 0.0 && tilt(sample.y, k) > 30.0) fell[static_cast<std::size_t>(k)] = sample.t;
    }
  }
  for (Index k = 0; k < n; ++k) {
    INFO("domino " << k << " passed 30 degrees at t = " << fell[static_cast<std::size_t>(k)]);
    CHECK(fell[static_cast<std::size_t>(k)] >= 0.0);
    if (k > 0) CHECK(fell[static_cast<std::size_t>(k)] > fell[static_cast<std::size_t>(k - 1)]);
    CHECK(tilt(out.samples.back().y, k) > 60.0);
  }
}

TEST_CASE("a pile of 100 mixed shapes comes to rest without interpenetrating", "[rigid][contact]") {
  // scenes/mixed_pile.yaml: 25 boxes, spheres, capsules and cylinders dropped
  // into a bin. At the end (8 s) 99 bodies are below 1.2e-3 m/s; one capsule
  // lying across a box edge still creeps at 5e-3 to 8e-3 m/s (1.4 mm/s measured
  // over the last second: the capsule-box contact is an approximation, README), so the
  // bar here is 1 cm/s. No pair
  // overlaps by more than the slop plus the fall of one step g h^2/2 = 2e-5 m
  // per body above it in the pile (at most 5 layers deep: 1e-4 m; measured
  // 6.4e-5 and 8.0e-5 m).
  // Under the sanitizers (46 s there) the first 2 s only: the bodies have
  // landed and lie in contact, so the overlap bar is checked at 2 s; the rest
  // bars need the full 8 s and are the Release suite's.
  const bool shortened = test::under_sanitizers();
  const auto s = shortened ? load(read_scene_file("mixed_pile.yaml"), {"duration=2"}) : load(read_scene_file("mixed_pile.yaml"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  REQUIRE(s.model->body_count() == 100);
  const VectorXd& y = out.samples.back().y;
  if (shortened) {
    const double deepest = deepest_penetration(*s.model, y);
    INFO("deepest overlap at 2 s " << deepest << " m");
    CHECK(deepest < kLinearSlop + 5 * 0.5 * kG * 4e-6);
    return;
  }
  double fastest = 0.0;
  const ConstBodyView b(s.model->layout, y);
  for (Index k = 0; k < 100; ++k) fastest = std::max(fastest, b.P.col(k).norm() * s.model->bodies.inv_mass[static_cast<std::size_t>(k)]);
  const double deepest = deepest_penetration(*s.model, y);
  INFO("fastest body " << fastest << " m/s, deepest overlap " << deepest << " m");
  CHECK(fastest < 1e-2);
  // And the kinetic energy of the whole pile no more than that of its heaviest
  // body at the speed bar, translation and rotation alike: M_max (1 cm/s)^2.
  // (The pile is chaotic: a change of rounding in the solver moved the creeping
  // capsule from 5.0e-3 to 7.7e-3 m/s and the total from 7e-5 to 1.1e-4 J.)
  const double heaviest = *std::max_element(s.model->bodies.mass.begin(), s.model->bodies.mass.end());
  CHECK(out.samples.back().observables.kinetic_energy < heaviest * 1e-2 * 1e-2);
  CHECK(deepest < kLinearSlop + 5 * 0.5 * kG * 4e-6);
}

TEST_CASE("the contact cache round-trips through save and restore", "[rigid][contact]") {
  const auto s = load(read_scene_file("ten_box_stack.yaml"), {"duration=0.1"});
  BodyContactSolver solver(*s.model);
  VectorXd y = scene::initial_state(s.desc, *s.model).y;
  BodyContactStats stats;
  solver.solve(y, nullptr, 2e-3, kBodyBounceSpeed, 20, stats);
  REQUIRE(!solver.contacts().empty());
  BodyContactSolver copy(*s.model);
  copy.restore(solver.save());
  CHECK(copy.save() == solver.save());
  CHECK_THROWS(copy.restore({3.0, 1.0}));
}

}  // namespace
}  // namespace physim::collision
