#include "physim/forces/tet_materials.hpp"

#include <array>
#include <Eigen/SVD>

namespace physim::forces {

std::span<const TetMaterial> tet_materials() {
  // In TetMaterialModel order (the registry test checks that each row's id is its index).
  static const std::array<TetMaterial, 2> rows{kCorotatedMaterial, kNeoHookeanMaterial};
  return rows;
}

const TetMaterial& tet_material(TetMaterialModel id) { return tet_materials()[static_cast<std::size_t>(id)]; }

SignedSvd signed_svd(const Eigen::Matrix3d& F) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  SignedSvd out{svd.matrixU(), svd.matrixV(), svd.singularValues()};
  if (out.u.determinant() < 0.0) {
    out.u.col(2) *= -1.0;
    out.sigma[2] *= -1.0;
  }
  if (out.v.determinant() < 0.0) {
    out.v.col(2) *= -1.0;
    out.sigma[2] *= -1.0;
  }
  return out;
}

}  // namespace physim::forces
