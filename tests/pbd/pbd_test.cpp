// Position-based dynamics against truth: the static sag of a hanging rope
// (closed form, and implicit Euler run to rest), XPBD's independence of the
// substep count, PBD's dependence on the iteration count, inextensibility of a
// stiff hanging cloth, a hand-computed projection, and bit-identical results
// for any thread count.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "physim/integrators/position_based_integrator.hpp"
#include "physim/pbd/constraint_colouring.hpp"
#include "physim/pbd/distance_projector.hpp"
#include "physim/pbd/position_based_system.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/simulator.hpp"
#include "pbd/xpbd_stepping.hpp"
#include "support/sanitizers.hpp"

namespace physim {
namespace {

constexpr double kG = 9.81;

struct Run {
  Model model;
  State final_state;
  sim::RunResult result;
};

/// Runs `yaml` with the integrator and PBD settings given, to its duration.
Run run_scene(const std::string& yaml, const std::string& integrator, int substeps, int iterations,
              int threads = 1) {
  const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
  Run run{scene::build_model(s), {}, {}};
  sim::SimulationSettings settings;
  settings.integrator = integrator;
  settings.dt = s.solver.dt;
  settings.rate = s.output.rate;
  settings.duration = s.duration;
  settings.substeps = substeps;
  settings.iterations = iterations;
  settings.threads = threads;
  sim::Simulator simulator(run.model, scene::initial_state(s, run.model), settings);
  run.result = simulator.run(nullptr);
  run.final_state = simulator.state();
  return run;
}

// A vertical rope: 10 segments of 0.1 m, k = 1000 N/m, 11 particles of 0.1 kg,
// the top one pinned. Drag nu = 1 N s/m damps every mode at the rate
// nu/(2m) = 5 1/s, so after 5 s the transient is e^-25 ~ 1e-11 of the sag.
const std::string kHangingRope = R"(duration: 5.0
output: {rate: 10}
solver: {dt: 1.0e-3}
gravity: [0, 0, -9.81]
drag: 1.0
rope: [{name: r, start: [0, 0, 0], end: [0, 0, -1], segments: 10, mass: 1.1, stiffness: 1000, damping: 2,
        pin: [start]}]
)";
constexpr int kSegments = 10;
constexpr double kParticleMass = 0.1, kStiffness = 1000.0, kSegmentLength = 0.1;

/// Spring j (1 = top) carries the weight of the N - j + 1 particles below it,
/// so it stretches by (N - j + 1) m g / k: the bottom sags by m g N (N + 1) / (2 k).
double analytic_sag() { return kParticleMass * kG / kStiffness * kSegments * (kSegments + 1) / 2.0; }

double bottom_sag(const Run& run) {
  const ConstParticleView p(run.model.layout, run.final_state.y);
  return -1.0 - p.x(2, kSegments);
}

// The rope at rest after 5 s: the transient is ~1e-11 of the sag (above); the
// projection's residual is what remains, 1e-9 of the sag measured. 1e-6
// relative keeps a thousandfold margin over both and still fails on any
// compliance error (a wrong h^2 scaling moves the sag by orders of magnitude).
constexpr double kSagTolerance = 1.0e-6;

}  // namespace

TEST_CASE("xpbd: a hanging rope's sag is the mass-spring equilibrium for 1 and 20 substeps", "[pbd]") {
  const double expected = analytic_sag();  // 0.053955 m
  const Run one = run_scene(kHangingRope, "xpbd", 1, 10);
  const Run twenty = run_scene(kHangingRope, "xpbd", 20, 10);
  REQUIRE(one.result.exit_code == ExitCode::kSuccess);
  REQUIRE(twenty.result.exit_code == ExitCode::kSuccess);
  CHECK(bottom_sag(one) == Approx(expected).epsilon(kSagTolerance));
  CHECK(bottom_sag(twenty) == Approx(expected).epsilon(kSagTolerance));
  CHECK(bottom_sag(one) == Approx(bottom_sag(twenty)).epsilon(kSagTolerance));

  // Every spring's stretch, not only the sum: spring j carries (N - j + 1) m g.
  const ConstParticleView p(twenty.model.layout, twenty.final_state.y);
  for (int j = 1; j <= kSegments; ++j) {
    CAPTURE(j);
    const double stretch = (p.x.col(j - 1) - p.x.col(j)).norm() - kSegmentLength;
    CHECK(stretch == Approx((kSegments - j + 1) * kParticleMass * kG / kStiffness).epsilon(kSagTolerance));
  }

  // The same equilibrium from the force-based implicit integrator run to rest.
  const Run implicit = run_scene(kHangingRope, "implicit_euler", 1, 1);
  REQUIRE(implicit.result.exit_code == ExitCode::kSuccess);
  CHECK(bottom_sag(implicit) == Approx(expected).epsilon(kSagTolerance));
}

TEST_CASE("xpbd: few iterations converge as the substeps shrink, and pbd's stiffness follows the iterations",
          "[pbd]") {
  const double expected = analytic_sag();
  // XPBD with one sweep per substep: the unconverged multiplier softens the rope
  // by O(h) (measured: 2.7% at 1 substep, 0.09% at 20: Macklin 2019's small steps).
  const double xpbd_1 = bottom_sag(run_scene(kHangingRope, "xpbd", 1, 1));
  const double xpbd_20 = bottom_sag(run_scene(kHangingRope, "xpbd", 20, 1));
  CHECK(std::abs(xpbd_20 - expected) < 0.1 * std::abs(xpbd_1 - expected));
  CHECK(std::abs(xpbd_20 - expected) < 2.0e-3 * expected);

  // PBD: each sweep moves a constraint by w/(w + alpha~) of its error with no
  // memory, so 10 sweeps make the rope about 10 times stiffer than k (sag 0.0055 m).
  const double pbd_1 = bottom_sag(run_scene(kHangingRope, "pbd", 1, 1));
  const double pbd_10 = bottom_sag(run_scene(kHangingRope, "pbd", 1, 10));
  const double pbd_10_20 = bottom_sag(run_scene(kHangingRope, "pbd", 20, 10));
  CHECK(pbd_1 == Approx(xpbd_1).epsilon(1e-12));  // one sweep from lambda = 0: the same update
  CHECK(pbd_10 < 0.15 * expected);
  CHECK(pbd_10 > 0.05 * expected);
  CHECK(pbd_10_20 < 0.15 * expected);
}

namespace {

/// The largest relative stretch of the first `count` springs over every sample,
/// and the lowest height any particle reached.
class StretchRecorder : public sim::Recorder {
 public:
  explicit StretchRecorder(Index count) : count_(count) {}
  void sample(const Model& model, std::int64_t, double, const VectorXd& y, const output::Observables&) override {
    const ConstParticleView p(model.layout, y);
    for (Index k = 0; k < count_; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const double length = (p.x.col(model.springs.i[s]) - p.x.col(model.springs.j[s])).norm();
      worst_stretch = std::max(worst_stretch, (length - model.springs.rest_length[s]) / model.springs.rest_length[s]);
    }
    lowest = std::min(lowest, p.x.row(2).minCoeff());
  }
  void solver_row(const output::SolverRow&) override {}
  double worst_stretch = 0.0;
  double lowest = 0.0;

 private:
  Index count_;
};

}  // namespace

TEST_CASE("xpbd: a stiff hanging cloth stretches less than 1%", "[pbd]") {
  // 16 x 16 particles over 1 m, 1 kg, starting horizontal and pinned at two
  // corners: it swings down, and at the bottom of the swing all its weight and
  // the centripetal load hang from two particles, the worst case for stretch.
  const std::string yaml = R"(duration: 1.5
output: {rate: 50}
solver: {dt: 2.0e-3}
gravity: [0, 0, -9.81]
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [16, 16],
         mass: 1.0, stiffness: {stretch: 1.0e6, shear: 1.0e3, bend: 1.0}, damping: 0.1, pin: [top_corners]}]
)";
  const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
  const Model model = scene::build_model(s);
  sim::SimulationSettings settings;
  settings.integrator = "xpbd";
  settings.dt = s.solver.dt;
  settings.rate = s.output.rate;
  settings.duration = s.duration;
  settings.substeps = 10;
  settings.iterations = 10;
  sim::Simulator simulator(model, scene::initial_state(s, model), settings);
  StretchRecorder recorder(2 * 15 * 16);  // the stretch springs come first (generators.hpp)
  REQUIRE(simulator.run(&recorder).exit_code == ExitCode::kSuccess);
  CAPTURE(recorder.worst_stretch, recorder.lowest);
  CHECK(recorder.worst_stretch < 0.01);
  // It did swing down (a cloth that did not move would pass trivially): its far
  // edge, 1 m from the pins, went below 0.9 m under them.
  CHECK(recorder.lowest < -0.9);
}

TEST_CASE("xpbd: one projection of one constraint matches the formula by hand", "[pbd]") {
  // Particle 0 fixed at the origin, particle 1 (m = 2 kg) predicted at 1.5 m on x,
  // rest length 1 m, k = 100 N/m, kd = 4 N s/m, h = 0.01 s, started at x = 1.4 m.
  Model model;
  model.layout.particle_count = 2;
  model.particles.mass = {1.0, 2.0};
  model.particles.inv_mass = {0.0, 0.5};
  model.springs.i = {0};
  model.springs.j = {1};
  model.springs.rest_length = {1.0};
  model.springs.stiffness = {100.0};
  model.springs.damping = {4.0};
  const double h = 0.01;
  const double x_start[6] = {0, 0, 0, 1.4, 0, 0};
  double p[6] = {0, 0, 0, 1.5, 0, 0};
  pbd::DistanceProjector projector(model, pbd::Method::kXpbd, 1, nullptr);
  projector.project(h, x_start, p);
  // n = (p0 - p1)/|.| = -x; C = 0.5; alpha~ = 1/(k h^2) = 100; gamma = kd/(k h) = 4;
  // rate term gamma n.(dp0 - dp1) = 4 (-1)(0 - 0.1) = 0.4;
  // dlambda = (-0.5 - 0 - 0.4) / ((1 + 4) 0.5 + 100) = -0.9 / 102.5; p1 -= w1 dlambda n
  // with n_x = -1: p1 = 1.5 + 0.5 dlambda, towards the rest length.
  const double dlambda = -0.9 / 102.5;
  CHECK(p[3] == Approx(1.5 + 0.5 * dlambda).epsilon(1e-15));
  CHECK(p[0] == 0.0);
}

TEST_CASE("xpbd: a sweep in vector lanes keeps the skipped cases exact", "[pbd]") {
  // 16 disjoint pairs (one colour, so the AVX-512 clone projects them 8 at a
  // time): the pair of the test above, repeated, between four special pairs
  // that the branch-free sweep must leave exactly as the scalar branches did:
  // both ends fixed, ends at the same point (length 0: no direction), and a
  // free end predicted at 1e300 m, whose dlambda is not finite while its fixed
  // partner must stay exactly where it is.
  constexpr int kPairs = 16;
  Model model;
  model.layout.particle_count = 2 * kPairs;
  std::vector<double> x_start(6 * kPairs, 0.0), p(6 * kPairs, 0.0);
  for (int k = 0; k < kPairs; ++k) {
    const int a = 2 * k, b = 2 * k + 1;
    model.particles.mass.insert(model.particles.mass.end(), {1.0, 2.0});
    model.particles.inv_mass.insert(model.particles.inv_mass.end(), {0.0, 0.5});
    model.springs.i.push_back(a);
    model.springs.j.push_back(b);
    model.springs.rest_length.push_back(1.0);
    model.springs.stiffness.push_back(100.0);
    model.springs.damping.push_back(4.0);
    x_start[3 * b] = 1.4;
    p[3 * b] = 1.5;
    p[3 * a + 1] = x_start[3 * a + 1] = static_cast<double>(k);  // pairs apart along y
    p[3 * b + 1] = x_start[3 * b + 1] = static_cast<double>(k);
  }
  const int both_fixed = 3, same_point = 6, far_away = 9;
  model.particles.inv_mass[2 * both_fixed + 1] = 0.0;
  p[3 * (2 * same_point + 1)] = 0.0;  // on top of its partner
  p[3 * (2 * far_away + 1)] = 1.0e300;
  const std::vector<double> before = p;
  pbd::DistanceProjector projector(model, pbd::Method::kXpbd, 1, nullptr);
  REQUIRE(projector.colour_count() == 1);
  projector.project(0.01, x_start.data(), p.data());

  const double dlambda = -0.9 / 102.5;  // the test above
  for (int k = 0; k < kPairs; ++k) {
    CAPTURE(k);
    const auto a = static_cast<std::size_t>(3 * (2 * k)), b = static_cast<std::size_t>(3 * (2 * k + 1));
    CHECK(std::memcmp(&p[a], &before[a], 3 * sizeof(double)) == 0);  // the fixed end, always
    if (k == both_fixed || k == same_point) {
      CHECK(std::memcmp(&p[b], &before[b], 3 * sizeof(double)) == 0);
    } else if (k == far_away) {
      CHECK_FALSE(std::isfinite(p[b]));  // it diverged; the simulator's finite check stops the run
    } else {
      CHECK(p[b] == Approx(1.5 + 0.5 * dlambda).epsilon(1e-15));
      CHECK(p[b + 1] == static_cast<double>(k));
    }
  }
}

TEST_CASE("xpbd: a fixed particle with a velocity moves kinematically, dragging a rope", "[pbd]") {
  // The rope's start is fixed and moves at 1 m/s along y: projections never
  // touch it and the velocity update leaves its velocity alone, so after 1 s it
  // is at start + (0, 1, 0) up to the rounding of 960 additions of h v (~1e-13).
  const std::string yaml = R"(duration: 1.0
solver: {dt: 1.0416666666666667e-3}
gravity: [0, 0, -9.81]
particles: [{name: hand, position: [0, 0, 0], velocity: [0, 1, 0], fixed: true}]
rope: [{name: r, start: [0, 0, -0.1], end: [0, 0, -1], segments: 9, stiffness: 1.0e4, damping: 1}]
springs: [{between: [hand, "r[0]"], stiffness: 1.0e4}]
)";
  const Run run = run_scene(yaml, "xpbd", 2, 10);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const ConstParticleView p(run.model.layout, run.final_state.y);
  CHECK((p.x.col(0) - Vec3(0, 1, 0)).norm() < 1.0e-12);
  CHECK(p.v.col(0) == Vec3(0, 1, 0));
  // The rope followed: its top is within a few stretched segments of the hand.
  CHECK(p.x(1, 1) > 0.5);
}

TEST_CASE("pbd: colouring separates constraints that share a particle", "[pbd]") {
  // A fan and a chain: 0-1, 0-2, 0-3 need three colours, 3-4 reuses the first.
  const pbd::Colouring c = pbd::colour_pairs({0, 0, 0, 3}, {1, 2, 3, 4}, 5);
  REQUIRE(c.colour_count() == 3);
  CHECK(c.order == std::vector<int>{0, 3, 1, 2});
  CHECK(c.offsets == std::vector<int>{0, 2, 3, 4});
}

TEST_CASE("xpbd: the thread count does not change a bit of the trajectory", "[pbd]") {
  const scene::SceneDesc s = scene::load_scene_text(R"(duration: 1
gravity: [0, 0, -9.81]
drag: 0.01
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [24, 24], axes: [[1, 0, 0], [0, 0, 1]],
         stiffness: {stretch: 1.0e4, shear: 1.0e3, bend: 10}, damping: 0.5, pin: [top_edge]}]
)",
                                                    "test.yaml");
  const Model model = scene::build_model(s);
  const auto run = [&](int threads) { return pbd_test::step_xpbd(s, model, 4, threads, 200); };
  const VectorXd serial = run(1);
  REQUIRE(serial.allFinite());
  // Under the sanitizers (45 s there) 2 threads only: a data race or an
  // order-dependent sum shows with two as with four.
  const std::vector<int> counts = test::under_sanitizers() ? std::vector<int>{2} : std::vector<int>{2, 3, 4};
  for (const int threads : counts) {
    CAPTURE(threads);
    const VectorXd parallel = run(threads);
    CHECK(std::memcmp(serial.data(), parallel.data(), sizeof(double) * static_cast<std::size_t>(serial.size())) == 0);
  }
  // And through the Simulator for 1 and 2 threads, with the default parallel
  // threshold: a 128 x 128 cloth has about 8000 constraints per colour, above it.
  const std::string yaml = R"(duration: 0.05
gravity: [0, 0, -9.81]
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [128, 128], axes: [[1, 0, 0], [0, 0, 1]],
         stiffness: {stretch: 1.0e4, shear: 1.0e3}, pin: [top_edge]}]
)";
  const Run a = run_scene(yaml, "xpbd", 2, 4, 1);
  const Run b = run_scene(yaml, "xpbd", 2, 4, 2);
  CHECK(std::memcmp(a.final_state.y.data(), b.final_state.y.data(),
                    sizeof(double) * static_cast<std::size_t>(a.final_state.y.size())) == 0);
}

}  // namespace physim
