// The tetrahedral materials (forces/tet_materials.hpp) against truth: the
// stress is the derivative of the energy and dP/dF the derivative of the
// stress (central differences), both vanish / reduce to linear elasticity at
// rest (the Lame re-parametrisation of the stable Neo-Hookean model), the
// energy is invariant under rotations, and every row is finite for inverted and
// collapsed elements.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "physim/forces/tet_materials.hpp"

using namespace physim;
using forces::Matrix9d;

namespace {

Eigen::Matrix3d rotation(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).matrix(); }

/// F = R1 diag(s) R2 for random rotations and the given singular values.
Eigen::Matrix3d deformation(std::mt19937& rng, const Vec3& s) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
  return rotation(3.0 * u(rng), a) * s.asDiagonal() * rotation(3.0 * u(rng), b);
}

/// The linear isotropic tensor over vec(F): dP = 2 mu sym(dF) + lambda tr(dF) I.
Matrix9d linear_tensor(double mu, double lambda) {
  Matrix9d c = Matrix9d::Zero();
  for (int k = 0; k < 9; ++k) {
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    dF(k % 3, k / 3) = 1.0;
    const Eigen::Matrix3d dP = mu * (dF + dF.transpose()) + lambda * dF.trace() * Eigen::Matrix3d::Identity();
    c.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dP.data());
  }
  return c;
}

constexpr double kMu = 1.3, kLambda = 2.1;  // [Pa]: the identities below are exact whatever the scale

}  // namespace

TEST_CASE("tet materials: one row per model, in model order, named as scenes name them", "[forces][solids]") {
  const auto rows = forces::tet_materials();
  REQUIRE(rows.size() == std::size(kTetMaterialNames));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(static_cast<std::size_t>(rows[k].id) == k);
    CHECK(rows[k].name == kTetMaterialNames[k]);
    CHECK(&forces::tet_material(rows[k].id) == &rows[k]);
  }
}

TEST_CASE("tet materials: stress is dPsi/dF and its derivative is dP/dF (central differences)",
          "[forces][solids]") {
  std::mt19937 rng(5);
  // Singular values away from 0 (the corotated dR/dF has 1/(sigma_i + sigma_j)),
  // one inverted case (sigma_2 < 0) for each.
  const Vec3 cases[] = {{1.2, 0.9, 0.8}, {1.5, 1.1, 0.6}, {0.7, 0.6, 0.5}, {1.3, 1.0, -0.4}, {1.0, 1.0, 1.0}};
  for (const forces::TetMaterial& m : forces::tet_materials()) {
    for (const Vec3& s : cases) {
      const Eigen::Matrix3d F = deformation(rng, s);
      CAPTURE(m.name, s.transpose());
      // Central differences, h = 1e-6: truncation h^2 |Psi'''| / 6 and rounding
      // eps |Psi| / h; here |Psi| and its derivatives are O(10) (mu, lambda ~ 2,
      // |F| ~ 2), so both are below 1e-9; 1e-7 (1 + max |P|) leaves a margin of 100
      // while a wrong term is O(mu) ~ 1.
      const double h = 1.0e-6;
      const Eigen::Matrix3d P = m.stress(F, kMu, kLambda);
      const Matrix9d A = m.stress_derivative(F, kMu, kLambda);
      Eigen::Matrix3d dpsi;
      Matrix9d dP;
      for (int k = 0; k < 9; ++k) {
        Eigen::Matrix3d plus = F, minus = F;
        plus(k % 3, k / 3) += h;
        minus(k % 3, k / 3) -= h;
        dpsi(k % 3, k / 3) = (m.energy(plus, kMu, kLambda) - m.energy(minus, kMu, kLambda)) / (2.0 * h);
        const Eigen::Matrix3d column = (m.stress(plus, kMu, kLambda) - m.stress(minus, kMu, kLambda)) / (2.0 * h);
        dP.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(column.data());
      }
      CHECK((dpsi - P).cwiseAbs().maxCoeff() <= 1.0e-7 * (1.0 + P.cwiseAbs().maxCoeff()));
      CHECK((dP - A).cwiseAbs().maxCoeff() <= 1.0e-7 * (1.0 + A.cwiseAbs().maxCoeff()));
      // A Hessian is symmetric.
      CHECK((A - A.transpose()).cwiseAbs().maxCoeff() <= 1.0e-12 * (1.0 + A.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("tet materials: at rest no stress, and both linearise to the same linear elasticity",
          "[forces][solids]") {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Rounding of O(mu + lambda) sums of O(1) terms: a few ulps of 10.
  const double tol = 1.0e-13 * (kMu + kLambda);
  const Matrix9d expected = linear_tensor(kMu, kLambda);
  for (const forces::TetMaterial& m : forces::tet_materials()) {
    CAPTURE(m.name);
    CHECK(std::abs(m.energy(I, kMu, kLambda)) <= tol);
    CHECK(m.stress(I, kMu, kLambda).cwiseAbs().maxCoeff() <= tol);
    // The stable Neo-Hookean model with mu' = 4/3 mu, lambda' = lambda + 5/6 mu
    // has the small-strain moduli mu, lambda: without the re-parametrisation the
    // tensor would differ by O(mu).
    CHECK((m.stress_derivative(I, kMu, kLambda) - expected).cwiseAbs().maxCoeff() <= tol);
    // A rigid rotation stores nothing and leaves the energy of a deformation unchanged.
    const Eigen::Matrix3d Q = rotation(2.0, Vec3(1.0, -2.0, 0.5));
    CHECK(std::abs(m.energy(Q, kMu, kLambda)) <= tol);
    std::mt19937 rng(9);
    const Eigen::Matrix3d F = deformation(rng, Vec3(1.3, 0.8, 0.7));
    CHECK(m.energy(Q * F, kMu, kLambda) == Approx(m.energy(F, kMu, kLambda)).epsilon(1.0e-12));
  }
}

TEST_CASE("tet materials: finite for inverted, flat and collapsed elements", "[forces][solids]") {
  const Eigen::Matrix3d cases[] = {
      Eigen::Matrix3d::Zero(),
      -Eigen::Matrix3d::Identity(),
      Vec3(1.0, 1.0, -1.0).asDiagonal(),
      Vec3(1.0, 1.0, 0.0).asDiagonal(),
      Vec3(2.0, -1.0e-9, 1.0e-9).asDiagonal(),
  };
  for (const forces::TetMaterial& m : forces::tet_materials()) {
    for (const Eigen::Matrix3d& F : cases) {
      CAPTURE(m.name, F);
      CHECK(std::isfinite(m.energy(F, kMu, kLambda)));
      CHECK(m.stress(F, kMu, kLambda).allFinite());
      CHECK(m.stress_derivative(F, kMu, kLambda).allFinite());
    }
    // An inverted element is pushed back: the stress does work towards det F > 0.
    // Along F(t) = diag(1, 1, t) from t = -0.5: dPsi/dt = P_33 < 0 (the energy falls as t grows).
    const Eigen::Matrix3d inverted = Vec3(1.0, 1.0, -0.5).asDiagonal();
    CHECK(m.stress(inverted, kMu, kLambda)(2, 2) < 0.0);
  }
}
