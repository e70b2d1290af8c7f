// Stable Neo-Hookean (B. Smith, F. de Goes, T. Kim, "Stable Neo-Hookean Flesh
// Simulation", ACM TOG 37(2), 2018, eq. 14 and section 3.4):
//   Psi = mu'/2 (I_C - 3) + lambda'/2 (J - alpha)^2 - mu'/2 log(I_C + 1),
//   I_C = |F|^2, J = det F, alpha, mu', lambda' as below.
// No log J: finite for inverted and collapsed elements (J <= 0). Psi is
// shifted by its rest value, lambda'/2 (1 - alpha)^2 - mu'/2 log 4, so that
// Psi(I) = 0 (the paper's form is not zero at rest; forces do not change).
// Rest stress: P(I) = (3/4 mu' + lambda' (1 - alpha)) I = 0 gives
//   alpha = 1 + 3 mu' / (4 lambda').
// Lame re-parametrisation: expanding Psi to second order in H = F - I,
//   Psi ~ 3mu'/8 (|H|^2 + tr H^2) + (lambda'/2 - 5 mu'/16) (tr H)^2,
// which equals mu/2 (|H|^2 + tr H^2) + lambda/2 (tr H)^2 of linear elasticity for
//   mu' = 4/3 mu,   lambda' = lambda + 5/6 mu
// (the paper's values; lambda' > 0 for every Poisson ratio above -2.5).
// Stress and its derivative, with g = dJ/dF = cof F = [f1 x f2, f2 x f0, f0 x f1]:
//   P     = mu' (1 - 1/(I_C + 1)) F + lambda' (J - alpha) g,
//   dP/dF = mu' (1 - 1/(I_C + 1)) I + 2 mu'/(I_C + 1)^2 vec F vec F^T
//           + lambda' g g^T + lambda' (J - alpha) d^2J/dF^2,
// d^2J/dF^2 [dF] = [df1 x f2 + f1 x df2, df2 x f0 + f2 x df0, df0 x f1 + f0 x df1].
#include "physim/forces/tet_materials.hpp"

#include <cmath>

namespace physim::forces {

namespace {

struct Parameters {
  double mu, lambda, alpha;
};
Parameters reparametrise(double mu, double lambda) {
  const double mu_p = 4.0 / 3.0 * mu;
  const double lambda_p = lambda + 5.0 / 6.0 * mu;
  return {mu_p, lambda_p, 1.0 + 0.75 * mu_p / lambda_p};
}

Eigen::Matrix3d cofactor(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d g;
  g.col(0) = F.col(1).cross(F.col(2));
  g.col(1) = F.col(2).cross(F.col(0));
  g.col(2) = F.col(0).cross(F.col(1));
  return g;
}

double energy(const Eigen::Matrix3d& F, double mu, double lambda) {
  const Parameters p = reparametrise(mu, lambda);
  const double ic = F.squaredNorm();
  const double j = F.determinant() - p.alpha;
  const double rest = 0.5 * p.lambda * (1.0 - p.alpha) * (1.0 - p.alpha) - 0.5 * p.mu * std::log(4.0);
  return 0.5 * p.mu * (ic - 3.0) + 0.5 * p.lambda * j * j - 0.5 * p.mu * std::log(ic + 1.0) - rest;
}

Eigen::Matrix3d stress(const Eigen::Matrix3d& F, double mu, double lambda) {
  const Parameters p = reparametrise(mu, lambda);
  const double ic = F.squaredNorm();
  return p.mu * (1.0 - 1.0 / (ic + 1.0)) * F + p.lambda * (F.determinant() - p.alpha) * cofactor(F);
}

Matrix9d stress_derivative(const Eigen::Matrix3d& F, double mu, double lambda) {
  const Parameters p = reparametrise(mu, lambda);
  const double ic = F.squaredNorm();
  const double j_term = p.lambda * (F.determinant() - p.alpha);
  const Eigen::Matrix3d g = cofactor(F);
  const Eigen::Map<const Eigen::Matrix<double, 9, 1>> vf(F.data()), vg(g.data());
  Matrix9d out = p.mu * (1.0 - 1.0 / (ic + 1.0)) * Matrix9d::Identity() +
                 (2.0 * p.mu / ((ic + 1.0) * (ic + 1.0))) * vf * vf.transpose() + p.lambda * vg * vg.transpose();
  for (int k = 0; k < 9; ++k) {
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    dF(k % 3, k / 3) = 1.0;
    Eigen::Matrix3d dg;
    dg.col(0) = dF.col(1).cross(F.col(2)) + F.col(1).cross(dF.col(2));
    dg.col(1) = dF.col(2).cross(F.col(0)) + F.col(2).cross(dF.col(0));
    dg.col(2) = dF.col(0).cross(F.col(1)) + F.col(0).cross(dF.col(1));
    out.col(k) += j_term * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dg.data());
  }
  return out;
}

}  // namespace

const TetMaterial kNeoHookeanMaterial{.name = "neo_hookean",
                                      .id = TetMaterialModel::kNeoHookean,
                                      .energy = &energy,
                                      .stress = &stress,
                                      .stress_derivative = &stress_derivative};

}  // namespace physim::forces
