#pragma once
/// Cloth bending hinges (model/model.hpp HingeSet, forces/bending_force.hpp) as
/// PBD/XPBD constraints, projected after the distance sweep of every iteration.
///
/// Each hinge's energy is written as E = C^T C / (2 alpha), so that XPBD
/// (Macklin et al. 2016) converges to the implicit step of the same energy the
/// ODE integrators see:
///  - dihedral: the scalar C = theta - theta0 with gradient d theta/d p_i
///    (Bridson et al. 2003) and compliance alpha = 1 / (k w);
///  - isometric: the vector C = sum_i K_i p_i (3 rows with the same gradient
///    K_i, so J W J^T = sum_i w_i K_i^2 times the identity) and alpha = (A0 + A1) / k;
///    the constraint is linear, so one projection of a lone hinge is exact.
/// Per substep h, with alpha~ = alpha / h^2 and lambda = 0 at its start,
///   dlambda = (-C - alpha~ lambda) / (sum_i w_i |grad_i C|^2 + alpha~),
///   p_i += w_i grad_i C dlambda,  lambda += dlambda;
/// PBD drops the multiplier's memory alpha~ lambda (as the distance projector
/// does, Müller's stiffness factor). Hinges carry no damping. Serial, in hinge
/// order (every hinge shares particles with its neighbours), so the result
/// does not depend on the thread count. Particles with inverse mass 0 do not move.
#include <array>
#include <vector>

#include "physim/model/model.hpp"

namespace physim::pbd {

class BendingProjector {
 public:
  BendingProjector(const Model& model, bool xpbd);
  bool active() const { return !dihedral_.empty() || !isometric_.empty(); }
  /// Clears the multipliers and sets alpha~ for a substep of length h [s].
  void begin_substep(double h);
  /// One Gauss-Seidel sweep over the hinges: dihedral, then isometric. p: 3 x N positions.
  void project(double* p);

 private:
  struct Hinge {
    std::array<int, 4> particles;
    std::array<double, 4> inv_mass;
    std::array<double, 4> cotangent;  ///< isometric K
    double rest_angle = 0.0;           ///< dihedral theta0 [rad]
    double compliance = 0.0;           ///< alpha [1/J] (dihedral) or [m^2/J] (isometric)
    double alpha_tilde = 0.0;          ///< alpha / h^2
    double inv_denominator = 0.0;      ///< isometric: 1 / (sum w K^2 + alpha~); 0 when nothing moves
    Vec3 lambda = Vec3::Zero();        ///< dihedral: x only
  };
  void project_dihedral(Hinge& hinge, double* p) const;
  void project_isometric(Hinge& hinge, double* p) const;

  bool xpbd_;
  std::vector<Hinge> dihedral_, isometric_;
};

}  // namespace physim::pbd
