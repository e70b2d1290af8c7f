#include "physim/pbd/shape_matching_projector.hpp"

#include <Eigen/SVD>

namespace physim::pbd {

ShapeMatchingProjector::ShapeMatchingProjector(const Model& model)
    : clusters_(model.shape_matching), mass_(model.particles.mass), inv_mass_(model.particles.inv_mass) {}

void ShapeMatchingProjector::project(double* p) const {
  const auto at = [p](int i) { return Eigen::Map<Vec3>(p + 3L * i); };
  for (Index c = 0; c < clusters_.size(); ++c) {
    const auto begin = static_cast<std::size_t>(clusters_.offsets[static_cast<std::size_t>(c)]);
    const auto end = static_cast<std::size_t>(clusters_.offsets[static_cast<std::size_t>(c) + 1]);
    // Centre of mass of the current positions.
    double mass = 0.0;
    Vec3 centre = Vec3::Zero();
    for (std::size_t k = begin; k < end; ++k) {
      const int i = clusters_.particles[k];
      mass += mass_[static_cast<std::size_t>(i)];
      centre += mass_[static_cast<std::size_t>(i)] * at(i);
    }
    centre /= mass;
    // A = sum m (p - c) r^T and its rotation.
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    for (std::size_t k = begin; k < end; ++k) {
      const int i = clusters_.particles[k];
      a += mass_[static_cast<std::size_t>(i)] * (at(i) - centre) * clusters_.rest[k].transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d u = svd.matrixU();
    const Eigen::Matrix3d& v = svd.matrixV();
    if ((u * v.transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
    const Eigen::Matrix3d rotation = u * v.transpose();
    // Towards the goals.
    const double alpha = clusters_.stiffness[static_cast<std::size_t>(c)];
    for (std::size_t k = begin; k < end; ++k) {
      const int i = clusters_.particles[k];
      if (inv_mass_[static_cast<std::size_t>(i)] == 0.0) continue;
      const Vec3 goal = centre + rotation * clusters_.rest[k];
      at(i) += alpha * (goal - at(i));
    }
  }
}

}  // namespace physim::pbd
