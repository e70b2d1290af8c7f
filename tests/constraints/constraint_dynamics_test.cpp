// Constrained motion against truth: the large-amplitude pendulum's elliptic
// period, the double pendulum's energy, the virtual work principle on a chain,
// every integrator's order with constraint forces, and the post-step projection.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "constraints/constraint_test_support.hpp"

using namespace physim;
using namespace physim::constraint_test;

namespace {

/// K(k), the complete elliptic integral of the first kind, by the
/// arithmetic-geometric mean: K = pi / (2 AGM(1, sqrt(1 - k^2))); the AGM
/// converges quadratically, so 10 iterations reach round-off.
double elliptic_k(double k) {
  double a = 1.0;
  double b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 10; ++i) {
    const double mean = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = mean;
  }
  return M_PI / (2.0 * a);
}

/// Times where component `c` of particle 0's position crosses zero, from the
/// cubic Hermite interpolant of consecutive samples (positions and velocities),
/// located by bisection.
std::vector<double> zero_crossings(const std::vector<Sample>& samples, Index n, int c) {
  std::vector<double> times;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double t0 = samples[k].t, t1 = samples[k + 1].t, h = t1 - t0;
    const double x0 = samples[k].y[c], x1 = samples[k + 1].y[c];
    const double v0 = samples[k].y[3 * n + c], v1 = samples[k + 1].y[3 * n + c];
    if ((x0 < 0.0) == (x1 < 0.0)) continue;
    auto hermite = [&](double s) {
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * h * v1;
    };
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      if ((hermite(mid) < 0.0) == (x0 < 0.0)) lo = mid; else hi = mid;
    }
    times.push_back(t0 + 0.5 * (lo + hi) * h);
  }
  return times;
}

/// Q_c [N] at state y (3 x N): the total force minus the applied one.
Matrix3Xd constraint_force(const Model& model, const VectorXd& y, dynamics::Workspace& ws) {
  dynamics::accumulate_forces(model, 0.0, y, ws);
  const Matrix3Xd applied = ws.force;
  REQUIRE(dynamics::add_constraint_forces(model, y, ws).is_ok());
  return ws.force - applied;
}

}  // namespace

TEST_CASE("pendulum: the large-amplitude period is 4 sqrt(L/g) K(sin(theta0/2))", "[constraints]") {
  const LoadedScene s = load(read_scene_file("pendulum.yaml"));
  const double theta0 = 2.0, length = 1.0, g = 9.81;
  const double period = 4.0 * std::sqrt(length / g) * elliptic_k(std::sin(0.5 * theta0));
  // A check on K itself: K(sin(pi/4)) = 1.854074677301372 (Abramowitz & Stegun 17.3).
  REQUIRE(std::abs(elliptic_k(std::sin(M_PI / 4)) - 1.854074677301372) < 1e-15);

  const RunOutput out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const std::vector<double> crossings = zero_crossings(out.samples, 1, 0);
  REQUIRE(crossings.size() >= 7);  // 10 s is 3.75 periods: a crossing every half period
  // Successive crossings of the vertical are half a period apart.
  const double measured = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  // Error budget: dopri5 at rtol 1e-10 (global error ~1e-9 relative over 3
  // periods) and the Hermite interpolant at 1/100 s (h^4 |x''''| / 384 ~ 3e-9 m,
  // at 5 m/s: 6e-10 s): both 1000 times below the 1e-6.
  INFO("measured " << measured << " s, elliptic " << period << " s");
  CHECK(std::abs(measured - period) / period < 1e-6);
  // And far from the small-angle period, which a wrong constraint force could give.
  CHECK(std::abs(measured - 2.0 * M_PI * std::sqrt(length / g)) / period > 0.2);  // 2.67 s vs 2.01 s
}

TEST_CASE("double pendulum: energy is conserved and the violation stays bounded over 100 s",
          "[constraints]") {
  const LoadedScene s = load(read_scene_file("double_pendulum.yaml"), {"duration=100"});
  const RunOutput out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double rtol = s.desc.solver.rtol;
  const double e0 = out.samples.front().observables.total_energy;
  double worst_energy = 0.0, ke_max = 0.0;
  for (const Sample& sample : out.samples) {
    worst_energy = std::max(worst_energy, std::abs(sample.observables.total_energy - e0));
    ke_max = std::max(ke_max, sample.observables.kinetic_energy);
  }
  // Each of the N accepted steps errs by at most rtol relative in the weighted
  // norm; in a chaotic flow the signs decorrelate and the errors add like a
  // random walk, sqrt(N) rtol, times the energy scale (max KE, 29 J), with a
  // margin of 10. Without feedback the drift of C leaks into the energy and this
  // fails (measured 2.2e-4 J against 6.6e-7 J with it; the bound is 4e-5 J).
  const double steps = static_cast<double>(out.result.stats.accepted_steps);
  const double energy_bound = 10.0 * std::sqrt(steps) * rtol * ke_max;
  INFO("energy error " << worst_energy << " J, bound " << energy_bound << " J, " << steps << " steps");
  CHECK(worst_energy < energy_bound);

  // Bounded: as for the bead, |C| stays at rtol times the rod length (1 m),
  // and the last 10 s are no worse than twice the first 10 s.
  CHECK(max_violation(out.samples, 0.0, 100.0) < rtol * 1.0);
  CHECK(max_violation(out.samples, 90.0, 100.0) < 2.0 * max_violation(out.samples, 0.0, 10.0));
}

TEST_CASE("virtual work: on a frictionless chain the constraint forces do no work", "[constraints]") {
  const LoadedScene s = load(read_scene_file("constrained_chain.yaml"), {"duration=1.0"});
  const RunOutput out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const Model& model = *s.model;
  const Index n = model.particle_count();
  dynamics::Workspace ws(model, 1);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;

  double constraint_work = 0.0, gravity_work = 0.0;
  for (std::size_t k = 0; k < out.samples.size(); ++k) {
    const VectorXd& y = out.samples[k].y;
    const Matrix3Xd qc = constraint_force(model, y, ws);
    const ConstParticleView p(model.layout, y);

    // Q_c = J^T lambda is orthogonal to every virtual displacement dq with
    // J dq = 0 (moving particles only): project a random dq onto null(J).
    const constraints::RowValues& rows = ws.constraints->rows();
    const constraints::RowTopology& topology = ws.constraints->topology();
    const Index m = topology.size();
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(m, 3 * n);
    for (Index r = 0; r < m; ++r) {
      const int a = topology.a[static_cast<size_t>(r)], b = topology.b[static_cast<size_t>(r)];
      if (model.particles.inv_mass[static_cast<size_t>(a)] > 0.0) jacobian.block<1, 3>(r, 3 * a) = rows.ja.col(r).transpose();
      if (b >= 0 && model.particles.inv_mass[static_cast<size_t>(b)] > 0.0) jacobian.block<1, 3>(r, 3 * b) = rows.jb.col(r).transpose();
    }
    VectorXd dq(3 * n);
    for (Index i = 0; i < 3 * n; ++i) dq[i] = model.particles.inv_mass[static_cast<size_t>(i / 3)] > 0.0 ? normal(rng) : 0.0;
    dq -= jacobian.transpose() * (jacobian * jacobian.transpose()).ldlt().solve(jacobian * dq);
    const Eigen::Map<const VectorXd> qc_flat(qc.data(), 3 * n);
    // Round-off of the projection and of the solve, relative to |Q_c| |dq|: the
    // chain's J J^T has condition ~n^2 = 1e4, so 1e4 * 1e-16 with margin 100.
    CHECK(std::abs(qc_flat.dot(dq)) < 1e-10 * qc_flat.norm() * dq.norm());

    // Power along the actual motion, integrated by the trapezoid rule.
    double power_c = 0.0, power_g = 0.0;
    for (Index i = 0; i < n; ++i) {
      power_c += qc.col(i).dot(p.v.col(i));
      power_g += model.particles.mass[static_cast<size_t>(i)] * model.gravity.dot(p.v.col(i));
    }
    const double weight = (k == 0 || k + 1 == out.samples.size()) ? 0.5 : 1.0;
    constraint_work += weight * power_c;
    gravity_work += weight * std::abs(power_g);
  }
  // Q_c . v = lambda . C', and C' stays at the tolerance level (rtol 1e-6),
  // so the constraints' work is at most a 1e-6 fraction of gravity's (measured
  // 3e-8; a wrong J^T lambda, e.g. without J'q', does work of order one).
  INFO("constraint work " << constraint_work << ", |gravity work| " << gravity_work);
  CHECK(std::abs(constraint_work) < 1e-6 * gravity_work);
}

TEST_CASE("every fixed-step integrator keeps its order with constraint forces", "[constraints]") {
  // Without feedback, |C| is a component of the global error, so halving dt
  // divides it by 2^p (measured within 1 % of 2^p on this pendulum; the window
  // allows the O(h) corrections of the asymptotic regime).
  const std::string text = read_scene_file("pendulum.yaml");
  struct Method { const char* name; int order; };
  for (const Method method : {Method{"euler", 1}, Method{"midpoint", 2}, Method{"rk4", 4},
                              Method{"symplectic_euler", 1}, Method{"verlet", 2}}) {
    double violation[2];
    for (int k = 0; k < 2; ++k) {
      const LoadedScene s = load(text, {std::string("solver.integrator=") + method.name, "duration=2",
                                        k == 0 ? "solver.dt=1.0e-3" : "solver.dt=5.0e-4",
                                        "solver.constraint_feedback={stiffness: 0, damping: 0}"});
      const RunOutput out = run(s);
      REQUIRE(out.result.exit_code == ExitCode::kSuccess);
      violation[k] = max_violation(out.samples, 0.0, 2.0);
    }
    const double ratio = violation[0] / violation[1];
    INFO(method.name << ": ratio " << ratio);
    CHECK(ratio > 0.8 * std::pow(2.0, method.order));
    CHECK(ratio < 1.25 * std::pow(2.0, method.order));
  }
}

TEST_CASE("projection: after every step the state is back on C = 0 and C' = 0", "[constraints]") {
  const std::string text = read_scene_file("pendulum.yaml");
  const std::vector<std::string> coarse = {"solver.integrator=rk4", "solver.dt=1.0e-2",
                                           "solver.constraint_feedback={stiffness: 0, damping: 0}"};
  std::vector<std::string> projected = coarse;
  projected.emplace_back("solver.constraint_projection=true");
  const RunOutput drifting = run(load(text, coarse));
  const RunOutput on = run(load(text, projected));
  REQUIRE(on.result.exit_code == ExitCode::kSuccess);
  // Samples of a fixed-step run are step ends, so they are projected: |C| to
  // the projection tolerance (1e-12 m here), C' to round-off of |v| ~ 6 m/s.
  for (const Sample& sample : on.samples) {
    CHECK(sample.observables.constraint_violation[0] <= dynamics::kProjectionTolerance);
    CHECK(sample.observables.constraint_violation[1] < 1e-13);
  }
  CHECK(max_violation(drifting.samples, 0.0, 10.0) > 1e-8);  // rk4 at 10 ms drifts (measured 5e-7)

  // With an adaptive pair, samples inside a step come from the unprojected
  // interpolant: they stay within the tolerance.
  const RunOutput adaptive = run(load(text, {"solver.constraint_projection=true"}));
  REQUIRE(adaptive.result.exit_code == ExitCode::kSuccess);
  CHECK(max_violation(adaptive.samples, 0.0, 10.0) < 1e-10);
}
