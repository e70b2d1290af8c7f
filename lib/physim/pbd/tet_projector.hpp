#pragma once
/// Tetrahedral solids as XPBD constraints: the Neo-Hookean formulation of
/// Macklin & Mueller 2021 ("A Constraint-based Formulation of Stable
/// Neo-Hookean Materials", MIG 2021). Each element (rest volume V, F = Ds Dm^-1)
/// carries two constraints,
///   deviatoric   C_D = |F|_F,          compliance alpha_D = 1 / (mu V),
///   hydrostatic  C_H = det F - gamma,  compliance alpha_H = 1 / (lambda_h V),
/// whose energy C_D^2 / (2 alpha_D) + C_H^2 / (2 alpha_H) = V (mu/2 I_C +
/// lambda_h/2 (J - gamma)^2) has no rest stress for gamma = 1 + mu / lambda_h.
/// Expanding it to second order in H = F - I gives mu/2 (|H|^2 + tr H^2) +
/// (lambda_h - mu)/2 (tr H)^2: linear elasticity with Lame's mu and lambda_h - mu,
/// so lambda_h = lambda + mu gives the solid its E and nu at small strain (the
/// forces/tet_materials.hpp models share that limit; at large strain this
/// energy lacks their log term). The volume term is finite for inverted
/// elements (J < 0), as the ODE model's.
///
/// Each sweep visits the elements in order and, per element, the deviatoric
/// then the hydrostatic constraint (Gauss-Seidel, serial: the same bits on
/// every thread count), with the XPBD multiplier update of
/// distance_projector.hpp without damping,
///   dlambda = (-C - alpha~ lambda) / (sum_a w_a |grad_a C|^2 + alpha~),
///   p_a += w_a grad_a C dlambda,   grad_a C = (dC/dF) b_a,
/// alpha~ = alpha / h^2; PBD drops the memory term alpha~ lambda. A constraint
/// whose gradient vanishes (F = 0 for C_D) or whose vertices are all fixed is skipped.
#include <vector>

#include "physim/core/types.hpp"
#include "physim/model/model.hpp"

namespace physim::pbd {

class TetProjector {
 public:
  TetProjector(const Model& model, bool xpbd);

  bool active() const { return !vertex_.empty(); }
  /// Zeroes the multipliers and sets alpha~ for substep h [s].
  void begin_substep(double h);
  /// One sweep over every element, moving p (3 x N, column-major).
  void sweep(double* p);

 private:
  bool xpbd_;
  std::vector<std::array<int, 4>> vertex_;
  std::vector<Eigen::Matrix3d> rest_inverse_;
  std::vector<double> compliance_d_, compliance_h_;  ///< alpha [1/(Pa m^3)]
  std::vector<double> gamma_;
  std::vector<double> inv_mass_;
  std::vector<double> alpha_tilde_d_, alpha_tilde_h_, lambda_d_, lambda_h_;
  double cached_h_ = 0.0;
};

}  // namespace physim::pbd
