// Corotated linear elasticity (Mueller & Gross 2004; Sifakis & Barbic, "FEM
// simulation of 3D deformable solids", SIGGRAPH 2012 course, section 5.2):
// linear elasticity in the frame that rotates with the element,
//   Psi = mu |F - R|^2 + lambda/2 (tr(S) - 3)^2,   F = R S (polar),
//   P   = 2 mu (F - R) + lambda (tr(S) - 3) R.
// dP/dF: with tr(S) = R : F and R^T dR skew (so dR : F = 0),
//   dP = 2 mu dF + lambda (R : dF) R + (lambda (tr S - 3) - 2 mu) dR,
// and from the signed SVD F = U Sigma V^T, dR = U W V^T with W skew,
//   W_ij = (M_ij - M_ji) / (sigma_i + sigma_j),   M = U^T dF V
// (the antisymmetric part of U^T dF V = W Sigma + dS_hat). The denominator is
// kept at or above kMinSum: sigma_i + sigma_j -> 0 only when an element is
// collapsed or inverted through a face, where the derivative of R is infinite;
// there dP/dF is an approximation, and finite.
#include "physim/forces/tet_materials.hpp"

namespace physim::forces {

namespace {

/// Floor of sigma_i + sigma_j in dR (dimensionless, F is).
constexpr double kMinSum = 1.0e-6;

double energy(const Eigen::Matrix3d& F, double mu, double lambda) {
  const SignedSvd s = signed_svd(F);
  const Eigen::Matrix3d R = s.u * s.v.transpose();
  const double trace_s = s.sigma.sum() - 3.0;
  return mu * (F - R).squaredNorm() + 0.5 * lambda * trace_s * trace_s;
}

Eigen::Matrix3d stress(const Eigen::Matrix3d& F, double mu, double lambda) {
  const SignedSvd s = signed_svd(F);
  const Eigen::Matrix3d R = s.u * s.v.transpose();
  return 2.0 * mu * (F - R) + lambda * (s.sigma.sum() - 3.0) * R;
}

Matrix9d stress_derivative(const Eigen::Matrix3d& F, double mu, double lambda) {
  const SignedSvd s = signed_svd(F);
  const Eigen::Matrix3d R = s.u * s.v.transpose();
  const double rotation_factor = lambda * (s.sigma.sum() - 3.0) - 2.0 * mu;
  Matrix9d out;
  for (int k = 0; k < 9; ++k) {
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    dF(k % 3, k / 3) = 1.0;
    const Eigen::Matrix3d M = s.u.transpose() * dF * s.v;
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) {
      for (int j = i + 1; j < 3; ++j) {
        const double w = (M(i, j) - M(j, i)) / std::max(s.sigma[i] + s.sigma[j], kMinSum);
        W(i, j) = w;
        W(j, i) = -w;
      }
    }
    const Eigen::Matrix3d dR = s.u * W * s.v.transpose();
    const Eigen::Matrix3d dP = 2.0 * mu * dF + lambda * R(k % 3, k / 3) * R + rotation_factor * dR;
    out.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dP.data());
  }
  return out;
}

}  // namespace

const TetMaterial kCorotatedMaterial{.name = "corotated",
                                     .id = TetMaterialModel::kCorotated,
                                     .energy = &energy,
                                     .stress = &stress,
                                     .stress_derivative = &stress_derivative};

}  // namespace physim::forces
