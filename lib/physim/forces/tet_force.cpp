#include "physim/forces/tet_force.hpp"

#include <Eigen/Eigenvalues>

#include "physim/forces/tet_materials.hpp"

namespace physim::forces {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

/// b_0..b_3 of element e as the columns of a 3 x 4 matrix.
Eigen::Matrix<double, 3, 4> shape_gradients(const TetSet& tets, Index e) {
  const Eigen::Matrix3d& B = tets.rest_inverse[static_cast<std::size_t>(e)];
  Eigen::Matrix<double, 3, 4> b;
  b.rightCols<3>() = B.transpose();
  b.col(0) = -(b.col(1) + b.col(2) + b.col(3));
  return b;
}

Eigen::Matrix3d gradient_of(const TetSet& tets, Index e, const Eigen::Ref<const Matrix3Xd>& field) {
  const std::array<int, 4>& v = tets.vertex[static_cast<std::size_t>(e)];
  Eigen::Matrix3d ds;
  for (int a = 0; a < 3; ++a) ds.col(a) = field.col(v[static_cast<std::size_t>(a + 1)]) - field.col(v[0]);
  return ds * tets.rest_inverse[static_cast<std::size_t>(e)];
}

/// Adds -V S b_a to f at the element's vertices.
void scatter_stress(const TetSet& tets, Index e, const Eigen::Matrix3d& stress, Matrix3Xd& f) {
  const auto k = static_cast<std::size_t>(e);
  const Eigen::Matrix<double, 3, 4> h = -tets.rest_volume[k] * stress * shape_gradients(tets, e);
  for (int a = 0; a < 4; ++a) f.col(tets.vertex[k][static_cast<std::size_t>(a)]) += h.col(a);
}

/// -V G^T A G for the 9 x 9 A over vec(F).
Matrix12d element_matrix(const TetSet& tets, Index e, const Matrix9d& A) {
  const Eigen::Matrix<double, 3, 4> b = shape_gradients(tets, e);
  // G (9 x 12): d vec(F)_(i + 3 j) / d x_(a, c) = delta_ic b_a[j].
  Eigen::Matrix<double, 9, 12> G = Eigen::Matrix<double, 9, 12>::Zero();
  for (int a = 0; a < 4; ++a)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) G(i + 3 * j, 3 * a + i) = b(j, a);
  return -tets.rest_volume[static_cast<std::size_t>(e)] * (G.transpose() * A * G);
}

void append_blocks(const TetSet& tets, Index e, const Matrix12d& k, std::vector<Triplet>& out) {
  const std::array<int, 4>& v = tets.vertex[static_cast<std::size_t>(e)];
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) {
          out.emplace_back(3 * v[static_cast<std::size_t>(a)] + c, 3 * v[static_cast<std::size_t>(b)] + d,
                           k(3 * a + c, 3 * b + d));
        }
}

/// The linear isotropic tensor 2 mu sym + lambda tr I over vec(F) (9 x 9).
Matrix9d linear_tensor(double mu, double lambda) {
  Matrix9d c = Matrix9d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      c(i + 3 * j, i + 3 * j) += mu;
      c(i + 3 * j, j + 3 * i) += mu;
      if (i == j)
        for (int k = 0; k < 3; ++k) c(i + 3 * i, k + 3 * k) += lambda;
    }
  return c;
}

}  // namespace

Eigen::Matrix3d deformation_gradient(const TetSet& tets, Index e, const Eigen::Ref<const Matrix3Xd>& x) {
  return gradient_of(tets, e, x);
}

void accumulate_tet_elasticity(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& x, Matrix3Xd& f) {
  for (Index e = 0; e < tets.size(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    const TetMaterial& material = tet_material(tets.model[k]);
    scatter_stress(tets, e, material.stress(gradient_of(tets, e, x), tets.mu[k], tets.lambda[k]), f);
  }
}

double tet_elastic_energy(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& x) {
  double energy = 0.0;
  for (Index e = 0; e < tets.size(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    const TetMaterial& material = tet_material(tets.model[k]);
    energy += tets.rest_volume[k] * material.energy(gradient_of(tets, e, x), tets.mu[k], tets.lambda[k]);
  }
  return energy;
}

Eigen::Matrix<double, 12, 12> tet_stiffness(const TetSet& tets, Index e, const Eigen::Ref<const Matrix3Xd>& x,
                                            bool project) {
  const auto k = static_cast<std::size_t>(e);
  const TetMaterial& material = tet_material(tets.model[k]);
  Matrix9d A = material.stress_derivative(gradient_of(tets, e, x), tets.mu[k], tets.lambda[k]);
  A = 0.5 * (A + A.transpose());  // symmetric in exact arithmetic (a Hessian); exactly so here
  if (project) {
    const Eigen::SelfAdjointEigenSolver<Matrix9d> eigen(A);
    if (eigen.info() == Eigen::Success && eigen.eigenvalues().minCoeff() < 0.0) {
      const Vector9d clamped = eigen.eigenvalues().cwiseMax(0.0);
      A = eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
      A = 0.5 * (A + A.transpose());
    }
  }
  return element_matrix(tets, e, A);
}

void add_tet_elasticity_jacobian(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& x,
                                 std::vector<Triplet>& dfdx) {
  for (Index e = 0; e < tets.size(); ++e) append_blocks(tets, e, tet_stiffness(tets, e, x, true), dfdx);
}

void accumulate_tet_damping(const TetSet& tets, const Eigen::Ref<const Matrix3Xd>& v, Matrix3Xd& f) {
  for (Index e = 0; e < tets.size(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    const double beta = tets.damping[k];
    if (beta == 0.0) continue;
    const Eigen::Matrix3d rate = gradient_of(tets, e, v);
    const Eigen::Matrix3d stress = beta * (tets.mu[k] * (rate + rate.transpose()) +
                                           tets.lambda[k] * rate.trace() * Eigen::Matrix3d::Identity());
    scatter_stress(tets, e, stress, f);
  }
}

void add_tet_damping_jacobian(const TetSet& tets, std::vector<Triplet>& dfdv) {
  for (Index e = 0; e < tets.size(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    if (tets.damping[k] == 0.0) continue;
    append_blocks(tets, e, element_matrix(tets, e, tets.damping[k] * linear_tensor(tets.mu[k], tets.lambda[k])),
                  dfdv);
  }
}

}  // namespace physim::forces
