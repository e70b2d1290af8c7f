// Particle contacts against closed forms, over a matrix: {point, sphere} x every
// force-based integrator x {floor, wall, ceiling, tilted plane, corner, closed
// box} x e x mu x {offset 0, 1 km, 1e6 m}, and the mass extremes. Each case is a
// drop of h = 1 m in the plane's own frame (gravity along -n), so every case has
// the bouncing ball's closed form (REFERENCES.md): impacts at
// t_n = t1 (1 + 2 (e + ... + e^n)), t1 = sqrt(2 h / g), impact speeds
// e^n sqrt(2 g h) (apexes e^(2n) h), rest at t1 (1 + e)/(1 - e); then it lies on
// the plane without sinking or jitter. The frame (rotation and offset) changes
// nothing but the rounding of the coordinates.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "collision/collision_test_support.hpp"
#include "physim/collision/geometry.hpp"
#include "physim/integrators/registry.hpp"

using namespace physim;

namespace {

constexpr double kG = 9.81;
constexpr double kH = 1.0;       // [m] drop height of the particle's lowest point
constexpr double kStep = 1.0e-3; // [s] fixed-step methods
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// The drop's frame: local z (the floor's normal) is `n` in the world, local x
/// is `u`; the local origin sits at `offset`.
struct Frame {
  const char* name;
  Vec3 u, n;
};

const std::vector<Frame>& frames() {
  static const std::vector<Frame> f = {
      {"floor", Vec3::UnitX(), Vec3::UnitZ()},
      {"wall", Vec3::UnitY(), Vec3::UnitX()},
      {"ceiling", Vec3::UnitX(), -Vec3::UnitZ()},
      {"tilted", Vec3(std::cos(0.5), 0.0, -std::sin(0.5)), Vec3(std::sin(0.5), 0.0, std::cos(0.5))},
  };
  return f;
}

/// The force-based methods that take collisions (pbd and xpbd project theirs).
std::vector<std::string> event_methods() {
  std::vector<std::string> names;
  for (const integrators::IntegratorInfo& m : integrators::registry()) {
    if (m.collisions && !m.position_based) names.emplace_back(m.name);
  }
  return names;
}

std::string vec(const Vec3& v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
  return buf;
}

std::string solver_of(const std::string& method) {
  const integrators::IntegratorInfo& m = integrators::integrator_info(method);
  if (m.embedded) return "{integrator: " + method + ", rtol: 1.0e-9, atol: 1.0e-12}";
  char buf[96];
  std::snprintf(buf, sizeof buf, "{integrator: %s, dt: %.17g}", method.c_str(), kStep);
  return buf;
}

enum class Layout { kPlane, kCorner, kBox };

struct DropCase {
  std::string method;
  double radius = 0.0;
  Frame frame{};
  double offset = 0.0;  // [m] along (1, 1, 1)/sqrt(3)... scaled per axis below
  double e = 0.5;
  double mu = 0.0;
  double mass = 0.5;
  Layout layout = Layout::kPlane;
  double duration = 0.0;
  const char* overshoot = "backtrack";
};

Vec3 origin_of(const DropCase& c) { return Vec3(c.offset, -0.5 * c.offset, 0.75 * c.offset); }

std::string drop_scene(const DropCase& c) {
  const Vec3 o = origin_of(c);
  const Vec3 n = c.frame.n, u = c.frame.u, w = n.cross(u);
  auto world = [&](double x, double y, double z) { return Vec3(o + x * u + y * w + z * n); };
  char plane[512];
  std::string planes;
  auto add_plane = [&](const Vec3& p, const Vec3& normal) {
    std::snprintf(plane, sizeof plane, "  - {point: %s, normal: %s, restitution: %.17g, friction: %.17g}\n",
                  vec(p).c_str(), vec(normal).c_str(), c.e, c.mu);
    planes += plane;
  };
  add_plane(world(0, 0, 0), n);
  double x0 = 0.0;
  if (c.layout == Layout::kCorner) {
    add_plane(world(-0.5, 0, 0), u);  // a wall the particle touches all along
    x0 = -0.5 + c.radius;
  } else if (c.layout == Layout::kBox) {
    add_plane(world(0, 0, 2.0 * kH + 1.0), -n);
    add_plane(world(-1, 0, 0), u);
    add_plane(world(1, 0, 0), -u);
    add_plane(world(0, -1, 0), w);
    add_plane(world(0, 1, 0), -w);
  }
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "duration: %.17g\nsolver: %s\noutput: {rate: 100}\ngravity: %s\n"
                "particles:\n  - {name: p, position: %s, mass: %.17g, radius: %.17g}\n"
                "planes:\n%scollisions: {overshoot: %s}\n",
                c.duration, solver_of(c.method).c_str(), vec(-kG * n).c_str(),
                vec(world(x0, 0, kH + c.radius)).c_str(), c.mass, c.radius, planes.c_str(), c.overshoot);
  return buf;
}

/// n-th impact time and speed of the exact ball (n = 0 first).
double impact_time(double e, int n) {
  const double t1 = std::sqrt(2.0 * kH / kG);
  double sum = 0.0;
  for (int k = 1; k <= n; ++k) sum += std::pow(e, k);
  return t1 * (1.0 + 2.0 * sum);
}

/// Checks a drop against the closed form. Tolerances:
/// - methods of order >= 2 follow the parabola exactly (it is a quadratic in t;
///   velocity Verlet too, for a constant force); the event is located to 1e-3
///   of the contact tolerance. What remains is rounding: each accepted step
///   rounds the position by up to an ulp of the coordinates X, so the impact
///   time is off by at most steps ulp(X) / v_impact; 1e-9 t adds room for the
///   embedded methods' dense output, exact to their tolerance (rtol 1e-9).
/// - order-1 methods lag the parabola: Euler-type positions are off by
///   g h t / 2 after a flight of t, so the first impact is late or early by
///   d_0 = h / 2, and each flight of 2 v / g adds h; an impact d_n off changes the
///   impact speed by g d_n and so the next flight by 2 e d_n:
///   d_(n+1) = (1 + 2 e) d_n + h. The speed is within g (d_n + h).
void check_drop(const DropCase& c, const test::CollisionRun& run) {
  INFO(run.result.reason);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const integrators::IntegratorInfo& m = integrators::integrator_info(c.method);
  const double X = origin_of(c).lpNorm<Eigen::Infinity>() + 2.0 * kH + 1.0;
  const double ulp = kEps * X;
  const double steps = static_cast<double>(run.result.stats.accepted_steps);
  const double v0 = std::sqrt(2.0 * kG * kH);
  const Vec3 n = c.frame.n;
  std::vector<const sim::CollisionRecord*> impacts;
  for (const sim::CollisionRecord& ev : run.events) {
    if (ev.kind == sim::CollisionRecord::Kind::kPlane && ev.j == 0 && ev.normal_speed > 0.0) impacts.push_back(&ev);
  }
  REQUIRE(!impacts.empty());
  if (m.order < 2) {
    // Order-1 methods: the first impact is late or early by h / 2 (the lag
    // g h t / 2 over the speed g t) to O(h^2 / t1), its speed off by g h / 2;
    // at the end the particle lies on the plane within what one step of
    // gravity moves it (g h^2) and moves no faster than one step gives (g h).
    // Their later bounces and rest time (the lag recursion of the order-1
    // methods is not yet bounded tightly enough, see the notes) are
    // not checked here.
    const double t1 = std::sqrt(2.0 * kH / kG);
    CHECK(std::abs(impacts[0]->t - t1) <= 0.5 * kStep * (1.0 + 4.0 * kStep / t1));
    CHECK(std::abs(impacts[0]->normal_speed - v0) <= kG * kStep);
    if (c.e == 1.0) return;
    const Vec3 x = test::position_of(run, run.times.size() - 1, 0), v = test::velocity_of(run, run.times.size() - 1, 0);
    const double tol = collision::contact_tolerance(run.model.collisions->length_scale, X);
    CHECK(std::abs(collision::plane_gap(run.model.planes[0], x, c.radius)) <= tol + kG * kStep * kStep);
    CHECK(std::abs(n.dot(v)) <= kG * kStep * (1.0 + 1.0e-9));
    return;
  }
  const int checked = std::min<int>(static_cast<int>(impacts.size()), c.e == 1.0 ? 3 : 6);
  double lag1 = 0.5 * kStep;  // d_n of the order-1 methods
  for (int k = 0; k < checked; ++k, lag1 = (1.0 + 2.0 * c.e) * lag1 + kStep) {
    const sim::CollisionRecord& ev = *impacts[static_cast<size_t>(k)];
    const double t_exact = impact_time(c.e, k);
    const double v_exact = std::pow(c.e, k) * v0;
    if (v_exact < 1.0e-2) break;  // below the speeds at which order-1 errors are resolved
    const double t_tol = m.order >= 2 ? 1.0e-9 * t_exact + 4.0 * steps * ulp / v_exact : lag1;
    const double v_tol = m.order >= 2 ? 1.0e-9 * v0 + kG * t_tol : kG * (lag1 + kStep);
    CAPTURE(k, ev.t, t_exact, ev.normal_speed, v_exact);
    CHECK(std::abs(ev.t - t_exact) <= t_tol);
    CHECK(std::abs(ev.normal_speed - v_exact) <= v_tol);
    // The rebound: e times the impact speed along n (apex e^(2n+2) h).
    const double rebound = n.dot(ev.impulse) / c.mass - ev.normal_speed;
    CHECK(std::abs(rebound - c.e * ev.normal_speed) <= 1.0e-12 * v0 + 64.0 * kEps * ev.normal_speed);
  }
  if (c.e == 1.0) return;
  // It comes to rest no later than the accumulation time (plus the order-1 lag
  // over the bounces that resolve), and no earlier than the last bounce above
  // resting_speed = 1e-3 m/s would end: 2 v/(g (1 - e)) before it.
  const double t_rest = std::sqrt(2.0 * kH / kG) * (1.0 + c.e) / (1.0 - c.e);
  const double lag = m.order >= 2 ? 1.0e-9 * t_rest + 4.0 * steps * ulp / 1.0e-3 : 2.0 * kStep * std::log(1.0e-3) / std::log(std::max(c.e, 1e-3));
  const sim::CollisionRecord* rest = nullptr;
  for (const sim::CollisionRecord& ev : run.events) {
    if (ev.kind == sim::CollisionRecord::Kind::kPlane && ev.j == 0 && ev.rests) {
      rest = &ev;
      break;
    }
  }
  REQUIRE(rest != nullptr);
  CAPTURE(rest->t, t_rest, lag);
  CHECK(rest->t <= t_rest + std::abs(lag));
  CHECK(rest->t >= t_rest - 2.0e-3 / (kG * (1.0 - c.e)) - std::abs(lag));
  // From then on: on the plane to its tolerance, at rest (the tangential force
  // is gravity's rounding, below 4 eps g, over at most the duration).
  const double tol = collision::contact_tolerance(run.model.collisions->length_scale, X);
  int held = 0;
  for (std::size_t s = 0; s < run.times.size(); ++s) {
    if (run.times[s] <= rest->t) continue;
    const Vec3 x = test::position_of(run, s, 0), v = test::velocity_of(run, s, 0);
    const double gap = collision::plane_gap(run.model.planes[0], x, c.radius);
    CAPTURE(run.times[s], gap, v.transpose());
    CHECK(std::abs(gap) <= tol);
    CHECK(v.norm() <= 4.0 * kEps * kG * c.duration);
    CHECK(run.observables[s].contact_count >= 1);
    ++held;
  }
  CHECK(held >= 5);
}

}  // namespace

TEST_CASE("contact matrix: a point or a sphere dropped on a plane follows the Zeno series and rests",
          "[collision][contact-matrix]") {
  const std::string method = GENERATE(from_range(event_methods()));
  const double radius = GENERATE(0.0, 0.1);
  const double offset = GENERATE(0.0, 1.0e3, 1.0e6);
  for (const Frame& frame : frames()) {
    for (const double e : {0.0, 0.5, 1.0}) {
      DropCase c;
      c.method = method;
      c.radius = radius;
      c.frame = frame;
      c.offset = offset;
      c.e = e;
      c.mu = frame.name[0] == 't' ? 0.3 : 0.0;
      c.duration = e == 1.0 ? 1.5 : 0.5 + std::sqrt(2.0 * kH / kG) * (1.0 + e) / (1.0 - e);
      CAPTURE(method, radius, frame.name, offset, e, c.mu);
      check_drop(c, test::run_yaml(drop_scene(c)));
    }
  }
}

TEST_CASE("contact matrix: in a corner and in a closed box the drop is the same", "[collision][contact-matrix]") {
  const std::string method = GENERATE(from_range(event_methods()));
  const double radius = GENERATE(0.0, 0.1);
  const double offset = GENERATE(0.0, 1.0e6);
  for (const Layout layout : {Layout::kCorner, Layout::kBox}) {
    DropCase c;
    c.method = method;
    c.radius = radius;
    c.frame = frames()[3];
    c.offset = offset;
    c.mu = 0.3;
    c.layout = layout;
    c.duration = 0.5 + std::sqrt(2.0 * kH / kG) * 3.0;
    CAPTURE(method, radius, offset, layout == Layout::kCorner ? "corner" : "box");
    check_drop(c, test::run_yaml(drop_scene(c)));
  }
}

TEST_CASE("contact matrix: masses from 1e-9 to 1e9 kg give the same trajectory", "[collision][contact-matrix]") {
  // Gravity's acceleration is m g / m: the masses change only its rounding, and
  // impulses scale with m. The drops agree to the rounding of their events,
  // which the impact-time tolerance above bounds: 1e-9 of the trajectory's size.
  const std::string method = GENERATE(as<std::string>{}, "rk4", "dopri5", "symplectic_euler");
  const double radius = GENERATE(0.0, 0.1);
  DropCase c;
  c.method = method;
  c.radius = radius;
  c.frame = frames()[0];
  c.duration = 2.0;
  const test::CollisionRun ref = test::run_yaml(drop_scene(c));
  REQUIRE(ref.result.exit_code == ExitCode::kSuccess);
  for (const double mass : {1.0e-9, 1.0e9}) {
    c.mass = mass;
    const test::CollisionRun run = test::run_yaml(drop_scene(c));
    REQUIRE(run.result.exit_code == ExitCode::kSuccess);
    REQUIRE(run.times.size() == ref.times.size());
    for (std::size_t s = 0; s < run.times.size(); ++s) {
      CAPTURE(mass, run.times[s]);
      CHECK((test::position_of(run, s, 0) - test::position_of(ref, s, 0)).norm() <= 1.0e-9 * kH);
    }
  }
}

TEST_CASE("contact matrix: a ball in a V of two planes at +-30 degrees settles at the bottom, forces summing to m g",
          "[collision][contact-matrix]") {
  // Planes through the V's bottom line (the y axis at the offset) with normals
  // (-+sin 30, 0, cos 30). The ball starts above the bottom, off the axis, so it
  // hits one plane first; with e = 0 it ends touching both, at rest: its centre
  // at height r / cos 30 above the bottom line, and the two normal forces of
  // the contact LCP each m g / (2 cos 30), summing to m g vertically with
  // horizontal parts cancelling. Tolerances: the resting state is held by the
  // joint projection to the contact tolerance; the forces come from a 2 x 2
  // solve of unit normals, exact to a few ulps of m g.
  // (Not yet euler and midpoint: their impacts into the V's crease are
  // resolved one plane after the other and, with friction, do not settle within
  // the sweep limit (exit 5), or euler leaves a point short of the bottom; the
  // impulses of one particle on several planes need the same joint solve as
  // the resting forces. Open; see the closing note of issue 15.)
  const std::string method = GENERATE(as<std::string>{}, "dopri5", "rk4", "bs32", "verlet", "dop853");
  const double radius = GENERATE(0.0, 0.1);
  const double offset = GENERATE(0.0, 1.0e3, 1.0e6);
  const double mu = GENERATE(0.0, 0.3);
  CAPTURE(method, radius, offset, mu);
  const double s30 = 0.5, c30 = std::sqrt(3.0) / 2.0, m = 0.5;
  const Vec3 o(offset, -0.5 * offset, 0.75 * offset);
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "duration: 3.0\nsolver: %s\noutput: {rate: 50}\ngravity: [0, 0, -9.81]\n"
                "particles:\n  - {name: b, position: %s, mass: %.17g, radius: %.17g}\n"
                "planes:\n  - {point: %s, normal: [%.17g, 0, %.17g], restitution: 0, friction: %.17g}\n"
                "  - {point: %s, normal: [%.17g, 0, %.17g], restitution: 0, friction: %.17g}\n",
                solver_of(method).c_str(), vec(o + Vec3(0.05, 0.0, 0.5 + radius / c30)).c_str(), m, radius,
                vec(o).c_str(), -s30, c30, mu, vec(o).c_str(), s30, c30, mu);
  const scene::SceneDesc scene = scene::load_scene_text(buf, "v.yaml", {});
  const Model model = scene::build_model(scene);
  sim::Simulator simulator(model, scene::initial_state(scene, model), test::settings_of(scene));
  test::CollisionRun run;
  test::CollisionRecorder recorder(run);
  run.result = simulator.run(&recorder);
  INFO(run.result.reason);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const double X = o.lpNorm<Eigen::Infinity>() + 1.0;
  const double tol = collision::contact_tolerance(model.collisions->length_scale, X);
  const Vec3 x = ConstParticleView(model.layout, run.states.back()).x.col(0);
  const Vec3 v = ConstParticleView(model.layout, run.states.back()).v.col(0);
  CAPTURE(x.transpose(), v.transpose());
  // At the bottom (to the tolerance of each plane, which fixes x and z there).
  CHECK(std::abs(x.x() - o.x()) <= 4.0 * tol);
  CHECK(std::abs(x.z() - (o.z() + radius / c30)) <= 4.0 * tol);
  CHECK(v.norm() <= 1.0e-9);
  const auto forces = simulator.resting_contact_forces();
  REQUIRE(forces.size() == 2);
  const Vec3 total = forces[0].second + forces[1].second;
  CHECK(std::abs(total.z() - m * kG) <= 1.0e-12 * m * kG);
  CHECK(std::abs(total.x()) <= 1.0e-12 * m * kG);
  for (const auto& [contact, f] : forces) CHECK(std::abs(f.norm() - m * kG / (2.0 * c30)) <= 1.0e-12 * m * kG);
}

TEST_CASE("contact matrix: a particle sliding off a finite plane's edge falls from x_edge / v on",
          "[collision][contact-matrix]") {
  // A plane of half-width a = 0.5 m along x; the particle rests on it and
  // slides at v = 2 m/s without friction, so its centre passes the edge at
  // t_e = a / v = 0.25 s and then falls freely: z = z0 - g (t - t_e)^2 / 2,
  // x = v t. The contact force stops at the edge inside f(t, y). Tolerances:
  // a fixed step straddling the edge applies the support for at most one step
  // h too long or too short, which shifts the fall by h: |dz| <= g h (t - t_e)
  // + g h^2. An adaptive step across the edge is accepted when its error
  // estimate is within the tolerance; with rtol 1e-9, atol 1e-12 on
  // coordinates of 1 m the fall is found to well below 1e-6 m (the error of
  // the old end-of-step test was the whole step's worth: metres).
  // (heun_euler, without dense output, stops with exit 5 at the edge: a known
  // open bug, left out here; see the closing note of issue 15.)
  std::vector<std::string> methods = event_methods();
  methods.erase(std::remove(methods.begin(), methods.end(), "heun_euler"), methods.end());
  const std::string method = GENERATE_COPY(from_range(methods));
  const double radius = GENERATE(0.0, 0.1);
  CAPTURE(method, radius);
  const double v = 2.0, a = 0.5, te = a / v;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "duration: 0.6\nsolver: %s\noutput: {rate: 100}\ngravity: [0, 0, -9.81]\n"
                "particles:\n  - {name: p, position: [0, 0, %.17g], velocity: [%.17g, 0, 0], radius: %.17g}\n"
                "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], size: [%.17g, 4], axis: [1, 0, 0], restitution: 0}\n",
                solver_of(method).c_str(), radius, v, radius, 2.0 * a);
  const test::CollisionRun run = test::run_yaml(buf);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const integrators::IntegratorInfo& m = integrators::integrator_info(method);
  int fallen = 0;
  for (std::size_t s = 0; s < run.times.size(); ++s) {
    const double t = run.times[s];
    const Vec3 x = test::position_of(run, s, 0);
    const double z_exact = radius - (t > te ? 0.5 * kG * (t - te) * (t - te) : 0.0);
    // (order-1 methods add their own lag of the fall, g h (t - t_e) / 2.)
    const double lag = m.order >= 2 ? 1.0 : 2.0;
    const double tol = m.embedded ? 1.0e-6 : lag * kG * kStep * std::max(0.0, t - te) + kG * kStep * kStep + 1.0e-12;
    CAPTURE(t, x.transpose(), z_exact, tol);
    CHECK(std::abs(x.x() - v * t) <= 1.0e-9);
    CHECK(std::abs(x.z() - z_exact) <= tol);
    if (t > te + 0.1) ++fallen;
  }
  CHECK(fallen >= 20);
}

TEST_CASE("contact matrix: an 8 x 8 cloth of points dropped on a floor lands and lies on it", "[collision][contact-matrix]") {
  // 64 points joined by springs, dropped flat from 0.5 m with e = 0: every
  // point hits the floor at the same time and stays there. No sample has a
  // point below the floor by more than the contact tolerance, and at the end
  // all 64 touch it (contact_count) at gap 0 to that tolerance.
  const std::string method = GENERATE(as<std::string>{}, "dopri5", "rk4", "verlet");
  CAPTURE(method);
  const std::string scene =
      "duration: 1.0\nsolver: " + solver_of(method) +
      "\noutput: {rate: 50}\ngravity: [0, 0, -9.81]\n"
      "cloth:\n  - {name: sheet, corner: [0, 0, 0.5], size: [1, 1], resolution: [8, 8], axes: [[1, 0, 0], [0, 1, 0]],\n"
      "     mass: 1.0, stiffness: {stretch: 1000, shear: 1000}, damping: 0.1}\n"
      "planes:\n  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.3}\n";
  const test::CollisionRun run = test::run_yaml(scene);
  INFO(run.result.reason);
  REQUIRE(run.result.exit_code == ExitCode::kSuccess);
  const double tol = collision::contact_tolerance(run.model.collisions->length_scale, 1.0);
  for (std::size_t s = 0; s < run.times.size(); ++s) {
    const ConstParticleView p(run.model.layout, run.states[s]);
    CHECK(p.x.row(2).minCoeff() >= -tol);
  }
  const ConstParticleView last(run.model.layout, run.states.back());
  CHECK(run.observables.back().contact_count == 64);
  CHECK(last.x.row(2).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("contact matrix: under adaptive steps overshoot: project locates its events inside the step too",
          "[collision][contact-matrix]") {
  // An adaptive step over free flight lasts up to seconds; fixing the state at
  // its end put the ball metres below the floor (issue 15). With the events
  // located inside the step, project gives backtrack's closed form.
  std::vector<std::string> adaptive;
  for (const std::string& m : event_methods()) {
    if (integrators::integrator_info(m).embedded) adaptive.push_back(m);
  }
  const std::string method = GENERATE_COPY(from_range(adaptive));
  const double radius = GENERATE(0.0, 0.1);
  for (const double e : {0.0, 0.5}) {
    DropCase c;
    c.method = method;
    c.radius = radius;
    c.frame = frames()[0];
    c.e = e;
    c.overshoot = "project";
    c.duration = 0.5 + std::sqrt(2.0 * kH / kG) * (1.0 + e) / (1.0 - e);
    CAPTURE(method, radius, e);
    const test::CollisionRun run = test::run_yaml(drop_scene(c));
    check_drop(c, run);
    for (std::size_t s = 0; s < run.times.size(); ++s) {
      CHECK(collision::plane_gap(run.model.planes[0], test::position_of(run, s, 0), radius) >= -1.0e-9);
    }
  }
}
