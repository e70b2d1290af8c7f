// Rigid-body dynamics through the whole pipeline (loader, build_model, Simulator)
// against conservation laws, analytic motions and convergence orders.
#include <catch2/catch.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "constraints/constraint_test_support.hpp"
#include "physim/rigid/body_dynamics.hpp"
#include "physim/rigid/mass_properties.hpp"
#include "physim/rigid/quaternion.hpp"

namespace physim::rigid {
namespace {

using constraint_test::load;
using constraint_test::LoadedScene;
using constraint_test::run;
using constraint_test::Sample;

/// `x` as YAML reads it back exactly (std::to_string would print 1e-10 as 0.000000).
std::string num(double x) {
  std::ostringstream out;
  out << std::setprecision(17) << x;
  return out.str();
}

Eigen::Quaterniond orientation(const Model& model, const VectorXd& y, Index k) {
  return unit_quaternion(ConstBodyView(model.layout, y).q.col(k));
}

/// A free box with three distinct principal moments (I_xx < I_yy < I_zz) spinning
/// about a generic axis: torque free, so L (world) and the kinetic energy are constant.
std::string asymmetric_box(const std::string& solver, double duration, double rate = 60) {
  return "duration: " + num(duration) + "\nsolver: " + solver + "\noutput: {rate: " + num(rate) +
         "}\nrigid_bodies:\n"
         "  - {name: box, shape: box, size: [0.3, 0.2, 0.1], density: 700, position: [0, 0, 1],\n"
         "     velocity: [0.5, 0, 0], orientation: [0.9238795325112867, 0.3826834323650898, 0, 0],\n"
         "     angular_velocity: [1.0, 2.0, 3.0]}\n";
}

double max_relative_energy_drift(const std::vector<Sample>& samples) {
  const double e0 = samples.front().observables.kinetic_energy;
  double worst = 0.0;
  for (const Sample& s : samples) worst = std::max(worst, std::abs(s.observables.kinetic_energy - e0) / e0);
  return worst;
}

TEST_CASE("torque-free asymmetric body: energy conserved to the tolerance, L exactly", "[rigid]") {
  double previous = 1.0;
  for (const double rtol : {1e-6, 1e-8, 1e-10}) {
    const std::string solver = "{integrator: dopri5, rtol: " + num(rtol) + ", atol: " + num(rtol * 1e-3) + "}";
    const LoadedScene s = load(asymmetric_box(solver, 10.0));
    const auto out = run(s);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const double drift = max_relative_energy_drift(out.samples);
    // Each accepted step's local error is below rtol (weighted RMS norm <= 1); the
    // energy error is that of the state, so it tracks rtol. Measured: 0.55, 0.29
    // and 0.24 rtol at 1e-6, 1e-8, 1e-10. The bound 10 rtol is the tolerance
    // proportionality that adaptive control promises, with a margin; a wrong
    // q' (e.g. omega in the body frame) gives drifts of order 1.
    INFO("rtol " << rtol << ": relative energy drift " << drift);
    CHECK(drift < 10.0 * rtol);
    CHECK(drift < previous);
    previous = drift;
    // Torque free: L' = 0 in every stage, so the world angular momentum is constant
    // to the bit, as is |L| and the momentum about the origin L + x x P (x moves along P).
    const Vec3 l0 = out.samples.front().observables.angular_momentum;
    for (const Sample& sample : out.samples) {
      CHECK(ConstBodyView(s.model->layout, sample.y).L.col(0) == ConstBodyView(s.model->layout, out.samples.front().y).L.col(0));
      CHECK((sample.observables.angular_momentum - l0).norm() <= 1e-14 * l0.norm());
    }
  }
}

TEST_CASE("quaternions stay unit after every step", "[rigid]") {
  const LoadedScene s = load(asymmetric_box("{integrator: rk4, dt: 0.01}", 5.0));
  const auto out = run(s);
  for (const Sample& sample : out.samples) {
    // Renormalised after each step: |q| = 1 to rounding (a few ulps).
    CHECK(std::abs(ConstBodyView(s.model->layout, sample.y).q.col(0).norm() - 1.0) < 4e-16);
  }
}

TEST_CASE("intermediate-axis (Dzhanibekov) flip: spin about the middle axis reverses", "[rigid]") {
  const LoadedScene s = load(physim::constraint_test::read_scene_file("tumbling_box.yaml"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  // Body-frame angular velocity about the middle axis (body y), starting at +5 rad/s.
  std::vector<double> w2;
  for (const Sample& sample : out.samples) {
    const Eigen::Matrix3d r = orientation(*s.model, sample.y, 0).toRotationMatrix();
    w2.push_back((r.transpose() * angular_velocity(*s.model, sample.y, 0))[1]);
  }
  REQUIRE(w2.front() == Approx(5.0));
  int reversals = 0;
  for (std::size_t k = 1; k < w2.size(); ++k) reversals += (w2[k - 1] > 0) != (w2[k] > 0);
  // Energy and |L| conservation put the flipped state at -omega_2 up to the
  // small perturbation (0.01 rad/s on the other axes): it must come within 1%.
  CHECK(*std::min_element(w2.begin(), w2.end()) < -0.99 * 5.0);
  // 20 s at this perturbation is several flip periods; at least two reversals.
  CHECK(reversals >= 2);
  // Spinning about the middle axis alone does not flip: it is an equilibrium.
  LoadedScene exact = load(physim::constraint_test::read_scene_file("tumbling_box.yaml"),
                           {"rigid_bodies[0].angular_velocity=[0, 5, 0]", "duration=5"});
  const auto still = run(exact);
  const Sample& last = still.samples.back();
  CHECK((orientation(*exact.model, last.y, 0).toRotationMatrix().transpose() * angular_velocity(*exact.model, last.y, 0))[1] ==
        Approx(5.0).epsilon(1e-9));
}

TEST_CASE("torque-free symmetric body: the axis precesses about L at |L|/I_1", "[rigid]") {
  // A cylinder (I_1 = I_2 = m (3 r^2 + h^2)/12, I_3 = m r^2/2) spun about a tilted axis.
  const std::string yaml =
      "duration: 3.0\nsolver: {integrator: dopri5, rtol: 1.0e-11, atol: 1.0e-14}\noutput: {rate: 100}\n"
      "rigid_bodies:\n"
      "  - {name: top, shape: cylinder, size: [0.1, 1.0], mass: 2.0, position: [0, 0, 0],\n"
      "     angular_velocity: [1.0, 0.0, 5.0]}\n";
  const LoadedScene s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double i1 = 2.0 * (3 * 0.01 + 1.0) / 12.0;
  const Vec3 l = ConstBodyView(s.model->layout, out.samples.front().y).L.col(0);
  const double omega_p = l.norm() / i1;
  const Vec3 lhat = l.normalized();
  const Vec3 axis0 = Vec3::UnitZ();
  const Vec3 u = (axis0 - axis0.dot(lhat) * lhat).normalized();
  const Vec3 w = lhat.cross(u);
  double phase = 0.0, last = 0.0, worst = 0.0, worst_cone = 0.0;
  for (const Sample& sample : out.samples) {
    const Vec3 axis = orientation(*s.model, sample.y, 0) * Vec3::UnitZ();
    const double angle = std::atan2(axis.dot(w), axis.dot(u));
    double step = angle - last;
    if (step > std::numbers::pi) step -= 2 * std::numbers::pi;
    if (step < -std::numbers::pi) step += 2 * std::numbers::pi;
    phase += step;
    last = angle;
    worst = std::max(worst, std::abs(phase - omega_p * sample.t));
    worst_cone = std::max(worst_cone, std::abs(axis.dot(lhat) - axis0.dot(lhat)));
  }
  // rtol 1e-11 over about 3000 steps: a phase error of at most order 1e-8 rad
  // (measured 1.3e-12 rad); 1e-8 rad is a bound a wrong precession law (e.g. I_3
  // for I_1: a rate 1.7x off) exceeds by 10^8.
  INFO("precession rate " << omega_p << " rad/s, worst phase error " << worst << " rad");
  CHECK(worst < 1e-8);
  CHECK(worst_cone < 1e-8);  // the nutation angle is constant
}

TEST_CASE("a body on a spring oscillates at sqrt(k/m) without turning", "[rigid]") {
  // Hook at z = 2, spring k = 200 N/m, rest 0.5 m, to the top of a 0.5 kg ball
  // of radius 0.1 (anchor [0, 0, 0.1]): equilibrium stretch m g / k.
  const double k = 200.0, m = 0.5, g = 9.81, amplitude = 0.05;
  const double anchor_eq = 2.0 - 0.5 - m * g / k;
  const double z_eq = anchor_eq - 0.1;
  const std::string yaml =
      "duration: 2.0\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 1.0e-3}\noutput: {rate: 100}\n"
      "particles:\n  - {name: hook, position: [0, 0, 2], fixed: true}\n"
      "rigid_bodies:\n  - {name: ball, shape: sphere, size: 0.1, mass: 0.5, position: [0, 0, " +
      num(z_eq - amplitude) + "]}\n"
      "springs:\n  - {between: [hook, {body: ball, anchor: [0, 0, 0.1]}], stiffness: 200, rest_length: 0.5}\n";
  const LoadedScene s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double omega = std::sqrt(k / m);
  const double z0 = z_eq - amplitude;
  double worst = 0.0;
  for (const Sample& sample : out.samples) {
    const ConstBodyView b(s.model->layout, sample.y);
    const double exact = z_eq - (z_eq - z0) * std::cos(omega * sample.t);
    worst = std::max(worst, std::abs(b.x(2, 0) - exact));
    CHECK(b.L.col(0).norm() == 0.0);  // the force acts along the lever: no torque
  }
  // rk4's phase error at omega dt = 0.02 is omega t (omega dt)^4 / 120 ~ 5e-8 rad
  // after 2 s, times the amplitude 0.05 m: ~3e-9 m; 1e-7 m leaves room for rounding.
  CHECK(worst < 1e-7);
}

TEST_CASE("two bodies on an off-centre spring: momenta exact, energy to the tolerance", "[rigid]") {
  // The spring's anchors are off the centres, so it exerts torques: total P and
  // the angular momentum about the origin, sum (L + x x P), are conserved only
  // if each torque is (p - x) x f with the right sign. Rest length 1 m keeps the
  // bodies apart (at 0.5 m they met once body-body contact existed, and the
  // inelastic contact took 0.08 J: that is the contact tests' business).
  const std::string yaml =
      "duration: 4.0\nsolver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-13}\n"
      "rigid_bodies:\n"
      "  - {name: a, shape: box, size: [0.4, 0.2, 0.1], mass: 1.0, position: [0, 0, 0], angular_velocity: [0, 0, 1]}\n"
      "  - {name: b, shape: capsule, size: [0.05, 0.3], mass: 0.5, position: [1, 0.2, 0], velocity: [0, 0.3, 0.1],\n"
      "     orientation: [0.8660254037844387, 0, 0.5, 0]}\n"
      "springs:\n  - {between: [{body: a, anchor: [0.2, 0.1, 0]}, {body: b, anchor: [0, 0, -0.15]}], stiffness: 50,\n"
      "     rest_length: 1.0}\n";
  const LoadedScene s = load(yaml);
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const output::Observables& o0 = out.samples.front().observables;
  double worst_p = 0.0, worst_l = 0.0, worst_e = 0.0;
  for (const Sample& sample : out.samples) {
    worst_p = std::max(worst_p, (sample.observables.linear_momentum - o0.linear_momentum).norm());
    worst_l = std::max(worst_l, (sample.observables.angular_momentum - o0.angular_momentum).norm());
    worst_e = std::max(worst_e, std::abs(sample.observables.total_energy - o0.total_energy));
  }
  INFO("P drift " << worst_p << ", L drift " << worst_l << ", E drift " << worst_e);
  // Equal and opposite forces: P changes only by rounding of sums of order 10 N s.
  CHECK(worst_p < 1e-12);
  // L and E are conserved by the flow and kept by dopri5 to its tolerance: over
  // ~1000 steps of local error 1e-10 relative to values of order 1: below 1e-6.
  CHECK(worst_l < 1e-6);
  CHECK(worst_e < 1e-6 * std::abs(o0.kinetic_energy + 1.0));
  // And the spring did turn the bodies (the test is not vacuous).
  CHECK(ConstBodyView(s.model->layout, out.samples.back().y).L.col(1).norm() > 1e-3);
}

TEST_CASE("rk4 on a spinning body converges at order 4", "[rigid]") {
  // Errors of the orientation at t = 1 s against a run at h/16.
  auto final_q = [](double dt) {
    const LoadedScene s = load(asymmetric_box("{integrator: rk4, dt: " + num(dt) + "}", 1.0, 100));
    const auto out = run(s);
    return Eigen::Vector4d(ConstBodyView(s.model->layout, out.samples.back().y).q.col(0));
  };
  const double h = 0.01;
  const Eigen::Vector4d reference = final_q(h / 16);
  const double e1 = (final_q(h) - reference).norm();
  const double e2 = (final_q(h / 2) - reference).norm();
  const double e3 = (final_q(h / 4) - reference).norm();
  INFO("errors " << e1 << " " << e2 << " " << e3);
  // 2^4 = 16 per halving; at |omega| h <= 0.04 the next order changes the ratio by
  // a few percent, and the reference's own error (16^-2 of e3's) by less: 16 +- 15%.
  CHECK(e1 / e2 == Approx(16.0).epsilon(0.15));
  CHECK(e2 / e3 == Approx(16.0).epsilon(0.15));
}

}  // namespace
}  // namespace physim::rigid

namespace physim::rigid {
namespace {

TEST_CASE("heavy top on a pivot spring precesses at the analytic rate", "[rigid]") {
  // scenes/spinning_top.yaml: m = 1 kg, l = 0.2 m, I_3 = m r^2/2 = 0.005 kg m^2,
  // I_1 about the pivot = m (3 r^2 + h^2)/12 + m l^2, spin 400 rad/s, tilt 30 deg.
  const LoadedScene s = load(constraint_test::read_scene_file("spinning_top.yaml"));
  const auto out = run(s);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  const double m = 1.0, g = 9.81, l = 0.2, r = 0.1, h = 0.04, spin = 400.0;
  const double i3 = m * r * r / 2, i1 = m * (3 * r * r + h * h) / 12 + m * l * l;
  const double c = std::cos(std::numbers::pi / 6);
  // Two analytic limits: the gyroscopic rate m g l / (I_3 omega_3) (leading order
  // for a fast top released without precession, whose axis then nods in cusps),
  // and the slow steady precession at 30 deg, the smaller root of
  // I_1 cos(theta) W^2 - I_3 omega_3 W + m g l = 0. The mean rate lies between;
  // 1% beyond either covers the pivot spring's give (m g / k = 0.1 mm of 0.2 m).
  const double gyroscopic = m * g * l / (i3 * spin);
  const double steady = (i3 * spin - std::sqrt(std::pow(i3 * spin, 2) - 4 * i1 * m * g * l * c)) / (2 * i1 * c);
  double phase = 0.0, last = std::atan2(-0.1, 0.0), lowest = 1e9;
  for (const Sample& sample : out.samples) {
    const Vec3 x = ConstBodyView(s.model->layout, sample.y).x.col(0);
    const double angle = std::atan2(x.y(), x.x());
    double step = angle - last;
    if (step > std::numbers::pi) step -= 2 * std::numbers::pi;
    if (step < -std::numbers::pi) step += 2 * std::numbers::pi;
    phase += step;
    last = angle;
    lowest = std::min(lowest, x.z());
  }
  const double rate = phase / out.samples.back().t;
  INFO("mean precession " << rate << " rad/s; gyroscopic " << gyroscopic << ", steady " << steady);
  CHECK(rate > 0.99 * gyroscopic);
  CHECK(rate < 1.01 * steady);
  // It does not fall: the centre stays within 5 mm of its start height 1.1732 m
  // (the nutation's dip is about 2.4 mm).
  CHECK(lowest > 1.1732 - 0.005);
}

}  // namespace
}  // namespace physim::rigid
