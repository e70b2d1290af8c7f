// The constraint solve against closed forms (the course's bead on a wire), the
// frictionless incline, redundant systems, and the solver's one-time analysis.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "constraints/constraint_test_support.hpp"

using namespace physim;
using namespace physim::constraint_test;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

const char* kBead = R"(
duration: 1.0
gravity: [0, 0, -9.81]
particles:
  - {name: bead, position: [1, 0, 1], mass: 2.5}
constraints:
  - {type: circle, particle: bead, center: [0, 0, 1], axis: [0, 1, 0], radius: 1.0}
)";

/// Q_c at state y: m a - f, from one derivative evaluation.
Matrix3Xd constraint_force(const Model& model, const VectorXd& y) {
  dynamics::Workspace ws(model, 1);
  VectorXd dydt(y.size());
  REQUIRE(dynamics::eval_derivative(model, 0.0, y, dydt, ws).is_ok());
  const Index n = model.particle_count();
  Matrix3Xd qc(3, n);
  dynamics::accumulate_forces(model, 0.0, y, ws);
  for (Index i = 0; i < n; ++i) {
    qc.col(i) = model.particles.mass[static_cast<size_t>(i)] * dydt.segment<3>(3 * n + 3 * i) - ws.force.col(i);
  }
  return qc;
}

}  // namespace

TEST_CASE("bead on a wire: the constraint force is the course's lambda r", "[constraints]") {
  // lambda = (-f.r - m v.v) / (r.r), Q_c = lambda r, with r = x - c in the
  // wire's plane (Witkin & Baraff, "Constrained dynamics", the bead example).
  const LoadedScene s = load(kBead);
  const Model& model = *s.model;
  const double m = 2.5;
  const Vec3 f(0.0, 0.0, -9.81 * m);
  for (const double phi : {0.0, 0.7, 2.0, -2.9}) {
    for (const double omega : {0.0, 1.5, -4.0}) {
      const Vec3 r(std::cos(phi), 0.0, std::sin(phi));
      const Vec3 v = omega * Vec3(-std::sin(phi), 0.0, std::cos(phi));
      VectorXd y(6);
      y << Vec3(0, 0, 1) + r, v;
      const Vec3 qc = constraint_force(model, y).col(0);
      const double lambda = (-f.dot(r) - m * v.dot(v)) / r.dot(r);
      // A 2 x 2 solve on O(10) data: a few ulps of |f| + m v.v; feedback adds
      // k_s C with C at round-off (1e-16), far below.
      const double tolerance = 16.0 * kEps * (f.norm() + m * v.squaredNorm());
      INFO("phi " << phi << " omega " << omega);
      CHECK((qc - lambda * r).norm() < tolerance);
      CHECK(std::abs(qc.y()) < tolerance);  // nothing across the wire's plane
    }
  }
}

TEST_CASE("bead on a wire: dopri5 keeps it on the circle to rtol, and drift grows without feedback",
          "[constraints]") {
  const std::string text = read_scene_file("bead_on_wire.yaml");
  for (const double tol : {1.0e-6, 1.0e-8}) {
    const std::string t = tol == 1.0e-6 ? "1.0e-6" : "1.0e-8";
    const RunOutput with = run(load(text, {"solver.rtol=" + t, "solver.atol=" + t}));
    const RunOutput without =
        run(load(text, {"solver.rtol=" + t, "solver.atol=" + t, "solver.constraint_feedback={stiffness: 0, damping: 0}"}));
    REQUIRE(with.result.exit_code == ExitCode::kSuccess);
    REQUIRE(without.result.exit_code == ExitCode::kSuccess);

    // With feedback: each step's local error is at most rtol |y| (|y| <= 5 here,
    // in the weighted norm), and the feedback (time constant 2/k_d = 0.1 s, a
    // few steps) forgets older errors, so |C| stays at rtol times the radius
    // (measured: 0.23 and 0.15 rtol), uniformly in time.
    const double bound = tol * 1.0;
    CHECK(max_violation(with.samples, 0.0, 10.0) < bound);
    CHECK(max_violation(with.samples, 9.0, 10.0) < 2.0 * max_violation(with.samples, 0.0, 1.0));

    // Without: C'' = 0 is a double integrator, so velocity errors accumulate
    // and C grows like t^2 (at least t): from the first second to the last,
    // by far more than the 10x of linear growth (measured: 130x to 250x).
    const double early = max_violation(without.samples, 0.0, 1.0);
    const double late = max_violation(without.samples, 9.0, 10.0);
    INFO("tol " << tol << " early " << early << " late " << late);
    CHECK(late > 20.0 * early);
    CHECK(late > 10.0 * max_violation(with.samples, 9.0, 10.0));
  }
}

TEST_CASE("inclined plane: the block slides down at g sin(theta)", "[constraints]") {
  // The constraint force is constant (m g cos(theta) along the normal), so the
  // motion is x(t) = a t^2 / 2 with a = g - (g.n) n, which rk4 integrates
  // exactly: only round-off, about 100 steps' worth of 1e-16 on O(1) values.
  const LoadedScene s = load(read_scene_file("inclined_plane.yaml"));
  const RunOutput out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Vec3 g(0, 0, -9.81);
  const Vec3 n = Vec3(0.5, 0.0, 0.8660254037844386).normalized();
  const Vec3 a = g - g.dot(n) * n;
  CHECK(std::abs(a.norm() - 9.81 * 0.5) < 1e-12);
  for (const Sample& sample : out.samples) {
    const Vec3 x = sample.y.segment<3>(0);
    const Vec3 v = sample.y.segment<3>(3);
    CHECK((x - 0.5 * a * sample.t * sample.t).norm() < 1e-11);
    CHECK((v - a * sample.t).norm() < 1e-11);
  }
}

TEST_CASE("redundant constraints: a pinned triangle of rods solves without NaN, as if unrodded",
          "[constraints]") {
  // Three distance constraints and a pin on each vertex: 12 rows on 9
  // coordinates, J W J^T of rank 9. By the regularisation argument of
  // constraint_solver.hpp, Q_c equals that of the pins alone.
  const std::string particles = R"(
duration: 1.0
gravity: [0.3, -1.0, -9.81]
particles:
  - {name: a, position: [0, 0, 0], velocity: [0, 0, 0], mass: 1.0}
  - {name: b, position: [1, 0, 0], mass: 2.0}
  - {name: c, position: [0.5, 0.8, 0], mass: 0.5}
constraints:
  - {type: pin, particle: a}
  - {type: pin, particle: b}
  - {type: pin, particle: c}
)";
  const std::string rods = particles + R"(  - {type: distance, between: [a, b]}
  - {type: distance, between: [b, c]}
  - {type: distance, between: [c, a]}
)";
  const LoadedScene pinned = load(particles);
  const LoadedScene redundant = load(rods);
  const VectorXd y = scene::initial_state(redundant.desc, *redundant.model).y;
  const Matrix3Xd qc_pins = constraint_force(*pinned.model, y);
  const Matrix3Xd qc_all = constraint_force(*redundant.model, y);
  REQUIRE(qc_all.allFinite());
  // Both are -m g per particle up to round-off in a 12 x 12 factorisation of
  // O(1) entries (regularised rows at 1e-6: multipliers up to 1e6 times the
  // round-off of the right-hand side): 1e-9 of |m g| ~ 20 N.
  CHECK((qc_all - qc_pins).norm() < 1e-9 * 20.0);

  // The rank analysis names the three rods (the pins come first in AMD order).
  dynamics::Workspace ws(*redundant.model, 1);
  const ConstParticleView p(redundant.model->layout, y);
  ws.constraints->analyse({p.x, p.v});
  REQUIRE(ws.constraints->redundant().size() == 3);
  const std::string warning =
      constraints::redundancy_warning(redundant.model->constraints, redundant.model->particles.inv_mass, {p.x, p.v});
  CHECK(warning.find("constraints[3] (distance 'a'-'b'), constraints[4] (distance 'b'-'c'), constraints[5] "
                     "(distance 'c'-'a')") != std::string::npos);

  // A whole run stays finite and on the constraints.
  const RunOutput out = run(redundant);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  CHECK(max_violation(out.samples, 0.0, 1.0) < 1e-12);
  CHECK(out.samples.back().y.allFinite());
}

TEST_CASE("constraint solver: independent constraints get no regularisation and no warning",
          "[constraints]") {
  const LoadedScene s = load(read_scene_file("double_pendulum.yaml"));
  const VectorXd y = scene::initial_state(s.desc, *s.model).y;
  const ConstParticleView p(s.model->layout, y);
  CHECK(constraints::redundancy_warning(s.model->constraints, s.model->particles.inv_mass, {p.x, p.v}).empty());
}

TEST_CASE("constraint solver: the pattern is analysed once, then only refactorised", "[constraints]") {
  const LoadedScene s = load(read_scene_file("constrained_chain.yaml"), {"duration=0.1"});
  sim::Simulator simulator(*s.model, scene::initial_state(s.desc, *s.model), s.settings);
  const sim::RunResult r = simulator.run(nullptr);
  REQUIRE(r.exit_code == ExitCode::kSuccess);
  REQUIRE(r.stats.rhs_evaluations > 100);
  dynamics::Workspace ws(*s.model, 1);
  VectorXd dydt(simulator.state().y.size());
  for (int k = 0; k < 10; ++k) REQUIRE(dynamics::eval_derivative(*s.model, 0.0, simulator.state().y, dydt, ws).is_ok());
  CHECK(ws.constraints->symbolic_analyses() == 1);
}

TEST_CASE("constraint solver: a scene without constraints has no solver and no violation output",
          "[constraints]") {
  const LoadedScene s = load("duration: 1.0\nparticles:\n  - {position: [0, 0, 0]}\n");
  dynamics::Workspace ws(*s.model, 1);
  CHECK(ws.constraints == nullptr);
  CHECK(s.model->constraints.empty());
}
