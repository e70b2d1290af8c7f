// Constraints on rigid-body points: the rows' C', J and J'q' against finite
// differences along a rigid motion, a cube pinned at a corner swinging as a
// physical pendulum (period from the parallel-axis inertia, energy, bounded
// violation), and two bodies and a particle joined by rods (momenta and energy).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "constraints/constraint_test_support.hpp"
#include "physim/constraints/distance_constraint.hpp"
#include "physim/constraints/pin_constraint.hpp"

using namespace physim;
using namespace physim::constraints;
using namespace physim::constraint_test;

namespace {

// As in constraint_rows_test.cpp: central differences with h = 1e-5 on O(1)
// data err by h^2 |C'''| / 6 + eps |C| / h < 1e-10; 1e-8 cannot be met by a wrong formula.
constexpr double kStep = 1.0e-5;
constexpr double kFiniteDifferenceTolerance = 1.0e-8;

/// K(k) by the arithmetic-geometric mean (see constraint_dynamics_test.cpp).
double elliptic_k(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 10; ++i) {
    const double mean = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = mean;
  }
  return M_PI / (2.0 * a);
}

/// Two bodies and two particles at time t of the rigid motion x + t v,
/// R(t) = exp(t [omega]) R, particles x + t v, with v and omega constant.
struct Motion {
  Matrix3Xd px, pv, bx, bv, omega, L;
  std::vector<Eigen::Matrix3d> rotation;
  Motion at(double t) const {
    Motion m = *this;
    m.px = px + t * pv;
    m.bx = bx + t * bv;
    for (std::size_t k = 0; k < rotation.size(); ++k) {
      const Vec3 w = omega.col(static_cast<Index>(k));
      m.rotation[k] = Eigen::AngleAxisd(t * w.norm(), w.normalized()).toRotationMatrix() * rotation[k];
    }
    return m;
  }
};

void evaluate(const PinSet& pins, const DistanceSet& distances, const Motion& m, RowValues& rows) {
  const BodyKinematics bodies{ConstPoints(m.bx.data(), 3, 2), ConstPoints(m.bv.data(), 3, 2),
                              ConstPoints(m.omega.data(), 3, 2), ConstPoints(m.L.data(), 3, 2), &m.rotation};
  const KinematicView s{ConstPoints(m.px.data(), 3, 2), ConstPoints(m.pv.data(), 3, 2), &bodies};
  evaluate_pins(pins, 0, s, rows);
  evaluate_distances(distances, 3 * pins.size(), s, rows);
}

/// Times where the sampled coordinate `value(sample)` crosses zero, by linear
/// interpolation between samples.
template <class F>
std::vector<double> zero_crossings(const std::vector<Sample>& samples, F value) {
  std::vector<double> times;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double a = value(samples[k]), b = value(samples[k + 1]);
    if ((a < 0.0) == (b < 0.0)) continue;
    times.push_back(samples[k].t + a / (a - b) * (samples[k + 1].t - samples[k].t));
  }
  return times;
}

/// Runs a scene (dopri5 at rtol 1e-10, 5 s, no gravity, bodies apart) whose
/// forces are all internal and checks the invariants both free-body tests share.
void check_internal_forces_conserve(const std::string& yaml) {
  const LoadedScene s = load(yaml);
  const RunOutput out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const output::Observables& first = out.samples.front().observables;
  double dp = 0.0, dl = 0.0, de = 0.0, ke_max = 0.0;
  for (const Sample& sample : out.samples) {
    dp = std::max(dp, (sample.observables.linear_momentum - first.linear_momentum).norm());
    dl = std::max(dl, (sample.observables.angular_momentum - first.angular_momentum).norm());
    de = std::max(de, std::abs(sample.observables.total_energy - first.total_energy));
    ke_max = std::max(ke_max, sample.observables.kinetic_energy);
  }
  const double steps = static_cast<double>(out.result.stats.accepted_steps);
  INFO("dP " << dp << " dL " << dl << " dE " << de << " over " << steps << " steps");
  // Momentum: round-off only, ~eps per step on momenta of order 1 kg m/s (the rod
  // and joint forces reach ~1 N, the steps ~1e-2 s), random walk, margin 100.
  CHECK(dp < 100.0 * std::sqrt(steps) * 2.2e-16);
  // L (|L| ~ 1 kg m^2/s) and E: sqrt(N) rtol times their scale, margin 10.
  CHECK(dl < 10.0 * std::sqrt(steps) * 1e-10 * std::max(1.0, first.angular_momentum.norm()));
  CHECK(de < 10.0 * std::sqrt(steps) * 1e-10 * ke_max);
  CHECK(max_violation(out.samples, 0.0, 5.0) < 1e-9);
}

}  // namespace

TEST_CASE("body attachments: C', J and J'q' of body rows match finite differences of C", "[constraints][rigid]") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  for (int trial = 0; trial < 20; ++trial) {
    // Ends: a body pin; rods body-particle, body-body and body-point (ends N + k = 2 + k).
    PinSet pins;
    pins.particle = {0};
    pins.point = {vec()};
    pins.source = {0};
    pins.body = {0, 1};
    pins.anchor = {vec(), vec()};
    pins.particle = {0, 0};
    pins.point = {pins.point[0], Vec3::Zero()};
    pins.source = {0, 4};
    // The second is a ball joint from body 1 to body 0's point.
    pins.other = {-1, -1};
    pins.other_body = {-1, 0};
    pins.other_anchor = {Vec3::Zero(), vec()};
    DistanceSet d;
    d.a = {0, 0, 0};
    d.b = {1, -1, -1};
    d.anchor = {Vec3::Zero(), Vec3::Zero(), vec()};
    d.length = {1.1, 0.8, 1.4};
    d.source = {1, 2, 3};
    d.body_a = {1, 0, 1};
    d.body_b = {-1, 1, -1};
    d.anchor_a = {vec(), vec(), vec()};
    d.anchor_b = {Vec3::Zero(), vec(), Vec3::Zero()};
    RowTopology topology;
    append_pin_rows(pins, 2, topology);
    append_distance_rows(d, 2, topology);
    REQUIRE(topology.a == std::vector<int>{2, 2, 2, 3, 3, 3, 3, 2, 3});
    REQUIRE(topology.b == std::vector<int>{-1, -1, -1, 2, 2, 2, 1, 3, -1});

    Motion m;
    m.px.resize(3, 2);
    m.pv.resize(3, 2);
    m.bx.resize(3, 2);
    m.bv.resize(3, 2);
    m.omega.resize(3, 2);
    m.L.setZero(3, 2);
    for (Index k = 0; k < 2; ++k) {
      m.px.col(k) = vec();
      m.pv.col(k) = vec();
      m.bx.col(k) = vec();
      m.bv.col(k) = vec();
      m.omega.col(k) = vec();
      m.rotation.push_back(Eigen::Quaterniond(Eigen::Vector4d(vec().homogeneous()).normalized()).toRotationMatrix());
    }
    RowValues rows, plus, minus;
    for (RowValues* r : {&rows, &plus, &minus}) r->resize(9);
    evaluate(pins, d, m, rows);
    evaluate(pins, d, m.at(kStep), plus);
    evaluate(pins, d, m.at(-kStep), minus);
    for (Index r = 0; r < 9; ++r) {
      INFO("trial " << trial << " row " << r);
      const double numeric_rate = (plus.c[r] - minus.c[r]) / (2.0 * kStep);
      CHECK(std::abs(rows.c_dot[r] - numeric_rate) < kFiniteDifferenceTolerance);
      // J on (v, omega): [n^T, (r x n)^T] per end.
      auto velocity_of = [&](int end, Index& k) -> bool {
        k = end - 2;
        return end >= 2;
      };
      double j_qdot = 0.0;
      Index k = 0;
      const int a = topology.a[static_cast<size_t>(r)], b = topology.b[static_cast<size_t>(r)];
      if (velocity_of(a, k)) j_qdot += rows.ja.col(r).dot(m.bv.col(k)) + rows.ra.col(r).dot(m.omega.col(k));
      else j_qdot += rows.ja.col(r).dot(m.pv.col(a));
      if (b >= 0) {
        if (velocity_of(b, k)) j_qdot += rows.jb.col(r).dot(m.bv.col(k)) + rows.rb.col(r).dot(m.omega.col(k));
        else j_qdot += rows.jb.col(r).dot(m.pv.col(b));
      }
      CHECK(std::abs(j_qdot - numeric_rate) < kFiniteDifferenceTolerance);
      // J'q' = C'' along a motion with constant v and omega (zero accelerations).
      CHECK(std::abs(rows.jdot_qdot[r] - (plus.c_dot[r] - minus.c_dot[r]) / (2.0 * kStep)) <
            kFiniteDifferenceTolerance);
    }
  }
}

TEST_CASE("box pendulum: a cube pinned at a corner swings with the physical pendulum's period",
          "[constraints][rigid]") {
  const LoadedScene s = load(read_scene_file("box_pendulum.yaml"));
  const RunOutput out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double edge = 0.5, mass = 2.0, g = 9.81, theta0 = 0.1;
  const double d = edge * std::sqrt(3.0) / 2.0;                      // pivot to centre of mass
  const double pivot_inertia = mass * edge * edge / 6.0 + mass * d * d;  // parallel axis: (11/12) M s^2
  const double small_angle = 2.0 * M_PI * std::sqrt(pivot_inertia / (mass * g * d));
  const double exact = 4.0 * std::sqrt(pivot_inertia / (mass * g * d)) * elliptic_k(std::sin(0.5 * theta0));

  // The centre of mass crosses the vertical plane y = 0 every half period.
  const Index y_of_centre = s.model->layout.body_position_offset() + 1;
  const std::vector<double> crossings =
      zero_crossings(out.samples, [&](const Sample& sample) { return sample.y[y_of_centre]; });
  REQUIRE(crossings.size() >= 7);  // 6 s is 4.1 periods
  const double measured = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  INFO("measured " << measured << " s, exact " << exact << " s, small-angle " << small_angle << " s");
  // Error budget: dopri5 at rtol 1e-10 (~1e-9 relative over 4 periods), and the
  // linear interpolation of a crossing at 1/200 s: near y = 0 the curvature is
  // y'' = -omega^2 y ~ 0, so its error is h^2 |y'''| / 8 / |y'| ~ h^2 omega^2 / 8
  // = 6e-5 of h, i.e. 3e-7 s, 2e-7 of the period. 1e-6 holds both with margin.
  CHECK(std::abs(measured - exact) / exact < 1e-6);
  // The small-angle period differs by the amplitude correction theta0^2 / 16 =
  // 6.25e-4 (next term 11 theta0^4 / 3072 = 4e-7): the measurement resolves it.
  const double correction = measured / small_angle - 1.0;
  CHECK(std::abs(correction - theta0 * theta0 / 16.0) < 1e-6 + 11.0 * std::pow(theta0, 4) / 3072.0);
}

TEST_CASE("box pendulum: energy is conserved and the pin holds with rk4 and dopri5", "[constraints][rigid]") {
  const double mass = 2.0, g = 9.81, d = 0.5 * std::sqrt(3.0) / 2.0, theta0 = 0.1;
  const double swing_energy = mass * g * d * (1.0 - std::cos(theta0));  // the kinetic energy at the bottom
  for (const std::string integrator : {"rk4", "dopri5"}) {
    const LoadedScene s = load(read_scene_file("box_pendulum.yaml"),
                               {"solver.integrator=" + integrator, "solver.dt=1e-3"});
    const RunOutput out = run(s);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const double e0 = out.samples.front().observables.total_energy;
    double worst = 0.0;
    for (const Sample& sample : out.samples) worst = std::max(worst, std::abs(sample.observables.total_energy - e0));
    const double steps = static_cast<double>(out.result.stats.accepted_steps);
    // dopri5: each accepted step errs by at most rtol (1e-10) relative; random-walk sqrt(N) rtol
    // times the energy that moves (swing_energy), margin 10, as for the double pendulum.
    // rk4 at dt = 1 ms: for an oscillation of omega = 2 pi / 1.46 s the energy changes by
    // (omega h)^6 / 72 = 9e-17 relative per step, below round-off: the bound is N eps per step on
    // the total energy (|e0| = 11.2 J, potential included), margin 10.
    const double bound = integrator == "dopri5" ? 10.0 * std::sqrt(steps) * 1e-10 * swing_energy
                                                : 10.0 * steps * 2.2e-16 * std::abs(e0);
    INFO(integrator << ": energy error " << worst << " J, bound " << bound << " J over " << steps << " steps");
    CHECK(worst < bound);
    // Bounded violation: with feedback |C| stays at the integrator's local error, far below rtol x 1 m
    // for dopri5 and below (omega h)^4 x d ~ 1e-10 m for rk4; the last second is no worse than twice the first.
    CHECK(max_violation(out.samples, 0.0, 6.0) < 1e-9);
    CHECK(max_violation(out.samples, 5.0, 6.0) <= 2.0 * max_violation(out.samples, 0.0, 1.0) + 1e-15);
  }
}

TEST_CASE("body attachments: rods between two spinning bodies and a particle keep P, L and E",
          "[constraints][rigid]") {
  // No gravity: the rod forces are internal, so the total momentum is conserved
  // exactly by any Runge-Kutta method (a linear invariant) and L and E to the
  // integrator's tolerance. Initial velocities leave every rod's length constant.
  // The rod (1.4 m between anchors 0.3 m from each centre) keeps the centres at
  // least 0.8 m apart, beyond the sum of the half-diagonals (0.62 m): the bodies
  // never touch, so no contact impulse takes energy (it did at 0.4 m).
  const std::string yaml = R"(
duration: 5.0
solver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
output: {rate: 50}
rigid_bodies:
  - {name: a, shape: box, size: [0.4, 0.3, 0.2], mass: 1.5, position: [0, 0, 0], angular_velocity: [0.3, 1.0, 3.0]}
  - {name: b, shape: box, size: [0.6, 0.2, 0.3], mass: 0.8, position: [2, 0, 0], angular_velocity: [0.5, 0, 2.0]}
particles:
  - {name: bob, position: [0, -0.8, 0], mass: 0.3}
constraints:
  - {type: distance, between: [{body: a, anchor: [0.3, 0, 0]}, {body: b, anchor: [-0.3, 0, 0]}]}
  - {type: distance, between: [bob, {body: a, anchor: [0, -0.3, 0]}]}
)";
  check_internal_forces_conserve(yaml);
}

TEST_CASE("ball joint: two spinning bodies held at a common point keep P, L, E and the joint",
          "[constraints][rigid]") {
  // A pin with `to`: body a's point (0.3, 0, 0) held at body b's point (-0.3, 0, 0),
  // both at the world point (0.3, 0, 0) at t = 0, with the same initial velocity:
  // omega_a x (0.3, 0, 0) = (0, 0.9, -0.3) = v_b + omega_b x (-0.3, 0, 0). No gravity:
  // the joint force is internal. Small boxes (half-diagonals 0.14 and 0.16 m) on
  // 0.3 m levers; a contact between them would show as lost energy.
  const std::string yaml = R"(
duration: 5.0
solver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
output: {rate: 50}
rigid_bodies:
  - {name: a, shape: box, size: [0.2, 0.15, 0.1], mass: 1.5, position: [0, 0, 0], angular_velocity: [0.3, 1.0, 3.0]}
  - {name: b, shape: box, size: [0.25, 0.1, 0.15], mass: 0.8, position: [0.6, 0, 0], velocity: [0, 0.3, -0.3],
     angular_velocity: [0.5, 0, -2.0]}
constraints:
  - {type: pin, particle: {body: a, anchor: [0.3, 0, 0]}, to: {body: b, anchor: [-0.3, 0, 0]}}
)";
  check_internal_forces_conserve(yaml);
}
