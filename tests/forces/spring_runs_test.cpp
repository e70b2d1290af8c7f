// The run-organised spring pass (forces/spring_runs.hpp) and the fused
// symplectic Euler step give exactly the bits of the plain serial loop and of
// the generic derivative + kick + drift, for any thread count.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <string>

#include "physim/core/thread_pool.hpp"
#include "physim/dynamics/eval_derivative.hpp"
#include "physim/forces/spring_force.hpp"
#include "physim/forces/spring_runs.hpp"
#include "physim/integrators/symplectic_euler_integrator.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/state/state.hpp"

namespace physim::forces {

namespace {

bool same_bits(const double* a, const double* b, Index count) {
  return std::memcmp(a, b, sizeof(double) * static_cast<std::size_t>(count)) == 0;
}

/// An nu x nv cloth with stretch, shear and bend springs, pinned at the top.
std::string cloth_text(int nu, int nv, const std::string& extra = "") {
  return "duration: 1\ngravity: [0, 0, -9.81]\n" + extra +
         "cloth:\n  - {name: c, corner: [0, 0, 0], size: [1, 0.8], resolution: [" + std::to_string(nu) + ", " +
         std::to_string(nv) + "], axes: [[1, 0, 0], [0, 0, 1]], mass: 2, "
         "stiffness: {stretch: 800, shear: 300, bend: 20}, damping: 0.3, pin: [top_edge]}\n";
}

Model cloth_model(int nu, int nv, const std::string& extra = "") {
  return scene::build_model(scene::load_scene_text(cloth_text(nu, nv, extra), "runs.yaml"));
}

/// A random state near the flat sheet: positions jittered, velocities random.
VectorXd jittered_state(const Model& model, unsigned seed) {
  VectorXd y = VectorXd::Zero(model.layout.size());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleView p(model.layout, y);
  const Index n = model.particle_count();
  for (Index i = 0; i < n; ++i) {
    // Grid positions from the rest lengths' geometry are not needed: any
    // distinct positions exercise the same expressions.
    p.x.col(i) = Vec3(0.01 * static_cast<double>(i % 97), 0.02 * u(rng), -0.01 * static_cast<double>(i / 97)) +
                 1e-3 * Vec3(u(rng), u(rng), u(rng));
    p.v.col(i) = Vec3(u(rng), u(rng), u(rng));
  }
  return y;
}

}  // namespace

TEST_CASE("spring runs: a generated cloth's springs form a few long runs", "[forces][runs]") {
  // 4 x 3 sheet: stretch rows (3 runs), all column springs (1 run), shear
  // (2 runs per row of cells: 4), bend rows (3) and bend columns (1).
  const Model model = cloth_model(4, 3);
  const std::vector<SpringRun> runs = find_spring_runs(model.springs);
  CHECK(runs.size() == 12);
  long covered = 0;
  for (const SpringRun& run : runs) {
    CHECK(run.first == covered);  // in order, no gap, no overlap
    for (int t = 0; t < run.count; ++t) {
      CHECK(model.springs.i[static_cast<std::size_t>(run.first + t)] == run.a0 + t);
      CHECK(model.springs.j[static_cast<std::size_t>(run.first + t)] == run.b0 + t);
    }
    covered += run.count;
  }
  CHECK(covered == model.springs.size());
  // Runs of 3.25 springs on average are too short to pay; a 16 x 16 sheet's are long enough.
  CHECK_FALSE(SpringRunKernel(model.springs, model.particle_count()).usable());
  const Model larger = cloth_model(16, 16);
  CHECK(SpringRunKernel(larger.springs, larger.particle_count()).usable());

  // Random springs have runs of length ~1: the kernel declines them.
  SpringSet random;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, 99);
  for (int k = 0; k < 200; ++k) {
    random.i.push_back(pick(rng));
    random.j.push_back((random.i.back() + 1 + pick(rng) % 98) % 100);
    random.rest_length.push_back(1.0);
    random.stiffness.push_back(1.0);
    random.damping.push_back(0.0);
  }
  CHECK_FALSE(SpringRunKernel(random, 100).usable());
}

TEST_CASE("spring runs: accumulate() equals the serial loop bit for bit on any thread count", "[forces][runs]") {
  // 48 x 40 cloth: 9 140 springs (above kParallelSprings, so the pool is used),
  // the column run (1 880 springs) spans many chunks; plus a hand-made run
  // whose second ends come before its first (b0 < a0), so both orders of
  // pass 2 are exercised.
  Model model = cloth_model(48, 40);
  for (int t = 0; t < 300; ++t) {
    model.springs.i.push_back(400 + t);
    model.springs.j.push_back(10 + t);
    model.springs.rest_length.push_back(0.3);
    model.springs.stiffness.push_back(50.0);
    model.springs.damping.push_back(0.1);
  }
  REQUIRE(model.springs.size() > SpringRunKernel::kParallelSprings);
  const VectorXd y = jittered_state(model, 11);
  const ConstParticleView p(model.layout, y);
  Matrix3Xd start(3, model.particle_count());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Index i = 0; i < start.cols(); ++i) start.col(i) = Vec3(u(rng), u(rng), u(rng));  // other forces

  Matrix3Xd serial = start;
  accumulate_springs(model.springs, p.x, p.v, serial);
  REQUIRE_FALSE(serial.isApprox(start));  // the springs did something

  SpringRunKernel kernel(model.springs, model.particle_count());
  REQUIRE(kernel.usable());
  Matrix3Xd runs = start;
  REQUIRE(kernel.accumulate(p.x.data(), p.v.data(), runs.data(), nullptr));
  CHECK(same_bits(serial.data(), runs.data(), serial.size()));
  for (const int threads : {2, 3}) {
    CAPTURE(threads);
    ThreadPool pool(threads);
    for (int repeat = 0; repeat < 2; ++repeat) {  // nothing is left over from a previous pass
      runs = start;
      REQUIRE(kernel.accumulate(p.x.data(), p.v.data(), runs.data(), &pool));
      CHECK(same_bits(serial.data(), runs.data(), serial.size()));
    }
  }
}

TEST_CASE("spring runs: a spring of length 0 sends the pass back to the serial loop", "[forces][runs]") {
  const Model model = cloth_model(48, 40);
  VectorXd y = jittered_state(model, 12);
  ParticleView p(model.layout, y);
  p.x.col(model.springs.j[777]) = p.x.col(model.springs.i[777]);
  Matrix3Xd start = Matrix3Xd::Constant(3, model.particle_count(), -0.0);  // -0 + 0 would be +0
  SpringRunKernel kernel(model.springs, model.particle_count());
  ThreadPool pool(2);
  for (ThreadPool* used : {static_cast<ThreadPool*>(nullptr), &pool}) {
    Matrix3Xd f = start;
    CHECK_FALSE(kernel.accumulate(p.x.data(), p.v.data(), f.data(), used));
    CHECK(same_bits(f.data(), start.data(), f.size()));  // untouched
  }
  // Through the workspace: the serial loop's bits, the zero-length spring skipped.
  for (const int threads : {1, 2}) {
    dynamics::Workspace ws(model, threads);
    dynamics::accumulate_forces(model, 0.0, y, ws);
    Matrix3Xd expected = Matrix3Xd::Zero(3, model.particle_count());
    for (Index i = 0; i < expected.cols(); ++i) expected.col(i) += model.particles.mass[static_cast<std::size_t>(i)] * model.gravity;
    accumulate_springs(model.springs, p.x, p.v, expected);
    CHECK(same_bits(ws.force.data(), expected.data(), expected.size()));
  }
}

TEST_CASE("spring runs: the fused symplectic Euler step equals derivative + kick + drift", "[forces][runs][integrators]") {
  // Gravity, drag, springs and pinned particles (inverse mass 0): 40 steps.
  const Model model = cloth_model(48, 40, "drag: 0.05\n");
  REQUIRE(model.drag > 0.0);
  const VectorXd y0 = jittered_state(model, 13);
  constexpr double kH = 1.0e-4;
  constexpr int kSteps = 40;

  const auto generic_run = [&] {
    dynamics::Workspace ws(model, 1);
    integrators::OdeSystem system;
    system.position_size = model.layout.position_size();
    system.derivative = [&](double t, const VectorXd& y, VectorXd& dydt) {
      return dynamics::eval_derivative(model, t, y, dydt, ws);
    };
    integrators::SymplecticEulerIntegrator stepper;
    VectorXd y = y0;
    double t = 0.0;
    for (int s = 0; s < kSteps; ++s) REQUIRE(stepper.step(system, t, kH, y).status.is_ok());
    return y;
  };
  const VectorXd expected = generic_run();
  REQUIRE((expected - y0).norm() > 0.0);

  for (const int threads : {1, 2, 3}) {
    CAPTURE(threads);
    dynamics::Workspace ws(model, threads);
    REQUIRE(dynamics::can_fuse_symplectic_euler(model, ws));
    integrators::OdeSystem system;
    system.position_size = model.layout.position_size();
    int generic_calls = 0;
    system.derivative = [&](double t, const VectorXd& y, VectorXd& dydt) {
      ++generic_calls;
      return dynamics::eval_derivative(model, t, y, dydt, ws);
    };
    system.fused_symplectic_euler = [&](double h, VectorXd& y, bool& finite) {
      return dynamics::fused_symplectic_euler_step(model, h, y, ws, &finite);
    };
    integrators::SymplecticEulerIntegrator stepper;
    VectorXd y = y0;
    double t = 0.0;
    for (int s = 0; s < kSteps; ++s) {
      const integrators::StepResult r = stepper.step(system, t, kH, y);
      REQUIRE(r.status.is_ok());
      CHECK(r.finite_checked == 1);
    }
    CHECK(generic_calls == 0);  // every step took the fused path
    CHECK(same_bits(y.data(), expected.data(), y.size()));

    // The step's own finite test: a velocity of 1e308 / h overflows to inf, so
    // the step writes x = inf and v = inf for that particle and says so.
    VectorXd bad = y0;
    ParticleView(model.layout, bad).v(0, 5) = 1.0e308 / kH;
    const integrators::StepResult r = stepper.step(system, t, kH, bad);
    CHECK(r.finite_checked == 0);
    CHECK_FALSE(bad.allFinite());
  }
}

TEST_CASE("spring runs: the fused step is offered only to models it covers", "[forces][runs]") {
  const Model plain = cloth_model(16, 16);
  CHECK(dynamics::can_fuse_symplectic_euler(plain, dynamics::Workspace(plain, 1)));
  // A plane makes collisions: the generic step with its contact pass.
  const Model with_plane =
      cloth_model(16, 16, "planes: [{point: [0, 0, -5], normal: [0, 0, 1]}]\n");
  CHECK_FALSE(dynamics::can_fuse_symplectic_euler(with_plane, dynamics::Workspace(with_plane, 1)));
  // A workspace made for another model (a copy) does not fuse.
  const Model copy = plain;
  CHECK_FALSE(dynamics::can_fuse_symplectic_euler(copy, dynamics::Workspace(plain, 1)));
}

}  // namespace physim::forces
