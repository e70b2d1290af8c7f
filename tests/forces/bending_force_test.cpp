// Cloth bending (forces/bending_force.hpp, pbd/bending_projector.hpp) against
// truth: rigid-motion invariance, the closed-form small-angle ratio of the two
// models, the dihedral angle's gradient by central differences, the plate
// energy of a cylindrical bend on the generator's grid (and its 3x anisotropy),
// XPBD's projection equal to the implicit step, and a clamped strip's static
// deflection against the discrete beam and Euler-Bernoulli.
// (The force = -grad U and Jacobian checks of both kinds are rows of
// tests/dynamics/force_kinds_test.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "physim/forces/bending_force.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/generators.hpp"
#include "physim/scene/scene_loader.hpp"
#include "physim/sim/simulator.hpp"

namespace physim {
namespace {

/// A flat, scalene hinge in the xy-plane: edge (0,0)-(1.3,0), wings above and below.
Matrix3Xd flat_hinge() {
  Matrix3Xd x(3, 4);
  x.col(0) = Vec3(0.0, 0.0, 0.0);
  x.col(1) = Vec3(1.3, 0.0, 0.0);
  x.col(2) = Vec3(0.4, 0.9, 0.0);
  x.col(3) = Vec3(0.95, -0.6, 0.0);
  return x;
}

HingeSet one_hinge(const Matrix3Xd& rest, double stiffness) {
  HingeSet set;
  forces::add_hinge(set, {0, 1, 2, 3}, stiffness, rest);
  return set;
}

/// Rotates wing p3 of `x` by `theta` about the edge line p0-p1.
Matrix3Xd fold_wing(Matrix3Xd x, double theta) {
  const Vec3 axis = (x.col(1) - x.col(0)).normalized();
  const Eigen::AngleAxisd rotation(theta, axis);
  x.col(3) = x.col(0) + rotation * Vec3(x.col(3) - x.col(0));
  return x;
}

Matrix3Xd forces_of(bool dihedral, const HingeSet& set, const Matrix3Xd& x) {
  Matrix3Xd f = Matrix3Xd::Zero(3, x.cols());
  if (dihedral) {
    forces::accumulate_dihedral_bending(set, x, f);
  } else {
    forces::accumulate_isometric_bending(set, x, f);
  }
  return f;
}

double energy_of(bool dihedral, const HingeSet& set, const Matrix3Xd& x) {
  return dihedral ? forces::dihedral_bending_potential(set, x) : forces::isometric_bending_potential(set, x);
}

}  // namespace

TEST_CASE("bending: energy and forces are invariant to rigid motion", "[forces][bending]") {
  const HingeSet set = one_hinge(flat_hinge(), 0.7);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix3Xd x = fold_wing(flat_hinge(), 0.8);
  for (Index c = 0; c < 4; ++c) x.col(c) += 0.1 * Vec3(u(rng), u(rng), u(rng));  // a general shape
  const Eigen::Matrix3d r = Eigen::AngleAxisd(2.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vec3 t(4.0, -2.5, 7.0);
  const Matrix3Xd moved = (r * x).colwise() + t;
  for (const bool dihedral : {true, false}) {
    CAPTURE(dihedral);
    const double e = energy_of(dihedral, set, x), e_moved = energy_of(dihedral, set, moved);
    REQUIRE(e > 1.0e-3);  // a real bend, so that the comparison means something
    // Round-off: a few ulps of the coordinates (|x| <= 8) in each term of O(1) size.
    CHECK(std::abs(e_moved - e) <= 1.0e-13 * 8.0 * (1.0 + e) * 10.0);
    const Matrix3Xd f = forces_of(dihedral, set, x), f_moved = forces_of(dihedral, set, moved);
    CHECK((f_moved - r * f).cwiseAbs().maxCoeff() <= 1.0e-12 * (1.0 + f.cwiseAbs().maxCoeff()));
    // Translation and rotation do no work: the net force and torque vanish.
    CHECK(f.rowwise().sum().norm() <= 1.0e-13 * (1.0 + f.cwiseAbs().maxCoeff()));
    Vec3 torque = Vec3::Zero();
    for (Index c = 0; c < 4; ++c) torque += Vec3(x.col(c)).cross(Vec3(f.col(c)));
    CHECK(torque.norm() <= 1.0e-12 * (1.0 + f.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("bending: dihedral and isometric agree for small angles, E_iso/E_dih = (2 sin(theta/2)/theta)^2",
          "[forces][bending]") {
  // Folding one wing by theta about the edge: theta is measured exactly, so
  // E_dih = (k/2) w theta^2; the wing moves by 2 h3 sin(theta/2) and |K_3| = |e|/h3,
  // so |C| = 2 |e| sin(theta/2) and E_iso = (k / (2 A)) 4 |e|^2 sin^2(theta/2): the
  // ratio is (2 sin(theta/2)/theta)^2 = 1 - theta^2/12 + ..., exactly, for any flat hinge.
  const double k = 0.7;
  const HingeSet set = one_hinge(flat_hinge(), k);
  const double w = set.weight[0];
  CHECK(w == Approx(1.3 * 1.3 / (0.5 * 1.3 * 0.9 + 0.5 * 1.3 * 0.6)).epsilon(1e-15));
  for (const double theta : {1.0e-3, 0.1, 0.5, 1.5}) {
    CAPTURE(theta);
    const Matrix3Xd x = fold_wing(flat_hinge(), theta);
    const double e_dih = forces::dihedral_bending_potential(set, x);
    const double e_iso = forces::isometric_bending_potential(set, x);
    CHECK(e_dih == Approx(0.5 * k * w * theta * theta).epsilon(1e-12));
    const double ratio = std::pow(2.0 * std::sin(0.5 * theta) / theta, 2);
    CHECK(e_iso / e_dih == Approx(ratio).epsilon(1e-12));
  }
}

TEST_CASE("bending: the dihedral angle's gradient is its central difference", "[forces][bending]") {
  Matrix3Xd x = fold_wing(flat_hinge(), -0.9);
  x.col(2) += Vec3(0.05, -0.1, 0.3);
  std::array<Vec3, 4> p{x.col(0), x.col(1), x.col(2), x.col(3)};
  double theta = 0.0;
  std::array<Vec3, 4> gradient;
  REQUIRE(forces::dihedral_angle(p, theta, &gradient));
  // Central differences: error h^2 |theta'''| / 6 with |theta'''| ~ 1/h3^3 ~ 10 for
  // this hinge, and 1e-16/h of round-off: both below 1e-9 at h = 1e-6.
  const double h = 1.0e-6;
  for (std::size_t i = 0; i < 4; ++i) {
    for (Index c = 0; c < 3; ++c) {
      std::array<Vec3, 4> plus = p, minus = p;
      plus[i][c] += h;
      minus[i][c] -= h;
      double tp = 0.0, tm = 0.0;
      forces::dihedral_angle(plus, tp, nullptr);
      forces::dihedral_angle(minus, tm, nullptr);
      CAPTURE(i, c);
      CHECK(std::abs((tp - tm) / (2.0 * h) - gradient[i][c]) <= 1.0e-8);
    }
  }
  // A collapsed wing: no angle, no force.
  p[3] = p[0] + 0.5 * (p[1] - p[0]);
  CHECK_FALSE(forces::dihedral_angle(p, theta, &gradient));
  CHECK(theta == 0.0);
}

namespace {

/// The generator's cloth (nu x nv, cells s_u x s_v) with its hinges, mapped
/// onto a cylinder of curvature kappa whose axis runs along `axis` in the
/// sheet's plane: the in-plane coordinate across the axis becomes arc length.
struct BentSheet {
  HingeSet hinges;
  Matrix3Xd x;
};
BentSheet bent_sheet(int nu, int nv, double su, double sv, bool dihedral, double kappa, const Vec3& axis) {
  scene::ClothSpec spec;
  spec.name = "s";
  spec.size = {su * (nu - 1), sv * (nv - 1)};
  spec.resolution = {nu, nv};
  spec.stretch = 1.0;
  spec.bending_model = dihedral ? scene::BendingModel::kDihedral : scene::BendingModel::kIsometric;
  spec.bending_stiffness = 1.0;
  scene::Generated g;
  scene::generate_cloth(spec, 0, g);
  const Index n = static_cast<Index>(g.particles.size());
  Matrix3Xd rest(3, n), x(3, n);
  const Vec3 across = Vec3::UnitZ().cross(axis);
  for (Index i = 0; i < n; ++i) {
    const Vec3 p = g.particles[static_cast<std::size_t>(i)].position;
    rest.col(i) = p;
    const double s = across.dot(p), along = axis.dot(p);
    x.col(i) = along * axis + std::sin(kappa * s) / kappa * across + (1.0 - std::cos(kappa * s)) / kappa * Vec3::UnitZ();
  }
  BentSheet out;
  for (const scene::HingeDesc& h : g.hinges) forces::add_hinge(out.hinges, h.particles, h.stiffness, rest);
  out.x = x;
  // Interior edges of an nu x nv grid: (nu-2)(nv-1) along v, (nu-1)(nv-2) along u, (nu-1)(nv-1) diagonals.
  REQUIRE(out.hinges.size() == (nu - 2) * (nv - 1) + (nu - 1) * (nv - 2) + (nu - 1) * (nv - 1));
  return out;
}

}  // namespace

TEST_CASE("bending: a cylindrical bend of the generator's grid stores the plate energy (k/2) kappa^2 A",
          "[forces][bending]") {
  const int nu = 7, nv = 5;
  const double su = 0.03, sv = 0.02;
  SECTION("about the grid's v axis, exactly") {
    // Only the v-edges of the interior columns fold, each by exactly kappa s_u
    // (points on the circle at arc spacing s_u); the other hinges stay flat (an
    // affine image of their rest, which both models map to zero). So
    // E_dih = (k/2) (s_v/s_u) (kappa s_u)^2 per hinge = (k/2) kappa^2 s_u s_v each,
    // and E_iso is that times (2 sin(phi/2)/phi)^4, phi = kappa s_u: the symmetric
    // fold's (2 sin(phi/2)/phi)^2 of the test above, once more because the wings'
    // chords shorten from s_u to (2/kappa) sin(phi/2) on the circle.
    const double kappa = 3.0;
    const double expected = 0.5 * kappa * kappa * su * sv * (nu - 2) * (nv - 1);
    const BentSheet d = bent_sheet(nu, nv, su, sv, true, kappa, Vec3::UnitY());
    CHECK(forces::dihedral_bending_potential(d.hinges, d.x) == Approx(expected).epsilon(1e-12));
    const BentSheet i = bent_sheet(nu, nv, su, sv, false, kappa, Vec3::UnitY());
    const double ratio = std::pow(2.0 * std::sin(0.5 * kappa * su) / (kappa * su), 4);
    CHECK(forces::isometric_bending_potential(i.hinges, i.x) == Approx(expected * ratio).epsilon(1e-12));
  }
  SECTION("about the cells' diagonals (square cells): 1x along them, 3x across them") {
    // Linear analysis of the interpolated height kappa/2 (n.x)^2 (bending_force.hpp):
    // along the (i,j)-(i+1,j+1) diagonals only they fold, by kappa s/sqrt2 with
    // w = 2, i.e. (k/2) kappa^2 s^2 per diagonal; across them every interior edge
    // folds with (k/2) kappa^2 s^2. The cylinder departs from the parabola by
    // O((kappa L)^2) = 1e-4 relative at kappa L = 1e-2 (L ~ 0.2 m): tolerance 1e-3.
    const double s = 0.03, kappa = 0.05;
    const double per_hinge = 0.5 * kappa * kappa * s * s;
    const Vec3 diagonal = Vec3(1.0, 1.0, 0.0).normalized(), other = Vec3(1.0, -1.0, 0.0).normalized();
    for (const bool dihedral : {true, false}) {
      CAPTURE(dihedral);
      const BentSheet along = bent_sheet(nu, nv, s, s, dihedral, kappa, diagonal);
      const BentSheet across = bent_sheet(nu, nv, s, s, dihedral, kappa, other);
      const double e_along = energy_of(dihedral, along.hinges, along.x);
      const double e_across = energy_of(dihedral, across.hinges, across.x);
      CHECK(e_along == Approx(per_hinge * (nu - 1) * (nv - 1)).epsilon(1e-3));
      CHECK(e_across == Approx(per_hinge * static_cast<double>(along.hinges.size())).epsilon(1e-3));
    }
  }
}

namespace {

sim::SimulationSettings settings_of(const scene::SceneDesc& s, const std::string& integrator, int iterations) {
  sim::SimulationSettings settings;
  settings.integrator = integrator;
  settings.dt = s.solver.dt;
  settings.rate = s.output.rate;
  settings.duration = s.duration;
  settings.substeps = 1;
  settings.iterations = iterations;
  settings.threads = 1;
  return settings;
}

State run_to_end(const scene::SceneDesc& s, const Model& model, const std::string& integrator, int iterations) {
  sim::Simulator simulator(model, scene::initial_state(s, model), settings_of(s, integrator, iterations));
  REQUIRE(simulator.run(nullptr).exit_code == ExitCode::kSuccess);
  return simulator.state();
}

}  // namespace

TEST_CASE("bending: one xpbd substep of a lone hinge is its implicit Euler step", "[pbd][bending]") {
  // A 2 x 2 cloth has one hinge, its diagonal; three corners pinned, the fourth
  // (wing p3, |K_3| = |e|/h3 = 2 on the unit square, A = 1) falls under gravity
  // normal to the sheet. The isometric constraint is linear, so the projection solves
  //   (m/h^2)(z1 - z0) = m g - (k/A) K_3^2 (z1 - z0)  exactly:
  //   z1 - z0 = -m g h^2 / (m + h^2 (k/A) K_3^2)
  // (0.56 of the free fall's h^2 g here). The stretch springs to the pinned
  // neighbours move the wing in the plane, which changes only C's in-plane part;
  // their z move is O((dz/s)^2 dz) ~ 1e-7 dz. The dihedral constraint's
  // linearisation about the flat state is the isometric one (w |grad theta|^2 =
  // 2 * 2 = K_3^2 / A), off by O(theta^2) ~ 1e-6 at theta ~ 7e-4. Tolerance 1e-5.
  const double m = 0.25, h = 0.01, k = 500.0, g = 9.81;
  for (const char* model_name : {"isometric", "dihedral"}) {
    CAPTURE(model_name);
    const std::string yaml = std::string(R"(duration: 0.01
output: {rate: 100}
solver: {integrator: xpbd, dt: 0.01}
gravity: [0, 0, -9.81]
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [2, 2], mass: 1.0,
         stiffness: {stretch: 1.0e3}, bending: {model: )") + model_name + R"(, stiffness: 500},
         pin: [[0, 0], [1, 0], [1, 1]]}]
)";
    const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
    const Model model = scene::build_model(s);
    REQUIRE(model.dihedral_bending.size() + model.isometric_bending.size() == 1);
    const State end = run_to_end(s, model, "xpbd", 1);
    const double dz = end.y[model.layout.position_offset() + 3 * 2 + 2];  // particle c[0,1]
    const double expected = -m * g * h * h / (m + h * h * k * 4.0);
    CHECK(dz == Approx(expected).epsilon(1e-5));
  }
}

namespace {

// A strip 0.2 m x 0.04 m, 21 x 3 particles (s_u = 0.01 m), 8 g, columns i = 0 and 1
// pinned (a clamp: the first hinge sits at column 1), bending stiffness D = 1 N m.
std::string cantilever(const std::string& integrator, const std::string& model, double dt, double duration) {
  return "duration: " + std::to_string(duration) + "\noutput: {rate: " + std::to_string(1.0 / dt) +
         "}\nsolver: {integrator: " + integrator + ", dt: " + std::to_string(dt) + R"(}
gravity: [0, 0, -9.81]
cloth: [{name: strip, corner: [0, 0, 0], size: [0.2, 0.04], resolution: [21, 3], mass: 0.008,
         stiffness: {stretch: 1.0e4, shear: 1.0e3}, bending: {model: )" + model + R"(, stiffness: 1.0},
         pin: [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2]]}]
)";
}

/// The static tip deflection of the discrete beam the hinges make: N = 19 rigid
/// links of s = 0.01 m from the clamp, a rotational spring K = D b / s at each
/// node (the nv - 1 v-edges of a column: (k/2)(s_v/s_u) theta^2 each), the load
/// F = m_column g at each of the N free columns. Small angles: the moment at node
/// N - m is F s m (m + 1)/2, so
///   delta = (F s^2 / (2K)) sum_{m=1..N} m^2 (m + 1)
///         = delta_EB (1 + 10/(3N) + 3/N^2 + 2/(3N^3)),
/// delta_EB = q L^4 / (8 D b) with q = F/s and L = N s (Euler-Bernoulli).
constexpr int kLinks = 19;
constexpr double kSpacing = 0.01, kWidth = 0.04, kD = 1.0;
constexpr double kColumnLoad = 0.008 / 21.0 * 9.81;
double euler_bernoulli_tip() {
  const double q = kColumnLoad / kSpacing, l = kLinks * kSpacing;
  return q * std::pow(l, 4) / (8.0 * kD * kWidth);
}
double discrete_beam_tip() {
  const double n = kLinks;
  return euler_bernoulli_tip() * (1.0 + 10.0 / (3.0 * n) + 3.0 / (n * n) + 2.0 / (3.0 * n * n * n));
}

double tip_deflection(const std::string& yaml, const std::string& integrator, int iterations) {
  const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
  const Model model = scene::build_model(s);
  const State end = run_to_end(s, model, integrator, iterations);
  // The three particles of the last column, i = 20.
  double z = 0.0;
  for (int j = 0; j < 3; ++j) z += end.y[model.layout.position_offset() + 3 * (20 + 21 * j) + 2];
  return -z / 3.0;
}

}  // namespace

TEST_CASE("bending: a clamped strip comes to the static equilibrium of its hinges, softer than the cylindrical beam",
          "[forces][bending][implicit]") {
  // The discrete beam, summed directly, equals its closed form.
  double sum = 0.0;
  for (int m = 1; m <= kLinks; ++m) sum += m * m * (m + 1.0);
  CHECK(kColumnLoad * kSpacing * kSpacing / (2.0 * kD * kWidth / kSpacing) * sum ==
        Approx(discrete_beam_tip()).epsilon(1e-14));

  // Implicit Euler with h = 1 s >> the strip's periods is Newton's method on the
  // static equilibrium (isometric: exact constant Jacobian), run 30 steps.
  const std::string yaml = cantilever("implicit_euler", "isometric", 1.0, 30.0);
  const double implicit = tip_deflection(yaml, "implicit_euler", 1);

  // Truth: the small-deflection equilibrium of the same hinges, solved here. The
  // out-of-plane displacements w decouple from the in-plane springs at first
  // order (a spring's length changes by O(w^2)), so J_zz w = -f_gravity with J
  // the hinges' constant Jacobian (its z-z blocks) over the free particles.
  const scene::SceneDesc s = scene::load_scene_text(yaml, "test.yaml");
  const Model model = scene::build_model(s);
  std::vector<Triplet> triplets;
  forces::add_isometric_bending_jacobian(model.isometric_bending, triplets);
  const Index n = model.particle_count();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, n);
  for (const Triplet& t : triplets) {
    if (t.row() % 3 == 2 && t.col() % 3 == 2) j(t.row() / 3, t.col() / 3) += t.value();
  }
  std::vector<Index> free;
  for (Index i = 0; i < n; ++i) {
    if (model.particles.inv_mass[static_cast<std::size_t>(i)] != 0.0) free.push_back(i);
  }
  const auto f = static_cast<Index>(free.size());
  Eigen::MatrixXd a(f, f);
  Eigen::VectorXd load(f);
  for (Index r = 0; r < f; ++r) {
    for (Index c = 0; c < f; ++c) a(r, c) = -j(free[r], free[c]);
    load[r] = -model.particles.mass[static_cast<std::size_t>(free[r])] * 9.81;
  }
  const Eigen::VectorXd w = a.ldlt().solve(load);
  double linear_tip = 0.0;
  for (Index r = 0; r < f; ++r) {
    if (free[r] % 21 == 20) linear_tip -= w[r] / 3.0;
  }
  // delta/L ~ 0.015: the large-deflection correction is O((delta/L)^2) ~ 2e-4,
  // isometric's 1 - theta^2/12 below 2e-5, the springs' stretch under the
  // ~0.1 N tension ~1e-5 m / 0.2 m: tolerance 1e-3.
  CHECK(implicit == Approx(linear_tip).epsilon(1.0e-3));

  // The cylindrical (width-independent) bend is the discrete beam; the strip may
  // also twist, and a structure with more freedom is never stiffer (Rayleigh),
  // so delta >= delta_beam. On the generator's grid the hinges' energy density
  // for w = (a x^2 + 2 tau x y + b y^2)/2 is (D/2)[(a + tau)^2 + (b + tau)^2 + 4 tau^2]
  // (bending_force.hpp's edge folds): bending couples to twist, and the free edges
  // of a narrow strip let it twist. Measured on this 2-cell strip: 1.56 times the
  // beam; the middle of strips 0.2, 0.4, 0.8 m wide (square cells): 1.13, 1.08,
  // 1.036, tending to the beam as the edges recede (too slow to test here).
  CHECK(implicit >= discrete_beam_tip());
  CHECK(discrete_beam_tip() / euler_bernoulli_tip() ==
        Approx(1.0 + 10.0 / (3.0 * kLinks)).margin(3.5 / (kLinks * kLinks)));
}

}  // namespace physim
