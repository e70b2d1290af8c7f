#pragma once
/// Tetrahedral finite elements (linear tets, forces/tet_force.hpp), one entry
/// per element, structure-of-arrays; present only when the scene has solids.
#include <array>
#include <string_view>
#include <vector>

#include "physim/core/types.hpp"

namespace physim {

/// The constitutive models of a solid's `material.model` (forces/tet_materials.hpp).
enum class TetMaterialModel : int {
  kCorotated = 0,   ///< corotated linear elasticity
  kNeoHookean = 1,  ///< stable Neo-Hookean (Smith, de Goes, Kim 2018)
};

/// Their names in scenes, in TetMaterialModel order (forces/tet_materials.hpp has one row each).
inline constexpr std::string_view kTetMaterialNames[] = {"corotated", "neo_hookean"};

/// Lame's parameters [Pa] of Young's modulus E [Pa] and Poisson's ratio nu in (-1, 0.5).
inline double lame_mu(double young, double poisson) { return young / (2.0 * (1.0 + poisson)); }
inline double lame_lambda(double young, double poisson) {
  return young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
}

struct TetSet {
  std::vector<std::array<int, 4>> vertex;  ///< particle indices, positively oriented at rest
  std::vector<Eigen::Matrix3d> rest_inverse;  ///< Dm^-1, Dm = [X1 - X0, X2 - X0, X3 - X0] at rest [1/m]
  std::vector<double> rest_volume;         ///< V = det(Dm) / 6 > 0 [m^3]
  std::vector<TetMaterialModel> model;
  std::vector<double> mu;                  ///< Lame's shear modulus [Pa] > 0
  std::vector<double> lambda;              ///< Lame's first parameter [Pa] (< 0 for poisson < 0)
  std::vector<double> damping;             ///< beta [s] >= 0, Kelvin-Voigt viscosity (tet_force.hpp)
  bool any_damping = false;                ///< some element has beta > 0
  Index size() const { return static_cast<Index>(vertex.size()); }
};

}  // namespace physim
