// Spring, damper and drag Jacobians against central finite differences of the
// force, what the damper's dropped position term is, the compression clamp, and
// symmetry and definiteness of the assembled matrices.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "physim/core/sparse.hpp"
#include "physim/dynamics/eval_derivative.hpp"
#include "physim/dynamics/linearisation.hpp"
#include "physim/dynamics/workspace.hpp"
#include "physim/forces/spring_force.hpp"
#include "physim/forces/uniform_forces.hpp"
#include "physim/scene/build_model.hpp"
#include "support/random_systems.hpp"

using namespace physim;

namespace {

using Mat3 = Eigen::Matrix3d;
using DenseMatrix = Eigen::MatrixXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Central-difference step for positions, relative to the spring length L. The
/// spring force is -ks (l - r d): the -ks l part is linear, and the k-th
/// derivatives of d = l / L are O(1 / L^k), so the third derivative of the force
/// is about c ks r / L^3 with c <= ~15, while the Jacobian is about
/// ks max(1, r / L). With step delta = kFdRelativeStep L the truncation error
/// delta^2 |f'''| / 6 is then <= 2.5 kFdRelativeStep^2 of the Jacobian, and the
/// rounding error (|f| ~ ks max(L, r), perturbing x ~ L) is a few eps /
/// kFdRelativeStep of it: 2.5e-10 and ~1e-11 for 1e-5.
constexpr double kFdRelativeStep = 1.0e-5;
/// Accepted |J - J_fd| relative to the largest |J| entry: the bound above, times 10.
constexpr double kFdTolerance = 3.0e-9;
/// Velocity step [m/s]: the force is linear in v, so only rounding remains,
/// ~ eps |f| / delta relative to kd; |f| <= ks |L - r| + kd |dv| is O(10^2).
constexpr double kFdVelocityStep = 1.0e-3;
constexpr double kFdVelocityTolerance = 1.0e-9;

/// A pair of particles a = 0 at x_a, b = 1 at the origin (so l = x_a exactly).
struct SpringPair {
  SpringSet springs;
  Matrix3Xd x{3, 2};
  Matrix3Xd v{3, 2};
};

SpringPair make_pair(double length, double rest, double ks, double kd, const Vec3& va,
                     const Vec3& vb) {
  SpringPair pair;
  pair.springs.i = {0};
  pair.springs.j = {1};
  pair.springs.rest_length = {rest};
  pair.springs.stiffness = {ks};
  pair.springs.damping = {kd};
  pair.x.col(0) = length * Vec3(0.48, -0.6, 0.64);  // a unit vector
  pair.x.col(1).setZero();
  pair.v.col(0) = va;
  pair.v.col(1) = vb;
  return pair;
}

// The force on every coordinate, flattened (index 3 i + c).
VectorXd spring_force(const SpringSet& springs, const Matrix3Xd& x, const Matrix3Xd& v) {
  Matrix3Xd f = Matrix3Xd::Zero(3, x.cols());
  forces::accumulate_springs(springs, x, v, f);
  return Eigen::Map<const VectorXd>(f.data(), f.size());
}

// Central differences of the force with respect to x (positions = true) or v.
DenseMatrix finite_difference_jacobian(const SpringPair& pair, bool positions, double step) {
  const Index size = pair.x.size();
  DenseMatrix jacobian(size, size);
  for (Index k = 0; k < size; ++k) {
    Matrix3Xd up_x = pair.x, down_x = pair.x, up_v = pair.v, down_v = pair.v;
    Matrix3Xd& up = positions ? up_x : up_v;
    Matrix3Xd& down = positions ? down_x : down_v;
    up.data()[k] += step;
    down.data()[k] -= step;
    jacobian.col(k) = (spring_force(pair.springs, up_x, up_v) -
                       spring_force(pair.springs, down_x, down_v)) /
                      (2.0 * step);
  }
  return jacobian;
}

struct Jacobians {
  DenseMatrix dfdx;
  DenseMatrix dfdv;
};

Jacobians analytic_jacobians(const SpringSet& springs, const Matrix3Xd& x, bool clamp) {
  std::vector<Triplet> dfdx, dfdv;
  forces::add_spring_jacobians(springs, x, dfdx, dfdv, clamp);
  const Index size = x.size();
  SparseMatrix a(size, size), b(size, size);
  a.setFromTriplets(dfdx.begin(), dfdx.end());
  b.setFromTriplets(dfdv.begin(), dfdv.end());
  return {DenseMatrix(a), DenseMatrix(b)};
}

// The damper's position derivative that add_spring_jacobians leaves out, as the
// full 6 x 6 matrix: df_a/dx_a = -(kd / L) [d (dv^T P) + (dv . d) P].
DenseMatrix dropped_damper_term(const SpringPair& pair) {
  const Vec3 l = pair.x.col(0) - pair.x.col(1);
  const double length = l.norm();
  const Vec3 d = l / length;
  const Vec3 dv = pair.v.col(0) - pair.v.col(1);
  const Mat3 projector = Mat3::Identity() - d * d.transpose();
  const Mat3 block = -(pair.springs.damping[0] / length) *
                     (d * (dv.transpose() * projector) + dv.dot(d) * projector);
  DenseMatrix full(6, 6);
  full << block, -block, -block, block;
  return full;
}

}  // namespace

TEST_CASE("spring Jacobians match central differences of the force", "[implicit][forces]") {
  // Stretched, compressed, nearly zero length (entries ~ ks r / L = 1e8 ks), and
  // zero rest length (exactly linear); the unclamped matrix is the true derivative.
  struct Case {
    const char* name;
    double length;
    double rest;
  };
  const Case c = GENERATE(Case{"stretched", 1.5, 1.0}, Case{"compressed", 0.4, 1.0},
                          Case{"nearly zero length", 1.0e-8, 1.0}, Case{"zero rest length", 0.7, 0.0});
  CAPTURE(c.name);
  constexpr double kStiffness = 100.0;
  constexpr double kDamping = 0.7;
  // Equal end velocities: the damper force vanishes with its position derivative.
  const Vec3 velocity(0.3, -0.2, 0.5);
  const SpringPair pair = make_pair(c.length, c.rest, kStiffness, kDamping, velocity, velocity);

  const Jacobians exact = analytic_jacobians(pair.springs, pair.x, /*clamp=*/false);
  const DenseMatrix fd_x = finite_difference_jacobian(pair, true, kFdRelativeStep * c.length);
  const DenseMatrix fd_v = finite_difference_jacobian(pair, false, kFdVelocityStep);
  const double scale_x = exact.dfdx.cwiseAbs().maxCoeff();
  CAPTURE(scale_x, (exact.dfdx - fd_x).cwiseAbs().maxCoeff());
  CHECK((exact.dfdx - fd_x).cwiseAbs().maxCoeff() <= kFdTolerance * scale_x);
  CHECK((exact.dfdv - fd_v).cwiseAbs().maxCoeff() <= kFdVelocityTolerance * kDamping);

  if (c.rest == 0.0) {
    // alpha = 1: -ks I on the diagonal blocks, bit for bit.
    DenseMatrix expected(6, 6);
    expected << -kStiffness * Mat3::Identity(), kStiffness * Mat3::Identity(),
        kStiffness * Mat3::Identity(), -kStiffness * Mat3::Identity();
    CHECK(exact.dfdx == expected);
  }
}

TEST_CASE("spring Jacobians leave out exactly the damper's position derivative",
          "[implicit][forces]") {
  // Different end velocities: now df/dx has the damper term, which is dropped.
  const SpringPair pair = make_pair(1.3, 1.0, 100.0, 2.5, Vec3(0.3, -0.2, 0.5), Vec3(-0.4, 0.1, 0.2));
  const Jacobians kept = analytic_jacobians(pair.springs, pair.x, /*clamp=*/false);
  const DenseMatrix fd_x = finite_difference_jacobian(pair, true, kFdRelativeStep * 1.3);
  const DenseMatrix dropped = dropped_damper_term(pair);
  const double scale = fd_x.cwiseAbs().maxCoeff();
  CAPTURE(dropped.cwiseAbs().maxCoeff() / scale);
  // The term matters (it is not below the finite-difference noise) ...
  CHECK(dropped.cwiseAbs().maxCoeff() > 1.0e3 * kFdTolerance * scale);
  // ... and it is all that separates the kept matrix from the true derivative.
  CHECK((kept.dfdx + dropped - fd_x).cwiseAbs().maxCoeff() <= kFdTolerance * scale);
}

TEST_CASE("the compression clamp changes compressed springs only", "[implicit][forces]") {
  const Vec3 va(0.3, -0.2, 0.5), vb(-0.1, 0.2, 0.0);
  SECTION("stretched, however slightly: bit for bit unchanged") {
    const double length = GENERATE(1.0 + 1.0e-9, 1.2, 3.0);
    const SpringPair pair = make_pair(length, 1.0, 50.0, 0.3, va, vb);
    const Jacobians clamped = analytic_jacobians(pair.springs, pair.x, true);
    const Jacobians exact = analytic_jacobians(pair.springs, pair.x, false);
    CHECK(clamped.dfdx == exact.dfdx);
    CHECK(clamped.dfdv == exact.dfdv);
  }
  SECTION("compressed: indefinite without the clamp, -ks d d^T with it") {
    const double length = GENERATE(0.9, 0.5, 1.0e-6);
    const SpringPair pair = make_pair(length, 1.0, 50.0, 0.3, va, vb);
    const Jacobians clamped = analytic_jacobians(pair.springs, pair.x, true);
    const Jacobians exact = analytic_jacobians(pair.springs, pair.x, false);
    CHECK(clamped.dfdv == exact.dfdv);
    // -df/dx = [-B B; B -B] has the eigenvalues 2 eig(-B) and 0, and -B =
    // ks [alpha I + (1 - alpha) d d^T] has ks alpha across the spring: negative.
    const Eigen::SelfAdjointEigenSolver<DenseMatrix> exact_eigen(-exact.dfdx);
    const Eigen::SelfAdjointEigenSolver<DenseMatrix> clamped_eigen(-clamped.dfdx);
    const double expected_min = 2.0 * 50.0 * (1.0 - 1.0 / length);
    CHECK(exact_eigen.eigenvalues().minCoeff() ==
          Approx(expected_min).epsilon(1.0e3 * kEps));
    CHECK(clamped_eigen.eigenvalues().minCoeff() >= -16.0 * kEps * 50.0);
    // The clamped block is -ks d d^T: stiffness along the spring only.
    const Vec3 d = pair.x.col(0).normalized();
    const Mat3 block = clamped.dfdx.topLeftCorner<3, 3>();
    CHECK((block + 50.0 * d * d.transpose()).cwiseAbs().maxCoeff() <= 4.0 * kEps * 50.0);
  }
}

TEST_CASE("a zero-length spring has a defined Jacobian", "[implicit][forces]") {
  // r = 0: -ks I (its force -ks l is linear); r > 0: zero blocks, like its zero force.
  const double rest = GENERATE(0.0, 0.5);
  const bool clamp = GENERATE(false, true);
  SpringPair pair = make_pair(0.0, rest, 10.0, 1.0, Vec3(1, 0, 0), Vec3(0, 1, 0));
  const Jacobians j = analytic_jacobians(pair.springs, pair.x, clamp);
  REQUIRE(j.dfdx.allFinite());
  REQUIRE(j.dfdv.allFinite());
  CHECK(j.dfdv.isZero(0.0));
  if (rest == 0.0) {
    CHECK(j.dfdx.topLeftCorner<3, 3>() == -10.0 * Mat3::Identity());
  } else {
    CHECK(j.dfdx.isZero(0.0));
  }
  // The pattern is that of any other spring: 36 triplets per matrix.
  std::vector<Triplet> dfdx, dfdv;
  forces::add_spring_jacobians(pair.springs, pair.x, dfdx, dfdv, clamp);
  CHECK(dfdx.size() == 36);
  CHECK(dfdv.size() == 36);
}

TEST_CASE("drag Jacobian is -nu I", "[implicit][forces]") {
  std::vector<Triplet> dfdv;
  forces::add_drag_jacobian(0.25, 4, dfdv);
  SparseMatrix m(12, 12);
  m.setFromTriplets(dfdv.begin(), dfdv.end());
  CHECK(DenseMatrix(m) == -0.25 * DenseMatrix::Identity(12, 12));
}

TEST_CASE("assembled Jacobians of a model: symmetric, negative semidefinite, with drag",
          "[implicit][forces]") {
  // A ring of 8 random springs (some compressed, some stretched) with dampers, and drag.
  auto desc = test::random_particles(8);
  test::add_random_springs(desc);
  desc.springs[0].rest_length = 4.0;  // longer than the cube's diagonal: compressed
  desc.springs[5].rest_length = 4.0;
  desc.drag = 0.4;
  desc.gravity = Vec3(0.0, 0.0, -9.81);
  const Model model = scene::build_model(desc);
  const State state = scene::initial_state(desc, model);
  dynamics::Workspace ws(model, 1);
  VectorXd force;
  SparseMatrix dfdq, dfdv;
  REQUIRE(dynamics::eval_linearisation(model, 0.0, state.y, force, dfdq, dfdv, ws).is_ok());

  // The force is the one every integrator sees.
  dynamics::accumulate_forces(model, 0.0, state.y, ws);
  CHECK(force == Eigen::Map<const VectorXd>(ws.force.data(), ws.force.size()));

  // Exactly symmetric: every block is symmetric and duplicates are summed in the
  // same order for (i, j) and (j, i).
  const DenseMatrix k = dfdq;
  const DenseMatrix d = dfdv;
  CHECK(k == k.transpose());
  CHECK(d == d.transpose());

  // Negative semidefinite (clamped), to rounding: eigenvalues of -K above -n eps |K|.
  const double rounding_k = 64.0 * kEps * k.cwiseAbs().maxCoeff();
  const double rounding_d = 64.0 * kEps * d.cwiseAbs().maxCoeff();
  CHECK(Eigen::SelfAdjointEigenSolver<DenseMatrix>(-k).eigenvalues().minCoeff() >= -rounding_k);
  CHECK(Eigen::SelfAdjointEigenSolver<DenseMatrix>(-d).eigenvalues().minCoeff() >= -rounding_d);

  // Internal forces: every column of K, and of D without the drag, sums to zero per component.
  const DenseMatrix d_springs = d + model.drag * DenseMatrix::Identity(d.rows(), d.cols());
  for (Index col = 0; col < k.cols(); ++col) {
    for (Index c = 0; c < 3; ++c) {
      double sum_k = 0.0, sum_d = 0.0, abs_k = 0.0, abs_d = 0.0;
      for (Index i = 0; i < model.particle_count(); ++i) {
        sum_k += k(3 * i + c, col);
        sum_d += d_springs(3 * i + c, col);
        abs_k += std::abs(k(3 * i + c, col));
        abs_d += std::abs(d_springs(3 * i + c, col));
      }
      CHECK(std::abs(sum_k) <= 8.0 * kEps * abs_k);
      // d_springs = d + drag I: the diagonal entry of d rounded the sum of the
      // spring terms and -drag, so adding drag back leaves up to eps drag.
      CHECK(std::abs(sum_d) <= 8.0 * kEps * (abs_d + model.drag));
    }
  }

  // The ring has compressed springs, so the clamp was active: without it the
  // stiffness matrix is indefinite.
  const ConstParticleView p(model.layout, state.y);
  int compressed = 0;
  for (Index s = 0; s < model.springs.size(); ++s) {
    const auto k_s = static_cast<std::size_t>(s);
    const double length = (p.x.col(model.springs.i[k_s]) - p.x.col(model.springs.j[k_s])).norm();
    if (length < model.springs.rest_length[k_s]) ++compressed;
  }
  REQUIRE(compressed > 0);
  std::vector<Triplet> exact_triplets, unused;
  forces::add_spring_jacobians(model.springs, p.x, exact_triplets, unused, /*clamp_compression=*/false);
  SparseMatrix exact(k.rows(), k.cols());
  exact.setFromTriplets(exact_triplets.begin(), exact_triplets.end());
  CHECK(Eigen::SelfAdjointEigenSolver<DenseMatrix>(-DenseMatrix(exact)).eigenvalues().minCoeff() <
        -1.0);
}
