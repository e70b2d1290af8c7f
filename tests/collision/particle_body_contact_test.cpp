// Particles with a radius against rigid bodies (coupling): the
// particle is a sphere and a solver body with inverse mass 1/m and no inertia in
// the one body contact solver (collision/body_contact_solver.hpp), so the
// impulse acts on both.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "constraints/constraint_test_support.hpp"
#include "physim/collision/body_contact_solver.hpp"

namespace physim::collision {
namespace {

using constraint_test::load;
using constraint_test::read_scene_file;
using constraint_test::run;
using constraint_test::Sample;

constexpr double kG = 9.81;

TEST_CASE("cloth and rope particle_radius reaches every generated particle", "[generators][coupling]") {
  const auto s = load(
      "duration: 0.1\n"
      "cloth:\n  - {name: c, corner: [0, 0, 1], size: [1, 1], resolution: [3, 4], stiffness: {stretch: 10},"
      " particle_radius: 0.1}\n"
      "rope:\n  - {name: r, start: [0, 2, 1], end: [1, 2, 1], segments: 4, stiffness: 10, particle_radius: 0.05}\n"
      "  - {name: q, start: [0, 3, 1], end: [1, 3, 1], segments: 2, stiffness: 10}\n");
  const std::vector<double>& r = s.model->particles.radius;
  REQUIRE(r.size() == 12 + 5 + 3);
  CHECK(std::all_of(r.begin(), r.begin() + 12, [](double x) { return x == 0.1; }));
  CHECK(std::all_of(r.begin() + 12, r.begin() + 17, [](double x) { return x == 0.05; }));
  CHECK(std::all_of(r.begin() + 17, r.end(), [](double x) { return x == 0.0; }));  // default: points
}

TEST_CASE("a particle dropped on a resting box comes to rest on its top", "[rigid][contact][coupling]") {
  // A crate (0.4 m cube, top at z = 0.4) rests on the floor; a 0.05 kg sphere
  // particle of radius 0.02 m falls from 0.2 m above the top onto its centre
  // with e = 0. It ends at rest at z = 0.4 + r. Tolerance: each of the two
  // stacked contacts (floor-crate, crate-particle) may keep the slop plus one
  // step's fall g h^2 / 2 (as the body-on-body test).
  const std::string yaml =
      "duration: 1.5\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 2.0e-3}\noutput: {rate: 100}\n"
      "collisions: {restitution: 0.0, friction: 0.5}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: 0.5}\n"
      "rigid_bodies:\n"
      "  - {name: crate, shape: box, size: [0.4, 0.4, 0.4], mass: 5.0, position: [0, 0, 0.2], friction: 0.5}\n"
      "particles:\n  - {name: p, mass: 0.05, radius: 0.02, position: [0, 0, 0.62]}\n";
  const auto s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double h = 2e-3, r = 0.02;
  const double tolerance = 2 * (kLinearSlop + 0.5 * kG * h * h);
  const ConstParticleView p(s.model->layout, out.samples.back().y);
  CHECK(p.x(2, 0) == Approx(0.4 + r).margin(tolerance));
  // Central drop: nothing sideways but round-off of the friction sweeps
  // (measured 4e-11 m after 750 steps with per-corner friction, 5.8e-9 m with
  // the crate's friction as one patch: its centroid lever and twisting row
  // round differently); 1e-7 m is far below one step of any real sideways push
  // (g h^2 = 4e-5 m).
  CHECK(Vec3(p.x.col(0)).head<2>().norm() < 1e-7);
  // At rest: the particle's speed below what one step of gravity gives (g h).
  CHECK(Vec3(p.v.col(0)).norm() < kG * h);
  // And never below the top by more than the tolerance on the way.
  for (const Sample& sample : out.samples) {
    CHECK(ConstParticleView(s.model->layout, sample.y).x(2, 0) >= 0.4 + r - tolerance);
  }
}

TEST_CASE("a particle hitting a free body head on matches the 1-D closed form", "[rigid][contact][coupling]") {
  // No gravity, no planes: a particle m1 = 0.5 kg at v1 = 2 m/s along x meets a
  // box m2 = 3 kg at rest, through its centre (central: no lever, no spin).
  // Newton's restitution with conserved momentum:
  //   v1' = (m1 v1 + m2 v2 + m2 e (v2 - v1)) / (m1 + m2), v2' likewise.
  // One contact point with zero levers: one sweep solves it exactly, so the
  // velocities agree to rounding (1e-12 m/s at speeds of 1 m/s) and the
  // momentum to 1e-14 N s (a few ulps of m1 v1 = 1 N s).
  for (double e : {1.0, 0.0}) {
    INFO("e = " << e);
    std::ostringstream yaml;
    yaml << "duration: 1.0\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 10}\n"
         << "rigid_bodies:\n"
         << "  - {name: b, shape: box, size: [0.2, 0.2, 0.2], mass: 3.0, position: [0.3, 0, 0],"
         << " restitution: " << e << ", friction: 0.0}\n"
         << "particles:\n"
         << "  - {name: p, mass: 0.5, radius: 0.05, position: [-0.3, 0, 0], velocity: [2.0, 0, 0],"
         << " restitution: " << e << ", friction: 0.0}\n";
    const auto s = load(yaml.str());
    REQUIRE(s.model->collisions.has_value());  // the particle's material is kept for the body contact
    const auto out = run(s);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const double m1 = 0.5, m2 = 3.0, v1 = 2.0, v2 = 0.0;
    const double v1e = (m1 * v1 + m2 * v2 + m2 * e * (v2 - v1)) / (m1 + m2);
    const double v2e = (m1 * v1 + m2 * v2 + m1 * e * (v1 - v2)) / (m1 + m2);
    const ConstBodyView b(s.model->layout, out.samples.back().y);
    const ConstParticleView p(s.model->layout, out.samples.back().y);
    CHECK(p.v(0, 0) == Approx(v1e).margin(1e-12));
    CHECK(b.P(0, 0) / m2 == Approx(v2e).margin(1e-12));
    CHECK(std::abs(m1 * p.v(0, 0) + b.P(0, 0) - m1 * v1) < 1e-14);
    CHECK(b.L.norm() < 1e-15);  // central: no spin
    CHECK(Vec3(p.v.col(0)).tail<2>().norm() < 1e-15);
    // They did meet (e = 0: moving together; e = 1: the particle bounced back).
    CHECK(b.P(0, 0) > 0.1);
  }
}

TEST_CASE("a cloth dropped on a ball stays outside it and pushes it down", "[rigid][contact][coupling]") {
  // scenes/cloth_on_ball.yaml: an 8 x 8 sheet of sphere particles (r = 0.02 m)
  // over a rigid ball (R = 0.15 m) resting on the floor, rk4 at dt = 1 ms.
  // Bound on penetration at a sample: the slop, plus one step's fall g h^2/2,
  // plus the linearisation of the sphere's surface over one step of sliding,
  // (v h)^2 / (2 R) at v <= 3 m/s (the fall from 0.35 m gives 2.6 m/s).
  const auto s = load(read_scene_file("cloth_on_ball.yaml"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& m = *s.model;
  REQUIRE(m.body_count() == 1);
  const double R = m.bodies.shape[0].size[0];
  const double h = s.settings.dt;
  const double slop = kLinearSlop + 0.5 * kG * h * h + (3.0 * h) * (3.0 * h) / (2.0 * R);
  double closest = 1e9;
  for (const Sample& sample : out.samples) {
    const ConstParticleView p(m.layout, sample.y);
    const Vec3 c = ConstBodyView(m.layout, sample.y).x.col(0);
    for (Index i = 0; i < m.particle_count(); ++i) {
      const double r = m.particles.radius[static_cast<std::size_t>(i)];
      closest = std::min(closest, (Vec3(p.x.col(i)) - c).norm() - (R + r));
    }
  }
  INFO("closest approach (surface gap) " << closest << " m, bound -" << slop << " m");
  CHECK(closest >= -slop);
  CHECK(closest < 1e-3);  // the sheet did land on the ball

  // Two-way: the ball carries the sheet into the floor. The sheet touches
  // nothing else (its lowest particle stays above the floor), so over a window
  // [t0, t1] the vertical impulse of the ball on it is m_s g T + dp_s (its
  // momentum change), and the floor's normal impulse on the resting ball is
  // M g T plus that. The solver rows sum the normal impulses of every contact
  // (floor-ball, sheet-ball), so their sum over the window is at least
  //   (M + m_s) g T + dp_s,
  // and could only be M g T (a ball alone) if the sheet never pushed on it.
  {
    const double t0 = 1.0, t1 = 1.5;
    struct RowRecorder : constraint_test::MemoryRecorder {
      double t0 = 0.0, impulse = 0.0;
      void solver_row(const output::SolverRow& row) override {
        if (row.time > t0) impulse += row.impulse;
      }
    } recorder;
    recorder.t0 = t0;
    sim::Simulator simulator(m, scene::initial_state(s.desc, m), s.settings);
    REQUIRE(simulator.run(&recorder).exit_code == ExitCode::kSuccess);
    auto sheet_momentum = [&](double t) {
      for (const Sample& sample : recorder.samples) {
        if (std::abs(sample.t - t) < 1e-9) {
          const ConstParticleView p(m.layout, sample.y);
          double pz = 0.0, lowest = 1e9;
          for (Index i = 0; i < m.particle_count(); ++i) {
            pz += m.particles.mass[static_cast<std::size_t>(i)] * p.v(2, i);
            lowest = std::min(lowest, p.x(2, i) - m.particles.radius[static_cast<std::size_t>(i)]);
          }
          CHECK(lowest > 0.0);  // the sheet is off the floor: only the ball carries it
          return pz;
        }
      }
      FAIL("no sample at t = " << t);
      return 0.0;
    };
    double sheet_mass = 0.0;
    for (const double mass : m.particles.mass) sheet_mass += mass;
    const double dp = sheet_momentum(t1) - sheet_momentum(t0);
    const double ball_alone = m.bodies.mass[0] * kG * (t1 - t0);
    const double bound = (m.bodies.mass[0] + sheet_mass) * kG * (t1 - t0) + dp;
    INFO("normal impulses " << recorder.impulse << " N s, bound " << bound << " N s, ball alone " << ball_alone);
    // 1e-3 relative: the rows' window edges are steps, the momenta samples.
    CHECK(recorder.impulse >= bound * (1.0 - 1e-3));
    CHECK(recorder.impulse > 1.5 * ball_alone);
  }
}

}  // namespace
}  // namespace physim::collision
