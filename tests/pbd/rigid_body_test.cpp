// Rigid bodies under pbd / xpbd (pbd/body_projector.hpp):
// Müller et al. 2020's substepped XPBD for bodies, contacts with planes,
// particle spheres and other bodies as hard inequality constraints.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "constraints/constraint_test_support.hpp"
#include "pbd/xpbd_stepping.hpp"
#include "physim/core/errors.hpp"
#include "physim/rigid/body_dynamics.hpp"

namespace physim::pbd {
namespace {

using constraint_test::load;
using constraint_test::run;
using constraint_test::Sample;

constexpr double kG = 9.81;
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Total linear momentum of particles and bodies at y [kg m/s].
Vec3 total_momentum(const Model& model, const VectorXd& y) {
  Vec3 total = Vec3::Zero();
  const ConstParticleView p(model.layout, y);
  for (Index i = 0; i < model.particle_count(); ++i) total += model.particles.mass[static_cast<std::size_t>(i)] * p.v.col(i);
  const ConstBodyView b(model.layout, y);
  for (Index k = 0; k < model.body_count(); ++k) total += b.P.col(k);
  return total;
}

/// Largest |x| of any particle or body centre over the samples [m].
double largest_coordinate(const Model& model, const std::vector<Sample>& samples) {
  double largest = 0.0;
  for (const Sample& s : samples) {
    largest = std::max(largest, s.y.head(3 * model.particle_count()).lpNorm<Eigen::Infinity>());
    if (model.body_count() > 0) {
      largest = std::max(largest, ConstBodyView(model.layout, s.y).x.lpNorm<Eigen::Infinity>());
    }
  }
  return largest;
}

TEST_CASE("xpbd: a free body keeps its momentum, a torque-free box its |L| and energy", "[pbd][rigid]") {
  // No gravity: a box 0.4 x 0.2 x 0.1 m of 1 kg, moving and spinning mostly
  // about its major axis z, for 2 s (4000 substeps of h = 0.5 ms); and the same
  // box tumbling about (1, 1, 1), far from every principal axis, where the
  // gyroscopic term omega x I omega turns omega by a radian in the run (without
  // it omega would stay put in the world frame while I_world turns, and |L|
  // would change by a factor of order I_max / I_min).
  const Vec3 spin = GENERATE(Vec3(0.3, 0.2, 4.0), Vec3(2.0, 2.0, 2.0));
  CAPTURE(spin.transpose());
  const double dt = 2e-3, h = dt / 4, T = 2.0;
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "duration: 2.0\nsolver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 1}\noutput: {rate: 50}\n"
                "rigid_bodies:\n  - {name: box, shape: box, size: [0.4, 0.2, 0.1], mass: 1.0, position: [0, 0, 0],"
                " velocity: [0.3, -0.2, 0.1], angular_velocity: [%.17g, %.17g, %.17g]}\n",
                spin.x(), spin.y(), spin.z());
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& model = *s.model;
  const VectorXd& y0 = out.samples.front().y;
  const Vec3 p0 = ConstBodyView(model.layout, y0).P.col(0);
  const Vec3 l0 = ConstBodyView(model.layout, y0).L.col(0);
  const double e0 = rigid::body_kinetic_energy(model, y0);

  // Linear momentum: no force, so v = (x - x0)/h gives back the predicted v up
  // to the rounding of x (eps |x| per coordinate), divided by h, in each
  // substep; the worst case adds up linearly over the T/h substeps:
  //   |dP| <= M (T/h) 2 eps |x|_max / h.
  const double x_max = std::max(1.0, largest_coordinate(model, out.samples));
  const double momentum_bound = 1.0 * (T / h) * 2.0 * kEps * x_max / h;
  // Angular: per substep, the explicit gyroscopic update grows |L|^2 by
  // h^2 |omega x L|^2 <= h^2 |omega|^2 |L|^2, and recovering omega from the
  // normalised quaternion, 2 vec(dq)/h, shrinks it by 1/sqrt(1 + (h|omega|/2)^2):
  // |d|L|| / |L| <= (1/2 + 1/8) h^2 |omega|^2 per substep, and over T/h substeps
  //   (5/8) h T |omega|^2.  Energy likewise, with the inertia ratio kappa
  // (I_max / I_min = 4 here) for the kinetic-energy norm:
  //   |dE| / E <= (kappa/2 + 1/4) h T |omega|^2.
  // |omega|^2: the stable spin about z keeps it near its start; the tumble's
  // varies along the motion, and is at most 2 E / I_min (E = omega.I omega / 2).
  const Vec3 moments = model.bodies.inertia[0].diagonal();
  const bool about_major_axis = spin.z() > 10.0 * spin.head<2>().norm();
  const double omega2 = about_major_axis ? spin.squaredNorm() : 2.0 * e0 / moments.minCoeff();
  const double kappa = moments.maxCoeff() / moments.minCoeff();
  const double l_bound = 5.0 / 8.0 * h * T * omega2;
  // The vector L (the torque-free flow keeps it fixed in the world frame): in
  // the body frame the exact flow turns L_b at rate L_b x omega, and the
  // explicit step misses the second-order term, |d2 L_b / dt2| / 2 h^2 <=
  // (1 + kappa)/2 |omega|^2 |L| h^2 (|omega'| <= |L'| / I_min <= kappa |omega|^2);
  // the first-order quaternion update misses |omega'| h^2 / 2 <= kappa/2 |omega|^2 h^2
  // of the rotation, and its normalisation 1/8 of |omega|^2 h^2 as above: over
  // T/h substeps |dL| / |L| <= (5/8 + kappa) h T |omega|^2.
  const double e_bound = (kappa / 2 + 0.25) * h * T * omega2;
  const double l_vector_bound = (5.0 / 8.0 + kappa) * h * T * omega2;
  double worst_p = 0.0, worst_l = 0.0, worst_e = 0.0, worst_l_vector = 0.0;
  for (const Sample& sample : out.samples) {
    const ConstBodyView b(model.layout, sample.y);
    worst_p = std::max(worst_p, (Vec3(b.P.col(0)) - p0).norm());
    worst_l = std::max(worst_l, std::abs(b.L.col(0).norm() - l0.norm()) / l0.norm());
    worst_l_vector = std::max(worst_l_vector, (Vec3(b.L.col(0)) - l0).norm() / l0.norm());
    worst_e = std::max(worst_e, std::abs(rigid::body_kinetic_energy(model, sample.y) - e0) / e0);
  }
  INFO("|dP| = " << worst_p << " (bound " << momentum_bound << "), |dL|/L = " << worst_l << " (bound " << l_bound
                 << "), |dE|/E = " << worst_e << " (bound " << e_bound << ")");
  CHECK(worst_p <= momentum_bound);
  CHECK(worst_l <= l_bound);
  INFO("|L - L0|/L = " << worst_l_vector << " (bound " << l_vector_bound << ")");
  CHECK(worst_l_vector <= l_vector_bound);
  CHECK(worst_e <= e_bound);
  // The body moved as a free body: x(T) = x0 + v T to the same rounding bound (times T).
  const ConstBodyView end(model.layout, out.samples.back().y);
  CHECK((Vec3(end.x.col(0)) - T * Vec3(0.3, -0.2, 0.1)).norm() <= momentum_bound * T);
}

TEST_CASE("xpbd: a box dropped flat on the floor comes to rest on it", "[pbd][rigid][contact]") {
  // A 0.2 m cube of 1 kg, bottom 0.1 m above the floor, e = 0, mu = 0.5; 2 s.
  const double dt = 2e-3, h = dt / 4;
  const auto s = load(
      "duration: 2.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 2}\n"
      "output: {rate: 100}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}\n"
      "rigid_bodies:\n  - {name: box, shape: box, size: [0.2, 0.2, 0.2], mass: 1.0, position: [0, 0, 0.2]}\n");
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& model = *s.model;
  // Sinking: each substep's prediction carries a resting box g h^2 into the
  // floor, and the projection takes it out again; a sample sees at most that
  // (the box falls, in free flight, 0.1 m onto the floor: the landing substep
  // predicts a depth up to v h = sqrt(2 g 0.1) h, also removed by the projection).
  const double sink_bound = kG * h * h;
  double lowest = 1.0;
  for (const Sample& sample : out.samples) {
    lowest = std::min(lowest, ConstBodyView(model.layout, sample.y).x(2, 0) - 0.1);
  }
  INFO("lowest bottom " << lowest << " m (bound -" << sink_bound << ")");
  CHECK(lowest >= -sink_bound);
  // At rest after 1 s: below the kinetic energy of one substep's gravity kick,
  // M (g h)^2 / 2, which is what a resting body holds before the projection.
  const double rest_bound = 0.5 * 1.0 * (kG * h) * (kG * h);
  for (const Sample& sample : out.samples) {
    if (sample.t < 1.0) continue;
    CHECK(rigid::body_kinetic_energy(model, sample.y) < rest_bound);
  }
  // No sideways drift from a flat, central drop: the four floor points are
  // solved together (normals, then static friction, then the velocity pass
  // within the pair), which is symmetric for a flat box, so only round-off is
  // left (measured 6e-17 m). 1e-12 m is far below any real slide (one substep
  // of sliding at the landing speed would be v h = 7e-4 m); solved point by
  // point the box slid 3e-7 to 5e-4 m (README).
  const ConstBodyView end(model.layout, out.samples.back().y);
  CHECK(Vec3(end.x.col(0)).head<2>().norm() < 1e-12);
  // No creep once at rest: the position at 1 s and at 2 s agree to round-off.
  for (const Sample& sample : out.samples) {
    if (sample.t < 1.0) continue;
    CHECK((Vec3(ConstBodyView(model.layout, sample.y).x.col(0)) - Vec3(end.x.col(0))).norm() < 1e-12);
  }
  CHECK(end.x(2, 0) == Approx(0.1).margin(sink_bound));
}

TEST_CASE("xpbd: a particle sphere hitting a free body head on conserves momentum", "[pbd][rigid][contact]") {
  // No gravity, no friction: a 0.5 kg particle of radius 0.05 m at 2 m/s along
  // x meets a 3 kg box at rest through its centre (no lever, no spin). For
  // e = 0 both end with (m1 v1)/(m1 + m2); for e = 1 with Newton's law. The
  // velocity pass sets the relative normal velocity exactly, so the closed
  // form holds to rounding.
  for (double e : {0.0, 1.0}) {
    INFO("e = " << e);
    const std::string restitution = e == 0.0 ? "0.0" : "1.0";
    const auto s = load(
        "duration: 0.5\nsolver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 2}\noutput: {rate: 100}\n"
        "collisions: {restitution: " + restitution + ", friction: 0.0}\n"
        "rigid_bodies:\n  - {name: box, shape: box, size: [0.2, 0.2, 0.2], mass: 3.0, position: [0.3, 0, 0],"
        " restitution: " + restitution + ", friction: 0.0}\n"
        "particles:\n  - {name: p, mass: 0.5, radius: 0.05, position: [0, 0, 0], velocity: [2, 0, 0]}\n");
    const auto out = run(s);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const Model& model = *s.model;
    const double m1 = 0.5, m2 = 3.0, v1 = 2.0, h = 2e-3 / 4;
    // Momentum: every correction moves the two by -p/m1 and +p/m2, which
    // conserves it exactly but for rounding; each substep's v = (x - x0)/h
    // adds 2 eps |x| / h per particle and body: over the run's substeps,
    //   |dP| <= (T/h) (m1 + m2) 2 eps |x|_max / h.
    const double x_max = std::max(1.0, largest_coordinate(model, out.samples));
    const double bound = (0.5 / h) * (m1 + m2) * 2.0 * kEps * x_max / h;
    const Vec3 p0 = total_momentum(model, out.samples.front().y);
    for (const Sample& sample : out.samples) CHECK((total_momentum(model, sample.y) - p0).norm() <= bound);
    const VectorXd& y = out.samples.back().y;
    const double vp = ConstParticleView(model.layout, y).v(0, 0);
    const double vb = ConstBodyView(model.layout, y).P(0, 0) / m2;
    const double vp_expected = (m1 * v1 + m2 * e * (0.0 - v1)) / (m1 + m2);
    const double vb_expected = (m1 * v1 + m1 * e * (v1 - 0.0)) / (m1 + m2);
    // Rounding of one velocity pass on speeds of order 1 m/s, plus the
    // momentum bound spread over the lighter mass.
    const double speed_bound = 1e-12 + bound / m1;
    CHECK(vp == Approx(vp_expected).margin(speed_bound));
    CHECK(vb == Approx(vb_expected).margin(speed_bound));
    if (e == 0.0) CHECK(std::abs(vp - vb) <= speed_bound);
    // Nothing else moved: the box did not turn, the particle stayed on the axis.
    CHECK(ConstBodyView(model.layout, y).L.col(0).norm() <= 1e-15);
    CHECK(ConstParticleView(model.layout, y).x.col(0).tail<2>().norm() <= 1e-15);
  }
}

/// An 8 x 8 sheet of sphere particles (radius 0.02 m, 0.2 kg) above a free
/// ball (R = 0.15 m, 0.2 kg); `extra` adds gravity, planes or velocities.
std::string cloth_over_ball(const std::string& extra) {
  return "duration: 1.0\nsolver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 4}\noutput: {rate: 100}\n"
         "collisions: {friction: 0.5, restitution: 0.0}\n"
         "rigid_bodies:\n  - {name: ball, shape: sphere, size: 0.15, mass: 0.2, position: [0, 0, 0.15],"
         " friction: 0.5}\n"
         "cloth:\n  - {name: sheet, corner: [-0.25, -0.25, 0.35], size: [0.5, 0.5], resolution: [8, 8], mass: 0.2,"
         " stiffness: {stretch: 1000, shear: 100, bend: 1}, damping: 0.02, particle_radius: 0.02}\n" +
         extra;
}

TEST_CASE("xpbd: a sheet thrown onto a free ball pushes it and never enters it", "[pbd][rigid][contact]") {
  // No gravity, no floor: the sheet moves down at 1 m/s onto the ball at rest
  // (its lowest point 0.05 m below the sheet's particles' surfaces). The ball's
  // momentum change is the impulse the sheet gave it, -(the sheet's change).
  const auto s = load(cloth_over_ball(""));
  State initial = scene::initial_state(s.desc, *s.model);
  ParticleView(s.model->layout, initial.y).v.row(2).setConstant(-1.0);  // cloth has no velocity key
  sim::Simulator simulator(*s.model, initial, s.settings);
  constraint_test::MemoryRecorder recorder;
  constraint_test::RunOutput out;
  out.result = simulator.run(&recorder);
  out.samples = std::move(recorder.samples);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& model = *s.model;
  const double h = 2e-3 / 4, R = 0.15, r = 0.02;
  // Penetration: each iteration ends with the body contacts, each removing its
  // depth; a later contact of the same sweep moves the ball by at most
  // (w_ball / (w_ball + w_particle)) of its depth, and all the sheet's contacts
  // together by at most (m_sheet / M_ball) v h, which can push the earlier
  // particles back in: bound (m_sheet / M_ball) v h = 1 * 1 m/s * h.
  const double bound = (0.2 / 0.2) * 1.0 * h;
  double deepest = 0.0;
  for (const Sample& sample : out.samples) {
    const ConstParticleView p(model.layout, sample.y);
    const Vec3 c = ConstBodyView(model.layout, sample.y).x.col(0);
    for (Index i = 0; i < model.particle_count(); ++i) deepest = std::min(deepest, (Vec3(p.x.col(i)) - c).norm() - (R + r));
  }
  INFO("deepest " << deepest << " m (bound -" << bound << ")");
  CHECK(deepest >= -bound);

  // Momentum: as in the head-on test, rounding of v = (x - x0)/h per substep.
  const double x_max = std::max(1.0, largest_coordinate(model, out.samples));
  const double momentum_bound = (1.0 / h) * (0.2 + 0.2) * 2.0 * kEps * x_max / h;
  const VectorXd& y0 = out.samples.front().y;
  const VectorXd& y1 = out.samples.back().y;
  const double ball_change = ConstBodyView(model.layout, y1).P(2, 0) - ConstBodyView(model.layout, y0).P(2, 0);
  Vec3 sheet0 = total_momentum(model, y0) - Vec3(ConstBodyView(model.layout, y0).P.col(0));
  Vec3 sheet1 = total_momentum(model, y1) - Vec3(ConstBodyView(model.layout, y1).P.col(0));
  INFO("ball dP_z = " << ball_change << " N s, sheet dP_z = " << sheet1.z() - sheet0.z());
  CHECK(std::abs(ball_change + (sheet1.z() - sheet0.z())) <= momentum_bound);
  // Pushed: the sheet (0.2 N s) and the ball of equal mass cannot end slower
  // than together (0.1 N s each, fully inelastic); more than half of that
  // reached the ball by t = 1 s.
  CHECK(ball_change < -0.05);
}

TEST_CASE("xpbd: a sheet draped on a resting ball stays outside it", "[pbd][rigid][contact]") {
  // Gravity and a floor: the ball rests on the floor and the sheet falls onto
  // it; the penetration bound as above with the landing speed sqrt(2 g 0.03)
  // (the sheet's spheres fall 0.03 m onto the ball's top) and the ball held by
  // the floor (it can only move less).
  const auto s = load(cloth_over_ball(
      "gravity: [0, 0, -9.81]\nplanes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.6}\n"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& model = *s.model;
  const double h = 2e-3 / 4, R = 0.15, r = 0.02;
  const double bound = (0.2 / 0.2) * (std::sqrt(2 * kG * 0.03) + kG * 1.0) * h;
  double deepest = 0.0, lowest_ball = 1.0;
  for (const Sample& sample : out.samples) {
    const ConstParticleView p(model.layout, sample.y);
    const Vec3 c = ConstBodyView(model.layout, sample.y).x.col(0);
    lowest_ball = std::min(lowest_ball, c.z() - R);
    for (Index i = 0; i < model.particle_count(); ++i) deepest = std::min(deepest, (Vec3(p.x.col(i)) - c).norm() - (R + r));
  }
  INFO("deepest " << deepest << " m, ball bottom " << lowest_ball << " m");
  CHECK(deepest >= -bound);
  // The ball carries the sheet's weight into the floor without sinking more
  // than one substep's fall under the combined load (g h^2 per substep, as the box).
  CHECK(lowest_ball >= -kG * h * h * (1.0 + 0.2 / 0.2));
}

TEST_CASE("xpbd: two boxes stacked on the floor come to rest", "[pbd][rigid][contact]") {
  // Body-body contacts through the narrow phase's manifold: a 0.2 m cube
  // dropped 1 cm onto another, 2 cm off centre, on the floor; 8 substeps of one
  // iteration (the paper's recommendation) and of two.
  const double h = 2e-3 / 8;
  for (const char* iterations : {"1", "2"}) {
    INFO("iterations " << iterations);
    const auto s = load(
        std::string("duration: 2.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: xpbd, dt: 2.0e-3, substeps: 8, "
                    "iterations: ") + iterations + "}\noutput: {rate: 100}\n"
        "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}\n"
        "rigid_bodies:\n  - {name: low, shape: box, size: [0.2, 0.2, 0.2], mass: 1.0, position: [0, 0, 0.1]}\n"
        "  - {name: top, shape: box, size: [0.2, 0.2, 0.2], mass: 1.0, position: [0.02, 0, 0.31]}\n");
    const auto out = run(s);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const Model& model = *s.model;
    // Two stacked contacts, each at most one substep's fall under its load
    // (as the single box), the lower one carrying both boxes.
    const double sink_bound = kG * h * h * (1.0 + 2.0);
    const double rest_bound = 0.5 * 2.0 * (kG * h) * (kG * h);
    const VectorXd* at_one = nullptr;
    for (const Sample& sample : out.samples) {
      const ConstBodyView b(model.layout, sample.y);
      CHECK(b.x(2, 1) - b.x(2, 0) >= 0.2 - sink_bound);
      CHECK(b.x(2, 0) >= 0.1 - sink_bound);
      if (sample.t >= 1.0) CHECK(rigid::body_kinetic_energy(model, sample.y) < rest_bound);
      if (at_one == nullptr && sample.t >= 1.0) at_one = &sample.y;
    }
    REQUIRE(at_one != nullptr);
    const ConstBodyView end(model.layout, out.samples.back().y);
    CHECK(end.x(2, 1) == Approx(0.3).margin(sink_bound));
    // No creep from 1 s to 2 s: with static friction spent in every iteration
    // the pair crept 1.1e-5 m at two iterations (README); measured now 3e-9 m.
    const ConstBodyView one(model.layout, *at_one);
    CHECK((Vec3(end.x.col(1)) - Vec3(one.x.col(1))).norm() < 1e-7);
    CHECK((Vec3(end.x.col(0)) - Vec3(one.x.col(0))).norm() < 1e-7);
    // The landing (1 cm at 0.44 m/s, mu = 0.5, a stick) moved the top sideways
    // by less than its landing correction v h = 1.1e-4 m.
    CHECK(end.x(0, 1) == Approx(0.02).margin(std::sqrt(2 * kG * 0.01) * h));
  }
}

TEST_CASE("xpbd with rigid bodies: 1 and 2 threads give the same bits", "[pbd][rigid][threads]") {
  const auto s = load(cloth_over_ball(
      "gravity: [0, 0, -9.81]\nplanes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.6}\n"));
  const VectorXd one = pbd_test::step_xpbd(s.desc, *s.model, 4, 1, 150);
  const VectorXd two = pbd_test::step_xpbd(s.desc, *s.model, 4, 2, 150);
  REQUIRE(one.size() == two.size());
  CHECK(std::equal(one.data(), one.data() + one.size(), two.data()));
  // And the sheet reached the ball (the comparison is not of an untouched state).
  const ConstParticleView p(s.model->layout, one);
  CHECK(p.x.row(2).minCoeff() < 0.3);
}

TEST_CASE("integrators that split [x | v] still refuse rigid bodies and name pbd and xpbd", "[pbd][rigid][scene]") {
  try {
    scene::load_scene_text("duration: 1\nsolver: {integrator: symplectic_euler}\n"
                           "rigid_bodies:\n  - {shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1]}\n",
                           "inline.yaml", {});
    FAIL("symplectic_euler with rigid_bodies was accepted");
  } catch (const SceneError& e) {
    const std::string what = e.what();
    CHECK(what.find("does not support rigid_bodies") != std::string::npos);
    CHECK(what.find("position-based one (pbd or xpbd)") != std::string::npos);
  }
  // And xpbd takes them.
  CHECK_NOTHROW(scene::load_scene_text("duration: 1\nsolver: {integrator: xpbd}\n"
                                       "rigid_bodies:\n  - {shape: sphere, size: 0.1, mass: 1, position: [0, 0, 1]}\n",
                                       "inline.yaml", {}));
}

}  // namespace
}  // namespace physim::pbd
