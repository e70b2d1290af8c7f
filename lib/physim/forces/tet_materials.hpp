#pragma once
/// Hyperelastic materials of the tetrahedral solids: one row per model
/// (`material.model`), each written in its own file (corotated_material.cpp,
/// neo_hookean_material.cpp). A row gives the energy density Psi(F) [J/m^3],
/// the first Piola-Kirchhoff stress P = dPsi/dF [Pa] and its derivative
/// dP/dF (9 x 9 over vec(F), column-major: index i + 3 j for F_ij), all in
/// terms of Lame's mu and lambda of the linear material both models agree with
/// at rest (Psi = mu |eps|^2 + lambda/2 tr(eps)^2 for small strain eps).
/// Every row is finite for every finite F, inverted (det F <= 0) and collapsed
/// (F = 0) included: tests/forces/tet_force_test.cpp checks that.
#include <span>
#include <string_view>

#include "physim/core/types.hpp"
#include "physim/model/tet_set.hpp"

namespace physim::forces {

using Matrix9d = Eigen::Matrix<double, 9, 9>;

struct TetMaterial {
  std::string_view name;  ///< as written in scenes
  TetMaterialModel id;
  double (*energy)(const Eigen::Matrix3d& F, double mu, double lambda) = nullptr;
  Eigen::Matrix3d (*stress)(const Eigen::Matrix3d& F, double mu, double lambda) = nullptr;
  Matrix9d (*stress_derivative)(const Eigen::Matrix3d& F, double mu, double lambda) = nullptr;
};

/// Every material, in TetMaterialModel order.
std::span<const TetMaterial> tet_materials();
const TetMaterial& tet_material(TetMaterialModel id);

/// The rows, defined in their own files.
extern const TetMaterial kCorotatedMaterial;
extern const TetMaterial kNeoHookeanMaterial;

/// Polar decomposition F = R S by the signed SVD F = U Sigma V^T (Irving,
/// Teran, Fedkiw 2004): U and V rotations, the sign of det F carried by the
/// smallest singular value, so R = U V^T is a rotation also for inverted F.
struct SignedSvd {
  Eigen::Matrix3d u, v;
  Vec3 sigma;  ///< sigma_0 >= sigma_1 >= |sigma_2|
};
SignedSvd signed_svd(const Eigen::Matrix3d& F);

}  // namespace physim::forces
