#include "physim/pbd/tet_projector.hpp"

#include <algorithm>
#include <cmath>

namespace physim::pbd {

TetProjector::TetProjector(const Model& model, bool xpbd)
    : xpbd_(xpbd),
      vertex_(model.tets.vertex),
      rest_inverse_(model.tets.rest_inverse),
      inv_mass_(model.particles.inv_mass) {
  for (Index e = 0; e < model.tets.size(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    const double mu = model.tets.mu[k], lambda_h = model.tets.lambda[k] + model.tets.mu[k];
    compliance_d_.push_back(1.0 / (mu * model.tets.rest_volume[k]));
    compliance_h_.push_back(1.0 / (lambda_h * model.tets.rest_volume[k]));
    gamma_.push_back(1.0 + mu / lambda_h);
  }
  const std::size_t n = vertex_.size();
  alpha_tilde_d_.assign(n, 0.0);
  alpha_tilde_h_.assign(n, 0.0);
  lambda_d_.assign(n, 0.0);
  lambda_h_.assign(n, 0.0);
}

void TetProjector::begin_substep(double h) {
  if (h != cached_h_) {
    const double inv_h2 = 1.0 / (h * h);
    for (std::size_t k = 0; k < vertex_.size(); ++k) {
      alpha_tilde_d_[k] = compliance_d_[k] * inv_h2;
      alpha_tilde_h_[k] = compliance_h_[k] * inv_h2;
    }
    cached_h_ = h;
  }
  std::fill(lambda_d_.begin(), lambda_d_.end(), 0.0);
  std::fill(lambda_h_.begin(), lambda_h_.end(), 0.0);
}

namespace {

/// One XPBD update of a constraint with value c and dC/dF = `gradient`, on the
/// element's vertices (positions x, inverse masses w, shape gradients b).
void update(double c, const Eigen::Matrix3d& gradient, const Eigen::Matrix<double, 3, 4>& b, const double* w,
            double alpha_tilde, bool memory, double& lambda, Eigen::Matrix<double, 3, 4>& x) {
  const Eigen::Matrix<double, 3, 4> g = gradient * b;
  double denominator = alpha_tilde;
  for (int a = 0; a < 4; ++a) denominator += w[a] * g.col(a).squaredNorm();
  if (!(denominator > 0.0) || !(denominator > alpha_tilde)) return;  // no gradient, or every vertex fixed
  const double dlambda = (-c - (memory ? alpha_tilde * lambda : 0.0)) / denominator;
  lambda += dlambda;
  for (int a = 0; a < 4; ++a) x.col(a) += (w[a] * dlambda) * g.col(a);
}

}  // namespace

void TetProjector::sweep(double* p) {
  for (std::size_t k = 0; k < vertex_.size(); ++k) {
    const std::array<int, 4>& v = vertex_[k];
    const Eigen::Matrix3d& B = rest_inverse_[k];
    Eigen::Matrix<double, 3, 4> b;
    b.rightCols<3>() = B.transpose();
    b.col(0) = -(b.col(1) + b.col(2) + b.col(3));
    Eigen::Matrix<double, 3, 4> x;
    double w[4];
    for (int a = 0; a < 4; ++a) {
      const long i = v[static_cast<std::size_t>(a)];
      x.col(a) = Eigen::Map<const Vec3>(p + 3 * i);
      w[a] = inv_mass_[static_cast<std::size_t>(i)];
    }
    // F = sum_a x_a b_a^T.
    Eigen::Matrix3d F = x * b.transpose();
    const double norm = F.norm();
    if (norm > 0.0) update(norm, F / norm, b, w, alpha_tilde_d_[k], xpbd_, lambda_d_[k], x);
    F = x * b.transpose();
    Eigen::Matrix3d cofactor;
    cofactor.col(0) = F.col(1).cross(F.col(2));
    cofactor.col(1) = F.col(2).cross(F.col(0));
    cofactor.col(2) = F.col(0).cross(F.col(1));
    update(F.determinant() - gamma_[k], cofactor, b, w, alpha_tilde_h_[k], xpbd_, lambda_h_[k], x);
    for (int a = 0; a < 4; ++a) {
      if (w[a] != 0.0) Eigen::Map<Vec3>(p + 3L * v[static_cast<std::size_t>(a)]) = x.col(a);
    }
  }
}

}  // namespace physim::pbd
