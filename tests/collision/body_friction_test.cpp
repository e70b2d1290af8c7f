// Friction of rigid bodies against closed forms, under the impulse solver
// (collision/body_contact_solver.hpp: a face's friction as one patch at its
// centre with a twisting row, rolling and torsional friction) and xpbd
// (pbd/body_projector.hpp: static friction only inside the cone, dynamic
// friction in the velocity pass); and fast bodies against planes (the time of
// impact of a bounce).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "constraints/constraint_test_support.hpp"
#include "physim/collision/body_contact_solver.hpp"
#include "physim/collision/body_plane_contact.hpp"
#include "physim/rigid/quaternion.hpp"

namespace physim::collision {
namespace {

using constraint_test::load;
using constraint_test::run;
using constraint_test::Sample;

constexpr double kG = 9.81;

struct Slide {
  std::string integrator;  // rk4 (the impulse solver) or xpbd
  std::string shape, size;
  std::string orientation = "[1, 0, 0, 0]";
  double height = 0.0;  // [m] centre above the floor at rest
  bool diagonal = true;  // also slid along the diagonal (a capsule lying down would roll)
};

/// The solver line and the step the friction acts with: rk4 at dt; xpbd at
/// its substep dt / 4.
std::string solver_of(const std::string& integrator, double dt) {
  std::ostringstream s;
  s << "solver: {integrator: " << integrator << ", dt: " << dt << (integrator == "xpbd" ? ", substeps: 4" : "") << "}\n";
  return s.str();
}

/// A body resting on a floor of friction mu, launched along (cx, cy) at v0,
/// under gravity (gx, 0, -gz).
std::string slide_scene(const Slide& s, double mu, double v0, double cx, double cy, double duration, double dt,
                        double gx = 0.0, double gz = kG, double rolling = 0.0, double torsional = 0.0,
                        const std::string& spin = "[0, 0, 0]") {
  std::ostringstream y;
  y.precision(17);
  y << "duration: " << duration << "\ngravity: [" << gx << ", 0, " << -gz << "]\n" << solver_of(s.integrator, dt)
    << "output: {rate: 50}\n"
    << "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.0, friction: " << mu << "}\n"
    << "rigid_bodies:\n  - {name: b, shape: " << s.shape << ", size: " << s.size << ", mass: 1.0, position: [0, 0, "
    << s.height << "], orientation: " << s.orientation << ", velocity: [" << v0 * cx << ", " << v0 * cy
    << ", 0], angular_velocity: " << spin << ", rolling_friction: " << rolling
    << ", torsional_friction: " << torsional << "}\n";
  return y.str();
}

/// Yaw [rad] of body 0 at y: the turn about the vertical of its x axis.
double yaw_of(const Model& model, const VectorXd& y, const Eigen::Quaterniond& q0) {
  const Eigen::Quaterniond q = rigid::unit_quaternion(ConstBodyView(model.layout, y).q.col(0));
  const Vec3 a = (q0.conjugate() * q).toRotationMatrix().col(0);
  return std::atan2(a.y(), a.x());
}

Eigen::Quaterniond quaternion_of(const std::string& wxyz) {
  double w = 1, x = 0, y = 0, z = 0;
  std::sscanf(wxyz.c_str(), "[%lf, %lf, %lf, %lf]", &w, &x, &y, &z);
  return Eigen::Quaterniond(w, x, y, z).normalized();
}

// The shapes that slide without rolling: a cube, a tall box (h/w = 2.5 does not
// tip: mu h/2 < w/2 for mu = 0.3), a capsule lying along x (sliding along its
// axis), a cylinder standing on its end.
const Slide kSliders[] = {
    {"rk4", "box", "[0.2, 0.2, 0.2]", "[1, 0, 0, 0]", 0.1},
    {"rk4", "box", "[0.2, 0.2, 0.5]", "[1, 0, 0, 0]", 0.25},
    {"rk4", "capsule", "[0.05, 0.3]", "[0.7071067811865476, 0, 0.7071067811865476, 0]", 0.05, false},
    {"rk4", "cylinder", "[0.1, 0.2]", "[1, 0, 0, 0]", 0.1},
    {"xpbd", "box", "[0.2, 0.2, 0.2]", "[1, 0, 0, 0]", 0.1},
    {"xpbd", "box", "[0.2, 0.2, 0.5]", "[1, 0, 0, 0]", 0.25},
    {"xpbd", "cylinder", "[0.1, 0.2]", "[1, 0, 0, 0]", 0.1},
};

TEST_CASE("a sliding body stops at v0^2 / (2 mu g) along a face axis and the diagonal, without yaw",
          "[rigid][contact][friction]") {
  // v0 = 2 m/s, mu = 0.3: s = v0^2 / (2 mu g) = 0.6796 m, stopping at 0.68 s.
  // The discrete schemes: with a = mu g and the step h of the friction, the
  // impulse solver is symplectic Euler (v_k = v0 - k a h, x_k = x_{k-1} + h v_k),
  //   s = sum h v_k = v0^2/(2a) - v0 h/2 + a h^2 f (1 - f)/2,  f in [0, 1);
  // xpbd moves with the velocity before its velocity pass (x_k = x_{k-1} + h v_{k-1}),
  //   s = v0^2/(2a) + v0 h/2 - a h^2 f (1 - f)/2.
  // Checked: within the 0.5 % of v0^2/(2 mu g), and within 2 % of one
  // step's travel v0 h of the scheme's s (the first step starts without a
  // warm start and sets the normal impulse up; measured 0.7 %).
  // No yaw, no sideways drift: the twisting row holds the spin about the normal
  // at zero; what is left is rounding of the sweeps (measured below 1e-11 rad
  // and 1e-8 m): bars of 1e-7 rad and 1e-6 m, 5 and 4 orders below the 19 deg
  // and 2.8 cm the per-corner friction gave. xpbd's velocity pass is still per
  // point (16 Gauss-Seidel sweeps within a pair), whose residual turns a box
  // sliding diagonally by 2e-6 rad: its bar is 1e-5 rad.
  const double v0 = 2.0, mu = 0.3, dt = 2e-3;
  const double exact = v0 * v0 / (2 * mu * kG);
  for (const Slide& s : kSliders) {
    const double h = s.integrator == "xpbd" ? dt / 4 : dt;
    const double scheme = s.integrator == "xpbd" ? exact + 0.5 * v0 * h : exact - 0.5 * v0 * h;
    for (const bool diagonal : {false, true}) {
      if (diagonal && !s.diagonal) continue;
      const double c = diagonal ? std::sqrt(0.5) : 1.0;
      const auto scene = load(slide_scene(s, mu, v0, c, diagonal ? c : 0.0, 0.8, dt));
      const auto out = run(scene);
      REQUIRE(out.result.exit_code == ExitCode::kSuccess);
      const ConstBodyView end(scene.model->layout, out.samples.back().y);
      const Vec3 x = end.x.col(0);
      const double along = x.x() * c + x.y() * (diagonal ? c : 0.0);
      const double across = diagonal ? (x.x() - x.y()) * c : x.y();
      INFO(s.integrator << " " << s.shape << " " << s.size << (diagonal ? " diagonal" : " axis") << ": s = " << along
                        << " m, scheme " << scheme << ", exact " << exact << ", across " << across);
      CHECK(std::abs(along - exact) < 5e-3 * exact);
      CHECK(std::abs(along - scheme) < 0.02 * v0 * h);
      CHECK(std::abs(across) < 1e-6);
      const double yaw_bar = s.integrator == "xpbd" ? 1e-5 : 1e-7;
      CHECK(std::abs(yaw_of(*scene.model, out.samples.back().y, quaternion_of(s.orientation))) < yaw_bar);
      CHECK(end.P.col(0).norm() < 1e-9);  // stopped
    }
  }
}

TEST_CASE("a box on a slope sticks below tan theta = mu and slides above with g (sin - mu cos) t^2 / 2",
          "[rigid][contact][friction]") {
  // The 30 deg slope as the floor under gravity turned by 30 deg (the same
  // physics). tan 30 = 0.577: mu = 0.3 slides, a = g (sin 30 - mu cos 30);
  // over T = N h = 1 s the schemes give, with G = g sin 30,
  //   impulse (v_k = v_{k-1} + a h, x_k = x_{k-1} + h v_k): s = a T^2/2 (1 + h/T);
  //   xpbd (x_k = x_{k-1} + h (v_{k-1} + G h), then v_k = v_{k-1} + a h, substep h):
  //     s = a h^2 N (N - 1)/2 + G h^2 N = a T^2/2 (1 + (2G/a - 1) h/T);
  // checked to the 1 % of a T^2/2 and to 2 % of the scheme's
  // a h T/2 term. mu = 0.7 sticks: static
  // friction holds each step's tangential slip (a h^2 ~ 2e-5 m) to rounding;
  // bar 1e-6 m.
  const double theta = std::numbers::pi / 6, duration = 1.0, dt = 2e-3;
  const double gx = kG * std::sin(theta), gz = kG * std::cos(theta);
  for (const std::string integrator : {"rk4", "xpbd"}) {
    const Slide box{integrator, "box", "[0.3, 0.2, 0.1]", "[1, 0, 0, 0]", 0.05};
    const double h = integrator == "xpbd" ? dt / 4 : dt;
    {
      const double mu = 0.3, a = gx - mu * gz;
      const auto scene = load(slide_scene(box, mu, 0.0, 1.0, 0.0, duration, dt, gx, gz));
      const auto out = run(scene);
      REQUIRE(out.result.exit_code == ExitCode::kSuccess);
      const double s = ConstBodyView(scene.model->layout, out.samples.back().y).x(0, 0);
      const double closed = 0.5 * a * duration * duration;
      const double scheme = closed * (1.0 + (integrator == "xpbd" ? 2 * gx / a - 1 : 1.0) * h / duration);
      INFO(integrator << ": s = " << s << " m, closed form " << closed << ", scheme " << scheme);
      CHECK(std::abs(s - closed) < 0.01 * closed);
      CHECK(std::abs(s - scheme) < 0.02 * 0.5 * a * h * duration);
    }
    {
      const auto scene = load(slide_scene(box, 0.7, 0.0, 1.0, 0.0, duration, dt, gx, gz));
      const auto out = run(scene);
      REQUIRE(out.result.exit_code == ExitCode::kSuccess);
      const double s = ConstBodyView(scene.model->layout, out.samples.back().y).x(0, 0);
      INFO(integrator << ": stuck box moved " << s << " m");
      CHECK(std::abs(s) < 1e-6);
    }
  }
}

TEST_CASE("a sliding ball starts rolling at 5/7 v0 after 2 v0 / (7 mu g)", "[rigid][contact][friction]") {
  // A solid ball (I = 2/5 m R^2) launched without spin: friction mu m g slows
  // the centre (dv/dt = -mu g) and spins it up (dw/dt = 5 mu g / (2 R)) until
  // v = w R at t1 = 2 v0 / (7 mu g), v1 = 5/7 v0; then it rolls on. Checked
  // at T = 0.6 s > t1 = 0.194 s: v, w R to 0.5 %, and the distance
  // v0 t1 - mu g t1^2/2 + v1 (T - t1) to 0.5 %.
  const double v0 = 2.0, mu = 0.3, r = 0.1, duration = 0.6;
  for (const std::string integrator : {"rk4", "xpbd"}) {
    const Slide ball{integrator, "sphere", "0.1", "[1, 0, 0, 0]", r};
    const auto scene = load(slide_scene(ball, mu, v0, 1.0, 0.0, duration, 2e-3));
    const auto out = run(scene);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const ConstBodyView end(scene.model->layout, out.samples.back().y);
    const double t1 = 2 * v0 / (7 * mu * kG), v1 = 5.0 / 7.0 * v0;
    const double s = v0 * t1 - 0.5 * mu * kG * t1 * t1 + v1 * (duration - t1);
    const double omega = (scene.model->bodies.inv_inertia[0] * end.L.col(0)).y();
    INFO(integrator << ": v = " << end.P(0, 0) << ", w R = " << omega * r << ", x = " << end.x(0, 0));
    CHECK(end.P(0, 0) == Approx(v1).epsilon(5e-3));
    CHECK(omega * r == Approx(v1).epsilon(5e-3));
    CHECK(end.x(0, 0) == Approx(s).epsilon(5e-3));
  }
}

TEST_CASE("rolling friction decelerates a rolling ball at 5 mu_r g / (7 R)", "[rigid][contact][friction]") {
  // A solid ball rolling without slipping (v = w R) with a rolling torque
  // mu_r N opposing the roll: m dv/dt = -F, I dw/dt = F R - mu_r m g and
  // dv/dt = R dw/dt give F = m R mu_r g / (I / R + m R) ... i.e.
  //   dv/dt = -mu_r g R / (I/m + R^2) = -5 mu_r g / (7 R).
  // mu_r = 5 mm, R = 0.1 m: 0.3504 m/s^2; from v0 = 1 m/s, v(1 s) = 0.6496 m/s,
  // checked to 0.5 % (the friction needed, 5/7 mu_r / R m g = 0.036 m g, is
  // inside mu = 0.5). Without rolling friction the speed stays v0 (to 1e-9).
  const double v0 = 1.0, r = 0.1, mu_r = 5e-3, duration = 1.0;
  for (const double rolling : {0.0, mu_r}) {
    const Slide ball{"rk4", "sphere", "0.1", "[1, 0, 0, 0]", r};
    std::ostringstream spin;
    spin << "[0, " << v0 / r << ", 0]";
    const auto scene = load(slide_scene(ball, 0.5, v0, 1.0, 0.0, duration, 2e-3, 0.0, kG, rolling, 0.0, spin.str()));
    const auto out = run(scene);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const ConstBodyView end(scene.model->layout, out.samples.back().y);
    const double expected = v0 - 5 * rolling * kG / (7 * r) * duration;
    INFO("mu_r = " << rolling << ": v = " << end.P(0, 0) << ", expected " << expected);
    if (rolling == 0.0) {
      CHECK(std::abs(end.P(0, 0) - v0) < 1e-9);
    } else {
      CHECK(end.P(0, 0) == Approx(expected).epsilon(5e-3));
    }
  }
}

TEST_CASE("torsional friction stops a spinning ball at the rate mu_t m g / I", "[rigid][contact][friction]") {
  // A ball spinning about the vertical on a floor: the torque about the normal
  // is at most mu_t N = mu_t m g, so dw/dt = -mu_t m g / I = -5 mu_t g / (2 R^2).
  // mu_t = 2 mm, R = 0.1 m: 4.905 rad/s^2; w(1 s) = 10 - 4.905 = 5.095 rad/s to
  // 0.5 %; without torsional friction a point contact keeps the spin (to 1e-9).
  const double w0 = 10.0, r = 0.1, mu_t = 2e-3, duration = 1.0;
  for (const double torsional : {0.0, mu_t}) {
    const Slide ball{"rk4", "sphere", "0.1", "[1, 0, 0, 0]", r};
    std::ostringstream spin;
    spin << "[0, 0, " << w0 << "]";
    const auto scene = load(slide_scene(ball, 0.5, 0.0, 1.0, 0.0, duration, 2e-3, 0.0, kG, 0.0, torsional, spin.str()));
    const auto out = run(scene);
    REQUIRE(out.result.exit_code == ExitCode::kSuccess);
    const ConstBodyView end(scene.model->layout, out.samples.back().y);
    const double omega = (scene.model->bodies.inv_inertia[0] * end.L.col(0)).z();
    const double expected = w0 - 5 * torsional * kG / (2 * r * r) * duration;
    INFO("mu_t = " << torsional << ": w = " << omega << ", expected " << expected);
    if (torsional == 0.0) {
      CHECK(std::abs(omega - w0) < 1e-9);
    } else {
      CHECK(omega == Approx(expected).epsilon(5e-3));
    }
  }
}

/// Lowest point of body 0 (a sphere of radius size[0] or a box of size `size`)
/// above the floor z = 0 at y.
double lowest(const Model& model, const VectorXd& y) {
  std::array<Vec3, rigid::kMaxSupportPoints> support;
  const int n = support_points(model, y, 0, Vec3::UnitZ(), support.data());
  double low = 1e300;
  for (int k = 0; k < n; ++k) low = std::min(low, support[static_cast<std::size_t>(k)].z());
  return low;
}

TEST_CASE("fast bodies never show a sample inside the floor", "[rigid][contact]") {
  // A sphere and a box thrown at the floor at 20 and 60 m/s, straight down
  // and at 45 deg, e = 0, 0.5, 1, fixed steps of dt = 10 ms (one step moves up
  // to 0.6 m, three box sizes), under every integrator that takes bodies
  // (adaptive steps would sample from dense output across the floor: the
  // in-step contact events of issue #15 item 4). The
  // impulse solver's bound for a sample: a resting contact is left inside by at
  // most the slop kLinearSlop plus one step's fall g h^2/2 (which its position
  // iterations remove next step); a bounce leaves from its time of impact, so
  // it adds nothing. xpbd and pbd project contacts as hard constraints: the
  // same bound holds with their substep. Before the time of impact, a 50 m/s
  // sphere showed a sample 0.15 m inside.
  const double dt = 1e-2;
  const double bound = kLinearSlop + 0.5 * kG * dt * dt;
  for (const std::string integrator : {"euler", "midpoint", "rk4", "heun_euler", "bs32", "dopri5", "dop853", "pbd", "xpbd"}) {
    for (const std::string shape : {"sphere", "box"}) {
      for (const double e : {0.0, 0.5, 1.0}) {
        for (const double speed : {20.0, 60.0}) {
          for (const double angle : {90.0, 45.0}) {
            const double a = angle * std::numbers::pi / 180;
            std::ostringstream y;
            const bool embedded = integrator == "bs32" || integrator == "dopri5" || integrator == "dop853";
            y << "duration: 0.5\ngravity: [0, 0, -9.81]\nsolver: {integrator: " << integrator << ", dt: " << dt
              << (embedded ? ", adaptive: none" : "") << "}\noutput: {rate: 100}\n"
              << "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: " << e << ", friction: 0.3}\n"
              << "rigid_bodies:\n  - {name: b, shape: " << shape << ", size: "
              << (shape == "box" ? "[0.2, 0.3, 0.1]" : "0.1") << ", mass: 1.0, position: [0, 0, 1.0],"
              << " velocity: [" << speed * std::cos(a)
              << ", 0, " << -speed * std::sin(a) << "]}\n";
            const auto scene = load(y.str());
            const auto out = run(scene);
            REQUIRE(out.result.exit_code == ExitCode::kSuccess);
            double deepest = 0.0;
            for (const Sample& s : out.samples) deepest = std::max(deepest, -lowest(*scene.model, s.y));
            INFO(integrator << " " << shape << " e = " << e << " at " << speed << " m/s, " << angle
                            << " deg: deepest " << deepest << " m");
            CHECK(deepest <= bound);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace physim::collision

namespace physim::collision {
namespace {

/// Heights above the floor of body 0's centre at every sample: a `shape`
/// (sphere of radius 0.1 or a 0.2 m cube) of mass m dropped with its bottom
/// 1 m above a floor (e), everything moved by (D, D, D).
std::vector<double> drop_heights(const std::string& shape, double e, double mass, double offset, double duration) {
  std::ostringstream y;
  y.precision(17);
  y << "duration: " << duration << "\ngravity: [0, 0, -9.81]\nsolver: {integrator: rk4, dt: 1.0e-3}\n"
    << "output: {rate: 100}\nplanes:\n  - {point: [" << offset << ", " << offset << ", " << offset
    << "], normal: [0, 0, 1], restitution: " << e << ", friction: 0.3}\n"
    << "rigid_bodies:\n  - {name: b, shape: " << shape << ", size: " << (shape == "box" ? "[0.2, 0.2, 0.2]" : "0.1")
    << ", mass: " << mass << ", position: [" << offset << ", " << offset << ", " << offset + 1.1 << "]}\n";
  const auto scene = load(y.str());
  const auto out = run(scene);
  REQUIRE(out.result.exit_code == ExitCode::kSuccess);
  std::vector<double> heights;
  for (const Sample& s : out.samples) heights.push_back(ConstBodyView(scene.model->layout, s.y).x(2, 0) - offset);
  return heights;
}

TEST_CASE("a rigid sphere and box bounce down a Zeno series, the same for any mass", "[rigid][contact]") {
  // Dropped from h0 = 1 m (bottom above the floor) at h = 1 ms, e = 0, 0.5, 1.
  // Impact at t1 = sqrt(2 h0 / g) with v1 = g t1. First apex e^2 h0 above the
  // rest height: the bounce leaves at the time of impact with e times the
  // step-end speed, up to g h faster than v1, so the apex is high by up to
  // e^2 v1 g h / g + v1 h (sampling at 100 Hz misses the top by g (5 ms)^2 / 2):
  // bar 2 v1 h + 1.3e-4 m. Rest (e < 1) at t1 (1 + e) / (1 - e), minus what
  // the bounce threshold v_b = 0.05 m/s cuts off the series, at most
  // 2 v_b / (g (1 - e)), within a sample interval (10 ms); late by at most
  // the last landing's hover: an inelastic landing restarts the body from the
  // step's start, up to v h above the floor (v = v1 for e = 0, below v_b
  // otherwise), which it falls in sqrt(2 v h / g) (measured 40 ms at e = 0).
  // Masses 1e-9 and 1e9 kg: every impulse scales with the mass, so the heights
  // agree with 1 kg's to rounding (bar 1e-9 m). Offsets of 1 km and 1e6 m: the
  // coordinates round at 1.1e-13 and 1.2e-10 m, which decides where in the
  // resting band (the slop plus one step's fall g h^2/2, which the position
  // pass leaves) a body settles: measured g h^2/2 = 4.9e-6 m; bar the band.
  const double h0 = 1.0, g = 9.81, h = 1e-3, vb = kBodyBounceSpeed;
  const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1, duration = 3.0;
  for (const std::string shape : {"sphere", "box"}) {
    for (const double e : {0.0, 0.5, 1.0}) {
      const std::vector<double> ref = drop_heights(shape, e, 1.0, 0.0, duration);
      const double rest = ref.front() - h0;  // the centre's height at rest
      INFO(shape << ", e = " << e);
      if (e > 0.0) {
        double apex = 0.0;
        for (std::size_t k = 0; k < ref.size(); ++k) {
          const double t = 0.01 * static_cast<double>(k);
          if (t > t1 + 0.05 && t < t1 + 2 * e * v1 / g + 0.05) apex = std::max(apex, ref[k] - rest);
        }
        INFO("first apex " << apex << " m, expected " << e * e * h0);
        CHECK(std::abs(apex - e * e * h0) < 2 * v1 * h + 1.3e-4);
      }
      if (e < 1.0) {
        const double t_rest = t1 * (1 + e) / (1 - e);
        double settled = -1.0;
        for (std::size_t k = ref.size(); k-- > 0;) {
          if (std::abs(ref[k] - rest) > kLinearSlop + 0.5 * g * h * h) break;
          settled = 0.01 * static_cast<double>(k);
        }
        INFO("at rest from " << settled << " s, expected " << t_rest);
        CHECK(settled <= t_rest + std::sqrt(2 * (e == 0.0 ? v1 : vb) * h / g) + 0.01);
        CHECK(settled >= t_rest - 2 * vb / (g * (1 - e)) - 0.01);
      }
      for (const double mass : {1e-9, 1e9}) {
        const std::vector<double> other = drop_heights(shape, e, mass, 0.0, duration);
        REQUIRE(other.size() == ref.size());
        double worst = 0.0;
        for (std::size_t k = 0; k < ref.size(); ++k) worst = std::max(worst, std::abs(other[k] - ref[k]));
        INFO("mass " << mass << " kg: largest height difference " << worst << " m");
        CHECK(worst < 1e-9);
      }
      for (const double offset : {1e3, 1e6}) {
        const std::vector<double> other = drop_heights(shape, e, 1.0, offset, duration);
        REQUIRE(other.size() == ref.size());
        double worst = 0.0;
        for (std::size_t k = 0; k < ref.size(); ++k) worst = std::max(worst, std::abs(other[k] - ref[k]));
        INFO("offset " << offset << " m: largest height difference " << worst << " m");
        CHECK(worst < kLinearSlop + 0.5 * g * h * h);
      }
    }
  }
}

}  // namespace
}  // namespace physim::collision
