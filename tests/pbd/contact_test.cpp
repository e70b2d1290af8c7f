// Contacts of position-based steps (pbd/contact_projector) against truth:
// no penetration after any step (the projection ends every iteration on the
// contacts, so what remains is round-off), rest on a floor, the Coulomb stopping
// distance v0^2/(2 mu g), the bounce height e^2 h0, cloth over a ball, and the
// same bits for any thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "physim/integrators/position_based_integrator.hpp"
#include "physim/pbd/position_based_system.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/simulator.hpp"
#include "pbd/xpbd_stepping.hpp"

namespace physim {
namespace {

constexpr double kG = 9.81;
/// Round-off of one projection at scene scale L ~ 1 m: the last plane or pair
/// correction lands on the contact to a few ulps of the coordinates (a
/// subtraction and an addition, each half an ulp, and a square root for
/// pairs); 1e-12 m is 4500 ulps of 1 m, a wide margin that still fails on any
/// missed contact, whose depth is of the order of a substep's motion (1e-5 m and up).
constexpr double kRoundOff = 1.0e-12;

/// Calls `check(t, y)` after every step: output rate 1/dt samples each step.
class EveryStep : public sim::Recorder {
 public:
  template <class F>
  explicit EveryStep(F f) : check_(std::move(f)) {}
  void sample(const Model& model, std::int64_t, double t, const VectorXd& y, const output::Observables& o) override {
    check_(model, t, y, o);
  }
  void solver_row(const output::SolverRow&) override {}

 private:
  std::function<void(const Model&, double, const VectorXd&, const output::Observables&)> check_;
};

struct Run {
  Model model;
  State final_state;
  sim::RunResult result;
};

/// Runs `yaml` (which names its integrator, dt and rate) with the recorder given.
Run run_scene(const std::string& yaml, sim::Recorder* recorder, int substeps, int iterations, int threads = 1) {
  const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
  Run run{scene::build_model(s), {}, {}};
  sim::SimulationSettings settings;
  settings.integrator = s.solver.integrator;
  settings.dt = s.solver.dt;
  settings.rate = s.output.rate;
  settings.duration = s.duration;
  settings.substeps = substeps;
  settings.iterations = iterations;
  settings.threads = threads;
  sim::Simulator simulator(run.model, scene::initial_state(s, run.model), settings);
  run.result = simulator.run(recorder);
  run.final_state = simulator.state();
  return run;
}

double kinetic_energy(const Model& model, const VectorXd& y) {
  const ConstParticleView p(model.layout, y);
  double e = 0.0;
  for (Index i = 0; i < model.particle_count(); ++i) {
    if (model.particles.inv_mass[static_cast<std::size_t>(i)] == 0.0) continue;
    e += 0.5 * model.particles.mass[static_cast<std::size_t>(i)] * p.v.col(i).squaredNorm();
  }
  return e;
}

// A 4 x 4 x 4 jelly cube, 0.3 m wide and 1 kg, dropped from 0.2 m onto a floor
// with e = 0.5, mu = 0.5; damped springs.
const std::string kJellyOnFloor = R"(duration: 5.0
solver: {integrator: xpbd, dt: 2.0e-3}
output: {rate: 500}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}
soft_body:
  - {name: jelly, corner: [0, 0, 0.2], size: [0.3, 0.3, 0.3], resolution: [4, 4, 4], mass: 1.0,
     stiffness: {structural: 2000, shear: 1000}, damping: 1.0}
)";

}  // namespace

TEST_CASE("xpbd: a jelly cube dropped on a floor comes to rest on it and does not sink", "[pbd]") {
  double lowest = std::numeric_limits<double>::infinity();
  double peak_kinetic = 0.0, late_kinetic = 0.0;
  double com_at_3 = 0.0, com_at_5 = 0.0;
  int touching_at_end = 0;
  double bottom_at_end = 0.0;
  EveryStep recorder([&](const Model& model, double t, const VectorXd& y, const output::Observables& o) {
    const ConstParticleView p(model.layout, y);
    lowest = std::min(lowest, p.x.row(2).minCoeff());
    const double kinetic = kinetic_energy(model, y);
    peak_kinetic = std::max(peak_kinetic, kinetic);
    if (t > 4.0) late_kinetic = std::max(late_kinetic, kinetic);
    const double com = p.x.row(2).mean();
    if (std::abs(t - 3.0) < 1.0e-9) com_at_3 = com;
    if (std::abs(t - 5.0) < 1.0e-9) com_at_5 = com;
    touching_at_end = o.contact_count;
    bottom_at_end = p.x.row(2).head(16).maxCoeff();  // the k = 0 layer: indices 0 .. 15
  });
  const Run run = run_scene(kJellyOnFloor, &recorder, 4, 10);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  CAPTURE(lowest, peak_kinetic, late_kinetic, com_at_3, com_at_5);
  // No particle below the floor after any step, up to round-off.
  CHECK(lowest >= -kRoundOff);
  // It fell (peak kinetic energy about m g 0.2 m = 2 J) and came to rest: after
  // 4 s less than 1e-6 of the peak is left (the springs' damping and the
  // inelastic floor take it; a jittering contact would keep ~ m (g h)^2 / 2 ~ 1e-4 J).
  CHECK(peak_kinetic > 1.5);
  CHECK(late_kinetic < 1.0e-6 * peak_kinetic);
  // No sinking. A contact that leaked would lose the gravity kick's depth
  // g h_s^2 = 2.5e-6 m every substep (h_s = 0.5 ms), 9.8 mm over 2 s; what the
  // centre of mass does from 3 s to 5 s is the jelly's own slow settling (10
  // sweeps do not converge its solve, which relaxes like extra damping;
  // measured 2.2e-6 m, slowing). 1e-5 m separates the two by a factor 1000.
  CHECK(std::abs(com_at_5 - com_at_3) < 1.0e-5);
  // The bottom layer rests on the floor: within one substep's kick depth
  // g h_s^2 above it (the last sweep's residual, measured ~1e-9 m), and the 16
  // contacts are reported in contact_count.
  CHECK(bottom_at_end < kG * 0.5e-3 * 0.5e-3);
  CHECK(touching_at_end == 16);
}

TEST_CASE("pbd: the same contacts hold under pbd", "[pbd]") {
  // The contact pass does not depend on the method (compliance 0 either way):
  // the jelly lands without penetrating under pbd too, and comes to rest.
  std::string yaml = kJellyOnFloor;
  yaml.replace(yaml.find("integrator: xpbd"), 16, "integrator: pbd");
  double lowest = std::numeric_limits<double>::infinity(), peak = 0.0, late = 0.0;
  EveryStep recorder([&](const Model& model, double t, const VectorXd& y, const output::Observables&) {
    const ConstParticleView p(model.layout, y);
    lowest = std::min(lowest, p.x.row(2).minCoeff());
    peak = std::max(peak, kinetic_energy(model, y));
    if (t > 4.0) late = std::max(late, kinetic_energy(model, y));
  });
  const Run run = run_scene(yaml, &recorder, 4, 10);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  CAPTURE(lowest, peak, late);
  CHECK(lowest >= -kRoundOff);
  CHECK(peak > 1.5);
  CHECK(late < 1.0e-6 * peak);  // as for xpbd above
}

TEST_CASE("xpbd: a block sliding on a floor stops within v0^2/(2 mu g)", "[pbd]") {
  // A cube of 8 particles, 0.1 m wide and 0.125 kg each, every pair joined by a
  // stiff spring, resting on the floor and sliding at v0 along x. Each substep
  // the floor takes back the gravity kick of the block's weight from the bottom
  // particles' depth, and friction removes mu times that depth from their
  // slip: the block's speed falls by mu g h per substep while it slides, the
  // Coulomb deceleration mu g, so it stops after v0^2/(2 mu g).
  const double v0 = 2.0, mu = 0.5;
  std::string yaml = R"(duration: 1.0
solver: {integrator: xpbd, dt: 1.0e-3}
output: {rate: 1000}
gravity: [0, 0, -9.81]
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.5}
particles:
)";
  for (int k = 0; k < 8; ++k) {
    yaml += "  - {name: p" + std::to_string(k) + ", mass: 0.125, velocity: [2, 0, 0], position: [" +
            std::to_string(0.1 * (k & 1)) + ", " + std::to_string(0.1 * ((k >> 1) & 1)) + ", " +
            std::to_string(0.1 * ((k >> 2) & 1)) + "]}\n";
  }
  yaml += "springs:\n";
  for (int a = 0; a < 8; ++a) {
    for (int b = a + 1; b < 8; ++b) {
      yaml += "  - {between: [p" + std::to_string(a) + ", p" + std::to_string(b) + "], stiffness: 1.0e5, damping: 1}\n";
    }
  }
  double lowest = std::numeric_limits<double>::infinity();
  EveryStep recorder([&](const Model& model, double, const VectorXd& y, const output::Observables&) {
    const ConstParticleView p(model.layout, y);
    lowest = std::min(lowest, p.x.row(2).minCoeff());
  });
  const Run run = run_scene(yaml, &recorder, 1, 10);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const ConstParticleView p(run.model.layout, run.final_state.y);
  const double travelled = p.x.row(0).mean() - 0.05;  // the block started centred on x = 0.05
  const double expected = v0 * v0 / (2.0 * mu * kG);  // 0.408 m, stopped at 0.41 s < 1 s
  // The discrete stop: speeds v_k = v0 - k mu g h, each moving h v_k, sum to the
  // integral within one term, h v0 (2 mm at h = 1 ms).
  const double h = 1.0e-3;
  CAPTURE(travelled, expected, lowest);
  CHECK(std::abs(travelled - expected) <= h * v0);
  CHECK(p.v.cwiseAbs().maxCoeff() < 1.0e-9);  // stopped (static friction holds it)
  CHECK(lowest >= -kRoundOff);
}

TEST_CASE("xpbd: a point bounces back to about e^2 h0 (first order in the step)", "[pbd]") {
  // A point dropped from h0 = 1 m onto a floor with e = 0.5: the rebound leaves
  // with e times the approach speed before the contact substep, so its apex is
  // e^2 h0 up to the discretisation. Sources, each O(h): the approach speed is
  // that of the substep's start, up to g h short of the impact speed
  // v = sqrt(2 g h0); and symplectic Euler's climb from the floor reaches
  // (e v)^2/(2g) - e v h/2 + O(h^2). So |apex - e^2 h0| <= (e^2 + e) v h, and
  // halving h halves the error.
  const double e = 0.5, h0 = 1.0;
  const auto apex = [&](double dt) {
    const std::string yaml = "duration: 1.0\nsolver: {integrator: xpbd, dt: " + std::to_string(dt) +
                             "}\noutput: {rate: " + std::to_string(1.0 / dt) +
                             "}\ngravity: [0, 0, -9.81]\n"
                             "planes: [{point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5}]\n"
                             "particles: [{name: a, position: [0, 0, 1], mass: 1}]\n";
    double top = 0.0;
    bool bounced = false;
    double lowest = std::numeric_limits<double>::infinity();
    EveryStep recorder([&](const Model& model, double, const VectorXd& y, const output::Observables&) {
      const ConstParticleView p(model.layout, y);
      lowest = std::min(lowest, p.x(2, 0));
      if (p.v(2, 0) > 0.0) bounced = true;
      if (bounced) top = std::max(top, p.x(2, 0));
    });
    const Run run = run_scene(yaml, &recorder, 1, 10);
    REQUIRE(run.result.exit_code == ExitCode::kSuccess);
    REQUIRE(bounced);
    CHECK(lowest >= -kRoundOff);
    return top;
  };
  const double v = std::sqrt(2.0 * kG * h0);
  const double coarse = apex(2.0e-3), fine = apex(1.0e-3);
  CAPTURE(coarse, fine);
  CHECK(std::abs(coarse - e * e * h0) <= (e * e + e) * v * 2.0e-3);
  CHECK(std::abs(fine - e * e * h0) <= (e * e + e) * v * 1.0e-3);
}

TEST_CASE("xpbd: a resting point stays on the floor to the last bit", "[pbd]") {
  // Approach speed 0 before each substep is below resting_speed: the contact
  // leaves with v_n = 0, and the floor puts the point back exactly on z = r.
  const std::string yaml = R"(duration: 5.0
solver: {integrator: xpbd, dt: 1.0e-3}
gravity: [0, 0, -9.81]
planes: [{point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.8, friction: 0.3}]
particles: [{name: a, position: [0.25, 0.5, 0.1], radius: 0.1, mass: 1}]
)";
  const Run run = run_scene(yaml, nullptr, 2, 5);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const ConstParticleView p(run.model.layout, run.final_state.y);
  CHECK(p.x.col(0) == Vec3(0.25, 0.5, 0.1));
  CHECK(p.v.col(0) == Vec3::Zero());
}

TEST_CASE("xpbd: an approach slower than resting_speed ends in rest, a faster one bounces", "[pbd]") {
  // No gravity, a perfectly elastic floor (e = 1), resting_speed 1e-3 m/s (the
  // default): the contact's target normal speed is -e times the approach
  // speed before the substep when that approach is faster than resting_speed,
  // and 0 otherwise (README "Position-based dynamics", Contacts). A point
  // 1e-4 m above the floor at 0.5e-3 m/s lands at 0.2 s and must stay on it
  // with v_n = 0 exactly; one at 2e-3 m/s must leave at e 2e-3 m/s (the
  // approach is the constant velocity of the free flight, so to round-off).
  for (const double speed : {0.5e-3, 2.0e-3}) {
    CAPTURE(speed);
    char yaml[512];
    std::snprintf(yaml, sizeof yaml,
                  "duration: 0.5\nsolver: {integrator: xpbd, dt: 1.0e-3}\n"
                  "planes: [{point: [0, 0, 0], normal: [0, 0, 1], restitution: 1.0}]\n"
                  "particles: [{name: a, position: [0, 0, 1.0e-4], velocity: [0, 0, %.17g], mass: 1}]\n",
                  -speed);
    const Run run = run_scene(yaml, nullptr, 1, 4);
    REQUIRE(run.result.exit_code == ExitCode::kSuccess);
    const ConstParticleView p(run.model.layout, run.final_state.y);
    if (speed < 1.0e-3) {
      CHECK(p.v(2, 0) == 0.0);
      CHECK(std::abs(p.x(2, 0)) <= kRoundOff);
    } else {
      CHECK(p.v(2, 0) == Approx(speed).margin(1e-15));
      CHECK(p.x(2, 0) > 0.0);
    }
  }
}

namespace {

// A 16 x 16 cloth, 1 m square, 0.4 m above a fixed ball of radius 0.3 m at the
// origin; the cloth's particles are points (radius 0) and the ball a particle
// sphere: each point-ball pair is C = |p - c| - 0.3 >= 0.
const std::string kClothOnSphere = R"(duration: 1.5
solver: {integrator: xpbd, dt: 2.0e-3}
output: {rate: 500}
gravity: [0, 0, -9.81]
collisions: {friction: 0.3}
particles: [{name: ball, position: [0, 0, 0], radius: 0.3, fixed: true}]
cloth:
  - {name: sheet, corner: [-0.5, -0.5, 0.4], size: [1, 1], resolution: [16, 16], mass: 0.5,
     stiffness: {stretch: 5000, shear: 500, bend: 5}, damping: 0.5}
)";

}  // namespace

TEST_CASE("xpbd: cloth on a sphere: no cloth particle inside the ball after any step", "[pbd]") {
  constexpr double kRadius = 0.3;
  double deepest = 0.0;  // most negative |x - c| - R over particles and steps
  double lowest_centre = 1.0;
  EveryStep recorder([&](const Model& model, double, const VectorXd& y, const output::Observables&) {
    const ConstParticleView p(model.layout, y);
    for (Index i = 1; i < model.particle_count(); ++i) deepest = std::min(deepest, p.x.col(i).norm() - kRadius);
    lowest_centre = std::min(lowest_centre, p.x(2, 1 + 7 + 16 * 7));
  });
  const Run run = run_scene(kClothOnSphere, &recorder, 4, 10);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  CAPTURE(deepest, lowest_centre);
  CHECK(deepest >= -kRoundOff);
  // The cloth did reach the ball (its middle rests on top, 0.3 m up) and its
  // free edges hang below the ball's equator: draped, not stopped short.
  CHECK(lowest_centre < kRadius + 0.01);
  const ConstParticleView p(run.model.layout, run.final_state.y);
  CHECK(p.x(2, 1) < 0.0);  // the corner sheet[0,0]
  CHECK(p.x.col(0) == Vec3::Zero());  // the fixed ball never moved
}

TEST_CASE("xpbd: contacts give the same bits on 1 and 2 threads", "[pbd]") {
  // The jelly on the floor and the cloth on the ball through PositionBasedSystem
  // with parallel_minimum 1, so the plane pass and every colour go through the pool.
  for (const std::string& yaml : {kJellyOnFloor, kClothOnSphere}) {
    const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
    const Model model = scene::build_model(s);
    const auto run = [&](int threads) { return pbd_test::step_xpbd(s, model, 6, threads, 300); };
    const VectorXd serial = run(1);
    const VectorXd parallel = run(2);
    REQUIRE(serial.allFinite());
    CHECK(std::memcmp(serial.data(), parallel.data(), sizeof(double) * static_cast<std::size_t>(serial.size())) == 0);
  }
}

}  // namespace physim

namespace physim {

TEST_CASE("xpbd: two spheres collide head-on: momentum kept, e sets the rebound", "[pbd]") {
  // Masses 1 and 3 kg at 1 and -1 m/s, radii 0.1 m, restitution e = 0.5, no
  // gravity. The projection separates them mass-weighted (no momentum change)
  // and the velocity pass sets the relative normal speed to -e times the
  // approach before the contact substep, 2 m/s, split by inverse mass: the 1D
  // impulse law v_a' = v_cm - e u m_b/(m_a + m_b), v_b' = v_cm + e u m_a/(m_a + m_b),
  // exactly, since nothing changes the approach speed before the contact.
  // Round-off only: 1e-12 m/s.
  const std::string yaml = R"(duration: 1.0
solver: {integrator: xpbd, dt: 1.0e-3}
collisions: {restitution: 0.5}
particles:
  - {name: a, position: [-0.5, 0, 0], velocity: [1, 0, 0], radius: 0.1, mass: 1}
  - {name: b, position: [0.5, 0, 0], velocity: [-1, 0, 0], radius: 0.1, mass: 3}
)";
  const Run run = run_scene(yaml, nullptr, 1, 4);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const ConstParticleView p(run.model.layout, run.final_state.y);
  const double ma = 1.0, mb = 3.0, u = 2.0, e = 0.5;
  const double v_cm = (ma * 1.0 + mb * -1.0) / (ma + mb);  // -0.5 m/s
  CHECK(p.v(0, 0) == Approx(v_cm - e * u * mb / (ma + mb)).margin(1e-12));  // -1.25
  CHECK(p.v(0, 1) == Approx(v_cm + e * u * ma / (ma + mb)).margin(1e-12));  // -0.25
  CHECK(std::abs(ma * p.v(0, 0) + mb * p.v(0, 1) - (ma - mb)) < 1e-12);
  CHECK(p.x(0, 1) - p.x(0, 0) >= 0.2 - kRoundOff);  // apart
}

}  // namespace physim

namespace physim {

TEST_CASE("xpbd: a finite rectangle blocks only over its extent and from its front", "[pbd]") {
  // A 1 m x 1 m table at z = 0 (inelastic). Point a falls onto it inside its
  // extent and rests on it; b falls past its edge (x = 0.8 m, outside the half
  // size 0.5 m); c starts 0.5 m under it moving up at 5 m/s and passes through
  // from behind (the rectangle blocks only what starts a substep in front), to
  // an apex of 5^2/(2 g) - 0.5 = 0.77 m above it, then lands on it from the front.
  const std::string yaml = R"(duration: 1.5
solver: {integrator: xpbd, dt: 1.0e-3}
gravity: [0, 0, -9.81]
planes: [{point: [0, 0, 0], normal: [0, 0, 1], size: [1, 1], axis: [1, 0, 0], restitution: 0}]
particles:
  - {name: a, position: [0, 0, 0.5], mass: 1}
  - {name: b, position: [0.8, 0, 0.5], mass: 1}
  - {name: c, position: [0.2, 0.2, -0.5], velocity: [0, 0, 5], mass: 1}
)";
  double c_top = -1.0;
  EveryStep recorder([&](const Model& model, double, const VectorXd& y, const output::Observables&) {
    const ConstParticleView p(model.layout, y);
    c_top = std::max(c_top, p.x(2, 2));
  });
  const std::string every_step = yaml + "output: {rate: 1000}\n";
  const Run run = run_scene(every_step, &recorder, 1, 4);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const ConstParticleView p(run.model.layout, run.final_state.y);
  CHECK(std::abs(p.x(2, 0)) <= kRoundOff);  // a on the table
  CHECK(p.v(2, 0) == 0.0);
  // b fell freely for 1.5 s: 0.5 - g t^2/2 = -10.5 m, to first order in h (g t h/2 = 7 mm).
  CHECK(p.x(2, 1) == Approx(0.5 - 0.5 * kG * 1.5 * 1.5).margin(0.5 * kG * 1.5 * 1.0e-3 + 1.0e-9));
  // c went through from behind (its apex, 0.77 m, first order in h: 5 m/s x 1 ms)
  // and rests on the table after falling back onto it.
  CHECK(c_top == Approx(5.0 * 5.0 / (2.0 * kG) - 0.5).margin(5.0e-3));
  CHECK(std::abs(p.x(2, 2)) <= kRoundOff);
}

}  // namespace physim
