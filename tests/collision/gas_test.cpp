// A gas of 1,000 elastic spheres in a box of six planes, no gravity: energy to
// round-off over more than 10^4 collisions, momentum changed only by the
// walls' impulses, nobody leaves the box although the fastest move five radii
// per step, and the same scene gives the same bits twice.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "collision/collision_test_support.hpp"
#include "support/sanitizers.hpp"

using namespace physim;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRadius = 0.01;

/// 10 x 10 x 10 spheres on a 0.1 m lattice in the unit box, velocities uniform
/// in [-3, 3]^3 m/s from a fixed 64-bit LCG.
std::string gas_scene(const std::string& solver, double duration, int per_side = 10,
                      const std::string& overshoot = "backtrack") {
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "duration: %.17g\nsolver: %s\noutput: {rate: 100}\nparticles:\n", duration,
                solver.c_str());
  std::string yaml = buffer;
  const double spacing = 1.0 / per_side;
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; j < per_side; ++j) {
      for (int k = 0; k < per_side; ++k) {
        const double vx = 6 * uniform() - 3, vy = 6 * uniform() - 3, vz = 6 * uniform() - 3;
        std::snprintf(buffer, sizeof buffer,
                      "  - {position: [%.17g, %.17g, %.17g], velocity: [%.17g, %.17g, %.17g], radius: 0.01}\n",
                      (i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing, vx, vy, vz);
        yaml += buffer;
      }
    }
  }
  yaml += "collisions: {overshoot: " + overshoot + "}\nplanes:\n"
          "  - {point: [0, 0, 0], normal: [1, 0, 0]}\n  - {point: [1, 0, 0], normal: [-1, 0, 0]}\n"
          "  - {point: [0, 0, 0], normal: [0, 1, 0]}\n  - {point: [0, 1, 0], normal: [0, -1, 0]}\n"
          "  - {point: [0, 0, 0], normal: [0, 0, 1]}\n  - {point: [0, 0, 1], normal: [0, 0, -1]}\n";
  return yaml;
}

void check_gas(const test::CollisionRun& run, std::size_t min_collisions) {
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  std::size_t pairs = 0;
  double wall_impulse_sum = 0.0;
  Vec3 wall_impulse = Vec3::Zero();
  for (const sim::CollisionRecord& ev : run.events) {
    if (ev.kind == sim::CollisionRecord::Kind::kPair) {
      ++pairs;
    } else {
      wall_impulse += ev.impulse;
      wall_impulse_sum += ev.impulse.norm();
    }
  }
  CAPTURE(run.events.size(), pairs);
  CHECK(run.events.size() >= min_collisions);
  CHECK(pairs >= min_collisions / 10);

  // Energy: each elastic impulse keeps |v|^2 up to a few ulps of the energies
  // involved; bound 8 eps per collision, relative to the total.
  const double e0 = run.observables.front().total_energy;
  const double e1 = run.observables.back().total_energy;
  CHECK(std::abs(e1 - e0) <= 8.0 * kEps * static_cast<double>(run.events.size()) * e0);
  // Momentum: pair impulses cancel exactly; the walls' impulses account for the rest.
  const Vec3 dp = run.observables.back().linear_momentum - run.observables.front().linear_momentum;
  CHECK((dp - wall_impulse).norm() <= 8.0 * kEps * (wall_impulse_sum + 1.0));

  // Nobody leaves the box, at any sample (within the contact tolerance).
  const double slop = 1.0e-9;
  double worst = 0.0;
  for (const VectorXd& y : run.states) {
    const ConstParticleView p(run.model.layout, y);
    worst = std::max(worst, std::max((kRadius - p.x.array()).maxCoeff(), (p.x.array() - (1.0 - kRadius)).maxCoeff()));
  }
  CHECK(worst <= slop);
}

}  // namespace

TEST_CASE("gas of 1000 elastic spheres in a box, fixed steps: conservation and containment", "[collision]") {
  // dt = 10 ms: the fastest particles (5.2 m/s) move 5 radii per step.
  // Under the sanitizers the run is 4 times shorter, with 4 times fewer
  // collisions required (the rate is steady: the project case below needs 2000
  // in 0.4 s): 1.6 s took 65 s there (2.5 s in Release).
  const bool shorter = test::under_sanitizers();
  const test::CollisionRun run = test::run_yaml(gas_scene("{integrator: rk4, dt: 1.0e-2}", shorter ? 0.4 : 1.6));
  check_gas(run, shorter ? 2000 : 10000);
}

TEST_CASE("gas in a box, adaptive dopri5 with dense output: conservation and containment", "[collision]") {
  const test::CollisionRun run = test::run_yaml(gas_scene("{integrator: dopri5}", 0.5, 6));
  check_gas(run, 500);
}

TEST_CASE("gas in a box, project: conservation and containment", "[collision]") {
  // project moves penetrating spheres back (walls, pairs apart along the centre
  // line, then walls again): positions change, velocities only by elastic
  // impulses, so energy is kept as tightly and nobody is outside at any sample.
  const test::CollisionRun run = test::run_yaml(gas_scene("{integrator: rk4, dt: 1.0e-2}", 0.4, 10, "project"));
  check_gas(run, 2000);
}

TEST_CASE("collision runs are deterministic", "[collision]") {
  const std::string yaml = gas_scene("{integrator: rk4, dt: 1.0e-2}", 0.3, 6);
  const test::CollisionRun a = test::run_yaml(yaml);
  const test::CollisionRun b = test::run_yaml(yaml);
  REQUIRE(a.states.size() == b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) CHECK(a.states[k] == b.states[k]);
  CHECK(a.events.size() == b.events.size());
}
